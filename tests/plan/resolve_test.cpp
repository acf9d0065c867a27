// plan::resolve_scheme (sphdrp resolve, issue 15): the reported points per wavelength against a
// fine brute-force search over dx, the time-step rules (a fixed C, a dt rule, a fixed dt), the
// cancellation flag near C_max, a kernel whose small-k floor no dx can beat, and the refusals of
// unstable time steps.
#include "sphdrp/plan/resolve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "plan_test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/plan/planner.hpp"

namespace sphdrp::plan {
namespace {

using test::parameter_of;

// The issue's question: 2 kHz in air, 1 % of a cycle over 20 wavelengths (Wendland C2 at
// h = 1.3 dx with the first-moment correction: uncorrected, its small-k slope s = 0.974 gives a
// floor D k |s - 1| = 3.3 rad that no dx beats).
ResolveProblem issue_problem(StepRule rule, double value, Integrator integ = Integrator::leapfrog) {
  ResolveProblem p;
  p.frequency = 2000.0;
  p.c0 = 340.0;
  p.distance = 20 * p.c0 / p.frequency;
  p.max_phase_error = 0.01 * two_pi;
  p.integrator = integ;
  p.rule = rule;
  p.step_value = value;
  // Fewer band samples and a coarser scan than the command's (1000, 1 %), to keep the suite
  // cheap under the sanitizers; the brute force below uses the same band samples, so it checks
  // the search, and the command's own defaults are what the README's numbers come from.
  p.samples = 300;
  p.scan_ratio = 1.03;
  return p;
}

struct Scheme {
  Lattice lattice{LatticeKind::square};
  GradientOperator op;
  Scheme(const char* kernel, double q, Correction c = Correction::none)
      : op(with_correction(sph_gradient(builtin_kernel(kernel), q, lattice), c)) {}
};

const Vec3 along_x{1.0, 0.0, 0.0};

// The brute-force answer: X on a grid of relative steps 1e-3 from below the answer (every X
// below it meets: the scan of resolve_scheme found no failure there), the last X before the
// first failing one, with the problem's band samples.
double brute_force_ppw(const Scheme& s, const ResolveProblem& p, double x_start) {
  const ModifiedWavenumber mw(s.op, along_x, SymbolForm::acoustic);
  const double cmax = stability_limit_cfl(p.integrator, stability_report(s.op, s.lattice).symbol.value);
  const double dk = p.distance * p.k();
  double last_ok = 0.0;
  for (double X = x_start; X < pi; X *= 1.001) {
    double c = p.step_value;
    if (p.rule == StepRule::cfl_fraction) c = p.step_value * cmax;
    if (p.rule == StepRule::dt_rule) c = p.step_value * p.h_over_dx;
    if (p.rule == StepRule::dt) c = p.c0 * p.step_value * p.k() / X;
    if (predicted_phase_error(mw, p.integrator, c, X, dk, p.samples) > p.max_phase_error) break;
    last_ok = X;
  }
  return two_pi / last_ok;
}

TEST(Resolve, ConvergedAgainstABruteForceSearch) {
  const Scheme s("wendland_c2", 1.3, Correction::first_moment);
  for (const auto& [rule, value] : {std::pair{StepRule::cfl_fraction, 0.99}, std::pair{StepRule::dt_rule, 0.25}}) {
    ResolveProblem p = issue_problem(rule, value);
    p.h_over_dx = 1.3;
    const ResolveAnswer a = resolve_scheme(s.op, s.lattice, along_x, p);
    ASSERT_TRUE(a.met);
    EXPECT_FALSE(a.window);
    const double want = brute_force_ppw(s, p, a.kdx / 1.05);
    // 0.5 % is the issue's bound; the bisection and the band's 1000 samples do far better.
    EXPECT_NEAR(a.ppw, want, 1e-3 * want) << to_string(rule);
    EXPECT_LE(a.phase_error, p.max_phase_error);
    EXPECT_GT(a.phase_error, 0.99 * p.max_phase_error);  // the crossing, not a point below it
  }
}

TEST(Resolve, TheIssuesExampleMovesThreefoldWithTheTimeStep) {
  // Wendland C2 at h = 1.3 dx, 2 kHz, 1 % of a cycle over 20 wavelengths (the numbers are
  // measured by this code, checked against the brute force above, and quoted in the README;
  // the issue quoted 43 and 141 PPW: its 141 is 4 % above the converged 135.9, the size of the
  // planner's bias before it bisected the exact error past the grid's upper bound).
  const Scheme s("wendland_c2", 1.3, Correction::first_moment);
  ResolveProblem p = issue_problem(StepRule::cfl_fraction, 0.99);
  const ResolveAnswer lf = resolve_scheme(s.op, s.lattice, along_x, p);
  EXPECT_NEAR(lf.ppw, 43.1, 0.3);
  EXPECT_TRUE(lf.cancellation);
  EXPECT_EQ(lf.limiter, "kernel");
  p = issue_problem(StepRule::dt_rule, 0.25);
  p.h_over_dx = 1.3;
  const ResolveAnswer rule = resolve_scheme(s.op, s.lattice, along_x, p);
  EXPECT_NEAR(rule.cfl, 0.325, 1e-12);  // C = 0.25 h/dx, fixed as dx changes
  EXPECT_NEAR(rule.ppw, 135.9, 0.3);
  EXPECT_FALSE(rule.cancellation);
  // A given dt equal to the rule's dt at the rule's answer gives the same answer: there the
  // two rules have the same C.
  ResolveProblem pd = issue_problem(StepRule::dt, rule.dt);
  const ResolveAnswer fixed_dt = resolve_scheme(s.op, s.lattice, along_x, pd);
  ASSERT_TRUE(fixed_dt.met);
  EXPECT_NEAR(fixed_dt.cfl, pd.c0 * rule.dt / fixed_dt.dx, 1e-12);
  const double want = brute_force_ppw(s, pd, fixed_dt.kdx / 1.05);
  EXPECT_NEAR(fixed_dt.ppw, want, 1e-3 * want);
}

TEST(Resolve, CancellationIsFlaggedOnlyNearTheLimit) {
  const Scheme s("wendland_c2", 1.3, Correction::first_moment);
  const ResolveAnswer near = resolve_scheme(s.op, s.lattice, along_x, issue_problem(StepRule::cfl_fraction, 0.97));
  EXPECT_TRUE(near.cancellation);
  EXPECT_LT(near.semi_discrete_error / near.phase_error, 1e6);
  EXPECT_GT(near.semi_discrete_error, 0.01 * two_pi);
  const ResolveAnswer half = resolve_scheme(s.op, s.lattice, along_x, issue_problem(StepRule::cfl_fraction, 0.5));
  EXPECT_FALSE(half.cancellation);
  EXPECT_GT(half.ppw, near.ppw);
}

TEST(Resolve, ASmallKFloorAboveTheTargetMeetsAtNoDx) {
  // The uncorrected cubic spline at q = 1.02: s - 1 = 1.1 %, D k |s - 1| = 1.4 rad over 20
  // wavelengths, far above 0.063 rad.
  const Scheme s("cubic", 1.02);
  const ResolveAnswer a = resolve_scheme(s.op, s.lattice, along_x, issue_problem(StepRule::cfl_fraction, 0.5));
  EXPECT_FALSE(a.met);
  EXPECT_NEAR(a.small_k_slope - 1.0, 0.011, 0.001);
  EXPECT_NEAR(a.floor_error, 20 * two_pi * std::abs(a.small_k_slope - 1.0), 1e-9);
  // The fixes: the first-moment correction (s = 1) meets it; so does the q where s(q) = 1.
  const Scheme corrected("cubic", 1.02, Correction::first_moment);
  EXPECT_TRUE(resolve_scheme(corrected.op, corrected.lattice, along_x, issue_problem(StepRule::cfl_fraction, 0.5)).met);
  const auto q1 = unit_first_moment_q(builtin_kernel("cubic"), s.lattice, along_x, 1.02);
  ASSERT_TRUE(q1.has_value());
  const Scheme at_q1("cubic", *q1);
  EXPECT_NEAR(ModifiedWavenumber(at_q1.op, along_x, SymbolForm::acoustic).small_k_slope(), 1.0, 1e-8);
  EXPECT_LT(std::abs(*q1 - 1.02), 0.5);
}

TEST(Resolve, AnAmplitudeTargetBindsOnlyForTheDampingIntegrator) {
  // RK4 damps (|lambda| < 1): 1e-5 of the amplitude over 20 wavelengths needs a finer dx than
  // the phase error; the leapfrog below its limit does not damp at all.
  const Scheme s("wendland_c2", 1.3, Correction::first_moment);
  ResolveProblem p = issue_problem(StepRule::cfl_fraction, 0.99, Integrator::rk4);
  const ResolveAnswer phase_only = resolve_scheme(s.op, s.lattice, along_x, p);
  p.max_amplitude_error = 1e-5;
  const ResolveAnswer both = resolve_scheme(s.op, s.lattice, along_x, p);
  ASSERT_TRUE(both.met);
  EXPECT_EQ(both.limiter, "integrator (amplitude)");
  EXPECT_GT(both.ppw, 1.2 * phase_only.ppw);
  EXPECT_NEAR(both.amplitude_error, 1e-5, 1e-8);
  EXPECT_LT(both.phase_error, p.max_phase_error);
  ResolveProblem lf = issue_problem(StepRule::cfl_fraction, 0.99);
  lf.max_amplitude_error = 1e-5;
  const ResolveAnswer leapfrog = resolve_scheme(s.op, s.lattice, along_x, lf);
  EXPECT_EQ(leapfrog.amplitude_error, 0.0);
  EXPECT_NE(leapfrog.limiter, "integrator (amplitude)");
}

TEST(Resolve, UnstableTimeStepsAreRefusedOnTheirOption) {
  const Scheme s("wendland_c2", 1.3, Correction::first_moment);
  auto run = [&](ResolveProblem p) { (void)resolve_scheme(s.op, s.lattice, along_x, p); };
  EXPECT_EQ(parameter_of([&] { run(issue_problem(StepRule::cfl_fraction, 1.01)); }), "cfl_fraction");
  EXPECT_EQ(parameter_of([&] { run(issue_problem(StepRule::cfl, 50.0)); }), "cfl");
  ResolveProblem rule = issue_problem(StepRule::dt_rule, 2.0);
  rule.h_over_dx = 1.3;
  EXPECT_EQ(parameter_of([&] { run(rule); }), "dt_rule");
  // dt = 1e-3 s at 2 kHz: C_max dx / c0 at 2 points per wavelength is about 2e-4 s.
  EXPECT_EQ(parameter_of([&] { run(issue_problem(StepRule::dt, 1e-3)); }), "dt");
  ResolveProblem bad = issue_problem(StepRule::cfl_fraction, 0.5);
  bad.frequency = NAN;
  EXPECT_EQ(parameter_of([&] { run(bad); }), "frequency");
  bad = issue_problem(StepRule::cfl_fraction, 0.5);
  bad.max_phase_error = -1;
  EXPECT_EQ(parameter_of([&] { run(bad); }), "max_phase_error");
}

TEST(PlannerConverged, TheIssuesPlanEqualsResolveAtTheLimitAndItsFrontIsExact) {
  // `sphdrp plan` for the issue's question with one kernel choice and the leapfrog: its
  // refinement ends at the bound C = 0.99 C_max, where resolve gives the converged dx. Before
  // the exact bisection past the grid's upper bound it answered 46.2 PPW (7 % over-resolved).
  Problem pr;
  pr.fmax = 2000.0;
  pr.c0 = 340.0;
  pr.distance = 20 * pr.c0 / pr.fmax;
  pr.max_phase_error = 0.01 * two_pi;
  PlanOptions opt;
  const KernelChoice wc2{"wendland_c2", builtin_kernel("wendland_c2"), Correction::first_moment, true, {1.3}};
  opt.kernels = {wc2};
  opt.integrators = {Integrator::leapfrog};
  opt.cfl_fractions = {0.5, 0.9};
  opt.threads = 1;
  const PlanResult r = make_plan(pr, opt);
  ASSERT_TRUE(r.recommendation);
  EXPECT_NEAR(r.recommendation->cfl_fraction, 0.99, 1e-12);
  const Scheme s("wendland_c2", 1.3, Correction::first_moment);
  ResolveProblem same = issue_problem(StepRule::cfl_fraction, 0.99);
  same.samples = opt.samples;  // the planner's band samples (160)
  const ResolveAnswer a = resolve_scheme(s.op, s.lattice, along_x, same);
  EXPECT_NEAR(r.recommendation->ppw, a.ppw, 1e-4 * a.ppw);
  EXPECT_GT(r.recommendation->predicted_error, 0.999 * pr.max_phase_error);
  // Every front setting's error is its exact E (not the grid's upper bound).
  ASSERT_FALSE(r.front.empty());
  for (const Setting& f : r.front) {
    const Setting again = evaluate_setting(pr, wc2, f.q, f.integrator, f.cfl, f.dx, opt.cost);
    EXPECT_NEAR(f.predicted_error, again.predicted_error, 1e-12 * again.predicted_error) << f.ppw;
  }
}

}  // namespace
}  // namespace sphdrp::plan
