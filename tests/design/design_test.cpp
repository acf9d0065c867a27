// Tests of sphdrp::design (issue 3): designed kernels meet their constraints and targets when
// measured independently of the design code, the kernel contract (moments) holds, the same
// seed gives the same kernel, the least-squares objective matches an independent solve, an
// infeasible constraint set ends with NLopt's status, and the shipped kernels in data/kernels
// still measure what their files report.

#include "sphdrp/design/design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/test_support.hpp"
#include "design/design_fixtures.hpp"
#include "design/invalid_input_of.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/dispersion/gradient_operator.hpp"
#include "sphdrp/kernels/kernel_file.hpp"
#include "sphdrp/kernels/spline_kernel.hpp"

namespace sphdrp {
namespace {

using test::Contains;
using test::GaussLegendre;
using test::integrate_pieces;
using test::IsNear;
using test::StartsWith;

const GaussLegendre<double>& rule() {
  static const GaussLegendre<double> r(32);
  return r;
}

// Breakpoints of a spline kernel at h: its knots times h (polynomial pieces, GL-32 exact).
std::vector<double> pieces(const Kernel& k, double h) {
  const auto& s = dynamic_cast<const SplineKernelShape&>(k.shape());
  std::vector<double> b;
  for (double t : s.spline().knots().t) b.push_back(t * h);
  return b;
}

// 1D coefficients a_j = -dW/dr(j dx) at h = q dx (dx = 1): kbar dx = 2 sum_j a_j sin(j k dx).
std::vector<double> line_coefficients(const Kernel& k, double q) {
  std::vector<double> a;
  for (int j = 1; j < k.support_radius(q); ++j) a.push_back(-k.derivative(j, q, 1));
  return a;
}

// First k dx (scan step 1e-4, then bisection) where |kbar dx - k dx| > tol (abs) or
// |kbar/k - 1| > tol (phase), from the sine series written out here.
double line_kstar(const std::vector<double>& a, bool phase, double tol) {
  auto bad = [&](double x) {
    double kb = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) kb += 2.0 * a[j] * std::sin(static_cast<double>(j + 1) * x);
    return phase ? std::abs(kb / x - 1.0) > tol : std::abs(kb - x) > tol;
  };
  double x = 1e-4;
  while (x < pi && !bad(x)) x += 1e-4;
  double lo = x - 1e-4, hi = x;
  for (int i = 0; i < 40; ++i) (bad(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  return lo;
}

// The kernel contract in dimension d (PySPH-style moments): int W = 1, first moment -1, and
// smooth decay at the support.
void expect_contract(const Kernel& k, int d, double h) {
  const auto b = pieces(k, h);
  const double S = test::unit_sphere_area(d);
  const double integral =
      S * integrate_pieces([&](double r) { return std::pow(r, d - 1) * k.value(r, h, d); }, b, rule());
  EXPECT_TRUE(IsNear(integral, 1.0, 1e-10)) << "int W dV";
  const double moment =
      S / d * integrate_pieces([&](double r) { return std::pow(r, d) * k.derivative(r, h, d); }, b, rule());
  EXPECT_TRUE(IsNear(moment, -1.0, 1e-10)) << "int (x - x_j) grad W dV = -I";
  const double R = k.support_radius(h), scale = std::abs(k.value(0.0, h, d));
  EXPECT_TRUE(IsNear(k.value(R * (1 - 1e-9), h, d), 0.0, 1e-12 * scale)) << "W -> 0 at the support";
  EXPECT_TRUE(IsNear(k.derivative(R * (1 - 1e-9), h, d), 0.0, 1e-8 * scale / h)) << "W' -> 0 at the support";
  EXPECT_TRUE(IsNear(k.derivative(1e-12 * h, h, d), 0.0, 1e-9 * scale / h)) << "W'(0) = 0";
}

using sphdrp::test::line_request;

TEST(Design, LineAbsDesignBeatsTamsSevenPointStencilOnTheSameNeighbours) {
  const auto res = design::design_kernel(line_request());
  const Kernel& k = res.kernel;
  const double q = *k.design_q();
  const auto a = line_coefficients(k, q);
  ASSERT_EQ(a.size(), 3u) << "three neighbours, as Tam's 7-point stencil";
  // Consistency: 2 sum_j j a_j = 1 (small-k slope exactly 1).
  EXPECT_TRUE(IsNear(2.0 * (a[0] + 2.0 * a[1] + 3.0 * a[2]), 1.0, 1e-12));
  const double kstar = line_kstar(a, false, 0.005);
  EXPECT_GE(kstar, 1.5) << "issue 3 target";
  EXPECT_GT(kstar, 1.17 + 0.3) << "drp_tam7 reaches 1.17 on the same neighbours";
  // The file reports what an independent measurement finds.
  EXPECT_TRUE(IsNear(res.file.achieved.kstar_dx, kstar, 2e-4));
  EXPECT_TRUE(IsNear(res.file.achieved.ppw, 2.0 * pi / res.file.achieved.kstar_dx, 1e-12));
  EXPECT_EQ(res.file.achieved.neighbours, 6);
  // Signs change on the lattice, as a DRP stencil's do.
  EXPECT_GT(a[0], 0.0);
  EXPECT_LT(a[1], 0.0);
  expect_contract(k, 1, q);
  expect_contract(k, 1, 0.7 * q);  // the contract does not depend on h
}

TEST(Design, LinePhaseDesignReachesTheTarget) {
  design::DesignRequest r = line_request();
  r.criterion = Criterion::phase;
  r.tol = 1e-3;
  const auto res = design::design_kernel(r);
  const double kstar = line_kstar(line_coefficients(res.kernel, *res.kernel.design_q()), true, 1e-3);
  EXPECT_GE(kstar, 1.15);
  expect_contract(res.kernel, 1, 1.0);
}

TEST(Design, SameSeedGivesTheSameKernel) {
  design::DesignRequest r = line_request();
  r.starts = 3;
  r.seed = 12345;
  r.robust_q = 0.02;
  const auto a = design::design_kernel(r);
  const auto b = design::design_kernel(r);
  EXPECT_EQ(a.file.knots.t, b.file.knots.t);
  EXPECT_EQ(a.file.knots.w, b.file.knots.w);
  EXPECT_EQ(a.file.knots.dw, b.file.knots.dw);
  EXPECT_EQ(a.file.knots.d2w, b.file.knots.d2w);
  EXPECT_EQ(a.file.achieved.kstar_dx, b.file.achieved.kstar_dx);
}

TEST(Design, TamWebbObjectiveMatchesAnIndependentLeastSquaresSolve) {
  // min int_0^eta (2 sum_j a_j sin(j x) - x)^2 dx  s.t.  2 sum_j j a_j = 1, by a 4x4 KKT system
  // with Gauss-Legendre moments and Gaussian elimination, written out here.
  const double eta = 1.1;
  design::DesignRequest r = line_request();
  r.objective = design::ObjectiveKind::tam_webb;
  r.eta = eta;
  const auto res = design::design_kernel(r);
  const auto a = line_coefficients(res.kernel, *res.kernel.design_q());
  ASSERT_EQ(a.size(), 3u);
  double K[4][5] = {};
  const GaussLegendre<double> g(64);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      K[i][j] =
          2.0 * g.integrate([&](double x) { return 4.0 * std::sin((i + 1) * x) * std::sin((j + 1) * x); }, 0.0, eta);
    K[i][3] = 2.0 * (i + 1);
    K[3][i] = 2.0 * (i + 1);
    K[i][4] = 2.0 * g.integrate([&](double x) { return 2.0 * std::sin((i + 1) * x) * x; }, 0.0, eta);
  }
  K[3][4] = 1.0;
  for (int c = 0; c < 4; ++c) {  // Gaussian elimination with partial pivoting
    int p = c;
    for (int r2 = c + 1; r2 < 4; ++r2)
      if (std::abs(K[r2][c]) > std::abs(K[p][c])) p = r2;
    for (int k = 0; k < 5; ++k) std::swap(K[c][k], K[p][k]);
    for (int r2 = 0; r2 < 4; ++r2) {
      if (r2 == c) continue;
      const double f = K[r2][c] / K[c][c];
      for (int k = 0; k < 5; ++k) K[r2][k] -= f * K[c][k];
    }
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(IsNear(a[static_cast<std::size_t>(i)], K[i][4] / K[i][i], 2e-5)) << "a_" << i + 1;
  EXPECT_EQ(res.file.objective.kind, "tam-webb");
  EXPECT_EQ(*res.file.objective.eta, eta);
}

TEST(Design, NonNegativeKernelIsNonNegativeWhereSampled) {
  design::DesignRequest r = line_request();
  r.objective = design::ObjectiveKind::tam_webb;
  r.eta = 1.0;
  r.nonneg = true;
  const auto res = design::design_kernel(r);
  const double kappa = res.kernel.support_factor();
  for (int i = 0; i < 80; ++i) EXPECT_GE(res.kernel.w(kappa * i / 80.0, 1), -1e-9) << i;
  expect_contract(res.kernel, 1, 1.0);
}

TEST(Design, InfeasibleConstraintsEndWithTheOptimisersStatus) {
  // Bernstein's inequality: a sine polynomial of degree 3 with slope 1 at 0 has a maximum of at
  // least 1/3, so max |Ghat| dx <= 0.2 cannot hold together with consistency.
  design::DesignRequest r = line_request();
  r.max_symbol_norm = 0.2;
  r.starts = 2;
  try {
    (void)design::design_kernel(r);
    ADD_FAILURE() << "an infeasible design did not throw";
  } catch (const computation_error& e) {  // valid input, no feasible point: not invalid_input
    const std::string m = e.what();
    EXPECT_TRUE(StartsWith(m, "design: the constraints cannot be met")) << m;
    EXPECT_TRUE(Contains(m, "NLopt LD_SLSQP ended with status")) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST(Design, BadRequestsNameTheParameter) {
  auto rejected = [](design::DesignRequest r) {
    return test::invalid_input_of([&] { (void)design::design_kernel(r); });
  };
  design::DesignRequest r = line_request();
  r.radius = 0.9;
  test::Rejection e = rejected(r);
  EXPECT_EQ(e.parameter, "radius");
  EXPECT_EQ(e.cli, "--radius: 0.9 must be finite and in (1, 6] dx (the support must hold the nearest neighbours)");
  r = line_request();
  r.robust_q = 0.5;
  e = rejected(r);
  EXPECT_EQ(e.parameter, "robust_q");
  EXPECT_EQ(e.cli, "--robust-q: 0.5 must be finite and in (0, 0.2]");
  r = line_request();
  r.criterion = Criterion::group;
  EXPECT_EQ(rejected(r).parameter, "criterion");
  r = line_request();
  r.tol = std::nan("");
  EXPECT_EQ(rejected(r).parameter, "tol");
  r = line_request();
  r.q = 4.0;
  EXPECT_EQ(rejected(r).parameter, "q");
  r = line_request();
  r.max_evaluations = 5;
  EXPECT_EQ(rejected(r).cli, "--max-evaluations: 5 must be in 10..1e7");
  e = test::invalid_input_of([] { (void)design::parse_objective("best"); });
  EXPECT_EQ(e.parameter, "objective");
  EXPECT_EQ(e.detail, "unknown 'best'; valid: tam-webb, minimax, kstar");
}

// ---- the shipped kernels (data/kernels), golden values from their own files ----

struct Shipped {
  std::string name;
  double target;  ///< issue 3 target for k*dx (band minimum for robust designs)
  bool robust;
};

class ShippedKernel : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedKernel, MeetsItsTargetAndReproducesItsFile) {
  const Shipped s = GetParam();
  const std::filesystem::path p = std::filesystem::path(SPHDRP_SOURCE_DIR) / "data" / "kernels" / (s.name + ".json");
  const KernelFile f = read_kernel_file(p);
  const Kernel k = load_kernel_file(p);
  EXPECT_EQ(k.name(), s.name);
  EXPECT_TRUE(StartsWith(f.provenance.command, "sphdrp design "));
  const Lattice lattice(parse_lattice(f.design_lattice));
  const double q = f.design_q;
  const auto a = design::measure(k, q, lattice, parse_criterion(f.achieved.criterion), f.achieved.tol,
                                 parse_form(f.achieved.form));
  // What the file reports is what the core library measures now (tolerance: round-off of the
  // refined deviating point).
  EXPECT_TRUE(IsNear(a.kstar_dx, f.achieved.kstar_dx, 1e-9));
  EXPECT_TRUE(IsNear(a.max_symbol_norm, f.achieved.max_symbol_norm, 1e-9));
  EXPECT_EQ(a.neighbours, f.achieved.neighbours);
  EXPECT_TRUE(IsNear(a.small_k_slope, 1.0, 1e-12)) << "consistency";
  expect_contract(k, lattice.dim(), q);
  if (s.robust) {
    ASSERT_TRUE(f.objective.robust_q.has_value());
    const double delta = *f.objective.robust_q;
    double mn = 10.0;
    for (int i = 0; i <= 20; ++i) {  // denser than the design's own 9 samples
      const double qs = q * (1.0 + delta * (i / 10.0 - 1.0));
      mn = std::min(mn, design::measure(k, qs, lattice, Criterion::abs, 0.005, SymbolForm::acoustic).kstar_dx);
    }
    EXPECT_GE(mn, s.target) << "k*dx over the q band";
  } else {
    EXPECT_GE(a.kstar_dx, s.target);
  }
}

INSTANTIATE_TEST_SUITE_P(DataKernels, ShippedKernel,
                         ::testing::Values(Shipped{"drp_line_abs", 1.5, false}, Shipped{"drp_line_phase", 1.15, false},
                                           Shipped{"drp_square_abs", 1.5, false},
                                           Shipped{"drp_square_phase", 1.15, false},
                                           Shipped{"drp_line_abs_robust2", 1.2, true},
                                           Shipped{"drp_square_abs_robust2", 1.2, true},
                                           // No issue target for these two (the issue asks what
                                           // they reach): guards against regressions.
                                           Shipped{"drp_hex_abs", 1.7, false}, Shipped{"drp_cubic_abs", 1.38, false}),
                         [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace sphdrp
