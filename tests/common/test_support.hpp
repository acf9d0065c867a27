#pragma once
// Shared helpers for the core test suite (header only; each test target adds tests/ to its
// include path).
//
//  - IsNear(actual, expected, abs_tol, rel_tol): an EXPECT_NEAR-style predicate, used as
//    EXPECT_TRUE(IsNear(...)) << context, whose failure message shows both values, the
//    difference, the allowed difference and how many times it was exceeded.
//  - GaussLegendre<T>: n-point Gauss-Legendre nodes and weights on [-1, 1], computed by
//    Newton's method on the three-term recurrence (Golub & Welsch's alternative; see Press et
//    al., Numerical Recipes, 3rd ed., section 4.6). An n-point rule integrates polynomials of
//    degree <= 2n - 1 exactly, so a piecewise-polynomial kernel integrated piece by piece has
//    only round-off error.
//  - integrate_pieces(f, breakpoints, rule): the sum of the rule over each piece.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sphdrp/common/errors.hpp"

namespace sphdrp::test {

/// The unit vector along x (the paper's direction theta = 0).
inline constexpr std::array<double, 3> unit_x{1.0, 0.0, 0.0};

/// The largest |x| of a field (0 for an empty one).
inline double max_abs(const std::vector<double>& field) {
  double m = 0.0;
  for (double x : field) m = std::max(m, std::abs(x));
  return m;
}

/// |actual - expected| <= abs_tol + rel_tol |expected|, with a readable failure message.
inline ::testing::AssertionResult IsNear(long double actual, long double expected, long double abs_tol,
                                         long double rel_tol = 0.0L) {
  const long double diff = std::fabs(actual - expected);
  const long double allowed = abs_tol + rel_tol * std::fabs(expected);
  if (diff <= allowed) return ::testing::AssertionSuccess();
  // NaN compares false above and lands here too.
  return ::testing::AssertionFailure() << fmt::format(
             "actual {:.17g}, expected {:.17g}: |difference| {:.3e} > allowed {:.3e} ({:.3g} x) "
             "[abs_tol {:.1e}, rel_tol {:.1e}]",
             static_cast<double>(actual), static_cast<double>(expected), static_cast<double>(diff),
             static_cast<double>(allowed), static_cast<double>(diff / allowed), static_cast<double>(abs_tol),
             static_cast<double>(rel_tol));
}

/// Whether `text` starts with `prefix` (error messages start with the option or key name).
inline ::testing::AssertionResult StartsWith(const std::string& text, const std::string& prefix) {
  if (text.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not start with '" << prefix << "'";
}

/// Whether `text` contains `part`.
inline ::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

/// The message of the std::invalid_argument thrown by f, or a failure if f throws nothing
/// or something else.
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (...) {
    return "<threw something other than std::invalid_argument>";
  }
  return "<did not throw>";
}

/// The one line the command line prints for what f throws: an invalid_input rendered with its
/// parameter spelled as an option ("--dx: 0 must be finite and > 0"), any other
/// std::invalid_argument's what().
template <class F>
std::string cli_message(F&& f) {
  try {
    f();
  } catch (const sphdrp::invalid_input& e) {
    return e.render(sphdrp::Spelling::cli);
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (...) {
    return "<threw something other than std::invalid_argument>";
  }
  return "<did not throw>";
}

/// The parameter named by the sphdrp::invalid_input thrown by f, or a marker if f throws
/// nothing or something else.
template <class F>
std::string invalid_input_parameter(F&& f) {
  try {
    f();
  } catch (const sphdrp::invalid_input& e) {
    return e.parameter();
  } catch (...) {
    return "<threw something other than sphdrp::invalid_input>";
  }
  return "<did not throw>";
}

/// n-point Gauss-Legendre rule on [-1, 1].
template <class T>
struct GaussLegendre {
  std::vector<T> x, w;
  explicit GaussLegendre(int n) : x(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n)) {
    if (n < 1) throw std::invalid_argument("GaussLegendre: n must be >= 1");
    const T pi = std::numbers::pi_v<T>;
    for (int i = 0; i < (n + 1) / 2; ++i) {
      // Initial guess (Tricomi), then Newton on P_n.
      T z = std::cos(pi * (T(i) + T(0.75)) / (T(n) + T(0.5)));
      T dp = T(1);
      for (int it = 0; it < 100; ++it) {
        T p0 = T(1), p1 = z;  // P_0, P_1
        for (int k = 2; k <= n; ++k) {
          const T p2 = ((T(2 * k - 1)) * z * p1 - T(k - 1) * p0) / T(k);
          p0 = p1;
          p1 = p2;
        }
        // P_n'(z) = n (z P_n - P_{n-1}) / (z^2 - 1)
        dp = T(n) * (z * p1 - p0) / (z * z - T(1));
        const T dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) <= std::numeric_limits<T>::epsilon() * T(2)) {
          // One more evaluation of the derivative at the converged node.
          T q0 = T(1), q1 = z;
          for (int k = 2; k <= n; ++k) {
            const T q2 = ((T(2 * k - 1)) * z * q1 - T(k - 1) * q0) / T(k);
            q0 = q1;
            q1 = q2;
          }
          dp = T(n) * (z * q1 - q0) / (z * z - T(1));
          break;
        }
      }
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(n - 1 - i);
      x[a] = -z;
      x[b] = z;
      w[a] = w[b] = T(2) / ((T(1) - z * z) * dp * dp);
    }
  }
  /// Integral of f over [a, b].
  template <class F>
  T integrate(F&& f, T a, T b) const {
    const T c = (a + b) / T(2), h = (b - a) / T(2);
    T s = T(0);
    for (std::size_t i = 0; i < x.size(); ++i) s += w[i] * f(c + h * x[i]);
    return s * h;
  }
};

/// Sum of the rule over [b_0, b_1], [b_1, b_2], ...
template <class T, class F>
T integrate_pieces(F&& f, const std::vector<T>& breakpoints, const GaussLegendre<T>& rule) {
  T s = T(0);
  for (std::size_t i = 0; i + 1 < breakpoints.size(); ++i) s += rule.integrate(f, breakpoints[i], breakpoints[i + 1]);
  return s;
}

/// Surface area of the unit sphere in d dimensions: 2, 2 pi, 4 pi.
template <class T = double>
T unit_sphere_area(int d) {
  const T pi = std::numbers::pi_v<T>;
  return d == 1 ? T(2) : d == 2 ? T(2) * pi : T(4) * pi;
}

}  // namespace sphdrp::test
