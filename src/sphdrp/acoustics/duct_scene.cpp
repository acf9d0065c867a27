#include "sphdrp/acoustics/duct_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sphdrp/common/errors.hpp"

namespace sphdrp::acoustics {

double GaussianPulse::pressure(double t, double x) const {
  const double a = bandwidth * (t - t0 - x / c0);
  return amplitude * std::exp(-a * a);
}

GaussianPulse pulse_of(const DuctConfig& c) {
  return GaussianPulse{c.amplitude, c.bandwidth, c.source_delay(), c.c0, c.rho0};
}

DuctScene::DuctScene(const DuctConfig& c, double support_dx) : dx_(c.dx) {
  if (!(support_dx > 0.0) || !std::isfinite(support_dx))
    throw invalid_input("q", fmt::format("support {} dx must be finite and > 0", support_dx));
  periodic_x_ = c.x_boundary == XBoundary::periodic;
  periodic_y_ = c.y_boundary == YBoundary::periodic;
  closed_ = c.x_boundary == XBoundary::walls;
  const long duct = std::lround(c.length / c.dx);
  ny_ = static_cast<int>(std::max(1L, std::lround(c.height / c.dx)));
  if (periodic_x_ || closed_) {
    zone_ = 0;
    pml_ = 0;
  } else {
    // At least one support: every integrated particle sees only real or mirrored particles.
    zone_ = static_cast<int>(std::ceil(support_dx - 1e-9));
    pml_ = c.pml_layers;
    if (duct <= zone_)
      throw invalid_input("length",
                          fmt::format("{} m leaves no particle beyond the inflow zone of {} columns", c.length, zone_));
  }
  nx_ = static_cast<int>(duct) + pml_;
  sigma_.assign(static_cast<std::size_t>(nx_), 0.0);
  if (pml_ > 0) {
    const double sigma_max = c.pml_alpha * c.c0 / c.dx;
    const double layer = pml_ * c.dx;
    for (int ix = nx_ - pml_; ix < nx_; ++ix) {
      const double xi = (x(ix) - duct_length()) / layer;  // in (0, 1)
      sigma_[static_cast<std::size_t>(ix)] = sigma_max * std::pow(xi, c.pml_order);
    }
  }
}

std::optional<SiteImage> DuctScene::image(long ix, long iy) const {
  SiteImage im;
  const long nx = nx_, ny = ny_;
  if (periodic_y_) {
    iy = ((iy % ny) + ny) % ny;
  } else {
    // Even extension about y = 0 and y = H: period 2H, v changes sign at each reflection.
    while (iy < 0 || iy >= ny) {
      if (iy < 0)
        iy = -1 - iy;
      else
        iy = 2 * ny - 1 - iy;
      im.sign_v = -im.sign_v;
    }
  }
  if (periodic_x_) {
    ix = ((ix % nx) + nx) % nx;
  } else {
    if (ix < 0 && !closed_) return std::nullopt;
    // Rigid backing behind the PML (and, for a closed box, the wall at x = 0): u odd.
    while (ix < 0 || ix >= nx) {
      ix = ix < 0 ? -1 - ix : 2 * nx - 1 - ix;
      im.sign_u = -im.sign_u;
      if (ix < 0 && !closed_) return std::nullopt;
    }
  }
  im.index = index(static_cast<int>(ix), static_cast<int>(iy));
  return im;
}

std::size_t DuctScene::nearest(double px, double py) const {
  const int ix = std::clamp(static_cast<int>(std::floor(px / dx_)), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>(std::floor(py / dx_)), 0, ny_ - 1);
  return index(ix, iy);
}

}  // namespace sphdrp::acoustics

namespace sphdrp::acoustics {

std::vector<double> gaussian_bump(const DuctScene& s, double amplitude, double xc, double yc, double width) {
  if (!std::isfinite(amplitude)) throw invalid_input("amplitude", fmt::format("{} must be finite", amplitude));
  require_finite_positive("width", width);
  std::vector<double> p(s.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double ddx = s.x(s.column(i)) - xc, ddy = s.y(s.row(i)) - yc;
    p[i] = amplitude * std::exp(-(ddx * ddx + ddy * ddy) / (width * width));
  }
  return p;
}

}  // namespace sphdrp::acoustics
