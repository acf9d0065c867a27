// The planner's refinement (planner.hpp): a pattern search over (q, C/C_max) from each choice's
// cheapest grid setting. Checked against an independent fine-grid search (the refinement off,
// q and C/C_max on a 0.005 grid), for never being worse than its own grid, and for keeping
// C/C_max under the bound it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "plan_test_support.hpp"
#include "sphdrp/plan/planner.hpp"

namespace sphdrp::plan {
namespace {

using test::duct_problem;

std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> v;
  for (int i = 0; lo + i * step <= hi + 1e-12; ++i) v.push_back(lo + i * step);
  return v;
}

PlanOptions quintic_options(std::vector<double> qs, std::vector<double> fractions, bool refine) {
  PlanOptions o;
  o.kernels = {{"quintic", builtin_kernel("quintic"), Correction::none, true, std::move(qs)}};
  o.integrators = {Integrator::leapfrog};
  o.cfl_fractions = std::move(fractions);
  o.refine = refine;
  return o;
}

TEST(PlanRefinement, FindsTheFineGridOptimumFromACoarseGrid) {
  const Problem p = duct_problem();
  // Independent reference: no refinement, q every 0.005 in [0.9, 1.05], C/C_max every 0.005 in [0.85, 0.99].
  const PlanResult fine = make_plan(p, quintic_options(grid(0.9, 1.05, 0.005), grid(0.85, 0.99, 0.005), false));
  // The refinement from a coarse grid (q every 0.05, C/C_max 0.5 and 0.9).
  const PlanResult coarse = make_plan(p, quintic_options(grid(0.9, 1.05, 0.05), {0.5, 0.9}, true));
  const PlanResult coarse_grid_only = make_plan(p, quintic_options(grid(0.9, 1.05, 0.05), {0.5, 0.9}, false));
  ASSERT_TRUE(fine.recommendation && coarse.recommendation && coarse_grid_only.recommendation);
  const double w_fine = fine.recommendation->predicted_wall_s, w_ref = coarse.recommendation->predicted_wall_s;
  // Within 2 % of the fine grid (or better: the search is continuous), and far cheaper than the
  // coarse grid alone (the cancellation valley near the limit: about 5x measured).
  EXPECT_LE(w_ref, w_fine * 1.02) << "refined q " << coarse.recommendation->q << " f "
                                  << coarse.recommendation->cfl_fraction;
  EXPECT_LT(w_ref, coarse_grid_only.recommendation->predicted_wall_s / 3.0);
  EXPECT_GT(coarse.refinement_trials, 10u);
  EXPECT_EQ(coarse_grid_only.refinement_trials, 0u);
  // What it returns still meets E and respects the bound on C/C_max.
  EXPECT_LE(coarse.recommendation->predicted_error, p.max_phase_error);
  EXPECT_LE(coarse.recommendation->cfl_fraction, 0.99 + 1e-12);
  EXPECT_LE(coarse.recommendation->cfl, coarse.recommendation->cfl_limit);
  // Its numbers are reproduced from its parameters alone.
  const Setting& s = *coarse.recommendation;
  const KernelChoice ch{"quintic", builtin_kernel("quintic"), Correction::none, true, {s.q}};
  const Setting again = evaluate_setting(p, ch, s.q, s.integrator, s.cfl, s.dx, PlanOptions{}.cost);
  EXPECT_NEAR(again.predicted_error, s.predicted_error, 1e-9 * s.predicted_error);
  EXPECT_NEAR(again.predicted_wall_s, s.predicted_wall_s, 1e-9 * s.predicted_wall_s);
}

TEST(PlanRefinement, RespectsTheCflBoundItIsGiven) {
  const Problem p = duct_problem();
  PlanOptions o = quintic_options(grid(0.9, 1.05, 0.05), {0.5, 0.7}, true);
  o.max_cfl_fraction = 0.8;
  const PlanResult r = make_plan(p, o);
  ASSERT_TRUE(r.recommendation);
  EXPECT_LE(r.recommendation->cfl_fraction, 0.8 + 1e-12);
  o.max_cfl_fraction = 1.5;
  try {
    (void)make_plan(p, o);
    FAIL() << "accepted --max-cfl-fraction 1.5";
  } catch (const invalid_input& e) {
    EXPECT_EQ(e.parameter(), "max_cfl_fraction");
    EXPECT_EQ(e.render(Spelling::cli).rfind("--max-cfl-fraction: 1.5 must be in [1e-6, 1]", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace sphdrp::plan
