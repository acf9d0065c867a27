#include "sphdrp/plan/validation.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <fmt/format.h>

#include "sphdrp/acoustics/duct_solver.hpp"

namespace sphdrp::plan {
namespace {

constexpr double pi = 3.14159265358979323846;

// sum_n p(t_n) e^{i omega t_n} over t_lo <= t_n <= t_hi.
std::complex<double> dft(const std::vector<double>& p, const std::vector<double>& t, double omega, double t_lo,
                         double t_hi) {
  std::complex<double> s = 0.0;
  // Rotation recurrence e^{i omega t_n} = e^{i omega t_0} (e^{i omega dt})^n, re-anchored
  // every 1024 samples to bound round-off.
  const double dt = t.size() > 1 ? t[1] - t[0] : 0.0;
  const std::complex<double> rot = std::polar(1.0, omega * dt);
  std::complex<double> e = 1.0;
  for (std::size_t n = 0; n < p.size(); ++n) {
    if (n % 1024 == 0) e = std::polar(1.0, omega * t[n]);
    if (t[n] >= t_lo && t[n] <= t_hi) s += p[n] * e;
    e *= rot;
  }
  return s;
}

} // namespace

ValidationRun validate_on_duct(const Problem& pr, const Setting& s, const CostModel& cost, double lead, double margin) {
  pr.validate();
  if (s.correction != Correction::none)
    throw std::invalid_argument(
        fmt::format("--validate: '{}' uses the first-moment correction, which the duct solver does not offer", s.kernel));
  if (pr.lattice != LatticeKind::square)
    throw std::invalid_argument("--validate: the duct solver runs on the 2D square lattice only");
  acoustics::DuctConfig c;
  c.kernel = s.kernel_source;
  c.q = s.q;
  c.dx = s.dx;
  c.dt = s.dt;
  c.integrator = s.integrator;
  c.c0 = pr.c0;
  c.height = pr.width;
  c.bandwidth = pi * pr.fmax;
  c.threads = 1;
  c.quiet = true;
  // The inflow zone is about kappa q columns wide; put the first probe `lead` beyond it.
  const double zone = std::ceil(resolve_kernel(s.kernel_source).support_factor() * s.q) * s.dx;
  const double x1 = zone + lead, x2 = x1 + pr.distance;
  c.length = x2 + margin;
  c.probes = {{x1, 0.5 * pr.width}, {x2, 0.5 * pr.width}};
  // Record the dispersed pulse's tail too: 3 t0 past the exact arrival at the second probe.
  c.t_end = c.source_delay() + x2 / pr.c0 + 3.2 * c.source_delay();
  acoustics::DuctSolver solver(c);
  const acoustics::RunResult run = acoustics::run(solver);
  if (run.probes.size() != 2) throw std::runtime_error("--validate: the duct run did not record two probes");
  const auto& p1 = run.probes[0];
  const auto& p2 = run.probes[1];

  ValidationRun v;
  v.setting = s;
  v.probe_distance = p2.x - p1.x;
  v.particles = static_cast<double>(solver.p().size());
  v.steps = static_cast<double>(run.steps);
  v.measured_wall_s = run.wall_s;
  v.predicted_wall_s = cost.wall_time(v.particles, v.steps, s.neighbours, s.integrator);

  const Lattice lattice(LatticeKind::square);
  const GradientOperator op = sph_gradient(resolve_kernel(s.kernel_source), s.q, lattice);
  const ModifiedWavenumber mw(op, {1, 0, 0}, SymbolForm::acoustic);
  const double cfl = pr.c0 * s.dt / s.dx;
  // Each record is windowed to [t_c - 3 t0, t_c + 3 t0] around the exact arrival
  // t_c = t0 + x/c0: wide enough for the dispersed pulse (its high frequencies lag by
  // d (1/c_g - 1/c0)), short enough to exclude the outlet's echo (2 margin / c0 later).
  const double t0 = c.source_delay(), half = 3.0 * t0;
  const double t1 = t0 + p1.x / pr.c0, t2 = t0 + p2.x / pr.c0;
  const int nf = 48;
  for (int m = 1; m <= nf; ++m) {
    const double omega = 2 * pi * pr.fmax * m / nf;
    const std::complex<double> r = dft(p2.p, run.t, omega, t2 - half, t2 + half) *
                                   std::conj(dft(p1.p, run.t, omega, t1 - half, t1 + half)) *
                                   std::polar(1.0, -omega * v.probe_distance / pr.c0);
    const double measured = std::abs(std::arg(r));
    const double k = omega / pr.c0;
    const FullyDiscretePoint fp = fully_discrete_point(mw, s.integrator, cfl, k * s.dx);
    const double predicted = std::abs(v.probe_distance * k * (fp.phase_velocity - 1.0));
    v.measured_error = std::max(v.measured_error, measured);
    v.predicted_error = std::max(v.predicted_error, predicted);
    if (m == nf) {
      v.measured_error_fmax = measured;
      v.predicted_error_fmax = predicted;
    }
  }
  return v;
}

} // namespace sphdrp::plan
