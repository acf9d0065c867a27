#pragma once
// A kernel shape given as a quintic Hermite spline in q = r/h: the shape a kernel file
// (kernels/kernel_file.hpp) describes and `sphdrp design` writes.
//
// On knots 0 = t_0 < t_1 < ... < t_n = kappa the spline carries the value w_i, the slope w'_i
// and the curvature w''_i. On [t_i, t_i+1], with L = t_i+1 - t_i and u = (q - t_i)/L,
//   w(q) = w_i H0(u) + L w'_i H1(u) + L^2 w''_i H2(u) + w_i+1 H5(u) + L w'_i+1 H4(u) + L^2 w''_i+1 H3(u)
// with the quintic Hermite basis
//   H0 = 1 - 10u^3 + 15u^4 - 6u^5,   H1 = u - 6u^3 + 8u^4 - 3u^5,   H2 = (u^2 - 3u^3 + 3u^4 - u^5)/2,
//   H5 = 10u^3 - 15u^4 + 6u^5,       H4 = -4u^3 + 7u^4 - 3u^5,      H3 = (u^3 - 2u^4 + u^5)/2,
// so w is C2 and every number a designed kernel reports follows from the knot data alone.
// (Quintic rather than cubic Hermite: the curvature at the lattice distances is a design
// variable of the q-robust designs, and C2 keeps SPH second derivatives continuous.)
//
// Normalisation (docs/conventions.md): W = sigma_d / h^d w(r/h) with
//   1 / sigma_d = S_d int_0^kappa w(t) t^(d-1) dt,   S_1 = 2, S_2 = 2 pi, S_3 = 4 pi,
// the integral evaluated exactly (polynomial times binomial expansion, term by term).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp {

/// Knot data of a quintic Hermite spline (all vectors the same length, t strictly increasing).
struct HermiteKnots {
  std::vector<double> t;    ///< knots in q = r/h, t.front() = 0, t.back() = kappa
  std::vector<double> w;    ///< w(t_i)
  std::vector<double> dw;   ///< w'(t_i)
  std::vector<double> d2w;  ///< w''(t_i)
};

/// The piecewise quintic polynomial of a knot set (no kernel checks: see SplineKernelShape).
class QuinticHermiteSpline {
 public:
  /// Throws sphdrp::invalid_input ("knots: ...") for fewer than 2 knots, unequal lengths,
  /// non-finite data or knots that do not increase strictly.
  explicit QuinticHermiteSpline(HermiteKnots knots);

  [[nodiscard]] const HermiteKnots& knots() const { return knots_; }
  [[nodiscard]] double last_knot() const { return knots_.t.back(); }
  /// Monomial coefficients a_0..a_5 in u = (q - t_i)/L of each segment i: what eval() sums, for
  /// code that must evaluate the spline the same way (`sphdrp kernels export`).
  [[nodiscard]] const std::vector<std::array<double, 6>>& coefficients() const { return coef_; }
  /// d-th derivative (0, 1, 2) at q; zero outside [t_0, t_n).
  [[nodiscard]] double eval(double q, int derivative) const;
  /// int_0^kappa w(t) t^(d-1) dt, exact up to rounding (d = 1, 2, 3).
  [[nodiscard]] double radial_moment(int dim) const;

  /// The spline is linear in its knot data: d-th derivative at q equals
  ///   sum_k weight[k] * data[k] over (w_i, w'_i, w''_i, w_i+1, w'_i+1, w''_i+1) of the segment i
  /// that holds q. Returns i and the weights (segment -1 outside the knots).
  struct Basis {
    int segment = -1;
    std::array<double, 6> weight{};
  };
  [[nodiscard]] static Basis basis(const std::vector<double>& t, double q, int derivative);

 private:
  HermiteKnots knots_;
  std::vector<std::array<double, 6>> coef_;  ///< monomial coefficients in u per segment
};

/// S_d: 2, 2 pi, 4 pi (the measure of the unit sphere, d = 1 counting both directions).
[[nodiscard]] double sphere_measure(int dim);

/// Descriptive data a designed kernel carries besides its spline.
struct SplineKernelInfo {
  std::string name;
  std::string source;
  std::vector<int> valid_dims;  ///< subset of {1, 2, 3}
  std::optional<double> design_q;
  std::optional<std::string> design_lattice;
  std::optional<std::string> design_integrator = std::nullopt;  ///< fully discrete designs: leapfrog | rk4
  std::optional<double> design_cfl = std::nullopt;              ///< fully discrete designs: C = c0 dt/dx
};

/// A kernel shape given by a quintic Hermite spline in q; implements KernelShape.
/// Validation (sphdrp::invalid_input with the key first): first knot 0, w'(0) = 0 (zero slope at
/// the origin), w = w' = w'' = 0 at the last knot (smooth decay to zero at the support radius
/// kappa = last knot), finite data, valid dims in 1..3, and a positive integral in every valid
/// dimension. sigma_d = 1 / (S_d int w t^(d-1) dt) is computed exactly from the spline.
class SplineKernelShape final : public KernelShape {
 public:
  SplineKernelShape(SplineKernelInfo info, HermiteKnots knots);

  std::string name() const override { return info_.name; }
  double support_factor() const override { return spline_.last_knot(); }
  bool supports_dim(int dim) const override;
  double w(double q, int dim) const override;
  double dwdq(double q, int dim) const override;
  double d2wdq2(double q, int) const override { return spline_.eval(q, 2); }
  double sigma(int dim) const override;
  std::string sigma_text(int dim) const override;
  std::string source() const override { return info_.source; }
  std::optional<double> design_q() const override { return info_.design_q; }
  std::optional<std::string> design_lattice() const override { return info_.design_lattice; }
  std::optional<std::string> design_integrator() const override { return info_.design_integrator; }
  std::optional<double> design_cfl() const override { return info_.design_cfl; }

  [[nodiscard]] const QuinticHermiteSpline& spline() const { return spline_; }
  [[nodiscard]] const SplineKernelInfo& info() const { return info_; }
  /// w''(q), for tests and smoothness checks.
  [[nodiscard]] double d2wdq2(double q) const { return spline_.eval(q, 2); }

 private:
  SplineKernelInfo info_;
  QuinticHermiteSpline spline_;
  std::array<double, 3> sigma_{0.0, 0.0, 0.0};
};

/// A Kernel over a SplineKernelShape.
[[nodiscard]] Kernel make_spline_kernel(SplineKernelInfo info, HermiteKnots knots);

}  // namespace sphdrp
