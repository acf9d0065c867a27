// Tests of sphdrp/dispersion/gradient_operator.hpp: the SPH gradient weights, Eq. 9, the
// first-moment correction, and the operators applied directly to sampled plane waves on
// periodic lattices (no symbol code): plain (Eq. 8) vs difference (Eq. 11, sign corrected)
// divergence, plain vs symmetric (Eq. 12) gradient, both against i Ghat(k) from
// ModifiedWavenumber.

#include "sphdrp/dispersion/gradient_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/dispersion/stencil.hpp"
#include "sphdrp/kernels/builtin.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp {
namespace {

using test::IsNear;
using cplx = std::complex<double>;

TEST(SphGradient, CubicAtQOneOnTheLineIsTheCd2Stencil) {
  // h = dx: only r = 1 lies inside 2h; V sigma/h^2 |w'(1)| = (2/3)(3/4) = 1/2.
  const GradientOperator op = sph_gradient(builtin_kernel("cubic"), 1.0, Lattice(LatticeKind::line));
  const GradientOperator cd2 = stencil_gradient(stencil("cd2"), Lattice(LatticeKind::line));
  ASSERT_EQ(op.offsets.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_TRUE(IsNear(op.weights[j][0], 0.5 * op.offsets[j][0], 1e-16));
    EXPECT_EQ(op.weights[j][1], 0.0);
  }
  ASSERT_EQ(cd2.offsets.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_TRUE(IsNear(cd2.weights[j][0], 0.5 * cd2.offsets[j][0], 1e-16));
}

TEST(SphGradient, WeightsAreVGradWFromTheLongDoubleShapes) {
  // w_j = V_j grad_i W_ij = V (-o/r) sigma/q^(d+1) w'(r/q) with w' from builtin.hpp in long double.
  const Kernel k = builtin_kernel("cubic");
  for (LatticeKind kind : all_lattice_kinds) {
    const Lattice lat(kind);
    for (double q : {0.8, 1.02, 1.7, 3.3}) {
      const GradientOperator op = sph_gradient(k, q, lat);
      const long double scale = static_cast<long double>(lat.particle_volume()) * k.sigma(lat.dim()) /
                                std::pow(static_cast<long double>(q), lat.dim() + 1);
      std::size_t expected_count = 0;
      for (const Offset& o : lat.neighbours(2.0 * q))
        if (shapes::cubic_dwdq(static_cast<long double>(o.r) / q) != 0.0L) ++expected_count;
      EXPECT_EQ(op.offsets.size(), expected_count) << lat.name() << " q = " << q;
      for (std::size_t j = 0; j < op.offsets.size(); ++j) {
        const Vec3& o = op.offsets[j];
        const long double r = std::sqrt(static_cast<long double>(o[0]) * o[0] + static_cast<long double>(o[1]) * o[1] +
                                        static_cast<long double>(o[2]) * o[2]);
        const long double f = -scale * shapes::cubic_dwdq(r / static_cast<long double>(q)) / r;
        for (int a = 0; a < 3; ++a)
          EXPECT_TRUE(
              IsNear(op.weights[j][static_cast<std::size_t>(a)], f * o[static_cast<std::size_t>(a)], 1e-16L, 1e-14L));
      }
    }
  }
}

TEST(SphGradient, WeightsSumToZeroAndAreAntisymmetric) {
  // Eq. 9: sum_j V_j grad_i W_ij = 0 on a symmetric lattice; w(-o) = -w(o).
  for (const auto& name : builtin_kernel_names()) {
    const Kernel k = builtin_kernel(name);
    for (LatticeKind kind : all_lattice_kinds) {
      for (double q : {0.75, 1.02, 1.5, 2.37}) {
        const GradientOperator op = sph_gradient(k, q, Lattice(kind));
        double wmax = 0.0;
        for (const auto& w : op.weights) wmax = std::max({wmax, std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
        const Vec3 s = op.weight_sum();
        for (double c : s) EXPECT_TRUE(IsNear(c, 0.0, 1e-15 * wmax * static_cast<double>(op.weights.size()))) << name;
        for (std::size_t j = 0; j < op.offsets.size(); ++j) {
          std::size_t partner = op.offsets.size();
          for (std::size_t m = 0; m < op.offsets.size(); ++m)
            if (op.offsets[m][0] == -op.offsets[j][0] && op.offsets[m][1] == -op.offsets[j][1] &&
                op.offsets[m][2] == -op.offsets[j][2])
              partner = m;
          ASSERT_LT(partner, op.offsets.size()) << name << ": no partner for an offset";
          for (std::size_t a = 0; a < 3; ++a) EXPECT_EQ(op.weights[partner][a], -op.weights[j][a]);
        }
      }
    }
  }
}

TEST(SphGradient, SharedNeighbourListGivesTheSameOperator) {
  const Kernel k = builtin_kernel("quintic");
  const Lattice lat(LatticeKind::hex);
  const auto big = lat.neighbours(20.0);
  for (double q : {0.9, 1.33, 2.5}) {
    const GradientOperator a = sph_gradient(k, q, lat);
    const GradientOperator b = sph_gradient(k, q, lat, &big);
    ASSERT_EQ(a.offsets.size(), b.offsets.size());
    for (std::size_t j = 0; j < a.offsets.size(); ++j) {
      EXPECT_EQ(a.offsets[j], b.offsets[j]);
      EXPECT_EQ(a.weights[j], b.weights[j]);
    }
  }
}

TEST(SphGradient, FirstMomentOfTheCubicSplineOnTheLine) {
  // At integer q the discrete first moment of the 1D cubic spline is exactly 1 (partition of
  // unity of the B-spline's derivative weights); between integers it is not.
  const Kernel k = builtin_kernel("cubic");
  const Lattice line(LatticeKind::line);
  for (double q : {1.0, 2.0, 3.0, 4.0, 5.0})
    EXPECT_TRUE(IsNear(sph_gradient(k, q, line).first_moment()[0][0], 1.0, 1e-13)) << q;
  for (double q : {1.02, 1.5})
    EXPECT_GT(std::abs(sph_gradient(k, q, line).first_moment()[0][0] - 1.0), 1e-4) << q;  // 7.1e-4 at 1.02
}

TEST(SphGradient, FirstMomentCorrectionGivesTheIdentity) {
  for (const auto& name : builtin_kernel_names()) {
    const Kernel k = builtin_kernel(name);
    for (LatticeKind kind : all_lattice_kinds) {
      for (double q : {0.75, 1.02, 1.5, 2.37}) {
        const GradientOperator raw = sph_gradient(k, q, Lattice(kind));
        const GradientOperator op = first_moment_corrected(raw);
        const Mat3 m = op.first_moment();
        for (int a = 0; a < raw.dim; ++a)
          for (int b = 0; b < raw.dim; ++b)
            EXPECT_TRUE(IsNear(m[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)], a == b ? 1.0 : 0.0, 1e-13))
                << name << " " << Lattice(kind).name() << " q = " << q;
        // The correction keeps Eq. 9 and the offsets.
        for (double c : op.weight_sum()) EXPECT_TRUE(IsNear(c, 0.0, 1e-13));
        EXPECT_EQ(op.offsets, raw.offsets);
        // with_correction dispatches.
        EXPECT_EQ(with_correction(raw, Correction::first_moment).weights, op.weights);
        EXPECT_EQ(with_correction(raw, Correction::none).weights, raw.weights);
      }
    }
  }
}

TEST(SphGradient, Errors) {
  const Kernel k = builtin_kernel("cubic");
  const Lattice sq(LatticeKind::square);
  for (double q : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)sph_gradient(k, q, sq); }), "--q:")) << q;
  // q = 0.5: support radius 1 holds no neighbour (r < 1 strictly).
  const std::string msg = test::cli_message([&] { (void)sph_gradient(k, 0.5, sq); });
  EXPECT_TRUE(test::StartsWith(msg, "--q:"));
  EXPECT_EQ(test::invalid_input_parameter([&] { (void)sph_gradient(k, 0.5, sq); }), "q");
  EXPECT_TRUE(test::Contains(msg, "q > 0.5"));
  // A singular first moment cannot be corrected.
  GradientOperator zero;
  zero.dim = 1;
  zero.offsets = {{1, 0, 0}, {-1, 0, 0}};
  zero.weights = {{0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(test::invalid_input_parameter([&] { (void)first_moment_corrected(zero); }), "correction");
  EXPECT_EQ(parse_correction("none"), Correction::none);
  EXPECT_EQ(parse_correction("first-moment"), Correction::first_moment);
  EXPECT_EQ(to_string(Correction::first_moment), "first-moment");
  EXPECT_TRUE(test::StartsWith(test::cli_message([] { (void)parse_correction("cspm"); }), "--correction:"));
}

// ---- operators applied to sampled plane waves on periodic lattices ----

/// A periodic box of particles: positions and the box lengths (minimum image).
struct PeriodicLattice {
  int dim = 0;
  double volume = 1.0;
  std::vector<Vec3> x;
  Vec3 period{};
};

PeriodicLattice periodic(LatticeKind kind, int n) {
  PeriodicLattice p;
  const double s3 = std::sqrt(3.0) / 2.0;
  switch (kind) {
    case LatticeKind::line:
      p.dim = 1;
      for (int i = 0; i < n; ++i) p.x.push_back({double(i), 0, 0});
      p.period = {double(n), 0, 0};
      break;
    case LatticeKind::square:
      p.dim = 2;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) p.x.push_back({double(i), double(j), 0});
      p.period = {double(n), double(n), 0};
      break;
    case LatticeKind::hex: {
      // n columns, m = n + (n % 2) rows (even, so the shifted rows repeat): periods
      // (n, 0) and (0, m sqrt(3)/2).
      p.dim = 2;
      p.volume = s3;
      const int m = n + n % 2;
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) p.x.push_back({i + 0.5 * j, s3 * j, 0});
      p.period = {double(n), m * s3, 0};
      break;
    }
    case LatticeKind::cubic:
      p.dim = 3;
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) p.x.push_back({double(i), double(j), double(k)});
      p.period = {double(n), double(n), double(n)};
      break;
  }
  return p;
}

/// The results of the four operator forms at particle i for p = exp(i k.x), u = e p.
struct Applied {
  std::array<cplx, 3> grad_plain{}, grad_symmetric{};
  cplx div_plain{}, div_difference{}, div_eq11_literal{};
};

Applied apply_at(const PeriodicLattice& lat, const Kernel& kernel, double h, const Vec3& k, std::size_t i) {
  const double kn = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  const Vec3 e{k[0] / kn, k[1] / kn, k[2] / kn};
  auto field = [&](const Vec3& x) { return std::exp(cplx(0.0, k[0] * x[0] + k[1] * x[1] + k[2] * x[2])); };
  const cplx pi_ = field(lat.x[i]);
  Applied out;
  for (std::size_t j = 0; j < lat.x.size(); ++j) {
    if (j == i) continue;
    // x_i - x_j by the minimum image.
    Vec3 d{};
    for (int a = 0; a < lat.dim; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      double v = lat.x[i][aa] - lat.x[j][aa];
      v -= lat.period[aa] * std::round(v / lat.period[aa]);
      d[aa] = v;
    }
    const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double dw = kernel.derivative(r, h, lat.dim);
    if (dw == 0.0) continue;
    const cplx pj = field(lat.x[j]);
    Vec3 grad{};  // grad_i W_ij = W'(r) (x_i - x_j) / r
    for (std::size_t a = 0; a < 3; ++a) grad[a] = dw * d[a] / r;
    const double e_dot_grad = e[0] * grad[0] + e[1] * grad[1] + e[2] * grad[2];
    for (std::size_t a = 0; a < 3; ++a) {
      out.grad_plain[a] += lat.volume * pj * grad[a];              // Eq. 3 / Eq. 8 form
      out.grad_symmetric[a] += lat.volume * (pi_ + pj) * grad[a];  // Eq. 12 form
    }
    out.div_plain += lat.volume * pj * e_dot_grad;                 // Eq. 8
    out.div_difference += lat.volume * (pj - pi_) * e_dot_grad;    // Eq. 11, sign corrected
    out.div_eq11_literal += lat.volume * (pi_ - pj) * e_dot_grad;  // Eq. 11 as printed
  }
  // Normalise by the field at i: each operator returns (something) * p_i.
  for (auto& g : out.grad_plain) g /= pi_;
  for (auto& g : out.grad_symmetric) g /= pi_;
  out.div_plain /= pi_;
  out.div_difference /= pi_;
  out.div_eq11_literal /= pi_;
  return out;
}

struct PlaneWaveCase {
  LatticeKind kind;
  int n;
  std::vector<std::array<int, 3>> modes;  // k = 2 pi m / period
};

TEST(PlaneWaves, OperatorFormsAgreeAndEqualTheSymbol) {
  const std::vector<PlaneWaveCase> cases = {
      {LatticeKind::line, 24, {{1, 0, 0}, {5, 0, 0}, {11, 0, 0}}},
      {LatticeKind::square, 16, {{1, 0, 0}, {3, 2, 0}, {-5, 7, 0}, {4, 4, 0}}},
      {LatticeKind::hex, 16, {{2, 0, 0}, {3, 2, 0}, {-5, 7, 0}, {1, 9, 0}}},
      {LatticeKind::cubic, 10, {{1, 0, 0}, {2, 1, 3}, {-3, 2, 4}}},
  };
  int checked = 0;
  for (const auto& c : cases) {
    const PeriodicLattice plat = periodic(c.kind, c.n);
    const Lattice lat(c.kind);
    for (const auto& name : builtin_kernel_names()) {
      const Kernel kernel = builtin_kernel(name);
      const double max_q = 0.49 * plat.period[0] / kernel.support_factor();  // support < half the box
      for (double q : {0.9, 1.02, 1.5}) {
        if (q > max_q) continue;
        const GradientOperator op = sph_gradient(kernel, q, lat);
        for (const auto& m : c.modes) {
          Vec3 k{};
          for (std::size_t a = 0; a < 3; ++a)
            if (plat.period[a] > 0) k[a] = 2.0 * pi * m[a] / plat.period[a];
          const double kn = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
          const Vec3 e{k[0] / kn, k[1] / kn, k[2] / kn};
          const double kbar_dir = ModifiedWavenumber(op, e, SymbolForm::directional)(kn);
          const double kbar_ac = ModifiedWavenumber(op, e, SymbolForm::acoustic)(kn);
          for (std::size_t i : {std::size_t{0}, plat.x.size() / 2 + 3}) {
            const Applied r = apply_at(plat, kernel, q, k, i);
            const std::string ctx =
                fmt::format("{} {} q={} m=({},{},{}) particle {}", lat.name(), name, q, m[0], m[1], m[2], i);
            constexpr double tol = 1e-13;
            // Plain vs symmetric gradient, plain vs difference divergence (Eq. 9 makes them equal).
            for (std::size_t a = 0; a < 3; ++a) {
              EXPECT_TRUE(IsNear(r.grad_symmetric[a].real(), r.grad_plain[a].real(), tol)) << ctx;
              EXPECT_TRUE(IsNear(r.grad_symmetric[a].imag(), r.grad_plain[a].imag(), tol)) << ctx;
              // i Ghat: no real part.
              EXPECT_TRUE(IsNear(r.grad_plain[a].real(), 0.0, tol)) << ctx;
            }
            EXPECT_TRUE(IsNear(r.div_difference.real(), r.div_plain.real(), tol)) << ctx;
            EXPECT_TRUE(IsNear(r.div_difference.imag(), r.div_plain.imag(), tol)) << ctx;
            // Eq. 11 as printed flips the sign of the divergence.
            EXPECT_TRUE(IsNear(r.div_eq11_literal.imag(), -r.div_plain.imag(), tol)) << ctx;
            // Against ModifiedWavenumber: e.Ghat (directional) and |Ghat| (acoustic).
            const double ghat_e =
                e[0] * r.grad_plain[0].imag() + e[1] * r.grad_plain[1].imag() + e[2] * r.grad_plain[2].imag();
            const double ghat_norm = std::sqrt(std::norm(r.grad_plain[0].imag()) + std::norm(r.grad_plain[1].imag()) +
                                               std::norm(r.grad_plain[2].imag()));
            EXPECT_TRUE(IsNear(ghat_e, kbar_dir, tol)) << ctx;
            EXPECT_TRUE(IsNear(r.div_plain.imag(), kbar_dir, tol)) << ctx;
            EXPECT_TRUE(IsNear(r.div_plain.real(), 0.0, tol)) << ctx;
            EXPECT_TRUE(IsNear(ghat_norm, kbar_ac, tol)) << ctx;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 300);
}

}  // namespace
}  // namespace sphdrp
