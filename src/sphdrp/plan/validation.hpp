#pragma once
// Validation of the planner's predictions on the duct solver (issue 6, item 4).
//
// A planned setting is run on the 2D duct (sphdrp::acoustics, one thread) with two probes on
// the axis a distance d = the problem's distance apart, the first `lead` metres downstream of
// the inflow zone, and the source bandwidth B = validation_bandwidth(f_max, dt) (below; pi f_max
// unless the time step is coarse), so that the pulse's spectrum
// exp(-omega^2 / 4 B^2) is still e^-1 of its peak at f_max and the phases there are measurable.
//
// Measured phase error at angular frequency omega (cross-spectrum of the two probe records):
//   phi(omega) = arg( P2(omega) conj(P1(omega)) exp(-i omega d / c0) ),
//   P(omega)   = sum_n w(t_n) p(t_n) e^{i omega t_n},
// unwrapped along the 48 frequencies from omega -> 0, i.e. omega (tau - d/c0) for an arrival
// delay tau (> 0: the numerical wave is slow). The window w of each probe is 1 from t = 0 (the
// duct starts from rest) to t_s = t_c + tau_g + t0 + 16/f_max and falls to 0 by a Hann taper
// of length L = 16/f_max:
//   w(t) = 1/2 (1 + cos(pi (t - t_s) / L))   on t_s < t < t_s + L,
// where t_c = t0 + x/c0 is the exact arrival at the probe, tau_g = x max_{f <= f_max}
// (1/c_g - 1/c0) the largest predicted group delay of the band (fully discrete c_g,
// fully_discrete.hpp; c_g floored at c0/4), and t0 = 4.5/B the pulse's half-width at e^-20 of
// its peak: the whole band has passed by t_c + tau_g + t0, and the 16 flat periods let the
// slow out-of-band train (below) decay before the taper starts. The duct's margin beyond the
// second probe is sized so that the outlet's echo (2 margin / c0 behind the pulse, ~8e-5 of A)
// reaches the second probe only t0 after its window has closed.
//
// Why not the rectangular window [t_c - 3 t0, t_c + 3 t0] used before. Measured on the
// planner's recommendation for E = 0.1 rad over 17 m (designed kernel q = 1.55, RK4 at
// 0.5 C_max, 7.19 PPW): the frequencies above f_max, up to the top of the propagating branch
// (about 1.9 f_max there), travel with c_g well below c0 and trail the pulse for tens of ms
// (|p2| = 4e-2 A 2-4 ms after the arrival, 2e-2 A at 4-6 ms, 3e-4 A after 30 ms; 9.4e-4 of the
// record's energy lies outside that window). Cutting that train abruptly leaked a ripple of
// +-0.025 rad into the phase at every frequency of the band: 0.123 rad at f_max against
// 0.1002 rad for the exact mode. The whole record without a taper (2 m margin) still missed by
// 7e-3 rad; with the window above the measurement agrees with the exact mode to 8e-6 rad
// (and to at most 8e-5 rad on every setting of the plan README's validation table).
//
// Predictions at the same omega:
//  - the planner's model (predicted_*): d (k_r(omega) - omega/c0) = d k_r (1 - c_num(k_r)/c0),
//    k_r the real wavenumber to which the integrator's phase alone assigns omega
//    (discrete_phase(nu(k_r)) = omega dt; acoustics::DiscreteDispersion): the error the
//    planner bounds over the band omega <= omega_max (planner.hpp, since commit 6d45cb5);
//  - the exact mode (mode_*): d (Re k(omega) - omega/c0), k(omega) the complex wavenumber with
//    which the fully discrete scheme carries a real frequency omega (mode_wavenumber below);
//    it differs from the planner's model only for RK4, by the second-order coupling of the
//    damping into the phase, Re k - k_r ~ -k_i gamma'/c_g (-5e-5 rad on the recommendation);
//  - the fixed-wavenumber form (samples[].fixed_wavenumber): -d k (c_num(k)/c0 - 1) at
//    k = omega/c0, the planner's model before 6d45cb5. It is the error of a fixed wavenumber,
//    not of a fixed frequency; to first order the two differ by the factor c0/c_g:
//    d (k(omega) - omega/c0) ~ d (omega - omega_num(k)) / c_g = (c0/c_g) d k (1 - c_num/c0).
// Both are compared as the maximum of |.| over 48 frequencies up to f_max (the planner's E) and
// at f_max itself. measurement_uncertainty is max over the band of |phi - phi'|, phi' measured
// with windows half as long (taper L/2 ending at t_s + L/2): an estimate of what the window
// leaves out, not a bound (measured on the README's settings: the deviation from the exact
// mode is between 0 and 6 times this estimate, and at most 8e-5 rad).
//
// Wall time: the duct's measured stepping time against CostModel::wall_time for the run's
// particle count (inflow zone, margin and PML included) and step count.
// A first-moment corrected setting runs the duct with `correction` first-moment
// (acoustics/duct_operator.hpp), and its predictions use the corrected operator.

#include <complex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sphdrp/common/progress.hpp"
#include "sphdrp/plan/planner.hpp"

namespace sphdrp::plan {

/// The inflow zone imposes the exact pulse at the step times t_n, so the part of its spectrum
/// above the step's Nyquist frequency 1/(2 dt) folds back into the band: the frequency
/// 1/dt - f_max lands on f_max. The source bandwidth keeps that alias below alias_ratio of the
/// band's top, |S(2 pi/dt - w_max)| / |S(w_max)| <= alias_ratio with S(w) = exp(-w^2 / 4B^2):
///   B = min(pi f_max, sqrt((w_a^2 - w_max^2) / (4 ln(1/alias_ratio)))),  w_a = 2 pi/dt - w_max.
/// Measured on the leapfrog kernel at 3.6 PPW (dt = 3.9e-4 s, aliases of 1.56 kHz onto 1 kHz):
/// B = pi f_max put 0.45 rad of alias into the measured phase near f_max; B = 1255 /s (this
/// rule) leaves < 3e-3 rad. At fine steps (dt < 1 / (3.5 f_max) or so) B stays pi f_max.
inline constexpr double alias_ratio = 1e-4;
[[nodiscard]] double validation_bandwidth(double fmax, double dt);

/// A probe record's analysis window: w = 1 for t <= taper_start, a Hann taper to 0 at
/// taper_start + taper_length, 0 after (see above).
struct SpectralWindow {
  double taper_start = 0.0;   ///< s
  double taper_length = 0.0;  ///< s, >= 0 (0: rectangular, cut at taper_start)
  [[nodiscard]] double weight(double t) const;
};

/// Unwrapped phi(omega_m) = arg(P2 conj(P1) e^{-i omega_m delay}) for ascending omega_m > 0, with
/// P_i(omega) = sum_n w_i(t_n) p_i(t_n) e^{i omega t_n}: phi is continued from the previous
/// frequency (the first one taken in (-pi, pi]), so it may exceed pi. t, p1 and p2 have equal
/// lengths (throws sphdrp::invalid_input "probes: ..." otherwise, or when omega is not ascending).
/// For p2(t) = p1(t - tau) with both pulses inside their windows, phi = omega (tau - delay).
[[nodiscard]] std::vector<double> cross_spectrum_phase(std::span<const double> t, std::span<const double> p1,
                                                       std::span<const double> p2, std::span<const double> omega,
                                                       double delay, const SpectralWindow& w1,
                                                       const SpectralWindow& w2);

/// The complex wavenumber k (1/m) of the fully discrete scheme at real angular frequency omega
/// along x of the square lattice: a plane wave p = Re[exp(i (k x - omega t))] with
/// discrete_phase(integrator, nu) = omega dt, nu = (c0 dt/dx) kbar(k dx), continued to complex
/// k dx through the sine series kbar(z) = sum_m c_m sin(s_m z) (ModifiedWavenumber) and the
/// integrator's phase (leapfrog 2 asin(nu/2); rk4 -i log(1 + i nu + ... + (i nu)^4/24)).
/// Im k >= 0 is the attenuation (nepers/m; 0 for the leapfrog). Newton's method from the real
/// root of acoustics::DiscreteDispersion (which neglects the coupling of RK4's damping into the
/// phase, a second-order term). NaN when omega does not propagate (above the branch's top).
[[nodiscard]] std::complex<double> mode_wavenumber(const GradientOperator& op, Integrator integrator, double dx,
                                                   double dt, double c0, double omega);

/// One of the 48 frequencies of a validation run.
struct PhaseSample {
  double frequency = 0.0;         ///< Hz
  double measured = 0.0;          ///< phi (rad, signed, unwrapped)
  double predicted = 0.0;         ///< the planner's model d (k_r - omega/c0) (rad, signed; inf: not carried)
  double mode = 0.0;              ///< exact mode d (Re k(omega) - omega/c0) (rad, signed; NaN: not carried)
  double fixed_wavenumber = 0.0;  ///< -d k (c_num(k)/c0 - 1) at k = omega/c0 (rad, signed)
  double uncertainty = 0.0;       ///< |phi - phi'| (shorter windows)
  double amplitude1 = 0.0;        ///< |P1(omega)| / |P1(0)|
  double amplitude2 = 0.0;        ///< |P2(omega)| / |P1(0)|
  double group_velocity = 0.0;    ///< fully discrete c_g / c0 at Re k(omega) dx (NaN: no mode)
};

struct ValidationRun {
  Setting setting;
  double probe_distance = 0.0;           ///< d between the two probe particles (m)
  double predicted_error = 0.0;          ///< max |planner's model| over the 48 frequencies (rad)
  double measured_error = 0.0;           ///< max |phi| over f <= f_max (rad)
  double mode_error = 0.0;               ///< max |exact mode| over f <= f_max (rad)
  double predicted_error_fmax = 0.0;     ///< |planner's model (f_max)|
  double measured_error_fmax = 0.0;      ///< |phi(f_max)|
  double mode_error_fmax = 0.0;          ///< |exact mode (f_max)|
  double measurement_uncertainty = 0.0;  ///< max over the band of |phi - phi'|
  double margin = 0.0;                   ///< duct length beyond the second probe (m)
  double group_delay_s = 0.0;            ///< tau_g of the second probe (s)
  SpectralWindow window1, window2;       ///< the windows of the two probes
  double predicted_wall_s = 0.0;         ///< cost model for this run
  double measured_wall_s = 0.0;          ///< time stepping only
  double particles = 0.0;
  double steps = 0.0;
  std::vector<PhaseSample> samples;  ///< the 48 frequencies, ascending
  [[nodiscard]] double error_ratio() const { return measured_error / predicted_error; }
  /// measured against the exact mode: 1 within the measurement's accuracy.
  [[nodiscard]] double mode_ratio() const { return measured_error / mode_error; }
  [[nodiscard]] double wall_ratio() const { return measured_wall_s / predicted_wall_s; }
};

/// Runs `setting` on the duct (see above). lead: distance from the inflow zone's edge to the
/// first probe (m); margin: the smallest duct length beyond the second probe before the PML (m);
/// it is lengthened when the windows need it. progress (progress.hpp; empty: none): the duct
/// run's steps, simulated time and particle-steps, as ticks whose `what` is `label`.
[[nodiscard]] ValidationRun validate_on_duct(const Problem& problem, const Setting& setting, const CostModel& cost,
                                             double lead = 2.0, double margin = 2.0,
                                             const ProgressCallback& progress = {},
                                             std::string_view label = "validate");

}  // namespace sphdrp::plan
