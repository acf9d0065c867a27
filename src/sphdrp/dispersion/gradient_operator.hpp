#pragma once
// A discrete gradient operator on a uniform lattice, as weights on neighbour offsets (dx = 1):
//   (grad f)_i dx = sum_j w_j f(x_i + o_j dx)            (plain form, Eq. 3 / Eq. 8)
// For SPH, w_j = V_j grad_i W_ij = V_j (-o_j / r_j) dW/dr(r_j, h = q)  (dx = 1).
// For a plane wave f = exp(i k.x) the operator returns i Ghat(k) f with (Eq. 20)
//   Ghat(k) dx = sum_j w_j sin(k dx . o_j),
// the cosine part cancelling because the weights are antisymmetric (w(-o) = -w(o)).
// On such a lattice sum_j w_j = 0 (Eq. 9), so the difference form sum_j w_j (f_j - f_i)
// (Eq. 11, sign corrected) and the symmetric form sum_j w_j (f_i + f_j) (Eq. 12) have the
// same symbol as the plain form.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "sphdrp/dispersion/stencil.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

[[nodiscard]] inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
[[nodiscard]] inline double norm(const Vec3& v) { return std::sqrt(dot(v, v)); }

enum class Correction { none, first_moment };

struct GradientOperator {
  int dim = 0;
  std::vector<Vec3> offsets;  ///< o_j in units of dx
  std::vector<Vec3> weights;  ///< w_j (dimensionless, per dx)

  /// First moment M = sum_j o_j (x) w_j, M[a][b] = sum_j o_ja w_jb; the identity for an exact
  /// operator. With M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij (Bonet & Lok 1999).
  [[nodiscard]] Mat3 first_moment() const;
  /// sum_j w_j (zero on a symmetric lattice, Eq. 9).
  [[nodiscard]] Vec3 weight_sum() const;
};

/// SPH gradient of `kernel` at h = q dx on `lattice`. `neighbours`, if given, is a list sorted
/// by r (Lattice::neighbours) covering at least the support radius; the prefix inside the
/// support is used, which lets a sweep build the neighbour list once.
/// Throws sphdrp::invalid_input for q <= 0, a kernel not defined in the lattice's dimension, or
/// a support that contains no neighbour (q <= 0.5 / kappa... the message names the range).
[[nodiscard]] GradientOperator sph_gradient(const Kernel& kernel, double q, const Lattice& lattice,
                                            const std::vector<Offset>* neighbours = nullptr);

/// A finite-difference stencil applied along each axis of a line, square or cubic lattice.
/// Throws sphdrp::invalid_input on "stencil" for the hexagonal lattice.
[[nodiscard]] GradientOperator stencil_gradient(const FdStencil& stencil, const Lattice& lattice);

/// The first-moment corrected operator: weights w_j -> M^-T w_j, so that Ghat = k + O(k^3).
/// Throws sphdrp::invalid_input on "correction" when M is singular (the correction is undefined).
[[nodiscard]] GradientOperator first_moment_corrected(const GradientOperator& op);

/// Applies `correction` (a no-op for Correction::none).
[[nodiscard]] GradientOperator with_correction(GradientOperator op, Correction correction);

[[nodiscard]] Correction parse_correction(const std::string& name);
[[nodiscard]] std::string to_string(Correction c);

}  // namespace sphdrp
