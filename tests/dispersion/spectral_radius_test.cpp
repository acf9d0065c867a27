// max_symbol_norm: exact values (cd2, the 1D cubic spline at q = 1, cd4 in closed form) and
// brute-force scans of the whole periodic cell, independent of the library's symmetry wedge,
// grid and refinement.
#include "sphdrp/dispersion/spectral_radius.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/dispersion/stencil.hpp"

namespace sphdrp {
namespace {

// |sum_j w_j sin(k . o_j)| written out here, apart from the library.
double brute_norm(const GradientOperator& op, double kx, double ky, double kz) {
  double g[3] = {0, 0, 0};
  for (std::size_t j = 0; j < op.offsets.size(); ++j) {
    const auto& o = op.offsets[j];
    const double s = std::sin(kx * o[0] + ky * o[1] + kz * o[2]);
    for (int a = 0; a < 3; ++a) g[a] += op.weights[j][a] * s;
  }
  return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

// Maximum over an n^d grid of the full periodic cell: u in [0, 2 pi)^d with k = sum u_i b_i / 2 pi.
double brute_max(const GradientOperator& op, LatticeKind kind, int n) {
  double best = 0.0;
  const double h = 2.0 * pi / n;
  if (kind == LatticeKind::line) {
    for (int i = 0; i < n; ++i) best = std::max(best, brute_norm(op, i * h, 0, 0));
  } else if (kind == LatticeKind::square) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) best = std::max(best, brute_norm(op, i * h, j * h, 0));
  } else if (kind == LatticeKind::hex) {
    // Reciprocal basis of a1 = (1, 0), a2 = (1/2, sqrt 3/2): b1 = 2 pi (1, -1/sqrt 3), b2 = 2 pi (0, 2/sqrt 3).
    const double r3 = std::sqrt(3.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double u1 = i * h / (2 * pi), u2 = j * h / (2 * pi);
        best = std::max(best, brute_norm(op, 2 * pi * u1, 2 * pi * (-u1 / r3 + 2 * u2 / r3), 0));
      }
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) best = std::max(best, brute_norm(op, i * h, j * h, l * h));
  }
  return best;
}

TEST(MaxSymbolNorm, Cd2IsOneInOneDimensionAndSqrtDInD) {
  const FdStencil cd2 = stencil("cd2");
  const auto r1 = symbol_norm_maximum(stencil_gradient(cd2, Lattice(LatticeKind::line)), Lattice(LatticeKind::line));
  EXPECT_NEAR(r1.value, 1.0, 1e-13);
  EXPECT_NEAR(r1.kdx[0], pi / 2, 1e-6);
  EXPECT_NEAR(max_symbol_norm(stencil_gradient(cd2, Lattice(LatticeKind::square)), Lattice(LatticeKind::square)),
              std::sqrt(2.0), 1e-13);
  const auto r3 = symbol_norm_maximum(stencil_gradient(cd2, Lattice(LatticeKind::cubic)), Lattice(LatticeKind::cubic));
  EXPECT_NEAR(r3.value, std::sqrt(3.0), 1e-13);
  EXPECT_TRUE(r3.used_point_group);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(r3.kdx[a]), pi / 2, 1e-6);
}

TEST(MaxSymbolNorm, CubicSplineAtQOneIn1DIsCd2) {
  const Lattice line(LatticeKind::line);
  const auto r = symbol_norm_maximum(sph_gradient(builtin_kernel("cubic"), 1.0, line), line);
  EXPECT_NEAR(r.value, 1.0, 1e-12);
  EXPECT_NEAR(r.kdx[0], pi / 2, 1e-6);
}

TEST(MaxSymbolNorm, Cd4MatchesClosedForm) {
  // g(x) = 4/3 sin x - 1/6 sin 2x peaks where 4 cos x - cos 2x = 0, cos x = 1 - sqrt(6)/2.
  const double x = std::acos(1.0 - std::sqrt(6.0) / 2.0);
  const double g = 4.0 / 3.0 * std::sin(x) - std::sin(2 * x) / 6.0;
  const FdStencil cd4 = stencil("cd4");
  EXPECT_NEAR(max_symbol_norm(stencil_gradient(cd4, Lattice(LatticeKind::line)), Lattice(LatticeKind::line)), g, 1e-12);
  // On the square lattice the components are independent: the maximum is sqrt(2) g.
  EXPECT_NEAR(max_symbol_norm(stencil_gradient(cd4, Lattice(LatticeKind::square)), Lattice(LatticeKind::square)),
              std::sqrt(2.0) * g, 1e-12);
}

struct RadiusCase {
  const char* kernel;
  double q;
  LatticeKind lattice;
  Correction correction;
};

class AgainstBruteForce : public ::testing::TestWithParam<RadiusCase> {};

TEST_P(AgainstBruteForce, RefinedMaximumIsBracketedByDenseScan) {
  const RadiusCase c = GetParam();
  const Lattice lattice(c.lattice);
  const GradientOperator op = with_correction(sph_gradient(builtin_kernel(c.kernel), c.q, lattice), c.correction);
  const auto r = symbol_norm_maximum(op, lattice);
  const int n = lattice.dim() == 1 ? 200000 : (lattice.dim() == 2 ? 700 : 90);
  const double brute = brute_max(op, c.lattice, n);
  // The brute grid never exceeds the true maximum; the refined value must not fall below it
  // and must not exceed it by more than the brute grid's own discretisation error.
  EXPECT_GE(r.value, brute - 1e-12);
  // Brute grid error ~ (d/2) R^2 (h/2)^2 relative, R the longest offset.
  const double slack = lattice.dim() == 3 ? 1e-2 : 5e-4;
  EXPECT_LE(r.value, brute * (1.0 + slack));
  EXPECT_LE(r.grid_maximum, r.value);
  EXPECT_GE(r.upper_bound, r.value);
  EXPECT_TRUE(r.used_point_group || c.lattice == LatticeKind::line);
  // The reported location attains the value.
  EXPECT_NEAR(brute_norm(op, r.kdx[0], r.kdx[1], r.kdx[2]), r.value, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Kernels, AgainstBruteForce,
                         ::testing::Values(RadiusCase{"cubic", 1.02, LatticeKind::line, Correction::none},
                                           RadiusCase{"quintic", 1.3, LatticeKind::line, Correction::first_moment},
                                           RadiusCase{"cubic", 1.02, LatticeKind::square, Correction::none},
                                           RadiusCase{"cubic", 1.7, LatticeKind::square, Correction::first_moment},
                                           RadiusCase{"wendland_c2", 1.3, LatticeKind::square, Correction::none},
                                           RadiusCase{"quintic", 1.1, LatticeKind::hex, Correction::none},
                                           RadiusCase{"cubic", 1.5, LatticeKind::hex, Correction::first_moment},
                                           RadiusCase{"cubic", 1.02, LatticeKind::cubic, Correction::none},
                                           RadiusCase{"wendland_c2", 1.2, LatticeKind::cubic,
                                                      Correction::first_moment}),
                         [](const ::testing::TestParamInfo<RadiusCase>& p) {  // e.g. cubic_q1p02_square_none
                           std::string q = std::to_string(p.param.q);
                           q.erase(q.find_last_not_of('0') + 1);
                           std::string s = std::string(p.param.kernel) + "_q" + q + "_" +
                                           Lattice(p.param.lattice).name() + "_" + to_string(p.param.correction);
                           for (char& ch : s) ch = (ch == '.' ? 'p' : ch == '-' ? '_' : ch);
                           return s;
                         });

// An antisymmetric operator without the lattice's point-group symmetry: the library must scan
// the half cell, not the wedge, and still find the maximum.
GradientOperator random_antisymmetric(LatticeKind kind, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Lattice lattice(kind);
  GradientOperator op;
  op.dim = lattice.dim();
  for (const Offset& o : lattice.neighbours(2.3)) {
    const bool positive = o.x[0] > 1e-9 || (std::abs(o.x[0]) <= 1e-9 && o.x[1] > 1e-9);
    if (!positive) continue;
    Vec3 w{u(rng), op.dim >= 2 ? u(rng) : 0.0, 0.0};
    op.offsets.push_back(o.x);
    op.weights.push_back(w);
    op.offsets.push_back({-o.x[0], -o.x[1], -o.x[2]});
    op.weights.push_back({-w[0], -w[1], -w[2]});
  }
  return op;
}

TEST(MaxSymbolNorm, OperatorWithoutPointGroupSymmetry) {
  for (LatticeKind kind : {LatticeKind::square, LatticeKind::hex})
    for (unsigned seed : {1u, 2u, 3u}) {
      const GradientOperator op = random_antisymmetric(kind, seed);
      const auto r = symbol_norm_maximum(op, Lattice(kind));
      EXPECT_FALSE(r.used_point_group);
      const double brute = brute_max(op, kind, 800);
      EXPECT_GE(r.value, brute - 1e-12) << "seed " << seed;
      EXPECT_LE(r.value, brute * (1.0 + 5e-4)) << "seed " << seed;
    }
}

TEST(MaxSymbolNorm, RejectsInconsistentInput) {
  const Lattice line(LatticeKind::line), square(LatticeKind::square);
  const GradientOperator op1 = stencil_gradient(stencil("cd2"), line);
  EXPECT_THROW((void)max_symbol_norm(op1, square), std::invalid_argument);
  GradientOperator skew = op1;
  skew.weights[0][0] *= 2.0;  // w(-o) != -w(o)
  try {
    (void)max_symbol_norm(skew, line);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("operator:", 0), 0u) << e.what();
  }
  GradientOperator off = stencil_gradient(stencil("cd2"), square);
  off.offsets[0][0] = 0.5;  // not a lattice vector
  EXPECT_THROW((void)max_symbol_norm(off, square), std::invalid_argument);
}

}  // namespace
}  // namespace sphdrp
