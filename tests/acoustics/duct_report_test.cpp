// Tests of sphdrp/acoustics/duct_report.hpp: the metrics on synthetic records with known
// answers, and the text formats (probe CSV, VTU, PVD).

#include "sphdrp/acoustics/duct_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/test_support.hpp"

using namespace sphdrp::acoustics;
using sphdrp::test::Contains;
using sphdrp::test::IsNear;
using sphdrp::test::StartsWith;

namespace {

DuctConfig tiny() {
  DuctConfig c;
  c.length = 1.5;
  c.height = 0.06;
  c.pml_layers = 10;
  return c;
}

/// A record at the probe particle whose pressure is the exact pulse delayed by `delay` and
/// scaled by `gain`, and u = p / (rho0 c0) (a purely right-going wave).
RunResult synthetic(const DuctSolver& s, double delay, double gain) {
  const DuctConfig& c = s.config();
  RunResult r;
  const long steps = static_cast<long>(std::ceil(c.effective_t_end() / c.dt));
  r.steps = steps;
  ProbeSeries ps;
  ps.index = s.scene().nearest(0.75, 0.03);
  ps.x = s.scene().x(s.scene().column(ps.index));
  ps.y = s.scene().y(s.scene().row(ps.index));
  for (long n = 0; n < steps; ++n) {
    const double t = static_cast<double>(n) * c.dt;
    r.t.push_back(t);
    const double p = gain * s.pulse().pressure(t - delay, ps.x);
    ps.p.push_back(p);
    ps.u.push_back(p / (c.rho0 * c.c0));
    ps.v.push_back(0.0);
  }
  r.probes.push_back(ps);
  return r;
}

}  // namespace

TEST(DuctReport, ExactRecordHasZeroErrors) {
  DuctSolver s(tiny());
  const RunResult r = synthetic(s, 0.0, 1.0);
  const DuctAnalysis a = analyse(s, r);
  const ProbeMetrics& m = a.metrics.at(0);
  EXPECT_TRUE(IsNear(m.rel_l2_error, 0.0, 1e-15));
  EXPECT_TRUE(IsNear(m.peak_error, 0.0, 1e-15));
  EXPECT_TRUE(IsNear(m.arrival_shift, 0.0, 1e-12));
  EXPECT_TRUE(IsNear(a.pml_reflection, 0.0, 1e-15));  // right-going only
  // The prediction differs from the exact pulse by the analysis's dispersion only.
  EXPECT_GT(m.predicted_rel_l2_error, 1e-4);
  EXPECT_TRUE(IsNear(m.prediction_rel_diff, m.predicted_rel_l2_error, 1e-3, 0.05));
}

TEST(DuctReport, DelayAndGainAreMeasured) {
  DuctSolver s(tiny());
  const DuctConfig& c = s.config();
  const double delay = 3.3e-5, gain = 0.98;
  const DuctAnalysis a = analyse(s, synthetic(s, delay, gain));
  const ProbeMetrics& m = a.metrics.at(0);
  // Parabolic peak location on a Gaussian sampled at B dt = 0.044: to a few percent of dt.
  EXPECT_TRUE(IsNear(m.arrival_shift, delay, 0.05 * c.dt));
  EXPECT_TRUE(IsNear(m.peak_error, gain - 1.0, 2e-3));
  // ||g(t - d) gain - g(t)|| / ||g||: for a Gaussian exp(-(B t)^2) the shifted overlap is
  // exp(-(B d)^2 / 2), so rel^2 = gain^2 + 1 - 2 gain exp(-(B d)^2 / 2).
  const double bd = c.bandwidth * delay;
  const double expected = std::sqrt(gain * gain + 1.0 - 2.0 * gain * std::exp(-0.5 * bd * bd));
  EXPECT_TRUE(IsNear(m.rel_l2_error, expected, 0.0, 1e-3));
}

TEST(DuctReport, LeftGoingWaveIsReportedAsReflection) {
  DuctSolver s(tiny());
  const DuctConfig& c = s.config();
  RunResult r = synthetic(s, 0.0, 1.0);
  for (auto& u : r.probes[0].u) u = -u;  // p = -rho0 c0 u: travelling left
  const DuctAnalysis a = analyse(s, r);
  EXPECT_TRUE(IsNear(a.pml_reflection, 1.0, 1e-3));
  (void)c;
}

TEST(DuctReport, TextFormats) {
  DuctConfig c = tiny();
  c.vtk_every = 50;
  DuctSolver s(c);
  std::vector<std::pair<double, std::string>> snaps;
  RunCallbacks cb;
  cb.snapshot = [&](const DuctSolver& sv) { snaps.emplace_back(sv.time(), vtu_snapshot(sv)); };
  const RunResult r = run(s, cb);
  ASSERT_GE(snaps.size(), 2u);
  const std::string& vtu = snaps.back().second;
  EXPECT_TRUE(StartsWith(vtu, "<?xml"));
  EXPECT_TRUE(Contains(vtu, fmt::format("NumberOfPoints=\"{}\"", s.scene().size())));
  EXPECT_TRUE(Contains(vtu, "Name=\"p\""));
  const std::string pvd = pvd_collection({{0.0, "a.vtu"}, {1e-3, "b.vtu"}});
  EXPECT_TRUE(Contains(pvd, "<DataSet timestep=\"0.001\" group=\"\" part=\"0\" file=\"b.vtu\"/>"));
  const DuctAnalysis a = analyse(s, r);
  const std::string csv = probe_csv(r, a, 0);
  EXPECT_TRUE(StartsWith(csv,
                         "# units.t: s\n# units.p: Pa\n# units.p_exact: Pa\n# units.p_predicted: Pa\n# units.u: m/s\n# "
                         "units.v: m/s\nt,p,p_exact,p_predicted,u,v\n0,"));
  const std::string json = summary_json(s, r, a, {"probe_0.csv"});
  for (const char* key : {"\"rel_l2_error\"", "\"prediction_rel_diff\"", "\"cfl_limit\"", "\"particle_steps_per_s\"",
                          "\"pml_reflection\"", "\"t0\"", "\"arrival_shift_s\""})
    EXPECT_TRUE(Contains(json, key)) << key;
}
