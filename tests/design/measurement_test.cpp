// Tests of the measurement of a design (measurement.hpp): the kernel built from p, k*dx as the
// core measures it, the worst case over the robust band, and the kernel file's fields.

#include "sphdrp/design/measurement.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "design/design_fixtures.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/design/objectives.hpp"
#include "sphdrp/dispersion/deviating_point.hpp"

namespace sphdrp::design::detail {
namespace {

using sphdrp::test::line_request;

TEST(Measurement, KernelOfTheVariablesHasTheirDerivativesAtTheLatticeDistances) {
  const DesignRequest r = line_request();
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 1.5);
  const Kernel k = make_kernel_for(pb, p);
  EXPECT_EQ(k.name(), "designed_line");
  EXPECT_DOUBLE_EQ(k.support_factor(), pb.kappa);
  // D_j = dW/dr(r_j; h = q dx) with dx = 1.
  for (std::size_t j = 0; j < pb.design_groups.size(); ++j)
    EXPECT_NEAR(k.derivative(pb.design_groups[j].r, pb.q, 1), p[j], 1e-12 * (1.0 + std::abs(p[j])));
}

TEST(Measurement, WorstCaseIsTheCoresDeviatingPoint) {
  const DesignRequest r = line_request();
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 1.5);
  const Worst w = worst_case(pb, p);
  const Kernel k = make_kernel_for(pb, p);
  DeviationSettings s;
  s.criterion = r.criterion;
  s.tol = r.tol;
  const double direct =
      deviating_point(sph_gradient(k, pb.q, pb.lattice), Vec3{1.0, 0.0, 0.0}, SymbolForm::acoustic, s).kstar_dx;
  EXPECT_EQ(w.kstar, direct);
  EXPECT_EQ(w.q, pb.q);
  EXPECT_EQ(measure_kstar(pb, k, pb.q), direct);
}

TEST(Measurement, RobustWorstCaseIsTheMinimumOverTheBand) {
  DesignRequest r = line_request();
  r.robust_q = 0.05;
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 1.5);
  const Worst w = worst_case(pb, p);
  const Kernel k = make_kernel_for(pb, p);
  double mn = INFINITY;
  for (double qs : robust_q_samples(pb.q, 0.05)) mn = std::min(mn, measure_kstar(pb, k, qs));
  EXPECT_EQ(w.kstar, mn);
  EXPECT_EQ(measure_kstar(pb, k, w.q), mn);
}

TEST(Measurement, ResultFieldsDescribeTheRequestAndTheMeasurement) {
  DesignRequest r = line_request();
  r.objective = ObjectiveKind::tam_webb;
  r.name = "probe";
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 1.5);
  const DesignResult res = measured_result(pb, p, 1.5);
  const KernelFile& f = res.file;
  EXPECT_EQ(f.name, "probe");
  EXPECT_EQ(f.design_lattice, "line");
  EXPECT_DOUBLE_EQ(f.design_q, pb.q);
  EXPECT_DOUBLE_EQ(f.design_radius, 3.1);
  EXPECT_EQ(f.objective.kind, "tam-webb");
  EXPECT_EQ(f.objective.eta, 1.5);
  EXPECT_EQ(f.objective.directions, 1);
  EXPECT_FALSE(f.objective.integrator.has_value());
  const KernelAchieved a = measure(res.kernel, pb.q, pb.lattice, r.criterion, r.tol, r.form);
  EXPECT_EQ(f.achieved.kstar_dx, a.kstar_dx);
  EXPECT_EQ(f.achieved.kstar_dx, worst_case(pb, p).kstar);
  EXPECT_DOUBLE_EQ(f.achieved.ppw, two_pi / a.kstar_dx);
  EXPECT_NEAR(f.achieved.small_k_slope, 1.0, 1e-9);  // consistency
  EXPECT_EQ(f.achieved.neighbours, 6);
  EXPECT_FALSE(f.achieved.robust_min_kstar_dx.has_value());
}

TEST(Measurement, FullyDiscreteResultAboveItsStabilityLimitIsAComputationError) {
  // The least-squares solution ignores the symbol bound; at C = 1.9 the leapfrog needs
  // max |Ghat| dx <= 2 / 1.9, which the unconstrained DRP symbol exceeds.
  DesignRequest r = line_request();
  r.criterion = Criterion::phase;
  r.integrator = Integrator::leapfrog;
  r.cfl = 1.9;
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 2.0);
  try {
    (void)measured_result(pb, p, 2.0);
    ADD_FAILURE() << "an unstable design was accepted";
  } catch (const invalid_input&) {
    ADD_FAILURE() << "valid input: not invalid_input";
  } catch (const computation_error& e) {
    EXPECT_EQ(message_of(e, Spelling::cli).rfind("design: the designed kernel is unstable at --cfl 1.9:", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace sphdrp::design::detail
