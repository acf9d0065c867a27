#pragma once
// What the dispersion analysis predicts the duct's probes will record.
//
// Along the duct's axis a plane wave exp(i(k x - omega t)) on the particles obeys the fully
// discrete dispersion relation of the SPH operator (Eq. 20, kbar(k dx) from the core library's
// ModifiedWavenumber along x) and the time integrator (dispersion/time_integrator.hpp):
//   omega dt = discrete_phase(integrator, nu),   nu = c0 dt kbar(k dx) / dx.
// The inflow zone imposes the exact pulse, so each frequency omega enters the particles at the
// zone's last column x_e and travels with the wavenumber k_num(omega) that solves this relation
// (the first branch, 0 < k dx < the maximum of kbar); an integrator whose |lambda| < 1 (RK4)
// also damps it, at the spatial rate gamma / c_g, gamma = -ln|lambda| / dt the temporal rate
// and c_g = c0 kbar'(k dx) discrete_phase'(nu) the fully discrete group velocity. Frequencies
// above the branch's top do not propagate.
// The prediction at a probe at distance d = x - x_e is therefore (FFTW, zero-padded)
//   p_predicted = IFFT[ FFT(p_exact at the probe) exp(-i (k_num - omega/c0) d - alpha d) ].

#include <span>
#include <vector>

#include "sphdrp/dispersion/gradient_operator.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/dispersion/time_integrator.hpp"

namespace sphdrp::acoustics {

struct DiscreteMode {
  bool propagating = false;
  double k = 0.0;            ///< k_num (1/m)
  double attenuation = 0.0;  ///< alpha (nepers per m), 0 for the leapfrog
  double phase_speed = 0.0;  ///< omega / k_num (m/s)
};

/// The fully discrete dispersion relation along x of an operator on the square lattice.
class DiscreteDispersion {
 public:
  DiscreteDispersion(const GradientOperator& op, Integrator integrator, double dx, double dt, double c0);
  /// The mode carried at angular frequency omega >= 0.
  [[nodiscard]] DiscreteMode at(double omega) const;
  /// Highest angular frequency that propagates.
  [[nodiscard]] double omega_max() const { return omega_max_; }
  [[nodiscard]] double dx() const { return dx_; }
  /// k dx at the top of the propagating branch (the first maximum of kbar).
  [[nodiscard]] double kdx_peak() const { return x_peak_; }

 private:
  ModifiedWavenumber mw_;
  Integrator integrator_;
  double dx_, dt_, c0_, cfl_;
  double x_peak_ = 0.0, kbar_peak_ = 0.0, omega_max_ = 0.0;
};

/// p_predicted: the exact signal at a probe, sampled every dt, propagated over the extra
/// numerical phase of `distance` metres (see above). Same length as `exact`.
[[nodiscard]] std::vector<double> predict_signal(std::span<const double> exact, double dt, double distance, double c0,
                                                 const DiscreteDispersion& dispersion);

struct DispersionSample {
  double omega = 0.0;       ///< rad/s
  double kdx_theory = 0.0;  ///< k_num dx from the analysis
  double c_measured = 0.0;  ///< phase speed omega distance / phase, ratio to c0
  double c_theory = 0.0;    ///< omega / (k_num c0)
  double weight = 0.0;      ///< |P1(omega)| / max |P1|
  double phase = 0.0;       ///< the unwrapped arg(P1 conj(P2)) = k_num distance (rad)
  /// The phase may be off by a multiple of 2 pi: weight < min_weight here, or a step of the
  /// unwrapping (between frequencies of weight >= min_weight) above pi/2 here or below.
  bool ambiguous = false;
};

/// Phase speed against frequency from the cross-spectrum of two probe signals a distance
/// apart on the axis (FFTW, zero-padded to 4 times the record): phase(omega) =
/// arg(P1 conj(P2)) = k_num(omega) distance (P2 = P1 e^{-i k d}), unwrapped along frequency.
/// The exact delay's part omega distance / c0 is removed first and the residual
///   r(omega) = arg(P1 conj(P2) e^{-i omega distance / c0})
/// is unwrapped np.unwrap-style from r(0) = 0: each frequency takes the branch of r nearest to
/// the last frequency of weight >= min_weight (frequencies of smaller weight do not move that
/// reference, so a spectral hole does not slip the phase); phase = omega distance / c0 + r.
/// Rows: every frequency from the first bin up to the last one of weight >= min_weight
/// (a tone burst's spectrum rises from 0 at omega = 0: its low rows are marked ambiguous).
/// A step above pi/2 between reliable frequencies may be a 2 pi slip (bins 2 pi/(n dt) apart
/// turn a delay tau by tau 2 pi/(n dt) <= pi/2 for tau up to the record's length): from there
/// on every row is marked ambiguous.
[[nodiscard]] std::vector<DispersionSample> measure_phase_speed(std::span<const double> p1, std::span<const double> p2,
                                                                double dt, double distance, double c0,
                                                                const DiscreteDispersion& dispersion,
                                                                double min_weight = 1e-3);

}  // namespace sphdrp::acoustics
