// Tests of sphdrp/kernels/kernel.hpp and builtin.hpp: moment identities of every built-in
// kernel in every dimension, normalisation constants against an independent quadrature and
// against docs/references.md, derivatives against finite differences, long-double shapes, the
// registry.
//
// Radial integrals: for a radial function f(|x|) in d dimensions,
//   int_{R^d} f dV = S_d int_0^inf r^(d-1) f(r) dr,   S_1 = 2, S_2 = 2 pi, S_3 = 4 pi.
// Every built-in shape is a polynomial on each interval [n, n+1] of q (n integer), or the
// Gaussian, which is entire; a 32-point Gauss-Legendre rule on each such interval is exact
// for the polynomials (degree <= 63) and accurate to round-off for exp(-q^2).

#include "sphdrp/kernels/kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/kernels/builtin.hpp"

namespace sphdrp {
namespace {

using test::GaussLegendre;
using test::integrate_pieces;
using test::IsNear;
using test::unit_sphere_area;
using LD = long double;

// ---- independent reference data (docs/references.md, written out here, not read from the code) ----

/// sigma_d from docs/references.md; NaN for the Gaussian (renormalised over its truncated support;
/// checked against the quadrature and the untruncated constants instead).
double reference_sigma(const std::string& name, int d) {
  const std::map<std::string, std::array<double, 3>> table = {
      {"cubic", {2.0 / 3.0, 10.0 / (7.0 * pi), 1.0 / pi}},
      {"cubic_eq4", {1.0, 15.0 / (7.0 * pi), 3.0 / (2.0 * pi)}},  // Liu & Liu constants, paper Eq. 4
      {"quintic", {1.0 / 120.0, 7.0 / (478.0 * pi), 1.0 / (120.0 * pi)}},
      {"wendland_c2", {5.0 / 8.0, 7.0 / (4.0 * pi), 21.0 / (16.0 * pi)}},
      {"wendland_c4", {3.0 / 4.0, 9.0 / (4.0 * pi), 495.0 / (256.0 * pi)}},
      {"wendland_c6", {55.0 / 64.0, 39.0 / (14.0 * pi), 1365.0 / (512.0 * pi)}},
  };
  const auto it = table.find(name);
  return it == table.end() ? std::numeric_limits<double>::quiet_NaN() : it->second[static_cast<std::size_t>(d - 1)];
}

/// w(0) of each shape, by hand: cubic 1; quintic 3^5 - 6 2^5 + 15 = 66; Wendland 1; Gaussian 1.
double reference_w0(const std::string& name) { return name == "quintic" ? 66.0 : 1.0; }

/// Expected integral of W: 1, except the paper's literal Eq. 4 (Liu & Liu constants on
/// Monaghan's shape), which is 1.5 in every dimension (docs/references.md).
double expected_integral(const std::string& name) { return name == "cubic_eq4" ? 1.5 : 1.0; }

/// lim_{q -> kappa^-} w(q): zero for the splines and Wendland kernels, e^-9 for the Gaussian
/// truncated at q = 3.
double w_at_support_edge(const std::string& name) { return name == "gaussian" ? std::exp(-9.0) : 0.0; }

/// The shape in long double through the templates of builtin.hpp.
LD shape_w_ld(const std::string& name, LD q, int d) {
  if (name == "cubic" || name == "cubic_eq4") return shapes::cubic_w(q);
  if (name == "quintic") return shapes::quintic_w(q);
  if (name == "wendland_c2") return shapes::wendland_w(2, d == 1, q);
  if (name == "wendland_c4") return shapes::wendland_w(4, d == 1, q);
  if (name == "wendland_c6") return shapes::wendland_w(6, d == 1, q);
  if (name == "gaussian") return shapes::gaussian_w(q);
  throw std::invalid_argument("test: no long-double shape for " + name);
}
LD shape_dwdq_ld(const std::string& name, LD q, int d) {
  if (name == "cubic" || name == "cubic_eq4") return shapes::cubic_dwdq(q);
  if (name == "quintic") return shapes::quintic_dwdq(q);
  if (name == "wendland_c2") return shapes::wendland_dwdq(2, d == 1, q);
  if (name == "wendland_c4") return shapes::wendland_dwdq(4, d == 1, q);
  if (name == "wendland_c6") return shapes::wendland_dwdq(6, d == 1, q);
  if (name == "gaussian") return shapes::gaussian_dwdq(q);
  throw std::invalid_argument("test: no long-double shape for " + name);
}

/// Breakpoints 0, h, 2h, ..., kappa h (every shape is smooth between integer q).
template <class T>
std::vector<T> breakpoints(double kappa, T h) {
  std::vector<T> b;
  for (int n = 0; n <= static_cast<int>(std::lround(kappa)); ++n) b.push_back(T(n) * h);
  return b;
}

const GaussLegendre<double>& rule_d() {
  static const GaussLegendre<double> r(32);
  return r;
}
const GaussLegendre<LD>& rule_ld() {
  static const GaussLegendre<LD> r(32);
  return r;
}

// ---- the quadrature itself must be right before it judges anything ----

TEST(GaussLegendreRule, IntegratesMonomialsExactlyUpToDegree2nMinus1) {
  const GaussLegendre<LD> g(8);
  for (int k = 0; k <= 15; ++k) {
    const LD exact = (k % 2 == 1) ? 0.0L : 2.0L / (k + 1);
    const LD got = g.integrate([k](LD x) { return std::pow(x, k); }, -1.0L, 1.0L);
    EXPECT_TRUE(IsNear(got, exact, 1e-17L)) << "x^" << k;
  }
  // Degree 16 is not exact for n = 8: the rule must be a real 8-point rule.
  const LD got16 = g.integrate([](LD x) { return std::pow(x, 16); }, -1.0L, 1.0L);
  EXPECT_GT(std::fabs(got16 - 2.0L / 17.0L), 1e-6L);
  // A transcendental check: int_0^pi sin = 2.
  EXPECT_TRUE(
      IsNear(rule_ld().integrate([](LD x) { return std::sin(x); }, 0.0L, std::numbers::pi_v<LD>), 2.0L, 1e-17L));
}

// ---- typed / parameterised suite over every built-in kernel and dimension ----

class KernelProperties : public ::testing::TestWithParam<std::tuple<std::string, int>> {
 protected:
  std::string name() const { return std::get<0>(GetParam()); }
  int dim() const { return std::get<1>(GetParam()); }
  Kernel kernel() const { return builtin_kernel(name()); }
};

std::string case_name(const ::testing::TestParamInfo<std::tuple<std::string, int>>& info) {
  return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param)) + "d";
}

INSTANTIATE_TEST_SUITE_P(AllBuiltins, KernelProperties,
                         ::testing::Combine(::testing::ValuesIn(builtin_kernel_names()), ::testing::Values(1, 2, 3)),
                         case_name);

TEST_P(KernelProperties, IntegralOfWIsOne) {
  const Kernel k = kernel();
  const int d = dim();
  for (double h : {1.0, 0.37, 2.5}) {
    const double integral =
        unit_sphere_area(d) * integrate_pieces([&](double r) { return std::pow(r, d - 1) * k.value(r, h, d); },
                                               breakpoints(k.support_factor(), h), rule_d());
    EXPECT_TRUE(IsNear(integral, expected_integral(name()), 1e-13)) << name() << " " << d << "D, h = " << h;
  }
}

TEST_P(KernelProperties, IntegralOfGradWIsZero) {
  // int grad W dV with grad W = W'(r) x/r, evaluated component by component by quadrature in r
  // and the angles. For a radial kernel this vanishes by symmetry whatever W' is (and largely by
  // the symmetry of the nodes too), so it only guards the vector assembly; the half-space test
  // below is the one that ties W' to W.
  const Kernel k = kernel();
  const int d = dim();
  const double h = 0.37;
  const auto rb = breakpoints(k.support_factor(), h);
  const GaussLegendre<double>& g = rule_d();
  std::array<double, 3> total{};
  if (d == 1) {
    // x in [-R, R]: grad W = W'(|x|) sign(x), pieces -kappa h, ..., -h, 0, h, ..., kappa h.
    std::vector<double> xb;
    for (auto it = rb.rbegin(); it != rb.rend(); ++it) xb.push_back(-*it);
    xb.insert(xb.end(), rb.begin() + 1, rb.end());
    total[0] =
        integrate_pieces([&](double x) { return (x < 0 ? -1.0 : 1.0) * k.derivative(std::abs(x), h, 1); }, xb, g);
  } else {
    for (int a = 0; a < d; ++a) {
      auto angular = [&](double r) {
        const double dw = k.derivative(r, h, d);
        if (d == 2) {
          return dw * r * g.integrate([&](double t) { return a == 0 ? std::cos(t) : std::sin(t); }, 0.0, 2.0 * pi);
        }
        // 3D: x/r = (sin p cos t, sin p sin t, cos p), dV = r^2 sin p dp dt dr.
        return dw * r * r *
               g.integrate(
                   [&](double p) {
                     return g.integrate(
                         [&](double t) {
                           const double u[3] = {std::sin(p) * std::cos(t), std::sin(p) * std::sin(t), std::cos(p)};
                           return u[a] * std::sin(p);
                         },
                         0.0, 2.0 * pi);
                   },
                   0.0, pi);
      };
      total[static_cast<std::size_t>(a)] = integrate_pieces(angular, rb, g);
    }
  }
  // Scale: int |grad W| dV ~ 1/h.
  for (int a = 0; a < d; ++a)
    EXPECT_TRUE(IsNear(total[static_cast<std::size_t>(a)], 0.0, 1e-13 / h)) << "component " << a;
}

TEST_P(KernelProperties, HalfSpaceIntegralOfGradWIsMinusMidplaneIntegralOfW) {
  // Divergence theorem on the half space x_1 > 0 (W vanishes on the far boundary):
  //   int_{x1>0} dW/dx1 dV = - int_{x1=0} W dA.
  // Radially the left side is c_d int_0^R r^(d-1) W'(r) dr with c_d = int_{half sphere} x1/r
  // = 1, 2, pi; the right side is W(0) (1D), 2 int_0^R W dr (2D), 2 pi int_0^R r W dr (3D).
  // This ties dW/dr to W: a wrong derivative formula fails it.
  const Kernel k = kernel();
  const int d = dim();
  for (double h : {1.0, 0.37, 2.5}) {
    const auto rb = breakpoints(k.support_factor(), h);
    const double c = d == 1 ? 1.0 : d == 2 ? 2.0 : pi;
    const double lhs =
        c * integrate_pieces([&](double r) { return std::pow(r, d - 1) * k.derivative(r, h, d); }, rb, rule_d());
    double plane = 0.0;
    if (d == 1)
      plane = k.value(0.0, h, 1);
    else if (d == 2)
      plane = 2.0 * integrate_pieces([&](double r) { return k.value(r, h, 2); }, rb, rule_d());
    else
      plane = 2.0 * pi * integrate_pieces([&](double r) { return r * k.value(r, h, 3); }, rb, rule_d());
    // For the truncated Gaussian the far boundary is the sphere r = R where W(R^-) != 0:
    // the flux through the curved half sphere, W(R^-) int n_1 dS = c_d R^(d-1) W(R^-), adds to
    // the right side.
    const double R = k.support_radius(h);
    const double edge = k.sigma(d) / std::pow(h, d) * w_at_support_edge(name());
    const double expected = -plane + c * std::pow(R, d - 1) * edge;
    EXPECT_TRUE(IsNear(lhs, expected, 1e-13 / std::pow(h, d), 1e-13)) << "h = " << h;
  }
}

TEST_P(KernelProperties, FirstMomentIsMinusIdentityUpToTheBoundaryTerm) {
  // int (x - x_j) (x) grad W dV = I (S_d/d) int_0^R r^d W'(r) dr (angular average of
  // u (x) u is I/d). Integrating by parts, (S_d/d) int_0^R r^d W' dr
  //   = (S_d/d) R^d W(R^-) - int W dV = (S_d/d) R^d W(R^-) - 1.
  // We assert the exact value INCLUDING the boundary term (S_d/d) R^d W(R^-): zero for the
  // compact polynomial kernels, and for the Gaussian truncated at 3h, (S_d/d) 3^d sigma_d e^-9
  // = 4.2e-4 (1D), 1.1e-3 (2D), 2.5e-3 (3D), far above the tolerance, so omitting it fails.
  // cubic_eq4 integrates to 1.5, so its moment is -1.5.
  const Kernel k = kernel();
  const int d = dim();
  for (double h : {1.0, 0.37, 2.5}) {
    const auto rb = breakpoints(k.support_factor(), h);
    const double moment =
        unit_sphere_area(d) / d *
        integrate_pieces([&](double r) { return std::pow(r, d) * k.derivative(r, h, d); }, rb, rule_d());
    const double R = k.support_radius(h);
    const double boundary =
        unit_sphere_area(d) / d * std::pow(R, d) * k.sigma(d) / std::pow(h, d) * w_at_support_edge(name());
    EXPECT_TRUE(IsNear(moment, -expected_integral(name()) + boundary, 1e-13)) << "h = " << h;
    if (name() == "gaussian") {
      EXPECT_GT(boundary, 4e-4) << "the boundary term is not negligible";
    }
  }
}

TEST_P(KernelProperties, ValueAtOriginIsSigmaOverHToTheD) {
  const Kernel k = kernel();
  const int d = dim();
  const double sref = name() == "gaussian" ? k.sigma(d) : reference_sigma(name(), d);
  for (double h : {1.0, 0.37, 2.5}) {
    const double expected = sref / std::pow(h, d) * reference_w0(name());
    EXPECT_TRUE(IsNear(k.value(0.0, h, d), expected, 0.0, 1e-15)) << "h = " << h;
  }
  EXPECT_EQ(k.w(0.0, d), reference_w0(name()));
  EXPECT_EQ(k.dwdq(0.0, d), 0.0) << "the shape must be smooth (flat) at the origin";
}

TEST_P(KernelProperties, SigmaMatchesIndependentQuadratureAndReferences) {
  const Kernel k = kernel();
  const int d = dim();
  // Independent: 1 / (S_d int_0^kappa q^(d-1) w(q) dq), with w from the long-double templates.
  const LD shape_integral =
      unit_sphere_area<LD>(d) * integrate_pieces([&](LD q) { return std::pow(q, d - 1) * shape_w_ld(name(), q, d); },
                                                 breakpoints<LD>(k.support_factor(), 1.0L), rule_ld());
  const LD sigma_quad = static_cast<LD>(expected_integral(name())) / shape_integral;
  EXPECT_TRUE(IsNear(k.sigma(d), sigma_quad, 0.0L, 1e-14L)) << "quadrature";
  if (name() != "gaussian") {
    EXPECT_TRUE(IsNear(k.sigma(d), reference_sigma(name(), d), 0.0, 1e-15)) << "docs/references.md";
  } else {
    // Renormalisation over q < 3 raises sigma above the untruncated 1/sqrt(pi), 1/pi,
    // pi^-1.5 by about 0.002 %, 0.012 %, 0.044 % (docs/references.md).
    const double untruncated[] = {1.0 / std::sqrt(pi), 1.0 / pi, std::pow(pi, -1.5)};
    const double excess[] = {2.2e-5, 1.2e-4, 4.4e-4};
    EXPECT_TRUE(IsNear(k.sigma(d) / untruncated[d - 1] - 1.0, excess[d - 1], 0.1 * excess[d - 1]));
  }
  // The quintic's widely copied 3D constant 3/(359 pi) is 0.28 % off (docs/references.md): ours is not it.
  if (name() == "quintic" && d == 3) {
    EXPECT_GT(std::abs(k.sigma(3) / (3.0 / (359.0 * pi)) - 1.0), 2e-3);
  }
}

TEST_P(KernelProperties, CompactSupport) {
  const Kernel k = kernel();
  const int d = dim();
  for (double h : {1.0, 0.37, 2.5}) {
    const double R = k.support_radius(h);
    EXPECT_EQ(R, k.support_factor() * h);
    for (double r : {R, R * (1.0 + 1e-12), 1.5 * R, 10.0 * R, 1e300}) {
      EXPECT_EQ(k.value(r, h, d), 0.0) << "r = " << r << ", h = " << h;
      EXPECT_EQ(k.derivative(r, h, d), 0.0) << "r = " << r << ", h = " << h;
      EXPECT_EQ(k.value(-r, h, d), 0.0);
    }
    // Just inside the support W is still positive and W' negative.
    EXPECT_GT(k.value(R * (1.0 - 1e-6), h, d), 0.0);
    EXPECT_LT(k.derivative(R * (1.0 - 1e-6), h, d), 0.0);
    // Radial: W(-r) = W(r).
    EXPECT_EQ(k.value(-0.3 * R, h, d), k.value(0.3 * R, h, d));
  }
  const double kappa = k.support_factor();
  EXPECT_EQ(kappa, (name() == "quintic" || name() == "gaussian") ? 3.0 : 2.0);
}

TEST_P(KernelProperties, DerivativeMatchesCentralFiniteDifference) {
  // Fourth-order central difference of w (double) against dwdq (double), at 600 q in (0, kappa)
  // at least 5 delta away from the integer breakpoints. Truncation delta^4 |w^(5)|/30 and
  // round-off eps |w| / delta are both below 1e-10 |w(0)| for delta = 1e-3.
  const Kernel k = kernel();
  const int d = dim();
  const double kappa = k.support_factor();
  const double delta = 1e-3;
  const double scale = std::max(1.0, std::abs(k.dwdq(0.3, d))) * reference_w0(name());
  int checked = 0;
  for (int i = 1; i < 600; ++i) {
    const double q = kappa * i / 600.0;
    if (std::abs(q - std::round(q)) < 5 * delta) continue;
    const double fd =
        (-k.w(q + 2 * delta, d) + 8 * k.w(q + delta, d) - 8 * k.w(q - delta, d) + k.w(q - 2 * delta, d)) / (12 * delta);
    EXPECT_TRUE(IsNear(k.dwdq(q, d), fd, 1e-9 * scale)) << "q = " << q;
    // And the dimensional derivative is the chain rule of the value: dW/dr = sigma/h^(d+1) w'.
    const double h = 0.37;
    // (q h)/h differs from q by an ulp, hence the relative 1e-12.
    EXPECT_TRUE(IsNear(k.derivative(q * h, h, d), k.sigma(d) / std::pow(h, d + 1) * k.dwdq(q, d), 1e-15, 1e-12));
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST_P(KernelProperties, SecondDerivativeMatchesCentralFiniteDifference) {
  // The Hessian of the moving-particle analysis (sphdrp/wcsph) needs w''. Fourth-order central
  // difference of dwdq against d2wdq2 away from the integer breakpoints (where the third
  // derivative jumps), one derivative up from the first-derivative test; and the chain rule.
  const Kernel k = kernel();
  const int d = dim();
  const double kappa = k.support_factor();
  const double delta = 1e-3;
  const double scale = std::max(1.0, std::abs(k.d2wdq2(0.3, d))) * reference_w0(name());
  int checked = 0;
  for (int i = 1; i < 600; ++i) {
    const double q = kappa * i / 600.0;
    if (std::abs(q - std::round(q)) < 5 * delta) continue;
    const double fd =
        (-k.dwdq(q + 2 * delta, d) + 8 * k.dwdq(q + delta, d) - 8 * k.dwdq(q - delta, d) + k.dwdq(q - 2 * delta, d)) /
        (12 * delta);
    EXPECT_TRUE(IsNear(k.d2wdq2(q, d), fd, 1e-8 * scale)) << "q = " << q;
    const double h = 0.37;
    EXPECT_TRUE(
        IsNear(k.second_derivative(q * h, h, d), k.sigma(d) / std::pow(h, d + 2) * k.d2wdq2(q, d), 1e-15, 1e-12));
    ++checked;
  }
  EXPECT_GT(checked, 500);
  EXPECT_EQ(k.d2wdq2(kappa * 1.01, d), 0.0);
}

TEST_P(KernelProperties, LongDoubleShapesAgreeWithDouble) {
  const Kernel k = kernel();
  const int d = dim();
  const double kappa = k.support_factor();
  const double scale = reference_w0(name());
  for (int i = 0; i <= 997; ++i) {
    const double q = kappa * 1.001 * i / 997.0;
    const LD wl = shape_w_ld(name(), static_cast<LD>(q), d);
    const LD dl = shape_dwdq_ld(name(), static_cast<LD>(q), d);
    // Round-off of the double evaluation: a few eps times the largest term (<= 243 for the quintic).
    EXPECT_TRUE(IsNear(k.w(q, d), wl, 1e-14L * scale)) << "w, q = " << q;
    EXPECT_TRUE(IsNear(k.dwdq(q, d), dl, 1e-14L * scale * 5)) << "dwdq, q = " << q;
  }
}

TEST_P(KernelProperties, RejectsBadArguments) {
  const Kernel k = kernel();
  const int d = dim();
  for (double h : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)k.value(0.5, h, d); }), "h:"));
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)k.derivative(0.5, h, d); }), "h:"));
  }
  for (int bad : {0, 4, -1}) EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)k.sigma(bad); }), "--dim:"));
}

// ---- shape spot values against independent closed forms ----

TEST(KernelShapes, CubicEqualsLiuLiuFormTimesThreeHalves) {
  // docs/references.md: Liu & Liu's 2/3 - q^2 + q^3/2, (2-q)^3/6 with sigma 1, 15/(7 pi), 3/(2 pi)
  // is the same function as Monaghan's form with 2/3, 10/(7 pi), 1/pi.
  const Kernel k = builtin_kernel("cubic");
  for (int i = 0; i <= 400; ++i) {
    const double q = 2.2 * i / 400.0;
    const double liu = q < 1 ? 2.0 / 3.0 - q * q + q * q * q / 2.0 : q < 2 ? std::pow(2.0 - q, 3) / 6.0 : 0.0;
    EXPECT_TRUE(IsNear(k.w(q, 2), 1.5 * liu, 1e-15)) << "q = " << q;
    const double liu_sigma[] = {1.0, 15.0 / (7.0 * pi), 3.0 / (2.0 * pi)};
    for (int d = 1; d <= 3; ++d)
      EXPECT_TRUE(IsNear(k.value(q, 1.0, d), liu_sigma[d - 1] * liu, 1e-15)) << "q = " << q << ", " << d << "D";
  }
}

TEST(KernelShapes, SpotValuesAgainstHandFormulas) {
  const double q = 0.7;
  // Quintic: (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5 at q = 0.7 and 1.6 (one term dropped) and 2.5.
  EXPECT_TRUE(IsNear(builtin_kernel("quintic").w(q, 2), std::pow(2.3, 5) - 6 * std::pow(1.3, 5) + 15 * std::pow(0.3, 5),
                     1e-12));
  EXPECT_TRUE(IsNear(builtin_kernel("quintic").w(1.6, 2), std::pow(1.4, 5) - 6 * std::pow(0.4, 5), 1e-12));
  EXPECT_TRUE(IsNear(builtin_kernel("quintic").w(2.5, 2), std::pow(0.5, 5), 1e-15));
  // Wendland: 2D/3D and 1D forms differ.
  const double t = 1 - q / 2;
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c2").w(q, 2), std::pow(t, 4) * (2 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c2").w(q, 3), std::pow(t, 4) * (2 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c2").w(q, 1), std::pow(t, 3) * (1.5 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c4").w(q, 2), std::pow(t, 6) * (35.0 / 12 * q * q + 3 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c4").w(q, 1), std::pow(t, 5) * (2 * q * q + 2.5 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c6").w(q, 3),
                     std::pow(t, 8) * (4 * q * q * q + 25.0 / 4 * q * q + 4 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("wendland_c6").w(q, 1),
                     std::pow(t, 7) * (21.0 / 8 * q * q * q + 19.0 / 4 * q * q + 3.5 * q + 1), 1e-15));
  EXPECT_TRUE(IsNear(builtin_kernel("gaussian").w(q, 2), std::exp(-q * q), 1e-16));
  EXPECT_TRUE(IsNear(builtin_kernel("gaussian").dwdq(q, 2), -2 * q * std::exp(-q * q), 1e-16));
}

// ---- value semantics and the registry ----

TEST(KernelValue, TwoKernelsWithDifferentHCoexist) {
  // h is an argument, never state: interleaved evaluations at h = 1 and h = 2 obey the
  // scaling W(r, h) = W(r/h, 1) / h^d and do not disturb each other.
  const Kernel a = builtin_kernel("cubic");
  const Kernel b = builtin_kernel("cubic");
  const Kernel c = a;  // a copy shares the immutable shape
  const double a1 = a.value(0.8, 1.0, 2);
  const double b2 = b.value(0.8, 2.0, 2);
  const double a1_again = a.value(0.8, 1.0, 2);
  const double c2 = c.value(0.8, 2.0, 2);
  EXPECT_EQ(a1, a1_again);
  EXPECT_EQ(b2, c2);
  EXPECT_TRUE(IsNear(b2, a.value(0.4, 1.0, 2) / 4.0, 0.0, 1e-15));
  EXPECT_NE(a1, b2);
  // Different kernels side by side.
  const Kernel q = builtin_kernel("quintic");
  const double qv = q.value(0.8, 1.0, 2);
  EXPECT_EQ(a.value(0.8, 1.0, 2), a1);
  EXPECT_EQ(q.value(0.8, 1.0, 2), qv);
  EXPECT_EQ(a.support_radius(1.0), 2.0);
  EXPECT_EQ(q.support_radius(1.0), 3.0);
}

TEST(KernelRegistry, NamesAreTheDocumentedOnes) {
  const std::vector<std::string> expected = {"cubic",       "quintic",  "wendland_c2", "wendland_c4",
                                             "wendland_c6", "gaussian", "cubic_eq4"};
  EXPECT_EQ(builtin_kernel_names(), expected);
  for (const auto& n : builtin_kernel_names()) {
    const Kernel k = builtin_kernel(n);
    EXPECT_EQ(k.name(), n);
    EXPECT_FALSE(k.source().empty());
    for (int d = 1; d <= 3; ++d) {
      EXPECT_TRUE(k.supports_dim(d));
      EXPECT_FALSE(k.sigma_text(d).empty());
    }
    EXPECT_FALSE(k.design_q().has_value());
    EXPECT_EQ(resolve_kernel(n).name(), n);
  }
}

TEST(KernelRegistry, UnknownNameThrowsWithTheValidList) {
  for (const char* bad : {"cubik", "", "Cubic", "wendland_c8"}) {
    const std::string msg = test::cli_message([&] { (void)builtin_kernel(bad); });
    EXPECT_TRUE(test::StartsWith(msg, "--kernel:")) << bad;
    EXPECT_EQ(test::invalid_input_parameter([&] { (void)builtin_kernel(bad); }), "kernel") << bad;
    for (const auto& n : builtin_kernel_names()) EXPECT_TRUE(test::Contains(msg, n)) << bad;
    EXPECT_EQ(test::cli_message([&] { (void)resolve_kernel(bad); }), msg);
  }
  EXPECT_THROW((void)Kernel(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace sphdrp
