// Tests of the objectives and constraints (objectives.hpp): the symbol is linear in p with the
// gradient it reports, the least-squares solution is consistent and minimises the integrated
// error, the criterion values and their derivatives match finite differences, and the NLopt
// problem of each objective has the shape the search expects.

#include "sphdrp/design/objectives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "design/design_fixtures.hpp"
#include "sphdrp/common/constants.hpp"

namespace sphdrp::design::detail {
namespace {

using sphdrp::test::line_request;

DesignRequest square_request() {
  DesignRequest r;
  r.lattice = LatticeKind::square;
  r.radius = 2.1;
  r.directions = 3;
  return r;
}

TEST(Objectives, LineSymbolIsTheSineSeriesOfTheDesignVariables) {
  const DesignRequest r = line_request();
  const DesignProblem pb(r);
  const QSample& s = pb.q_samples.front();
  std::vector<double> p(static_cast<std::size_t>(pb.np));
  std::iota(p.begin(), p.end(), 1.0);
  const double x = 0.7;
  std::vector<Vec3> dgdp;
  const SymbolAt sa = symbol(s, pb.vol, Vec3{1.0, 0.0, 0.0}, x, p.data(), pb.np, &dgdp);
  // kbar dx = sum_j 2 (-dW/dr(r_j)) sin(x r_j) on the line (V = 1, o = r_j).
  double expected = 0.0;
  for (std::size_t j = 0; j < s.groups.size(); ++j) expected += -2.0 * s.D[j](p.data()) * std::sin(x * s.groups[j].r);
  EXPECT_NEAR(sa.g[0], expected, 1e-13);
  // dGhat/dp by central differences (exact up to round-off: the symbol is affine in p).
  for (int m = 0; m < pb.np; ++m) {
    auto pp = p, pm = p;
    pp[static_cast<std::size_t>(m)] += 1e-3;
    pm[static_cast<std::size_t>(m)] -= 1e-3;
    const double fd = (symbol(s, pb.vol, Vec3{1.0, 0.0, 0.0}, x, pp.data(), pb.np, nullptr).g[0] -
                       symbol(s, pb.vol, Vec3{1.0, 0.0, 0.0}, x, pm.data(), pb.np, nullptr).g[0]) /
                      2e-3;
    EXPECT_NEAR(dgdp[static_cast<std::size_t>(m)][0], fd, 1e-9);
  }
}

TEST(Objectives, LeastSquaresIsConsistentAndMinimisesTheIntegratedError) {
  const DesignRequest r = line_request();
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 1.5);
  EXPECT_NEAR(slope(pb)(p.data()), 1.0, 1e-10);
  const Quadratic e = integrated_error(pb, 1.5, pb.all_directions());
  const double e0 = e.value(p.data(), nullptr);
  // Any consistent perturbation (one that keeps the slope) raises the error.
  const Affine sl = slope(pb);
  for (int m = 0; m + 1 < pb.np; ++m) {
    auto d = std::vector<double>(static_cast<std::size_t>(pb.np), 0.0);
    d[static_cast<std::size_t>(m)] = sl.a[static_cast<std::size_t>(m + 1)];
    d[static_cast<std::size_t>(m + 1)] = -sl.a[static_cast<std::size_t>(m)];
    auto q = p;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += 1e-3 * d[i];
    EXPECT_NEAR(sl(q.data()), 1.0, 1e-10);
    EXPECT_GT(e.value(q.data(), nullptr), e0);
  }
  // The quadratic's gradient is the one it reports.
  std::vector<double> g(p.size());
  (void)e.value(p.data(), g.data());
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto pp = p, pm = p;
    pp[i] += 1e-4;
    pm[i] -= 1e-4;
    EXPECT_NEAR(g[i], (e.value(pp.data(), nullptr) - e.value(pm.data(), nullptr)) / 2e-4, 1e-7);
  }
  // The sampled k*dx of that solution is in the range the eta sweep looks at.
  const double score = sampled_score(pb, p);
  EXPECT_GT(score, 1.0);
  EXPECT_LT(score, pi);
}

TEST(Objectives, CriterionValuesOfEachKind) {
  DesignRequest r = line_request();
  r.criterion = Criterion::abs;
  const DesignProblem abs_pb(r);
  CriterionAt c = criterion_at(abs_pb, 1.2, 0.9, 1.25);
  EXPECT_DOUBLE_EQ(c.c, 1.2 - 1.25);
  EXPECT_DOUBLE_EQ(c.dcdx, 0.9 - 1.0);
  r.criterion = Criterion::phase;
  const DesignProblem phase_pb(r);
  c = criterion_at(phase_pb, 1.2, 0.9, 1.25);
  EXPECT_DOUBLE_EQ(c.c, 1.2 / 1.25 - 1.0);
  EXPECT_DOUBLE_EQ(c.dc_dkbar, 1.0 / 1.25);
  EXPECT_DOUBLE_EQ(target_symbol(phase_pb, 0.8), 0.8);
  // Fully discrete: the target makes the scheme exact, so the criterion vanishes there.
  r.integrator = Integrator::leapfrog;
  r.cfl = 0.8;
  const DesignProblem fd(r);
  const double t = target_symbol(fd, 1.1);
  EXPECT_NEAR(criterion_at(fd, t, 1.0, 1.1).c, 0.0, 1e-12);
}

TEST(Objectives, CriterionConstraintGradientMatchesFiniteDifferences) {
  const DesignRequest r = square_request();
  const DesignProblem pb(r);
  auto x = least_squares(pb, 1.2);
  x.push_back(1.3);  // X
  const int n = pb.np + 1;
  const std::size_t m = 2 * pb.q_samples.size() * pb.directions.size() * criterion_samples;
  std::vector<double> res(m), g(m * static_cast<std::size_t>(n));
  criterion_constraint(pb, x.data(), res.data(), g.data());
  for (int k = 0; k < n; ++k) {
    auto xp = x, xm = x;
    xp[static_cast<std::size_t>(k)] += 1e-6;
    xm[static_cast<std::size_t>(k)] -= 1e-6;
    std::vector<double> rp(m), rm(m);
    criterion_constraint(pb, xp.data(), rp.data(), nullptr);
    criterion_constraint(pb, xm.data(), rm.data(), nullptr);
    for (std::size_t row = 0; row < m; row += 37) {
      const double fd = (rp[row] - rm[row]) / 2e-6;
      EXPECT_NEAR(g[row * static_cast<std::size_t>(n) + static_cast<std::size_t>(k)], fd, 1e-4 * (1.0 + std::abs(fd)))
          << "row " << row << ", variable " << k;
    }
  }
  // Rows come in pairs +c/tau - 1, -c/tau - 1.
  for (std::size_t row = 0; row < m; row += 2) EXPECT_NEAR(res[row] + res[row + 1], -2.0, 1e-12);
}

TEST(Objectives, ZoneConstraintBoundsTheSymbolNorm) {
  DesignRequest r = line_request();
  r.max_symbol_norm = 1.5;
  const DesignProblem pb(r);
  const auto p = least_squares(pb, 1.5);
  std::vector<double> res(pb.zone.size());
  zone_constraint(pb, p.data(), res.data(), nullptr, pb.np);
  // r = |Ghat|^2 / L^2 - 1: recompute |Ghat| at each zone sample from the sine series.
  const QSample& s = pb.q_samples.front();
  for (std::size_t z = 0; z < pb.zone.size(); ++z) {
    const SymbolAt sa = symbol(s, pb.vol, Vec3{1.0, 0.0, 0.0}, pb.zone[z][0], p.data(), pb.np, nullptr);
    EXPECT_NEAR(res[z], sa.g[0] * sa.g[0] / (1.5 * 1.5) - 1.0, 1e-12);
  }
}

TEST(Objectives, NloptProblemOfEachObjective) {
  DesignRequest r = square_request();
  r.objective = ObjectiveKind::kstar;
  r.nonneg = true;
  DesignProblem pb(r);
  const auto p = least_squares(pb, 1.2);
  NloptSetup s = nlopt_problem(pb, p, 1.2);
  EXPECT_EQ(s.problem.n, pb.np + 1);  // p and X
  EXPECT_EQ(s.x0.size(), static_cast<std::size_t>(pb.np + 1));
  ASSERT_EQ(s.problem.inequalities.size(), 2u);
  EXPECT_EQ(s.problem.inequalities[0].name, "criterion");
  EXPECT_EQ(s.problem.inequalities[1].name, "nonneg (w >= 0)");
  ASSERT_EQ(s.problem.equalities.size(), 1u);
  EXPECT_EQ(s.problem.equalities[0].name, "consistency");
  // The least-squares start is consistent.
  std::vector<double> h(1);
  s.problem.equalities[0].fn(s.x0.data(), h.data(), nullptr);
  EXPECT_NEAR(h[0], 0.0, 1e-10);

  r.objective = ObjectiveKind::minimax;
  r.nonneg = false;
  const DesignProblem mm(r);
  s = nlopt_problem(mm, least_squares(mm, 1.2), 1.2);
  EXPECT_EQ(s.problem.n, mm.np + 1);  // p and the epigraph variable
  ASSERT_EQ(s.problem.inequalities.size(), 1u);
  EXPECT_EQ(s.problem.inequalities[0].m, mm.directions.size());

  r.objective = ObjectiveKind::tam_webb;
  const DesignProblem tw(r);
  s = nlopt_problem(tw, least_squares(tw, 1.2), 1.2);
  EXPECT_EQ(s.problem.n, tw.np);
  EXPECT_TRUE(s.problem.inequalities.empty());
}

}  // namespace
}  // namespace sphdrp::design::detail
