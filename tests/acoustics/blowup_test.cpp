// Tests of the duct solver's blow-up detection (issue 6): a dt just above the computed stability
// limit (allowed with allow_unstable) blows up and the run is reported incomplete at the step it
// was caught; just below the limit the run stays bounded and completes; an injected NaN is caught,
// also after the last step when the run is shorter than the check interval; the bound itself;
// summary.json's "complete"/"stopped_reason"/"steps_completed"; `sphdrp duct` exits 3.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "periodic_box.hpp"
#include "sphdrp/acoustics/duct_report.hpp"
#include "sphdrp/acoustics/duct_solver.hpp"
#include "sphdrp/lattice/lattice.hpp"

using namespace sphdrp::acoustics;
using sphdrp::test::cli_message;
using sphdrp::test::Contains;
using sphdrp::test::slurp;
using sphdrp::test::StartsWith;

namespace {

DuctConfig box(sphdrp::Integrator integrator, double dt_factor, long steps) {
  return test::periodic_box(integrator, dt_factor, steps);
}
using test::seed_noise;

using sphdrp::test::max_abs;

/// A tiny duct (inflow zone, walls, PML): 0.6 m x 0.12 m.
DuctConfig tiny_duct(long steps) {
  DuctConfig c;
  c.length = 0.6;
  c.height = 0.12;
  c.pml_layers = 6;
  c.t_end = (static_cast<double>(steps) - 0.5) * c.dt;
  c.probes = {{0.3, 0.06}};
  return c;
}

}  // namespace

TEST(DuctBlowup, AboveTheLimitBlowsUpAndIsReportedIncomplete) {
  for (auto integrator : {sphdrp::Integrator::leapfrog, sphdrp::Integrator::rk4}) {
    const long planned = 4000;
    DuctConfig c = box(integrator, 1.01, planned);
    DuctSolver s(c);
    ASSERT_FALSE(s.stability().stable());
    seed_noise(s, 1e-6 * c.amplitude);
    const RunResult r = run(s);
    EXPECT_FALSE(r.complete) << to_string(integrator);
    EXPECT_EQ(r.steps_planned, planned);
    ASSERT_LT(r.steps, planned);
    EXPECT_EQ(r.steps % blowup_check_interval, 0);
    EXPECT_EQ(s.steps(), r.steps);
    // The stop is real: the state exceeds the bound, and the last check before it passed.
    const double bound = c.blowup_factor * c.amplitude;
    EXPECT_FALSE(max_abs(s.p()) <= bound) << max_abs(s.p());
    ASSERT_EQ(r.t.size(), static_cast<std::size_t>(r.steps));  // samples t_0 .. t_{steps-1}
    ASSERT_EQ(r.probes[0].p.size(), r.t.size());
    const auto k = static_cast<std::size_t>(r.steps - blowup_check_interval);
    EXPECT_LE(std::abs(r.probes[0].p[k]), bound);
    // The message names the step, the time, the CFL used and the computed limit.
    EXPECT_TRUE(StartsWith(r.stopped_reason, fmt::format("blow-up at step {} (t = {:.6g} s)", r.steps, s.time())))
        << r.stopped_reason;
    EXPECT_TRUE(Contains(r.stopped_reason, fmt::format("CFL used {:.6g}, computed limit {:.6g}", s.stability().cfl,
                                                       s.stability().cfl_limit)))
        << r.stopped_reason;
    EXPECT_EQ(r.stopped_reason.find('\n'), std::string::npos);
    // The outputs: summary marked incomplete, the probe CSV holds the samples up to the stop.
    const DuctAnalysis a = analyse(s, r);
    const auto j = nlohmann::json::parse(summary_json(s, r, a, {"probe_0.csv"}));
    EXPECT_EQ(j.at("complete"), false);
    EXPECT_EQ(j.at("stopped_reason"), r.stopped_reason);
    EXPECT_EQ(j.at("steps_completed"), r.steps);
    EXPECT_EQ(j.at("steps_planned"), planned);
    const std::string csv = probe_csv(r, a, 0);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), r.steps + 7);  // 6 units lines, header, samples
  }
}

TEST(DuctBlowup, BelowTheLimitStaysBoundedAndCompletes) {
  for (auto integrator : {sphdrp::Integrator::leapfrog, sphdrp::Integrator::rk4}) {
    const long planned = 4000;
    DuctConfig c = box(integrator, 0.99, planned);
    DuctSolver s(c);
    ASSERT_TRUE(s.stability().stable());
    const double a0 = 1e-6 * c.amplitude;
    seed_noise(s, a0);
    const double e0 = s.acoustic_energy();
    const RunResult r = run(s);
    EXPECT_TRUE(r.complete) << r.stopped_reason;
    EXPECT_TRUE(r.stopped_reason.empty());
    EXPECT_EQ(r.steps, planned);
    EXPECT_EQ(s.steps(), planned);
    // Bounded: acoustic_energy() with the leapfrog's staggered u exceeds the scheme's conserved
    // quadratic form by at most 1/(1 - nu^2/4) = 1/(1 - 0.99^2) = 50 (RK4 dissipates); the
    // seed is all pressure, so E(t) <= 50.3 E(0) unless a mode grows. |p| stays of the seed's order
    // (the 1.01 x run above grows by 1e9 in fewer steps).
    EXPECT_LE(s.acoustic_energy(), 50.3 * e0) << to_string(integrator);
    EXPECT_LE(max_abs(s.p()), 50.0 * a0) << to_string(integrator);
    const auto j = nlohmann::json::parse(summary_json(s, r, analyse(s, r), {}));
    EXPECT_EQ(j.at("complete"), true);
    EXPECT_TRUE(j.at("stopped_reason").is_null());
    EXPECT_EQ(j.at("steps_completed"), planned);
  }
}

TEST(DuctBlowup, InjectedNaNIsCaught) {
  for (const char* field : {"p", "u", "v"}) {
    DuctConfig c = tiny_duct(200);
    DuctSolver s(c);
    const std::size_t n = s.scene().size();
    std::vector<double> p(n, 0.0), u(n, 0.0), v(n, 0.0);
    const std::size_t i = s.scene().nearest(0.3, 0.06);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    (field[0] == 'p' ? p : field[0] == 'u' ? u : v)[i] = nan;
    s.set_state(std::move(p), std::move(u), std::move(v));
    const RunResult r = run(s);
    EXPECT_FALSE(r.complete) << field;
    EXPECT_EQ(r.steps, blowup_check_interval) << field;
    EXPECT_TRUE(Contains(r.stopped_reason, "non-finite")) << r.stopped_reason;
    EXPECT_TRUE(StartsWith(r.stopped_reason, fmt::format("blow-up at step {} ", blowup_check_interval)));
  }
}

TEST(DuctBlowup, CheckedAfterTheLastStepOfAShortRun) {
  DuctConfig c = tiny_duct(5);  // fewer steps than the check interval
  DuctSolver s(c);
  std::vector<double> p = s.p(), u = s.u(), v = s.v();
  u[s.scene().nearest(0.3, 0.06)] = std::numeric_limits<double>::infinity();
  s.set_state(std::move(p), std::move(u), std::move(v));
  const RunResult r = run(s);
  EXPECT_EQ(r.steps_planned, 5);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.steps, 5);
  EXPECT_TRUE(StartsWith(r.stopped_reason, "blow-up at step 5 ")) << r.stopped_reason;
}

TEST(DuctBlowup, TheBoundIsBlowupFactorTimesA) {
  DuctConfig c = tiny_duct(10);
  c.blowup_factor = 20.0;
  DuctSolver s(c);
  EXPECT_TRUE(s.check_blowup().empty());
  const std::size_t n = s.scene().size(), i = s.scene().nearest(0.3, 0.06);
  for (double f : {0.999, 1.001}) {
    std::vector<double> p(n, 0.0), u(n, 0.0), v(n, 0.0);
    p[i] = -f * 20.0 * c.amplitude;
    s.set_state(std::move(p), std::move(u), std::move(v));
    const std::string why = s.check_blowup();
    if (f < 1.0)
      EXPECT_TRUE(why.empty()) << why;
    else
      EXPECT_TRUE(StartsWith(why, fmt::format("max |p| = {:.4g} Pa > 20 x A = 10 Pa", 1.001 * 10.0))) << why;
  }
  // A normal run of the tiny duct completes.
  DuctSolver fresh(tiny_duct(300));
  const RunResult r = run(fresh);
  EXPECT_TRUE(r.complete) << r.stopped_reason;
  EXPECT_EQ(r.steps, 300);
}

TEST(DuctBlowup, FactorIsValidated) {
  DuctConfig c = tiny_duct(10);
  for (double f : {1.0, 0.5, -3.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    c.blowup_factor = f;
    EXPECT_TRUE(StartsWith(cli_message([&] { validate(c); }), "--blowup-factor:")) << f;
  }
  DuctConfig t;
  apply_toml_text(t, "blowup-factor = 50.0\n");
  EXPECT_EQ(t.blowup_factor, 50.0);
}

#ifdef SPHDRP_CLI
namespace {
namespace fs = std::filesystem;
}  // namespace

TEST(DuctBlowupCli, ExitStatus3WithIncompleteOutputs) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("sphdrp_blowup_cli_{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out", err = dir / "stderr.txt";
  // Tiny duct, dt 1.01 x the limit of the cubic spline at q 1.02 (leapfrog), noise from the pulse.
  DuctConfig c = tiny_duct(10);
  const auto gop =
      sphdrp::sph_gradient(sphdrp::builtin_kernel(c.kernel), c.q, sphdrp::Lattice(sphdrp::LatticeKind::square));
  const double dt = 1.5 * stability_report(c, gop).dt_limit;
  const std::string cmd = fmt::format(
      "{} duct --length 0.6 --height 0.12 --pml-layers 6 --probe 0.3,0.06 --t-end 0.05 --dt {} "
      "--allow-unstable --blowup-factor 100 --quiet --out {} 2> {}",
      SPHDRP_CLI, dt, out.string(), err.string());
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  const std::string e = slurp(err);
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_TRUE(StartsWith(e, "sphdrp duct: blow-up at step ")) << e;
  EXPECT_TRUE(Contains(e, "computed limit")) << e;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j.at("complete"), false);
  const long steps = j.at("steps_completed").get<long>();
  EXPECT_LT(steps, j.at("steps_planned").get<long>());
  EXPECT_TRUE(Contains(e, fmt::format("step {} ", steps))) << e;
  const std::string csv = slurp(out / "probe_0.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), steps + 7);  // 6 units lines, the header, the rows
  // Bad factor: exit 2, named.
  const int rc2 = std::system(
      fmt::format("{} duct --blowup-factor 1 --quiet --out {} 2> {}", SPHDRP_CLI, (dir / "bad").string(), err.string())
          .c_str());
  EXPECT_EQ(WEXITSTATUS(rc2), 2);
  EXPECT_TRUE(StartsWith(slurp(err), "sphdrp duct: --blowup-factor:")) << slurp(err);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}
#endif
