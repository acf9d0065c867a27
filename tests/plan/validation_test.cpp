// The duct validation's phase measurement (plan/validation.hpp): the cross-spectrum of a
// delayed copy returns omega tau, the exact mode's wavenumber satisfies the fully discrete
// dispersion relation, and a duct run whose phase error is known from the exact mode measures it.
#include "sphdrp/plan/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "plan_test_support.hpp"
#include "sphdrp/acoustics/duct_solver.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/dispersion/fully_discrete.hpp"

namespace sphdrp::plan {
namespace {

using test::message_of;

std::vector<double> band(double fmax, int n = 48) {
  std::vector<double> omega;
  for (int m = 1; m <= n; ++m) omega.push_back(2 * pi * fmax * m / n);
  return omega;
}

// A pulse with a non-trivial spectrum: the Gaussian of the duct's source (B = pi f_max) plus a
// modulated, later, broader Gaussian (so that the spectrum's phase is not linear).
double signal(double t) {
  const double b = pi * 1000.0;
  const double a = b * (t - 0.01), c = 0.5 * b * (t - 0.013);
  return std::exp(-a * a) + 0.3 * std::exp(-c * c) * std::sin(2 * pi * 700.0 * t);
}

TEST(SpectralWindow, FlatThenHannTaperThenZero) {
  const SpectralWindow w{1.0, 0.5};
  EXPECT_EQ(w.weight(0.0), 1.0);
  EXPECT_EQ(w.weight(1.0), 1.0);
  EXPECT_NEAR(w.weight(1.25), 0.5, 1e-15);
  EXPECT_NEAR(w.weight(1.125), 0.5 * (1 + std::cos(pi / 4)), 1e-15);
  EXPECT_EQ(w.weight(1.5), 0.0);
  EXPECT_EQ(w.weight(2.0), 0.0);
  const SpectralWindow rect{1.0, 0.0};
  EXPECT_EQ(rect.weight(1.0), 1.0);
  EXPECT_EQ(rect.weight(1.0 + 1e-12), 0.0);
}

// p2(t) = p1(t - tau), sampled (not shifted by whole samples: tau / dt = 123.456...). The
// sampled Gaussian's spectrum is below e^-80 beyond the Nyquist frequency 5 kHz, so the shift
// theorem holds for the sampled sums to round-off; the windows close where both records are
// below e^-100. The phase passes pi near 600 Hz and must be unwrapped.
TEST(CrossSpectrumPhase, DelayedCopyReturnsOmegaTau) {
  const double dt = 1e-4, tau = 0.0123456, delay = 0.0115;
  std::vector<double> t, p1, p2;
  for (int n = 0; n < 2000; ++n) {
    t.push_back(n * dt);
    p1.push_back(signal(t.back()));
    p2.push_back(signal(t.back() - tau));
  }
  const std::vector<double> omega = band(1000.0);
  const std::vector<double> phi =
      cross_spectrum_phase(t, p1, p2, omega, delay, SpectralWindow{0.03, 0.02}, SpectralWindow{0.045, 0.02});
  ASSERT_EQ(phi.size(), omega.size());
  for (std::size_t m = 0; m < omega.size(); ++m)
    EXPECT_NEAR(phi[m], omega[m] * (tau - delay), 1e-9) << "f = " << omega[m] / (2 * pi) << " Hz";
  EXPECT_GT(phi.back(), pi);  // unwrapped: 5.35 rad at 1 kHz

  // A delay the window of the second record cuts (it closes before the copy has passed): the
  // test above is sensitive to the window, the phase is then wrong.
  const std::vector<double> cut =
      cross_spectrum_phase(t, p1, p2, omega, delay, SpectralWindow{0.03, 0.02}, SpectralWindow{0.024, 0.0});
  double worst = 0.0;
  for (std::size_t m = 0; m < omega.size(); ++m) worst = std::max(worst, std::abs(cut[m] - omega[m] * (tau - delay)));
  EXPECT_GT(worst, 1e-2);
}

// A duct probe record (designed kernel, RK4: its slow out-of-band train is still arriving when
// the record ends) and the same record delayed by n whole samples, tau = n dt, its window
// delayed with it: P2 = e^{i omega tau} P1 term by term, so phi = omega (tau - delay) to
// round-off, however much of the train the window cuts.
TEST(CrossSpectrumPhase, DelayedDuctProbeRecordReturnsOmegaTau) {
  acoustics::DuctConfig c;
  c.kernel = std::string(SPHDRP_SOURCE_DIR) + "/tests/plan/data/designed_phase3e-4_R3.1.json";
  c.q = 1.55;
  c.dx = 0.0473003067127057;
  c.dt = 7.836207976808193e-05;
  c.integrator = Integrator::rk4;
  c.height = 0.1;
  c.length = 3.0;
  c.bandwidth = pi * 1000.0;
  c.threads = 1;
  c.quiet = true;
  c.probes = {{2.0, 0.05}};
  c.t_end = 0.03;
  acoustics::DuctSolver solver(c);
  const acoustics::RunResult run = acoustics::run(solver);
  const std::vector<double>& p = run.probes.at(0).p;
  const std::size_t n = 37;
  const double tau = static_cast<double>(n) * c.dt, delay = 0.001;
  std::vector<double> delayed(p.size(), 0.0);
  for (std::size_t i = n; i < p.size(); ++i) delayed[i] = p[i - n];
  const SpectralWindow w1{0.012, 0.006}, w2{0.012 + tau, 0.006};
  ASSERT_LT(w2.taper_start + w2.taper_length, run.t.back());
  const std::vector<double> omega = band(1000.0);
  const std::vector<double> phi = cross_spectrum_phase(run.t, p, delayed, omega, delay, w1, w2);
  for (std::size_t m = 0; m < omega.size(); ++m)
    EXPECT_NEAR(phi[m], omega[m] * (tau - delay), 1e-10) << "f = " << omega[m] / (2 * pi) << " Hz";
}

TEST(CrossSpectrumPhase, RejectsMismatchedRecordsAndUnorderedFrequencies) {
  const std::vector<double> t{0.0, 1.0, 2.0}, p{1.0, 2.0, 1.0}, short_p{1.0, 2.0};
  const std::vector<double> omega{1.0, 2.0}, unordered{2.0, 1.0};
  const SpectralWindow w{10.0, 0.0};
  EXPECT_EQ(message_of([&] { (void)cross_spectrum_phase(t, p, short_p, omega, 0.0, w, w); }).rfind("probes:", 0), 0u);
  EXPECT_EQ(message_of([&] { (void)cross_spectrum_phase(t, p, p, unordered, 0.0, w, w); }).rfind("probes:", 0), 0u);
}

// Leapfrog: unimodular, so the mode at real omega has a real k with
// C kbar(k dx) = 2 sin(omega dt / 2) (theta = 2 asin(nu/2), time_integrator.hpp).
TEST(ModeWavenumber, LeapfrogSolvesTheRealDispersionRelation) {
  const GradientOperator op = sph_gradient(builtin_kernel("cubic"), 1.02, Lattice(LatticeKind::square));
  const ModifiedWavenumber mw(op, {1, 0, 0}, SymbolForm::directional);
  const double dx = 0.02, c0 = 340.0, dt = 0.5 * dx / c0;
  for (const double f : {100.0, 1000.0, 2000.0}) {  // k dx up to 0.74
    const double omega = 2 * pi * f;
    const std::complex<double> k = mode_wavenumber(op, Integrator::leapfrog, dx, dt, c0, omega);
    EXPECT_EQ(k.imag(), 0.0) << f;
    EXPECT_NEAR(0.5 * mw(k.real() * dx), 2 * std::sin(omega * dt / 2), 1e-13) << f;
  }
}

// RK4: the complex root satisfies lambda(C kbar(conj(k) dx)) = e^{i omega dt} (lambda's
// polynomial written out here), its attenuation is to first order the temporal damping
// -ln|lambda| / dt over the group velocity, and its real part differs from the root that
// ignores the damping (arg lambda only) by a second-order amount.
TEST(ModeWavenumber, Rk4RootDampsAtTheTemporalRateOverTheGroupVelocity) {
  const GradientOperator op = sph_gradient(builtin_kernel("cubic"), 1.02, Lattice(LatticeKind::square));
  const ModifiedWavenumber mw(op, {1, 0, 0}, SymbolForm::directional);
  const ModifiedWavenumber mwa(op, {1, 0, 0}, SymbolForm::acoustic);
  const double dx = 0.02, c0 = 340.0, cfl = 1.5, dt = cfl * dx / c0;  // C_max(rk4) = 2.71
  const double omega = 2 * pi * 2000.0;                               // k dx = 0.74, nu = 1.1
  const std::complex<double> k = mode_wavenumber(op, Integrator::rk4, dx, dt, c0, omega);
  ASSERT_TRUE(std::isfinite(k.real()));
  const std::complex<double> z = std::conj(k) * dx;
  std::complex<double> kbar = 0.0;
  for (std::size_t m = 0; m < mw.terms(); ++m) kbar += mw.coefficients()[m] * std::sin(mw.frequencies()[m] * z);
  const std::complex<double> x = std::complex<double>(0, 1) * cfl * kbar;
  const std::complex<double> lambda = 1.0 + x + x * x / 2.0 + x * x * x / 6.0 + x * x * x * x / 24.0;
  EXPECT_NEAR(std::abs(lambda - std::polar(1.0, omega * dt)), 0.0, 1e-13);

  const double kr = k.real() * dx;
  const FullyDiscretePoint fp = fully_discrete_point(mwa, Integrator::rk4, cfl, kr);
  const double gamma = -std::log(fp.amplification) / dt;
  const double attenuation = gamma / (c0 * fp.group_velocity);
  EXPECT_GT(k.imag(), 0.0);
  EXPECT_NEAR(k.imag(), attenuation, 1e-2 * attenuation);
  // Root of arg lambda = omega dt alone (bisection on the real axis), and the second-order
  // correction of the real part: with the complex frequency Omega(k) = omega_r(k) - i gamma(k)
  // of a real k, Omega(k_r + i k_i) = omega gives k_i = gamma / c_g and
  // omega_r(k_r) = omega - k_i gamma' + k_i^2 omega_r'' / 2 (derivatives by central differences).
  auto omega_r = [&](double kk) {
    return fully_discrete_point(mwa, Integrator::rk4, cfl, kk * dx).kbar_eff_dx * c0 / dx;
  };
  auto gamma_of = [&](double kk) {
    return -std::log(fully_discrete_point(mwa, Integrator::rk4, cfl, kk * dx).amplification) / dt;
  };
  double lo = 0.01 / dx, hi = 1.5 / dx;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (omega_r(mid) < omega ? lo : hi) = mid;
  }
  const double k_phase_only = 0.5 * (lo + hi), h = 1e-3 / dx, ki = k.imag();
  const double cg = (omega_r(k_phase_only + h) - omega_r(k_phase_only - h)) / (2 * h);
  const double dgamma = (gamma_of(k_phase_only + h) - gamma_of(k_phase_only - h)) / (2 * h);
  const double d2omega = (omega_r(k_phase_only + h) - 2 * omega_r(k_phase_only) + omega_r(k_phase_only - h)) / (h * h);
  const double correction = (-ki * dgamma + 0.5 * ki * ki * d2omega) / cg;
  EXPECT_LT(correction, -0.01 * ki);  // measurable: Re k differs from the phase-only root
  EXPECT_NEAR(k.real(), k_phase_only + correction, 0.01 * std::abs(correction));  // third order: k_i dx = 0.012
}

// A duct run whose phase error is known: the cubic spline at q = 1.02, leapfrog at C = 0.5,
// dx = 0.02 m (34 PPW at f_max = 500 Hz), probes 3 m apart in a duct 4 particles high. Its
// small-k speed error (s = 1.011), less its dispersion at k dx = 0.185, gives
// d (k(omega) - omega/c0) = -0.165 rad at f_max (largest |.| 0.175 rad mid-band), which the
// exact mode (mode_wavenumber) predicts; the solver carries that mode (DuctSolver's plane-wave
// tests), so the measurement must return it. Bound: 1e-6 rad at every frequency. Measured:
// 3e-13 rad, and 3e-15 between the two window lengths: this setting has no slow out-of-band
// train (34 PPW at f_max, far from the branch's top), so the windows miss nothing but
// round-off; 1e-6 leaves room for the platform's round-off and stays far below the 1e-5 rad
// the measurement reaches on the planner's settings (validation.hpp).
TEST(ValidateOnDuct, CubicLeapfrogMeasuresTheExactModePhase) {
  Problem pr;
  pr.fmax = 500.0;
  pr.c0 = 340.0;
  pr.distance = 3.0;
  pr.max_phase_error = 0.1;
  pr.width = 0.08;
  const KernelChoice cubic{"cubic", builtin_kernel("cubic"), Correction::none, true, {1.02}};
  const Setting s = evaluate_setting(pr, cubic, 1.02, Integrator::leapfrog, 0.5, 0.02, CostModel{});
  // The run's progress: its steps up to the last, under the label it was given.
  std::vector<sphdrp::ProgressTick> ticks;
  const ValidationRun v = validate_on_duct(
      pr, s, CostModel{}, 0.5, 2.0, [&](const sphdrp::ProgressTick& t) { ticks.push_back(t); }, "run 1/1");
  ASSERT_FALSE(ticks.empty());
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_EQ(ticks[i].what, "run 1/1");
    EXPECT_EQ(static_cast<double>(ticks[i].total), v.steps);
    if (i > 0) {
      EXPECT_GT(ticks[i].done, ticks[i - 1].done);
    }
  }
  EXPECT_EQ(static_cast<double>(ticks.back().done), v.steps);
  EXPECT_DOUBLE_EQ(ticks.back().simulated_s, v.steps * s.dt);
  ASSERT_EQ(v.samples.size(), 48u);
  EXPECT_NEAR(v.probe_distance, 3.0, 0.02);
  for (const PhaseSample& p : v.samples) {
    EXPECT_NEAR(p.measured, p.mode, 1e-6) << "f = " << p.frequency << " Hz";
    EXPECT_LT(p.uncertainty, 1e-6) << "f = " << p.frequency << " Hz";
  }
  EXPECT_GT(v.mode_error_fmax, 0.1);
  EXPECT_NEAR(v.measured_error, v.mode_error, 1e-6);
  // Leapfrog: no damping, so the planner's model (the real root k_r) is the exact mode. The
  // fixed-wavenumber form differs from the fixed-omega phase by c0/c_g to first order: at f_max
  // c_g/c0 = 0.9953, a 0.5 % difference, explained to 1e-3 of the error. (At the band's largest
  // |error| d/dk [k (c_num - c0)] = c_g - c0 = 0, so the maxima nearly agree.)
  const PhaseSample& last = v.samples.back();
  for (const PhaseSample& p : v.samples) EXPECT_NEAR(p.predicted, p.mode, 1e-12) << "f = " << p.frequency << " Hz";
  EXPECT_NEAR(last.mode, last.fixed_wavenumber / last.group_velocity, 1e-3 * std::abs(last.mode));
  EXPECT_GT(std::abs(last.mode - last.fixed_wavenumber), 3e-3 * std::abs(last.mode));
}

TEST(ValidateOnDuct, DesignedKernelRk4WithASlowOutOfBandTrainMeasuresTheExactMode) {
  Problem pr;
  pr.fmax = 1000.0;
  pr.c0 = 340.0;
  pr.distance = 4.0;
  pr.max_phase_error = 0.1;
  pr.width = 0.1;
  const std::string designed = std::string(SPHDRP_SOURCE_DIR) + "/tests/plan/data/designed_phase3e-4_R3.1.json";
  const Kernel kernel = resolve_kernel(designed);
  const KernelChoice choice{designed, kernel, Correction::none, false, {1.55}};
  const double dx = 0.0473003067127057, dt = 7.836207976808193e-05;  // the recommendation's
  const Setting s = evaluate_setting(pr, choice, 1.55, Integrator::rk4, pr.c0 * dt / dx, dx, CostModel{});
  const ValidationRun v = validate_on_duct(pr, s, CostModel{}, 0.5);
  ASSERT_EQ(v.samples.size(), 48u);
  for (const PhaseSample& p : v.samples) {
    EXPECT_NEAR(p.measured, p.mode, 1e-4) << "f = " << p.frequency << " Hz";
    EXPECT_LT(p.uncertainty, 1e-4) << "f = " << p.frequency << " Hz";
  }
  EXPECT_NEAR(v.mode_error, 0.0237, 5e-4);
  EXPECT_NEAR(v.measured_error, v.mode_error, 1e-4);
  // RK4: the planner's model (phase-only root) misses the damping's second-order coupling,
  // a few 1e-5 rad here; bounded by 1e-4.
  EXPECT_NEAR(v.predicted_error, v.mode_error, 1e-4);
}

// A first-moment corrected setting runs the duct with `correction` first-moment: the measured
// phase is the corrected operator's exact mode (as tight as the uncorrected run above), and it
// differs from the uncorrected run's (the cubic spline at q = 1.02 is 1.1 % fast for long
// waves; corrected, its small-k slope is 1 and the error at f_max changes sign and size).
TEST(ValidateOnDuct, CorrectedCubicMeasuresTheCorrectedModePhase) {
  Problem pr;
  pr.fmax = 500.0;
  pr.c0 = 340.0;
  pr.distance = 3.0;
  pr.max_phase_error = 0.1;
  pr.width = 0.08;
  const KernelChoice corrected{"cubic", builtin_kernel("cubic"), Correction::first_moment, true, {1.02}};
  const KernelChoice plain{"cubic", builtin_kernel("cubic"), Correction::none, true, {1.02}};
  const Setting s = evaluate_setting(pr, corrected, 1.02, Integrator::leapfrog, 0.5, 0.02, CostModel{});
  const Setting u = evaluate_setting(pr, plain, 1.02, Integrator::leapfrog, 0.5, 0.02, CostModel{});
  const ValidationRun v = validate_on_duct(pr, s, CostModel{}, 0.5);
  const ValidationRun w = validate_on_duct(pr, u, CostModel{}, 0.5);
  ASSERT_EQ(v.samples.size(), 48u);
  for (const PhaseSample& p : v.samples) {
    EXPECT_NEAR(p.measured, p.mode, 1e-6) << "f = " << p.frequency << " Hz";
    EXPECT_NEAR(p.predicted, p.mode, 1e-12) << "f = " << p.frequency << " Hz";  // leapfrog
  }
  EXPECT_NEAR(v.measured_error, v.mode_error, 1e-6);
  EXPECT_GT(std::abs(v.samples.back().measured - w.samples.back().measured), 0.05);
  // The planner's prediction for the corrected setting is what the corrected duct measures.
  EXPECT_NEAR(v.predicted_error, s.predicted_error, 1e-3 * s.predicted_error);
}

}  // namespace
}  // namespace sphdrp::plan
