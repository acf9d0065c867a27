#pragma once
// Internal: the minimum over the directions of a 2D lattice's symmetry sector of a deviating
// point f(theta_deg), shared by deviating_point_all_directions and the fully discrete measures:
// samples every 0.5 degrees, then golden-section refinement (to 1e-6 degrees) in the two sample
// intervals around the smallest sample.

#include <algorithm>
#include <cmath>
#include <limits>

#include "sphdrp/dispersion/deviating_point.hpp"

namespace sphdrp::detail {

/// As minimum_over_sector, with f(theta_deg, cap) allowed to stop its scan at `cap` (the
/// smallest sample so far): a sample that cannot beat it need not find its own crossing, and
/// returns at least cap; the samples' minimum and its direction are those of uncapped samples
/// (a capped one never replaces it: the comparison is strict). The golden-section refinement
/// compares its two points, so it runs uncapped (cap = infinity). Once a sample is 0 (the
/// criterion fails at the origin) nothing can beat it: the remaining samples are skipped.
template <class F>
DirectionalMinimum minimum_over_sector_pruned(double sector_deg, F&& f) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  DirectionalMinimum best;
  best.point.kstar_dx = inf;
  auto consider = [&](double th, double cap) {
    const DeviatingPoint p = f(th, cap);
    if (p.kstar_dx < best.point.kstar_dx) best = {p, th, 0.0};
    return p.kstar_dx;
  };
  const int n = static_cast<int>(std::lround(sector_deg / 0.5));
  for (int i = 0; i <= n && best.point.kstar_dx > 0.0; ++i) consider(sector_deg * i / n, best.point.kstar_dx);
  double lo = std::max(0.0, best.theta_deg - sector_deg / n),
         hi = std::min(sector_deg, best.theta_deg + sector_deg / n);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = consider(a, inf), fb = consider(b, inf);
  for (int it = 0; it < 40 && hi - lo > 1e-6; ++it) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = consider(a, inf);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = consider(b, inf);
    }
  }
  return best;
}

template <class F>
DirectionalMinimum minimum_over_sector(double sector_deg, F&& f) {
  DirectionalMinimum best;
  best.point.kstar_dx = std::numeric_limits<double>::infinity();
  auto consider = [&](double th) {
    const DeviatingPoint p = f(th);
    if (p.kstar_dx < best.point.kstar_dx) best = {p, th, 0.0};
    return p.kstar_dx;
  };
  const int n = static_cast<int>(std::lround(sector_deg / 0.5));
  for (int i = 0; i <= n; ++i) consider(sector_deg * i / n);
  double lo = std::max(0.0, best.theta_deg - sector_deg / n),
         hi = std::min(sector_deg, best.theta_deg + sector_deg / n);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = consider(a), fb = consider(b);
  for (int it = 0; it < 40 && hi - lo > 1e-6; ++it) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = consider(a);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = consider(b);
    }
  }
  return best;
}

}  // namespace sphdrp::detail
