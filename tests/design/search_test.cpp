// Tests of the search (search.hpp): which local runs are candidates, the tam-webb search is the
// least-squares solve at the swept eta, the kstar search improves on its start and is
// reproducible, and an infeasible constraint set is a computation_error.

#include "sphdrp/design/search.hpp"

#include <gtest/gtest.h>

#include "design/design_fixtures.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/design/measurement.hpp"
#include "sphdrp/design/objectives.hpp"

namespace sphdrp::design::detail {
namespace {

using sphdrp::test::line_request;

const auto now = [] { return std::chrono::steady_clock::now(); };

TEST(Search, CandidatesAreFeasibleOrSlightlyOffTheSampledCriterionOnly) {
  RunResult rr;
  rr.max_violation = 1e-7;
  rr.worst_constraint = "consistency";
  EXPECT_TRUE(acceptable(rr));
  rr.max_violation = 5e-3;
  EXPECT_FALSE(acceptable(rr));
  rr.worst_constraint = "criterion";
  EXPECT_TRUE(acceptable(rr));
  rr.max_violation = 2e-2;
  EXPECT_FALSE(acceptable(rr));
}

TEST(Search, TamWebbWithEtaIsTheLeastSquaresSolution) {
  DesignRequest r = line_request();
  r.objective = ObjectiveKind::tam_webb;
  r.eta = 1.4;
  DesignProblem pb(r);
  const SearchResult s = search(pb, now());
  EXPECT_EQ(s.p, least_squares(pb, 1.4));
  EXPECT_EQ(s.eta, 1.4);
  EXPECT_EQ(s.evaluations, 0);
  EXPECT_EQ(s.status, "least squares (KKT)");
}

TEST(Search, KstarImprovesOnItsStartAndIsReproducible) {
  const DesignRequest r = line_request();
  DesignProblem pb(r);
  const SearchResult s = search(pb, now());
  ASSERT_TRUE(s.eta.has_value());
  const double start = worst_case(pb, least_squares(pb, *s.eta)).kstar;
  const double found = worst_case(pb, s.p).kstar;
  EXPECT_GT(found, start + 0.01);
  EXPECT_GT(s.evaluations, 0);
  EXPECT_NE(s.algorithm.find("LD_SLSQP from the least-squares start, 4 start(s)"), std::string::npos) << s.algorithm;
  DesignProblem again(r);
  EXPECT_EQ(search(again, now()).p, s.p);  // same seed, same kernel
}

TEST(Search, InfeasibleConstraintsAreAComputationError) {
  DesignRequest r = line_request();
  r.max_symbol_norm = 0.2;  // below 1/3: impossible together with consistency (Bernstein)
  r.starts = 1;
  DesignProblem pb(r);
  EXPECT_THROW((void)search(pb, now()), computation_error);
  try {
    DesignProblem again(r);
    (void)search(again, now());
  } catch (const invalid_input&) {
    ADD_FAILURE() << "valid input: not invalid_input";
  } catch (const computation_error& e) {
    EXPECT_NE(std::string(e.what()).find("'max_symbol_norm' violated"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sphdrp::design::detail
