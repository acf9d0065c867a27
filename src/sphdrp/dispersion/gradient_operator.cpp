#include "sphdrp/dispersion/gradient_operator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "sphdrp/common/errors.hpp"

namespace sphdrp {

Mat3 GradientOperator::first_moment() const {
  Mat3 m{};
  for (std::size_t j = 0; j < offsets.size(); ++j)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] += offsets[j][a] * weights[j][b];
  return m;
}

Vec3 GradientOperator::weight_sum() const {
  Vec3 s{};
  for (const auto& w : weights)
    for (int a = 0; a < 3; ++a) s[a] += w[a];
  return s;
}

GradientOperator sph_gradient(const Kernel& kernel, double q, const Lattice& lattice,
                              const std::vector<Offset>* neighbours) {
  require_finite_positive("q", q);  // the front ends cap q (require_q); the library takes any
  const int dim = lattice.dim();
  if (!kernel.supports_dim(dim))
    throw invalid_input("kernel", fmt::format("'{}' is not defined in {}D", kernel.name(), dim));
  const double radius = kernel.support_radius(q);
  std::vector<Offset> own;
  if (neighbours == nullptr) {
    own = lattice.neighbours(radius);
    neighbours = &own;
  }
  const double sigma = kernel.sigma(dim);
  const double vol = lattice.particle_volume();
  // dW/dr at h = q: sigma / q^(d+1) w'(r/q).
  const double scale = vol * sigma / std::pow(q, dim + 1);
  GradientOperator op;
  op.dim = dim;
  for (const Offset& o : *neighbours) {
    if (o.r >= radius) break;
    const double dw = kernel.dwdq(o.r / q, dim);
    if (dw == 0.0) continue;
    const double f = -scale * dw / o.r;
    op.offsets.push_back(o.x);
    op.weights.push_back({f * o.x[0], f * o.x[1], f * o.x[2]});
  }
  if (op.offsets.empty())
    throw invalid_input("q", fmt::format("{} gives no neighbour inside the support {} dx of '{}'; valid: q > {:.6g}", q,
                                         radius, kernel.name(), 1.0 / kernel.support_factor()));
  return op;
}

GradientOperator stencil_gradient(const FdStencil& s, const Lattice& lattice) {
  if (lattice.kind() == LatticeKind::hex)
    throw invalid_input("stencil", "finite-difference stencils need a line, square or cubic lattice");
  GradientOperator op;
  op.dim = lattice.dim();
  for (int axis = 0; axis < op.dim; ++axis)
    for (std::size_t j = 0; j < s.a.size(); ++j)
      for (int sign : {1, -1}) {
        Vec3 o{}, w{};
        o[axis] = sign * static_cast<double>(j + 1);
        w[axis] = sign * s.a[j];
        op.offsets.push_back(o);
        op.weights.push_back(w);
      }
  return op;
}

GradientOperator first_moment_corrected(const GradientOperator& op) {
  const Mat3 m = op.first_moment();
  // Invert M^T restricted to the operator's dimension.
  const int d = op.dim;
  double a[3][3] = {};
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) a[i][j] = m[j][i];  // M^T
  double inv[3][3] = {};
  double det = 0.0;
  if (d == 1) {
    det = a[0][0];
    if (det != 0.0) inv[0][0] = 1.0 / det;
  } else if (d == 2) {
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if (det != 0.0) {
      inv[0][0] = a[1][1] / det;
      inv[0][1] = -a[0][1] / det;
      inv[1][0] = -a[1][0] / det;
      inv[1][1] = a[0][0] / det;
    }
  } else {
    det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
          a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    if (det != 0.0) {
      inv[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det;
      inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
      inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
      inv[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) / det;
      inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
      inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
      inv[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) / det;
      inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
      inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
    }
  }
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
    throw invalid_input("correction", "the first moment matrix is singular; the correction is undefined");
  GradientOperator out = op;
  for (auto& w : out.weights) {
    Vec3 c{};
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) c[i] += inv[i][j] * w[j];
    w = c;
  }
  return out;
}

GradientOperator with_correction(GradientOperator op, Correction correction) {
  if (correction == Correction::first_moment) return first_moment_corrected(op);
  return op;
}

Correction parse_correction(const std::string& name) {
  if (name == "none") return Correction::none;
  if (name == "first-moment") return Correction::first_moment;
  throw invalid_input("correction", fmt::format("unknown '{}'; valid: none, first-moment", name));
}

std::string to_string(Correction c) { return c == Correction::none ? "none" : "first-moment"; }

}  // namespace sphdrp
