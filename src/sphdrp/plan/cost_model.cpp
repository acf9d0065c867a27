#include "sphdrp/plan/cost_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sphdrp/acoustics/duct_solver.hpp"

namespace sphdrp::plan {

double CostModel::seconds_per_particle_step(int neighbours, Integrator integrator) const {
  return stages_per_step(integrator) * (t_particle + t_pair * neighbours);
}

double CostModel::wall_time(double particles, double steps, int neighbours, Integrator integrator) const {
  return particles * steps * seconds_per_particle_step(neighbours, integrator);
}

namespace {

// Seconds per particle-step of the duct solver, and its neighbour count.
std::pair<double, int> time_duct(double q, int particles, int steps) {
  acoustics::DuctConfig c;
  c.kernel = "cubic";
  c.q = q;
  c.dx = 0.01;
  c.height = 0.3;
  // length x height / dx^2 ~ particles (PML columns included).
  c.pml_layers = 10;
  c.length = std::max(1.0, particles * c.dx * c.dx / c.height - c.pml_layers * c.dx);
  c.dt = 0.3 * c.dx / c.c0;
  c.threads = 1;
  c.quiet = true;
  acoustics::DuctSolver solver(c);
  for (int i = 0; i < 5; ++i) solver.step(); // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) solver.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(solver.p().size());
  int nb = 0;
  for (const auto& w : solver.symbol_operator().weights)
    if (w[0] != 0.0 || w[1] != 0.0) ++nb;
  return {wall / (n * steps), nb};
}

} // namespace

CostModel calibrate_cost_model(int particles, int steps) {
  if (particles < 1000 || steps < 10)
    throw std::invalid_argument(fmt::format("--calibrate: needs >= 1000 particles and >= 10 steps (got {}, {})",
                                            particles, steps));
  const auto [s1, n1] = time_duct(1.02, particles, steps);
  const auto [s2, n2] = time_duct(3.02, particles, steps);
  CostModel m;
  m.t_pair = std::max(0.0, (s2 - s1) / (n2 - n1));
  m.t_particle = std::max(0.0, s1 - m.t_pair * n1);
  m.provenance = fmt::format(
      "calibrated now: duct solver, 1 thread, leapfrog, {} steps; {:.3g} s/particle-step at {} neighbours, "
      "{:.3g} at {}",
      steps, s1, n1, s2, n2);
  return m;
}

} // namespace sphdrp::plan
