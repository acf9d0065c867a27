// Tests of sphdrp/acoustics/duct_operator.hpp: the assembled CSR operator against the naive
// per-pair evaluation, the core library's moments, and the mirror walls' symmetry.

#include "sphdrp/acoustics/duct_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/lattice/lattice.hpp"

using namespace sphdrp::acoustics;
using sphdrp::test::IsNear;

namespace {

DuctConfig small_duct() {
  DuctConfig c;
  c.length = 0.9;
  c.height = 0.27;
  c.pml_layers = 6;
  return c;
}

using sphdrp::test::max_abs;

struct Fields {
  std::vector<double> gx, gy, dx, dy;
};

Fields apply(const PairOperator& op, const std::vector<double>& p, const std::vector<double>& u,
             const std::vector<double>& v) {
  Fields f{std::vector<double>(p.size(), 0.0), std::vector<double>(p.size(), 0.0), std::vector<double>(p.size(), 0.0),
           std::vector<double>(p.size(), 0.0)};
  op.gradient(p.data(), f.gx.data(), f.gy.data());
  op.divergence(u.data(), v.data(), f.dx.data(), f.dy.data());
  return f;
}

}  // namespace

class NaiveVsAssembled : public ::testing::TestWithParam<std::tuple<const char*, double, bool>> {};

TEST_P(NaiveVsAssembled, AgreeToRoundOff) {
  const auto [kernel_name, q, periodic] = GetParam();
  DuctConfig c = small_duct();
  if (periodic) {
    c.x_boundary = XBoundary::periodic;
    c.y_boundary = YBoundary::periodic;
  }
  const sphdrp::Kernel kernel = sphdrp::builtin_kernel(kernel_name);
  const DuctScene scene(c, kernel.support_factor() * q);
  const auto gop = sphdrp::sph_gradient(kernel, q, sphdrp::Lattice(sphdrp::LatticeKind::square));
  const AssembledOperator assembled(scene, gop, 1);
  const NaiveOperator naive(scene, kernel, q, 1);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<double> p(scene.size()), u(scene.size()), v(scene.size());
  for (auto* f : {&p, &u, &v})
    for (double& x : *f) x = d(rng);
  const Fields a = apply(assembled, p, u, v);
  const Fields b = apply(naive, p, u, v);
  // Scale: sum_j |w_j| / dx bounds every output for inputs in [-1, 1].
  double scale = 0.0;
  for (const auto& w : gop.weights) scale += std::abs(w[0]) + std::abs(w[1]);
  scale *= 2.0 / c.dx;
  for (std::size_t i = scene.first_active(); i < scene.size(); ++i) {
    ASSERT_TRUE(IsNear(a.gx[i], b.gx[i], 1e-13 * scale)) << "gx at " << i;
    ASSERT_TRUE(IsNear(a.gy[i], b.gy[i], 1e-13 * scale)) << "gy at " << i;
    ASSERT_TRUE(IsNear(a.dx[i], b.dx[i], 1e-13 * scale)) << "div_x at " << i;
    ASSERT_TRUE(IsNear(a.dy[i], b.dy[i], 1e-13 * scale)) << "div_y at " << i;
  }
  // And the outputs are not trivially zero.
  EXPECT_GT(max_abs(a.gx), 0.1 * scale / 4.0);
}

INSTANTIATE_TEST_SUITE_P(Kernels, NaiveVsAssembled,
                         ::testing::Values(std::make_tuple("cubic", 1.02, false), std::make_tuple("cubic", 4.02, false),
                                           std::make_tuple("quintic", 1.3, false),
                                           std::make_tuple("wendland_c2", 2.02, true)),
                         [](const auto& p) {  // e.g. cubic_q1p02_walls
                           std::string s = fmt::format("{}_q{}_{}", std::get<0>(p.param), std::get<1>(p.param),
                                                       std::get<2>(p.param) ? "periodic" : "walls");
                           for (char& ch : s) ch = ch == '.' ? 'p' : ch;
                           return s;
                         });

TEST(AssembledOperator, LinearFieldGivesTheFirstMoment) {
  // For p = a x, sum_j w_j (p_i + p_j)/dx = a sum_j w_j o_jx = a M_xx (sum_j w_j = 0):
  // interior rows reproduce the core library's first moment (1.011... for cubic q = 1.02).
  DuctConfig c = small_duct();
  c.pml_layers = 0;
  const sphdrp::Kernel kernel = sphdrp::builtin_kernel("cubic");
  const auto gop = sphdrp::sph_gradient(kernel, 1.02, sphdrp::Lattice(sphdrp::LatticeKind::square));
  const DuctScene scene(c, 2.04);
  const AssembledOperator op(scene, gop, 1);
  std::vector<double> p(scene.size()), gx(scene.size()), gy(scene.size());
  for (std::size_t i = 0; i < scene.size(); ++i) p[i] = 2.5 * scene.x(scene.column(i));
  op.gradient(p.data(), gx.data(), gy.data());
  const double mxx = gop.first_moment()[0][0];
  EXPECT_GT(std::abs(mxx - 1.0), 1e-3);  // the raw cubic spline is not first-order consistent
  for (std::size_t i = scene.first_active(); i < scene.size(); ++i) {
    const int ix = scene.column(i);
    if (ix + 3 >= scene.nx()) continue;  // the backing mirror changes the field there
    ASSERT_TRUE(IsNear(gx[i], 2.5 * mxx, 1e-11)) << "row " << i;
    ASSERT_TRUE(IsNear(gy[i], 0.0, 1e-11)) << "row " << i;  // walls: p even in y
  }
}

TEST(AssembledOperator, WallsKeepAFieldUniformInY) {
  // p(x) only, u(x) only, v = 0: the mirror walls leave grad_y p = 0 and div_y = 0 in every row.
  const DuctConfig c = small_duct();
  const sphdrp::Kernel kernel = sphdrp::builtin_kernel("cubic");
  const auto gop = sphdrp::sph_gradient(kernel, 3.02, sphdrp::Lattice(sphdrp::LatticeKind::square));
  const DuctScene scene(c, 6.04);
  const AssembledOperator op(scene, gop, 1);
  std::vector<double> p(scene.size()), u(scene.size()), v(scene.size(), 0.0);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const double x = scene.x(scene.column(i));
    p[i] = std::sin(7.0 * x);
    u[i] = std::cos(5.0 * x);
  }
  const Fields f = apply(op, p, u, v);
  for (std::size_t i = scene.first_active(); i < scene.size(); ++i) {
    ASSERT_TRUE(IsNear(f.gy[i], 0.0, 1e-10)) << i;
    ASSERT_TRUE(IsNear(f.dy[i], 0.0, 1e-10)) << i;
    // Same value in every row of a column.
    const std::size_t i0 = scene.index(scene.column(i), 0);
    ASSERT_TRUE(IsNear(f.gx[i], f.gx[i0], 1e-10)) << i;
    ASSERT_TRUE(IsNear(f.dx[i], f.dx[i0], 1e-10)) << i;
  }
}

TEST(AssembledOperator, CsrMergesMirrorImagesAndHasTheInteriorStencil) {
  const DuctConfig c = small_duct();
  const sphdrp::Kernel kernel = sphdrp::builtin_kernel("cubic");
  const auto gop = sphdrp::sph_gradient(kernel, 1.02, sphdrp::Lattice(sphdrp::LatticeKind::square));
  const DuctScene scene(c, 2.04);
  const AssembledOperator op(scene, gop, 1);
  EXPECT_EQ(op.rows(), scene.size() - scene.first_active());
  // Interior row: 12 neighbours + the diagonal.
  const std::size_t i = scene.index(10, 4) - scene.first_active();
  EXPECT_EQ(op.row_ptr()[i + 1] - op.row_ptr()[i], gop.offsets.size() + 1);
  // A wall row has fewer distinct columns (images merge onto real particles).
  const std::size_t w = scene.index(10, 0) - scene.first_active();
  EXPECT_LT(op.row_ptr()[w + 1] - op.row_ptr()[w], gop.offsets.size() + 1);
  for (std::size_t r = 0; r < op.rows(); ++r)
    for (std::size_t k = op.row_ptr()[r] + 1; k < op.row_ptr()[r + 1]; ++k) ASSERT_LT(op.cols()[k - 1], op.cols()[k]);
}
