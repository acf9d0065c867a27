#include "sphdrp/dispersion/fully_discrete.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/dispersion/direction_search.hpp"
#include "sphdrp/dispersion/resolution.hpp"

namespace sphdrp {
namespace {

void check(double cfl, double kdx) {
  require_finite_positive("cfl", cfl);
  if (!(kdx > 0.0) || !(kdx <= pi + 1e-12)) throw invalid_input("kdx", fmt::format("{} must be in (0, pi]", kdx));
}

}  // namespace

FullyDiscretePoint fully_discrete_point(const ModifiedWavenumber& mw, Integrator integrator, double cfl, double kdx) {
  check(cfl, kdx);
  FullyDiscretePoint p;
  p.kdx = kdx;
  const SymbolValue s = mw.at(kdx);
  p.kbar_dx = s.kbar;
  p.semi_phase_velocity = mw.phase_ratio(kdx);
  p.semi_group_velocity = s.dkbar;
  // A directional symbol may be negative (a wave the operator sends backwards): the step acts
  // on omega = c0 kbar with its sign, and discrete_phase is odd in nu.
  p.nu = cfl * s.kbar;
  p.amplification = std::abs(amplification(integrator, p.nu));
  const double theta = discrete_phase(integrator, p.nu);
  p.kbar_eff_dx = theta / cfl;
  // theta/nu -> 1 as nu -> 0; write the phase velocity as (theta/nu)(kbar/k) to keep it exact.
  const double ratio = p.nu == 0.0 ? 1.0 : theta / p.nu;
  p.phase_velocity = ratio * p.semi_phase_velocity;
  p.group_velocity = discrete_phase_derivative(integrator, p.nu) * s.dkbar;
  p.stable = p.amplification <= 1.0 + 1e-12;
  return p;
}

std::vector<FullyDiscretePoint> fully_discrete_curve(const ModifiedWavenumber& mw, Integrator integrator, double cfl,
                                                     std::span<const double> kdx) {
  std::vector<FullyDiscretePoint> out;
  out.reserve(kdx.size());
  for (double x : kdx) out.push_back(fully_discrete_point(mw, integrator, cfl, x));
  return out;
}

double accumulated_phase_error(const ModifiedWavenumber& mw, Integrator integrator, double cfl, double kdx,
                               double distance_dx) {
  if (!(distance_dx >= 0.0) || !std::isfinite(distance_dx))
    throw invalid_input("distance", fmt::format("{} must be finite and >= 0", distance_dx));
  const FullyDiscretePoint p = fully_discrete_point(mw, integrator, cfl, kdx);
  // (kbar_eff - k) dx = k dx (c_num/c0 - 1), written with the velocity ratio to avoid cancellation.
  return distance_dx * kdx * (p.phase_velocity - 1.0);
}

StabilityReport stability_report(const GradientOperator& op, const Lattice& lattice) {
  StabilityReport r;
  r.symbol = symbol_norm_maximum(op, lattice);
  for (Integrator i : all_integrators())
    r.limits.push_back({i, stability_limit_nu(i), stability_limit_cfl(i, r.symbol.value)});
  return r;
}

double inverse_discrete_phase(Integrator integrator, double theta) {
  if (!(theta >= 0.0) || !std::isfinite(theta))
    throw invalid_input("", fmt::format("theta: {} must be finite and >= 0", theta));
  const double nu_max = stability_limit_nu(integrator);
  if (theta == 0.0) return 0.0;
  if (integrator == Integrator::leapfrog) return theta >= pi ? nu_max : 2.0 * std::sin(0.5 * theta);
  // rk4: discrete_phase is increasing on [0, nu_max] (its derivative Re(lambda'/lambda) > 0
  // there, tested): bisection.
  if (theta >= discrete_phase(integrator, nu_max)) return nu_max;
  double lo = 0.0, hi = nu_max;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * nu_max; ++it) {
    const double mid = 0.5 * (lo + hi);
    (discrete_phase(integrator, mid) < theta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

DeviatingPoint fully_discrete_deviating_point(const ModifiedWavenumber& mw, Integrator integrator, double cfl,
                                              double tol, double kdx_max) {
  require_finite_positive("tol", tol);
  check(cfl, kdx_max);
  auto c = [&](double x) { return fully_discrete_point(mw, integrator, cfl, x).phase_velocity - 1.0; };
  DeviatingPoint out;
  const double x0 = std::min(1e-6, kdx_max);
  out.error_at_origin = c(x0);
  auto finish = [&](double k, DeviationStatus st, std::string note) {
    out.kstar_dx = k;
    out.ppw = points_per_wavelength(k);
    out.status = st;
    out.note = std::move(note);
    return out;
  };
  if (std::abs(out.error_at_origin) > tol)
    return finish(0.0, DeviationStatus::fails_at_origin,
                  fmt::format("the fully discrete phase speed is off by {:.3g} already as k dx -> 0 (> tol {})",
                              out.error_at_origin, tol));
  constexpr double h_max = 1e-3, h_min = 1e-6;
  double x = x0, cx = out.error_at_origin;
  while (x < kdx_max) {
    // Local slope by a one-sided difference; the step spends at most half the margin.
    const double d = std::min(h_min * 10, kdx_max - x);
    const double slope = d > 0 ? std::abs(c(x + d) - cx) / d : 0.0;
    const double margin = tol - std::abs(cx);
    double h = slope > 0 ? 0.5 * margin / slope : h_max;
    h = std::clamp(h, h_min, h_max);
    const double xn = std::min(kdx_max, x + h);
    const double cn = c(xn);
    if (std::abs(cn) > tol) {
      double lo = x, hi = xn;
      for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
        const double mid = 0.5 * (lo + hi);
        (std::abs(c(mid)) > tol ? hi : lo) = mid;
      }
      return finish(0.5 * (lo + hi), DeviationStatus::found, "");
    }
    x = xn;
    cx = cn;
  }
  return finish(kdx_max, DeviationStatus::holds_to_limit,
                fmt::format("|c_num/c0 - 1| <= {} holds up to k dx = {}", tol, kdx_max));
}

namespace {

// Minimum over the directions of a 1D or 2D lattice of f(theta) (direction_search.hpp).
template <class F>
DirectionalMinimum minimum_over_directions(const Lattice& lattice, F&& f) {
  if (lattice.dim() == 3)
    throw invalid_input("lattice", "the fully discrete measures over directions are for 1D and 2D lattices");
  if (lattice.dim() == 1) return {f(0.0), 0.0, 0.0};
  return detail::minimum_over_sector(lattice.symmetry_sector_deg(), f);
}

}  // namespace

DirectionalMinimum fully_discrete_deviating_point_all_directions(const GradientOperator& op, const Lattice& lattice,
                                                                 SymbolForm form, Integrator integrator, double cfl,
                                                                 double tol, double kdx_max) {
  return minimum_over_directions(lattice, [&](double th) {
    return fully_discrete_deviating_point(ModifiedWavenumber(op, direction_vector(th), form), integrator, cfl, tol,
                                          kdx_max);
  });
}

double fully_discrete_reach(const ModifiedWavenumber& mw, Integrator integrator, double cfl, double tol,
                            double kdx_max) {
  require_finite_positive("tol", tol);
  check(cfl, kdx_max);
  auto g = [&](double x) { return x * std::abs(fully_discrete_point(mw, integrator, cfl, x).phase_velocity - 1.0); };
  constexpr double h_max = 1e-3;
  const double x0 = std::min(1e-6, kdx_max);
  double running = g(x0);
  double last_ok = running <= tol * x0 ? x0 : 0.0, running_at_ok = running;
  double x = x0;
  bool pending = false;  // the sample after last_ok failed: bisect that interval at the end
  double fail_x = 0.0;
  while (x < kdx_max) {
    const double xn = std::min(kdx_max, x + h_max);
    running = std::max(running, g(xn));
    if (running <= tol * xn) {
      last_ok = xn;
      running_at_ok = running;
      pending = false;
    } else if (!pending && last_ok > 0.0 && last_ok == x) {
      pending = true;
      fail_x = xn;
    }
    x = xn;
  }
  if (pending) {
    // Between last_ok and fail_x the running maximum is max(running_at_ok, max of g there).
    double lo = last_ok, hi = fail_x;
    for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
      const double mid = 0.5 * (lo + hi);
      double m = running_at_ok;
      for (int s = 1; s <= 8; ++s) m = std::max(m, g(lo + (mid - lo) * s / 8.0));
      (m <= tol * mid ? lo : hi) = mid;
    }
    last_ok = lo;
  }
  return last_ok;
}

DeviatingPoint fully_discrete_reach_point(const ModifiedWavenumber& mw, Integrator integrator, double cfl, double tol,
                                          double kdx_max) {
  DeviatingPoint p;
  p.kstar_dx = fully_discrete_reach(mw, integrator, cfl, tol, kdx_max);
  p.ppw = points_per_wavelength(p.kstar_dx);
  p.status = DeviationStatus::found;
  return p;
}

DirectionalMinimum fully_discrete_reach_all_directions(const GradientOperator& op, const Lattice& lattice,
                                                       SymbolForm form, Integrator integrator, double cfl, double tol,
                                                       double kdx_max) {
  return minimum_over_directions(lattice, [&](double th) {
    return fully_discrete_reach_point(ModifiedWavenumber(op, direction_vector(th), form), integrator, cfl, tol,
                                      kdx_max);
  });
}

}  // namespace sphdrp
