#pragma once
// Predicted wall time of an SPH acoustics run (issue 6, item 2).
//
//   wall = N_particles * N_steps * stages * (t_particle + t_pair * neighbours)
//   N_particles = domain measure / dx^d,  N_steps = ceil(time_span / dt),
//   stages = stages_per_step(integrator) (leapfrog 1, rk4 4; each stage is one pressure
//   gradient and one velocity divergence over every particle's neighbours).
// t_particle (per particle and stage: state updates) and t_pair (per neighbour pair and
// stage: the two operator products) are calibrated on this machine by timing the duct solver
// (sphdrp::acoustics::DuctSolver, one thread, assembled operators) at two q values and solving
// the two equations (calibrate_cost_model, `sphdrp plan --calibrate`). The defaults are the
// mean of two such calibrations on 2026-12-12 on the team's shared 2-core build machine
// (18600 particles, 200 steps, cubic spline at q = 1.02 and 3.02: 54-60 ns per particle-step
// at 12 neighbours, 312-347 ns at 112): t_particle = 24 ns, t_pair = 2.7 ns. An earlier
// measurement on the same machine under heavier load (`sphdrp duct --dx 0.01 --threads 1`)
// gave 69 and 584 ns: expect +-40 % with the machine's load.

#include <string>

#include "sphdrp/dispersion/time_integrator.hpp"

namespace sphdrp::plan {

struct CostModel {
  double t_particle = 2.4e-8; ///< s per particle and stage
  double t_pair = 2.7e-9;     ///< s per neighbour pair and stage
  std::string provenance = "default constants (cost_model.hpp): duct solver, 1 thread, calibrated 2026-12-12";

  /// Seconds per particle-step for `neighbours` neighbours and `integrator`.
  [[nodiscard]] double seconds_per_particle_step(int neighbours, Integrator integrator) const;
  /// Predicted wall time (s) of particles x steps.
  [[nodiscard]] double wall_time(double particles, double steps, int neighbours, Integrator integrator) const;
};

/// Times the duct solver (one thread, leapfrog, a 2D square lattice of about `particles`
/// particles) for `steps` steps with the cubic spline at q = 1.02 and q = 3.02, and fits
/// t_particle and t_pair (least squares through the two points, both clamped to >= 0).
[[nodiscard]] CostModel calibrate_cost_model(int particles = 20000, int steps = 200);

} // namespace sphdrp::plan
