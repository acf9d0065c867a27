// The duct's tone-burst source (duct_scene.hpp IncidentPulse: formula, analytic spectrum, the
// aliasing figure, the exact solution and the prediction of a run), the first-moment
// correction of the duct's operators (duct_operator.hpp), and the unwrapped phase of
// dispersion_measured.csv (prediction.hpp measure_phase_speed).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/acoustics/duct_operator.hpp"
#include "sphdrp/acoustics/duct_report.hpp"
#include "sphdrp/acoustics/duct_solver.hpp"
#include "sphdrp/acoustics/prediction.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/lattice/lattice.hpp"

using namespace sphdrp::acoustics;
using sphdrp::pi;

namespace {

IncidentPulse burst(double f, int n, double t0 = 1e-3) {
  IncidentPulse p;
  p.kind = SourceKind::tone_burst;
  p.amplitude = 0.5;
  p.t0 = t0;
  p.frequency = f;
  p.cycles = n;
  return p;
}

/// int p(t, 0) e^{-i omega t} dt by the trapezoidal rule on a fine grid over the support.
std::complex<double> numerical_spectrum(const IncidentPulse& p, double omega) {
  const int m = 200000;
  const double a = p.t0, T = p.cycles / p.frequency, h = T / m;
  std::complex<double> s = 0.0;
  for (int i = 0; i <= m; ++i) {
    const double t = a + i * h;
    s += (i == 0 || i == m ? 0.5 : 1.0) * p.pressure(t, 0.0) * std::polar(1.0, -omega * t);
  }
  return s * h;
}

sphdrp::GradientOperator square_cubic(double q) {
  return sphdrp::sph_gradient(sphdrp::builtin_kernel("cubic"), q, sphdrp::Lattice(sphdrp::LatticeKind::square));
}

}  // namespace

TEST(ToneBurst, PressureIsTheHannWindowedSine) {
  const IncidentPulse p = burst(500.0, 4);
  const double c0 = p.c0, x = 0.6;
  EXPECT_EQ(p.pressure(p.t0 + x / c0 - 1e-6, x), 0.0);
  EXPECT_EQ(p.pressure(p.t0 + x / c0 + 4.0 / 500.0 + 1e-6, x), 0.0);
  for (double tau : {0.1e-3, 1.3e-3, 4.0e-3, 7.9e-3}) {
    const double expected = 0.5 * std::sin(2 * pi * 500.0 * tau) * 0.5 * (1.0 - std::cos(2 * pi * 500.0 * tau / 4.0));
    EXPECT_NEAR(p.pressure(p.t0 + x / c0 + tau, x), expected, 1e-15) << tau;
  }
  EXPECT_NEAR(p.velocity(p.t0 + 2e-3, 0.0), p.pressure(p.t0 + 2e-3, 0.0) / (p.rho0 * c0), 1e-18);
  EXPECT_NEAR(p.arrival(x), p.t0 + x / c0 + 4e-3, 1e-15);
  EXPECT_NEAR(p.half_width(), 4e-3, 1e-18);
}

TEST(ToneBurst, AnalyticSpectrumIsTheFourierTransform) {
  for (int n : {1, 2, 5}) {
    const IncidentPulse p = burst(400.0, n);
    for (double f : {0.0, 37.0, 200.0, 400.0, 400.0 * (n + 1.0) / n, 1234.5, 5000.0}) {
      const double w = 2 * pi * f;
      const std::complex<double> a = p.spectrum(w), b = numerical_spectrum(p, w);
      EXPECT_LT(std::abs(a - b), 1e-9 * std::abs(p.spectrum(2 * pi * 400.0)) + 1e-14) << n << " " << f;
    }
  }
  // The Gaussian's closed form, for comparison.
  IncidentPulse g;
  EXPECT_NEAR(std::abs(g.spectrum(0.0)), 0.5 * std::sqrt(pi) / 1000.0, 1e-15);
}

TEST(ToneBurst, SpectrumAtNyquistFollowsTheSourceKind) {
  DuctConfig c;
  c.source = SourceKind::tone_burst;
  c.frequency = 500.0;
  c.cycles = 4;
  // Hann sidelobes fall as omega^-3: at 11.4 kHz, well below 1e-4 of the peak at 500 Hz.
  const double fine = c.source_spectrum_at_nyquist();
  EXPECT_GT(fine, 0.0);
  EXPECT_LT(fine, 1e-4);
  // The peak is |S(2 pi F)| ~ A N/(4 F) for many cycles.
  const IncidentPulse p = pulse_of(c);
  EXPECT_NEAR(fine, std::abs(p.spectrum(pi / c.dt)) / std::abs(p.spectrum(2 * pi * 500.0)), 0.05 * fine);
  // A coarse step: 2.5 samples per period of F put the Nyquist frequency 1.25 F inside the
  // main lobe (F +- 2F/N).
  c.dt = 1.0 / (2.5 * 500.0);
  EXPECT_GT(c.source_spectrum_at_nyquist(), 1e-2);
  // The default delay of the burst is 0; of the Gaussian 4.5/B.
  EXPECT_EQ(c.source_delay(), 0.0);
  EXPECT_NEAR(DuctConfig{}.source_delay(), 4.5e-3, 1e-18);
}

namespace {

struct BurstRun {
  double rel_l2_error, prediction_rel_diff, predicted_rel_l2_error;
  nlohmann::json summary;
};

BurstRun run_burst(double dx, sphdrp::Correction correction) {
  DuctConfig c;
  c.source = SourceKind::tone_burst;
  c.frequency = 500.0;
  c.cycles = 4;
  c.dx = dx;
  c.dt = 0.4 * dx / c.c0;
  c.length = 1.5;
  c.height = 0.06;
  c.probes = {{0.9, 0.03}};
  c.correction = correction;
  c.threads = 1;
  c.quiet = true;
  DuctSolver s(c);
  const RunResult r = run(s);
  const DuctAnalysis a = analyse(s, r);
  // The probe record is the exact burst delayed: p_exact as the report writes it.
  const auto& ps = r.probes.at(0);
  for (std::size_t k = 0; k < r.t.size(); ++k) EXPECT_EQ(a.p_exact[0][k], s.pulse().pressure(r.t[k], ps.x));
  const ProbeMetrics& m = a.metrics.at(0);
  return {m.rel_l2_error, m.prediction_rel_diff, m.predicted_rel_l2_error,
          nlohmann::json::parse(summary_json(s, r, a, {}))};
}

}  // namespace

// The tone burst through the duct against the exact burst. Without correction the cubic
// spline at q = 1.02 is 1.1 % fast at long waves whatever dx (docs/conventions.md), so the
// error does not vanish as dx -> 0; with the first-moment correction it does. The analysis's
// prediction (FFT of the exact burst at the probe, propagated by the fully discrete relation)
// explains the run: prediction_rel_diff is a small part of rel_l2_error.
TEST(ToneBurst, DuctRunAgainstTheExactBurstAndThePrediction) {
  // Measured: corrected 0.496 (dx 0.06, 11 points per wavelength), 0.116 (0.03), 0.029 (0.015):
  // second order; uncorrected 0.036 (0.03) and 0.064 (0.015), where the long waves' 1.1 %
  // dominates; prediction_rel_diff 2e-5 to 9e-4 throughout.
  const BurstRun coarse = run_burst(0.06, sphdrp::Correction::first_moment);
  const BurstRun fine = run_burst(0.015, sphdrp::Correction::first_moment);
  EXPECT_LT(fine.rel_l2_error, 0.04);
  EXPECT_GT(coarse.rel_l2_error, 10.0 * fine.rel_l2_error);
  const BurstRun plain = run_burst(0.03, sphdrp::Correction::none);
  const BurstRun plain_fine = run_burst(0.015, sphdrp::Correction::none);
  EXPECT_GT(plain_fine.rel_l2_error, plain.rel_l2_error);  // no convergence without the correction
  EXPECT_GT(plain_fine.rel_l2_error, 2.0 * fine.rel_l2_error);
  EXPECT_GT(plain.rel_l2_error, 0.02);  // the uncorrected operator's long-wave speed error
  EXPECT_LT(plain.prediction_rel_diff, 0.05 * plain.rel_l2_error);
  EXPECT_NEAR(plain.predicted_rel_l2_error, plain.rel_l2_error, 0.05 * plain.rel_l2_error);
  for (const BurstRun* b : {&coarse, &fine}) EXPECT_LT(b->prediction_rel_diff, 0.1 * b->rel_l2_error + 1e-4);
  // summary.json records the source and the correction.
  const nlohmann::json& s = fine.summary;
  EXPECT_EQ(s["source"]["kind"], "tone-burst");
  EXPECT_DOUBLE_EQ(s["source"]["frequency_hz"].get<double>(), 500.0);
  EXPECT_EQ(s["source"]["cycles"].get<int>(), 4);
  EXPECT_FALSE(s["source"].contains("B"));
  EXPECT_EQ(s["inputs"]["source"], "tone-burst");
  EXPECT_EQ(s["inputs"]["correction"], "first-moment");
  EXPECT_EQ(plain.summary["inputs"]["correction"], "none");
  EXPECT_TRUE(s["conventions"]["correction"].get<std::string>().starts_with("first-moment"));
  const double begin = s["probes"][0]["window"][0].get<double>(), end = s["probes"][0]["window"][1].get<double>();
  EXPECT_NEAR(end - begin, 4.0 / 500.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// First-moment correction of the duct's operators

namespace {

DuctConfig corrected_duct() {
  DuctConfig c;
  c.length = 0.9;
  c.height = 0.27;
  c.pml_layers = 6;
  return c;
}

}  // namespace

// M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij is the bulk first moment at every active particle
// (walls and PML included: the mirror ghosts continue the lattice), so the corrected operator is
// M^-T times the uncorrected one on every row, in the gradient and in the divergence; in the
// bulk it is the analysis's first_moment_corrected operator applied to the neighbours.
TEST(FirstMomentCorrection, IsMInverseTimesTheUncorrectedOperatorOnEveryRow) {
  const double q = 1.02;
  const auto op = square_cubic(q);
  const auto corrected = sphdrp::with_correction(op, sphdrp::Correction::first_moment);
  const DuctConfig c = corrected_duct();
  const DuctScene scene(c, sphdrp::builtin_kernel("cubic").support_factor() * q);
  const AssembledOperator plain(scene, op, 1), corr(scene, corrected, 1);
  const sphdrp::Mat3 m = op.first_moment();
  // A = (M^T)^-1 in 2D.
  const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const double a00 = m[1][1] / det, a01 = -m[1][0] / det, a10 = -m[0][1] / det, a11 = m[0][0] / det;
  EXPECT_GT(std::abs(a00 - 1.0), 5e-3);  // a correction worth testing (the cubic at q = 1.02)
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const std::size_t n = scene.size();
  std::vector<double> p(n), u(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = uni(rng);
    u[i] = uni(rng);
    v[i] = uni(rng);
  }
  auto apply = [&](const PairOperator& o, std::vector<double>& gx, std::vector<double>& gy, std::vector<double>& dx,
                   std::vector<double>& dy) {
    gx.assign(n, 0.0);
    gy.assign(n, 0.0);
    dx.assign(n, 0.0);
    dy.assign(n, 0.0);
    o.gradient(p.data(), gx.data(), gy.data());
    o.divergence(u.data(), v.data(), dx.data(), dy.data());
  };
  std::vector<double> gx, gy, dx, dy, cgx, cgy, cdx, cdy;
  apply(plain, gx, gy, dx, dy);
  apply(corr, cgx, cgy, cdx, cdy);
  for (std::size_t i = scene.first_active(); i < n; ++i) {
    EXPECT_NEAR(cgx[i], a00 * gx[i] + a01 * gy[i], 1e-11) << i;
    EXPECT_NEAR(cgy[i], a10 * gx[i] + a11 * gy[i], 1e-11) << i;
  }
  // The divergence: its x part needs the cross sums, so compare on fields whose cross sums
  // vanish: u = u(x), v = 0 in the bulk rows reads div_x = a00 sum_j (u_j - u_i) w_jx. Instead
  // check the bulk rows directly against the analysis's corrected weights.
  const double inv_dx = 1.0 / scene.dx();
  int bulk = 0;
  for (int ix = scene.zone_columns() + 3; ix < scene.nx() - scene.pml_columns() - 3; ++ix)
    for (int iy = 3; iy < scene.ny() - 3; ++iy) {
      const std::size_t i = scene.index(ix, iy);
      double sgx = 0.0, sgy = 0.0, sdx = 0.0, sdy = 0.0;
      for (std::size_t j = 0; j < corrected.offsets.size(); ++j) {
        const std::size_t k = scene.index(ix + static_cast<int>(std::lround(corrected.offsets[j][0])),
                                          iy + static_cast<int>(std::lround(corrected.offsets[j][1])));
        const double wx = corrected.weights[j][0] * inv_dx, wy = corrected.weights[j][1] * inv_dx;
        sgx += wx * (p[i] + p[k]);
        sgy += wy * (p[i] + p[k]);
        sdx += wx * (u[k] - u[i]);
        sdy += wy * (v[k] - v[i]);
      }
      EXPECT_NEAR(cgx[i], sgx, 1e-10);
      EXPECT_NEAR(cgy[i], sgy, 1e-10);
      EXPECT_NEAR(cdx[i], sdx, 1e-10);
      EXPECT_NEAR(cdy[i], sdy, 1e-10);
      ++bulk;
    }
  EXPECT_GT(bulk, 0);
}

// The corrected gradient and divergence of a field linear in x are exact on every active
// particle whose support stays clear of the rigid backing (walls and PML included; a field
// linear in x is even about the walls), the uncorrected ones off by the first moment.
TEST(FirstMomentCorrection, LinearFieldsAlongTheDuctAreExact) {
  const double q = 2.02, slope = 3.0;
  const auto op = square_cubic(q);
  const DuctConfig c = corrected_duct();
  const double support = sphdrp::builtin_kernel("cubic").support_factor() * q;
  const DuctScene scene(c, support);
  const AssembledOperator plain(scene, op, 1),
      corr(scene, sphdrp::with_correction(op, sphdrp::Correction::first_moment), 1);
  const std::size_t n = scene.size();
  std::vector<double> p(n), zero(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) p[i] = slope * scene.x(scene.column(i)) + 1.0;
  std::vector<double> gx(n), gy(n), cgx(n), cgy(n), dx(n), dy(n), cdx(n), cdy(n);
  plain.gradient(p.data(), gx.data(), gy.data());
  corr.gradient(p.data(), cgx.data(), cgy.data());
  plain.divergence(p.data(), zero.data(), dx.data(), dy.data());
  corr.divergence(p.data(), zero.data(), cdx.data(), cdy.data());
  double worst_plain = 0.0;
  const int last = scene.nx() - static_cast<int>(std::ceil(support)) - 1;
  for (std::size_t i = scene.first_active(); i < n; ++i) {
    if (scene.column(i) > last) continue;
    // (grad p)_i = sum_j (p_i + p_j) w_j = sum_j (p_j - p_i) w_j + 2 p_i sum_j w_j, sum_j w_j = 0.
    EXPECT_NEAR(cgx[i], slope, 1e-10) << i;
    EXPECT_NEAR(cdx[i], slope, 1e-10) << i;
    EXPECT_NEAR(cgy[i], 0.0, 1e-10) << i;
    worst_plain = std::max(worst_plain, std::abs(gx[i] - slope));
  }
  EXPECT_GT(worst_plain, 1e-4 * slope);
}

TEST(FirstMomentCorrection, NeedsTheAssembledOperator) {
  DuctConfig c = corrected_duct();
  c.correction = sphdrp::Correction::first_moment;
  c.op = OperatorKind::naive;
  try {
    validate(c);
    FAIL() << "accepted";
  } catch (const sphdrp::invalid_input& e) {
    EXPECT_EQ(e.parameter(), "correction");
  }
}

// ---------------------------------------------------------------------------------------------
// The unwrapped phase of the two-probe cross-spectrum

// A synthetic pair: p2 = p1 delayed by tau = D / (0.8 c0), a delay of many periods at the
// band's top (omega tau up to 60 rad; its excess over the exact delay D/c0 passes 2 pi too),
// so a phase taken modulo 2 pi would give a wrong speed there. Every unambiguous row returns
// c = 0.8 c0 and the phase omega tau.
TEST(MeasurePhaseSpeed, UnwrapsADelayOfManyPeriods) {
  const double dt = 4.4e-5, c0 = 340.0, D = 1.0, B = 3000.0, t1 = 0.003;
  const double tau = D / (0.8 * c0);
  std::vector<double> p1(1500), p2(1500);
  for (std::size_t k = 0; k < p1.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    const double a = B * (t - t1), b = B * (t - t1 - tau);
    p1[k] = std::exp(-a * a);
    p2[k] = std::exp(-b * b);
  }
  const DiscreteDispersion d(square_cubic(1.02), sphdrp::Integrator::leapfrog, 0.03, dt, c0);
  const auto rows = measure_phase_speed(p1, p2, dt, D, c0, d);
  ASSERT_GT(rows.size(), 50u);
  int beyond = 0;
  for (const auto& r : rows) {
    ASSERT_FALSE(r.ambiguous) << r.omega;  // a monotone spectrum above the threshold
    EXPECT_NEAR(r.phase, r.omega * tau, 1e-6) << r.omega;
    EXPECT_NEAR(r.c_measured, 0.8, 1e-6) << r.omega;
    if (r.omega * (tau - D / c0) > 2.0 * pi) ++beyond;
  }
  EXPECT_GT(beyond, 10);
}

// A tone burst's spectrum rises from 0 at omega = 0: the rows below the threshold are marked
// ambiguous, the band's rows are not and give the delay's speed.
TEST(MeasurePhaseSpeed, MarksLowWeightRowsAmbiguous) {
  const double dt = 4.4e-5, c0 = 340.0, D = 0.5;
  IncidentPulse b = burst(800.0, 6, 2e-3);
  const double tau = D / (0.95 * c0);
  std::vector<double> p1(1200), p2(1200);
  for (std::size_t k = 0; k < p1.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    p1[k] = b.pressure(t, 0.0);
    p2[k] = b.pressure(t - tau, 0.0);
  }
  const DiscreteDispersion d(square_cubic(1.02), sphdrp::Integrator::leapfrog, 0.03, dt, c0);
  const auto rows = measure_phase_speed(p1, p2, dt, D, c0, d, 1e-3);
  int ambiguous = 0, good = 0;
  for (const auto& r : rows) {
    if (r.weight < 1e-3) {
      EXPECT_TRUE(r.ambiguous) << r.omega;
      ++ambiguous;
    } else {
      ASSERT_FALSE(r.ambiguous) << r.omega;
      // the sampled burst's shift by a fraction of a step is exact only up to its alias (1e-5)
      EXPECT_NEAR(r.c_measured, 0.95, 1e-4) << r.omega;
      ++good;
    }
  }
  EXPECT_GT(ambiguous, 0);
  EXPECT_GT(good, 20);
  // The rows reach the band's top: the last row has weight >= the threshold.
  EXPECT_GE(rows.back().weight, 1e-3);
}
