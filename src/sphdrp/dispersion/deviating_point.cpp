#include "sphdrp/dispersion/deviating_point.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/dispersion/direction_search.hpp"
#include "sphdrp/dispersion/resolution.hpp"

namespace sphdrp {
namespace {

struct ScanPoint {
  double value;  // criterion value c(x)
  double slope;  // c'(x)
};

ScanPoint evaluate(const ModifiedWavenumber& mw, Criterion c, double x) {
  switch (c) {
    case Criterion::abs: {
      const SymbolValue v = mw.at(x);
      return {v.kbar - x, v.dkbar - 1.0};
    }
    case Criterion::phase:
      return {mw.phase_ratio(x) - 1.0, mw.phase_ratio_derivative(x)};
    case Criterion::group: {
      // c = kbar' - 1, c' = kbar'' from the symbol's jet (one evaluation, where a central
      // difference of kbar' took three).
      const std::array<double, 3> j = mw.jet(x);
      return {j[1] - 1.0, j[2]};
    }
  }
  return {0.0, 0.0};
}

// A step d such that |c| stays <= tol on [x, x + d], given |c(x)| < tol.
// Directional form: |c''| <= L2 globally (from the sine-series coefficients), so
//   |c(x + d)| <= |c(x)| + |c'(x)| d + L2 d^2 / 2,  solved for = tol.
// Acoustic form: kbar = |Ghat| has no global bound on its second derivative near Ghat = 0;
// we use the global first-derivative bound L1 (|c(x+d)| <= |c(x)| + L1 d) for abs and phase,
// and for group a local estimate (documented as not rigorous).
double safe_step(const ModifiedWavenumber& mw, Criterion c, const ScanPoint& p, double tol, double x) {
  const double margin = tol - std::abs(p.value);
  if (mw.form() == SymbolForm::directional) {
    double l2 = 0.0;
    switch (c) {
      case Criterion::abs:
        l2 = mw.derivative_bound(2);
        break;
      case Criterion::phase:
        l2 = mw.derivative_bound(3) / 3.0;
        break;  // |sinc''| <= 1/3
      case Criterion::group:
        l2 = mw.derivative_bound(3);
        break;
    }
    const double a = std::abs(p.slope);
    if (l2 <= 0.0) return a > 0.0 ? margin / a : std::numeric_limits<double>::infinity();
    return 2.0 * margin / (a + std::sqrt(a * a + 2.0 * l2 * margin));
  }
  // abs and phase: the larger of the first-order step and a second-order one. With
  // F = Ghat (abs) or F = Ghat / x (phase), |F|'' = (|F'|^2 - (F^.F')^2) / |F| + F^.F'', so
  // ||F|''| <= |F''| + |F'|^2 / |F|; on a step t <= |F(x)| / (2 B1), where B1 bounds |F'|,
  // |F| >= |F(x)| / 2, so ||F|''| <= B2 + 2 B1^2 / |F(x)| = L2 (B2 bounds |F''|: for Ghat
  // from derivative_bound(1), (2); for Ghat / x from |sinc'| <= 1/2, |sinc''| <= 1/3), and
  // |c(x + t)| <= |c| + |c'| t + L2 t^2 / 2 as in the directional form. Rigorous, and near a
  // crossing it converges quadratically where the first-order step only does geometrically.
  auto second_order = [&](double f, double b1, double b2) {
    if (!(f > 0.0) || !(b1 > 0.0)) return 0.0;
    const double l2 = b2 + 2.0 * b1 * b1 / f, a = std::abs(p.slope);
    const double d = 2.0 * margin / (a + std::sqrt(a * a + 2.0 * l2 * margin));
    return std::min(d, f / (2.0 * b1));
  };
  double l1 = 0.0;
  switch (c) {
    case Criterion::abs:
      l1 = mw.derivative_bound(1) + 1.0;
      return std::max(margin / l1, second_order(p.value + x, mw.derivative_bound(1), mw.derivative_bound(2)));
    case Criterion::phase:
      l1 = mw.derivative_bound(2) / 2.0;
      return std::max(margin / l1,
                      second_order(p.value + 1.0, mw.derivative_bound(2) / 2.0, mw.derivative_bound(3) / 3.0));
      // |sinc'| <= 1/2
    case Criterion::group: {
      // |d^2|G|/dx^2| <= 2 |G'|^2 / |G| + |G''|, evaluated with the global bounds on G', G''
      // and the local |G| (held to at least half its value over the step): local, not global.
      const double g = std::max(mw.at(x).kbar, 1e-300);
      l1 = 0.0;
      const double b1 = mw.derivative_bound(1), b2 = mw.derivative_bound(2);
      const double l2 = 4.0 * b1 * b1 / g + b2;
      const double a = std::abs(p.slope);
      return 2.0 * margin / (a + std::sqrt(a * a + 2.0 * l2 * margin));
    }
  }
  return margin / l1;
}

struct RootData {
  const ModifiedWavenumber* mw;
  Criterion c;
  double tol;
  bool non_finite = false;  ///< the callback met a non-finite margin
};

double margin(const RootData& d, double x) { return d.tol - std::abs(criterion_value(*d.mw, d.c, x)); }

// GSL's callback. GSL reports a non-finite function value through its error handler
// (GSL_EBADFUNC); instead, the value is flagged here and the caller stops iterating.
double margin_fn(double x, void* params) {
  auto* d = static_cast<RootData*>(params);
  const double m = margin(*d, x);
  if (std::isfinite(m)) return m;
  d->non_finite = true;
  return 0.0;
}

struct RootSolverFree {
  void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
};
using RootSolver = std::unique_ptr<gsl_root_fsolver, RootSolverFree>;

// Brent refinement of the crossing of |c| = tol inside [a, b] (margin(a) > 0 >= margin(b)).
// Every precondition of a GSL call is checked before it, so that GSL's error handler never
// fires: gsl_root_fsolver_set needs a finite bracket a <= b whose margins are finite and do not
// share a strict sign. Rounding can break that (the scans evaluate c by other formulas than
// criterion_value); the bracket's midpoint, within 1e-7 of the crossing, then stands for it.
double refine(const ModifiedWavenumber& mw, Criterion c, double tol, double a, double b) {
  RootData data{&mw, c, tol};
  const double fb = margin(data, b);
  if (fb == 0.0) return b;
  const double fa = margin(data, a);
  double root = 0.5 * (a + b);
  const bool finite = std::isfinite(a) && std::isfinite(b) && std::isfinite(fa) && std::isfinite(fb);
  if (!finite || !(a <= b) || (fa < 0.0 && fb < 0.0) || (fa > 0.0 && fb > 0.0)) return root;
  const RootSolver s(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!s) throw computation_error("deviating point: GSL could not allocate a root solver");
  gsl_function f{&margin_fn, &data};
  if (gsl_root_fsolver_set(s.get(), &f, a, b) != GSL_SUCCESS || data.non_finite) return root;
  for (int it = 0; it < 200; ++it) {
    if (gsl_root_fsolver_iterate(s.get()) != GSL_SUCCESS || data.non_finite) break;
    root = gsl_root_fsolver_root(s.get());
    const double lo = gsl_root_fsolver_x_lower(s.get()), hi = gsl_root_fsolver_x_upper(s.get());
    if (!(lo <= hi)) continue;  // gsl_root_test_interval's precondition (Brent keeps lo <= hi)
    if (gsl_root_test_interval(lo, hi, 1e-11, 0.0) == GSL_SUCCESS) break;
  }
  return root;
}

// Largest t with |c| + a t + b t^2 + e t^3 <= tol, given |c| < tol and a, b, e >= 0, returned as
// a lower bound: p(t) = |c| + a t + b t^2 + e t^3 - tol is increasing and convex on t >= 0, so
// Newton iterates started right of the root stay right of it, and the chord from (0, p(0)) to
// the last iterate crosses zero left of it.
double cubic_safe_step(double c, double a, double b, double e, double tol) {
  const double margin = tol - c;
  double t = std::numeric_limits<double>::infinity();  // each one-term bound exceeds the root
  if (a > 0.0) t = std::min(t, margin / a);
  if (b > 0.0) t = std::min(t, std::sqrt(margin / b));
  if (e > 0.0 && !(t * t * t * e <= margin)) t = std::cbrt(margin / e);  // cbrt only when it is lower
  if (!std::isfinite(t)) return t;
  for (int it = 0; it < 3; ++it) {
    const double p = c + t * (a + t * (b + t * e)) - tol, dp = a + t * (2.0 * b + 3.0 * t * e);
    if (!(p > 0.0) || !(dp > 0.0)) break;
    t -= p / dp;
  }
  const double p = c + t * (a + t * (b + t * e)) - tol;
  return p <= 0.0 ? t : t * margin / (p + margin);
}

// Safeguarded Newton for the crossing of s c(x) = tol in [lo, hi], where c = kbar - x is
// certified monotone (s c' > 0) on the bracket, s c(lo) <= tol < s c(hi): the root is unique
// and a step leaving the bracket is replaced by bisection. The start is the root of the
// quadratic Taylor model at hi (c, c', c'' known from the scan). Newton's error obeys
// e_next <= L2 e^2 / (2 |c'(x)|) with |c''| <= L2, so the iteration stops once the step e
// makes that bound (with a factor 4 of slack) fall below 1e-13, or the bracket is below 1e-12:
// well inside the 1e-10 promise.
double newton_refine(const ModifiedWavenumber& mw, double sign, double tol, double lo, double hi,
                     const std::array<double, 3>& jet_hi, double l2) {
  // g(t) = s c(hi + t) - tol ~ g0 + g1 t + g2 t^2 / 2 on t in [lo - hi, 0].
  const double g0 = sign * (jet_hi[0] - hi) - tol, g1 = sign * (jet_hi[1] - 1.0), g2 = sign * jet_hi[2];
  double x = 0.5 * (lo + hi);
  if (g1 > 0.0) {
    const double t0 = -g0 / g1;
    const double t1 = -(g0 + 0.5 * g2 * t0 * t0) / g1;
    if (hi + t1 > lo && hi + t1 < hi)
      x = hi + t1;
    else if (hi + t0 > lo && hi + t0 < hi)
      x = hi + t0;
  }
  for (int it = 0; it < 100; ++it) {
    const SymbolValue v = mw.at(x);
    const double g = sign * (v.kbar - x) - tol, dg = sign * (v.dkbar - 1.0);
    if (g == 0.0) return x;
    if (g > 0.0)
      hi = x;
    else
      lo = x;
    double step = dg > 0.0 ? -g / dg : 0.0;
    if (!(dg > 0.0) || !(x + step > lo && x + step < hi)) {
      step = 0.5 * (lo + hi) - x;  // bisection
      if (hi - lo < 1e-12) return x + step;
    } else if (2.0 * l2 * step * step / dg < 1e-13 || hi - lo < 1e-12) {
      return x + step;
    }
    x += step;
  }
  return x;
}

// The scan for the abs criterion in the directional form, c = kbar - x, where the sine series
// gives c, c', c'' exactly and global bounds |c''| <= L2 = sum |c_m| s_m^2, |c'''| <= L3 =
// sum |c_m| s_m^3. From a point x with |c(x)| <= tol a step d is taken as the larger of
//  - a safe step: |c(x+t)| <= |c| + |c'| t + |c''| t^2/2 + L3 t^3/6 <= tol on [0, d]
//    (and the second-order bound of safe_step, whichever reaches further), and
//  - a monotone step: c' keeps its sign on [x, x+d] because |c'| - |c''| t - L3 t^2/2 > 0.1 |c'|
//    (or |c'| - L2 t > 0.1 |c'|), capped near the crossing predicted by the tangent.
// On a monotone step |c| <= tol at both ends implies |c| <= tol in between, and a failure at
// x+d on the side c' points to is the unique crossing in the step, refined by newton_refine.
// So no failure window is stepped over, in fewer evaluations than safe steps alone.
// Returns the crossing, or kdx_max when the criterion holds up to it; a step that fails where
// neither certificate applies (rounding, steps clamped to `bracket`) goes to Brent like the
// general scan.
double scan_abs_directional(const ModifiedWavenumber& mw, double tol, double kdx_max, double slope_at_origin,
                            bool& found) {
  constexpr double bracket = 1e-7;
  const double l2 = mw.derivative_bound(2), l3 = mw.derivative_bound(3);
  double x = 0.0, c = 0.0, c1 = slope_at_origin, c2 = 0.0;  // c(0) = 0, c''(0) = 0 (odd series)
  found = false;
  while (x < kdx_max) {
    const double a = std::abs(c1), ac = std::abs(c);
    const double margin = tol - ac;
    double d = l2 > 0.0 ? 2.0 * margin / (a + std::sqrt(a * a + 2.0 * l2 * margin))
                        : (a > 0.0 ? margin / a : std::numeric_limits<double>::infinity());
    d = std::max(d, cubic_safe_step(ac, a, 0.5 * std::abs(c2), l3 / 6.0, tol));
    bool monotone = false;
    if (a > 0.0) {
      const double keep = 0.9 * a;  // |c'| may drop by at most this much over the step
      double dm = l2 > 0.0 ? keep / l2 : std::numeric_limits<double>::infinity();
      if (l3 > 0.0) dm = std::max(dm, 2.0 * keep / (std::abs(c2) + std::sqrt(c2 * c2 + 2.0 * l3 * keep)));
      const double sign = c1 > 0.0 ? 1.0 : -1.0;
      dm = std::min(dm, 1.25 * (tol - sign * c) / a + bracket);  // just past the tangent's crossing
      if (dm > d) {
        d = dm;
        monotone = true;
      }
    }
    if (d < bracket) {  // neither certificate reaches this far: a plain bracket, as in the general scan
      d = bracket;
      monotone = false;
    }
    const double xn = std::min(x + d, kdx_max);
    const std::array<double, 3> j = mw.jet(xn);
    const double cn = j[0] - xn;
    if (std::abs(cn) > tol) {
      found = true;
      const double sign = c1 > 0.0 ? 1.0 : -1.0;
      if (monotone && sign * cn > tol) return newton_refine(mw, sign, tol, x, xn, j, l2);
      return refine(mw, Criterion::abs, tol, x, xn);
    }
    x = xn;
    c = cn;
    c1 = j[1] - 1.0;
    c2 = j[2];
  }
  return kdx_max;
}

}  // namespace

Criterion parse_criterion(const std::string& name) {
  if (name == "abs") return Criterion::abs;
  if (name == "phase") return Criterion::phase;
  if (name == "group") return Criterion::group;
  throw invalid_input("criterion", fmt::format("unknown '{}'; valid: abs, phase, group", name));
}

std::string to_string(Criterion c) {
  switch (c) {
    case Criterion::abs:
      return "abs";
    case Criterion::phase:
      return "phase";
    case Criterion::group:
      return "group";
  }
  return "?";
}

void validate(const DeviationSettings& s) {
  require_finite_positive("tol", s.tol);
  if (!(s.kdx_max > 0.0) || !(s.kdx_max <= pi))
    throw invalid_input("kdx_max", fmt::format("{} must be in (0, pi]", s.kdx_max));
}

double criterion_value(const ModifiedWavenumber& mw, Criterion c, double x) {
  switch (c) {
    case Criterion::abs:
      return mw.at(x).kbar - x;
    case Criterion::phase:
      return mw.phase_ratio(x) - 1.0;
    case Criterion::group:
      return (x == 0.0 ? mw.small_k_slope() : mw.at(x).dkbar) - 1.0;
  }
  return 0.0;
}

DeviatingPoint deviating_point(const ModifiedWavenumber& mw, const DeviationSettings& s) {
  validate(s);
  DeviatingPoint out;
  const double slope_error = mw.small_k_slope() - 1.0;
  out.error_at_origin = s.criterion == Criterion::abs ? 0.0 : slope_error;
  auto finish = [&](double k, DeviationStatus st, std::string note) {
    out.kstar_dx = k;
    out.ppw = points_per_wavelength(k);
    out.status = st;
    out.note = std::move(note);
    return out;
  };
  if (std::abs(out.error_at_origin) > s.tol)
    return finish(0.0, DeviationStatus::fails_at_origin,
                  fmt::format("criterion '{}' fails as k dx -> 0: kbar/k - 1 = {:.6g} exceeds tol {:g}",
                              to_string(s.criterion), slope_error, s.tol));

  if (s.criterion == Criterion::abs && mw.form() == SymbolForm::directional) {
    bool found = false;
    const double k = scan_abs_directional(mw, s.tol, s.kdx_max, slope_error, found);
    if (found) return finish(k, DeviationStatus::found, "");
    return finish(s.kdx_max, DeviationStatus::holds_to_limit,
                  fmt::format("criterion '{}' holds up to k dx = {:.6g}", to_string(s.criterion), s.kdx_max));
  }

  constexpr double bracket = 1e-7;
  constexpr double max_step = 0.05;
  double x = 0.0;
  ScanPoint p = evaluate(mw, s.criterion, x);
  if (s.criterion == Criterion::abs) p.slope = slope_error;
  while (x < s.kdx_max) {
    double d = safe_step(mw, s.criterion, p, s.tol, x);
    d = std::min(std::max(d, bracket), max_step);
    const double xn = std::min(x + d, s.kdx_max);
    const ScanPoint pn = evaluate(mw, s.criterion, xn);
    if (std::abs(pn.value) > s.tol) {
      return finish(refine(mw, s.criterion, s.tol, x, xn), DeviationStatus::found, "");
    }
    x = xn;
    p = pn;
  }
  return finish(s.kdx_max, DeviationStatus::holds_to_limit,
                fmt::format("criterion '{}' holds up to k dx = {:.6g}", to_string(s.criterion), s.kdx_max));
}

DeviatingPoint deviating_point(const GradientOperator& op, const Vec3& direction, SymbolForm form,
                               const DeviationSettings& s) {
  return deviating_point(ModifiedWavenumber(op, direction, form), s);
}

std::vector<std::array<double, 2>> cubic_direction_grid() {
  // Fundamental domain x >= y >= z >= 0: azimuth in [0, 45], elevation in
  // [0, atan(sin(azimuth))], 1-degree grid, plus the domain's edge y = z at each azimuth.
  std::vector<std::array<double, 2>> out;
  for (int i = 0; i <= 45; ++i) {
    const double elmax = std::atan(std::sin(i * pi / 180.0)) * 180.0 / pi;
    const int ne = std::max(0, static_cast<int>(std::floor(elmax)));
    for (int j = 0; j <= ne; ++j) out.push_back({static_cast<double>(i), static_cast<double>(j)});
    if (elmax > ne) out.push_back({static_cast<double>(i), elmax});
  }
  return out;
}

DirectionalMinimum deviating_point_all_directions(const GradientOperator& op, const Lattice& lattice, SymbolForm form,
                                                  const DeviationSettings& s, const ProgressCallback& progress) {
  validate(s);
  // A direction's scan may stop at `cap`, the smallest k*dx so far (direction_search.hpp):
  // one that cannot beat it need not find its own crossing. The minimum is unchanged.
  auto measure = [&](const Vec3& e, double cap) {
    DeviationSettings sc = s;
    sc.kdx_max = std::min(s.kdx_max, cap);
    return deviating_point(ModifiedWavenumber(op, e, form), sc);
  };
  DirectionalMinimum best;
  best.point.kstar_dx = std::numeric_limits<double>::infinity();
  if (lattice.dim() == 1) {
    best = {deviating_point(op, direction_vector(0.0), form, s), 0.0, 0.0};
    return best;
  }
  // The minimising direction measured again uncapped, so that its k*dx is the one
  // deviating_point(op, that direction, ...) gives, to the bit (a capped scan's last step, and
  // so its root bracket, can differ).
  auto uncapped = [&](DirectionalMinimum m) {
    m.point = deviating_point(op, direction_vector(m.theta_deg, m.elevation_deg), form, s);
    return m;
  };
  if (lattice.dim() == 2)
    return uncapped(detail::minimum_over_sector_pruned(
        lattice.symmetry_sector_deg(), [&](double th, double cap) { return measure(direction_vector(th), cap); }));
  // 3D cubic: the grid of cubic_direction_grid(), its three corners first (the axis, the face
  // diagonal, the body diagonal: where the extremes usually are, so that the cap is low early),
  // then the rest in grid order.
  const std::vector<std::array<double, 2>> grid = cubic_direction_grid();
  std::vector<std::size_t> order;
  order.reserve(grid.size());
  const std::size_t axis = 0, body = grid.size() - 1;
  std::size_t face = 0;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (grid[i][0] == 45.0 && grid[i][1] == 0.0) face = i;
  order = {axis, face, body};
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (i != axis && i != face && i != body) order.push_back(i);
  ProgressMeter meter(progress, "kstar", "directions", static_cast<long long>(grid.size()));
  for (const std::size_t i : order) {
    if (best.point.kstar_dx > 0.0) {  // 0 (fails at the origin) cannot be beaten
      const double th = grid[i][0], el = grid[i][1];
      const DeviatingPoint p = measure(direction_vector(th, el), best.point.kstar_dx);
      if (p.kstar_dx < best.point.kstar_dx) best = {p, th, el};
    }
    meter.advance();
  }
  meter.finish();
  return uncapped(best);
}

}  // namespace sphdrp
