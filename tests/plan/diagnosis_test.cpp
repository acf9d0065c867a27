// The planner's diagnosis (diagnosis.hpp): why each kernel choice fails, the typed error of a
// plan without a feasible setting, and why no built-in kernel is recommended.
#include "sphdrp/plan/diagnosis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "plan_test_support.hpp"
#include "test_kernels.hpp"

namespace sphdrp::plan {
namespace {

using test::duct_problem;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PlanDiagnosis, NamesTheFloorOfAnUncorrectedKernel) {
  const Problem p = duct_problem(0.1);
  PlanOptions o;
  o.kernels = {{"cubic", builtin_kernel("cubic"), Correction::none, true, {1.02, 1.3}}};
  o.cfl_fractions = {0.5};
  const detail::Enumeration en(p, o);
  const auto inf = detail::diagnose_infeasible(en);
  ASSERT_EQ(inf.size(), 1u);
  EXPECT_EQ(inf[0].kernel, "cubic");
  // The smallest floor D k_max |s - 1| over the q values, and the q it is reached at.
  double floor = INFINITY, floor_q = 0;
  for (const auto& op : en.ops)
    if (en.dk * std::abs(op.slope - 1.0) < floor) floor = en.dk * std::abs(op.slope - 1.0), floor_q = op.q;
  EXPECT_EQ(inf[0].floor_error, floor);
  EXPECT_EQ(inf[0].q, floor_q);
  EXPECT_TRUE(contains(inf[0].reason, "refining dx at fixed q cannot meet E")) << inf[0].reason;

  const invalid_input err = detail::no_feasible_setting(en, inf);
  EXPECT_EQ(err.parameter(), "max_phase_error");
  EXPECT_EQ(err.render(Spelling::cli).rfind("--max-phase-error: 0.1 rad is below what any enumerated setting", 0), 0u)
      << err.render(Spelling::cli);
  EXPECT_TRUE(contains(err.detail(), "; cubic: small-k speed error")) << err.detail();
}

TEST(PlanDiagnosis, NamesTheResolutionAConsistentKernelWouldNeed) {
  // A corrected kernel meets any E as dx -> 0; the enumeration stops at kdx_min.
  const Problem p = duct_problem(1e-3);
  PlanOptions o;
  o.kernels = {{"cubic", builtin_kernel("cubic"), Correction::first_moment, true, {1.3}}};
  o.cfl_fractions = {0.5};
  o.kdx_min = 0.5;
  const detail::Enumeration en(p, o);
  const auto inf = detail::diagnose_infeasible(en);
  ASSERT_EQ(inf.size(), 1u);
  EXPECT_EQ(inf[0].reason, "would need k_max dx below 0.5 (more than 13 points per wavelength)");
}

TEST(PlanDiagnosis, NamesAKernelTheLatticeDoesNotDefine) {
  const Problem p = duct_problem(0.5);
  PlanOptions o;
  o.kernels = {{"cubic", builtin_kernel("cubic"), Correction::first_moment, true, {1.3}},
               test::shape_choice(std::make_shared<test::RestrictedCubic>(std::set<int>{1, 3}), {1.3})};
  const detail::Enumeration en(p, o);
  const auto inf = detail::diagnose_infeasible(en);
  ASSERT_EQ(inf.size(), 1u);
  EXPECT_EQ(inf[0].kernel, "restricted_cubic");
  EXPECT_TRUE(std::isnan(inf[0].floor_error));
  EXPECT_EQ(inf[0].reason, "not defined on the square lattice (the kernel is valid in 1D, 3D)");
  // Only the file-like (not built-in) choice is infeasible: the built-in reason is empty of it,
  // and with no built-in choice the reason says so.
  EXPECT_EQ(detail::no_builtin_reason(en, inf), "no built-in kernel setting meets E");
  o.kernels.erase(o.kernels.begin());
  const detail::Enumeration only_file(p, o);
  EXPECT_EQ(detail::no_builtin_reason(only_file, detail::diagnose_infeasible(only_file)),
            "no built-in kernel was enumerated (the kernels option)");
}

}  // namespace
}  // namespace sphdrp::plan
