#include "sphdrp/dispersion/fully_discrete.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace sphdrp {
namespace {

constexpr double pi = 3.14159265358979323846;

void check(double cfl, double kdx) {
  if (!(cfl > 0.0) || !std::isfinite(cfl))
    throw std::invalid_argument(fmt::format("--cfl: {} must be finite and > 0", cfl));
  if (!(kdx > 0.0) || !(kdx <= pi + 1e-12))
    throw std::invalid_argument(fmt::format("--kdx: {} must be in (0, pi]", kdx));
}

} // namespace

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
    throw std::invalid_argument(fmt::format("--distance: {} must be finite and >= 0", distance_dx));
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

} // namespace sphdrp
