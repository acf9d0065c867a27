#include "sphdrp/acoustics/duct_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <omp.h>

#include "sphdrp/dispersion/spectral_radius.hpp"
#include "sphdrp/dispersion/time_integrator.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp::acoustics {

StabilityReport stability_report(const DuctConfig& c, const GradientOperator& op) {
  StabilityReport r;
  r.max_symbol_norm = max_symbol_norm(op, Lattice(LatticeKind::square));
  r.cfl = c.c0 * c.dt / c.dx;
  r.cfl_limit = stability_limit_cfl(c.integrator, r.max_symbol_norm);
  r.dt_limit = r.cfl_limit * c.dx / c.c0;
  return r;
}

void enforce_stability(const DuctConfig& c, const StabilityReport& r) {
  if (r.stable() || c.allow_unstable) return;
  throw std::invalid_argument(fmt::format(
      "--dt: {:.6g} s exceeds the stability limit {:.6g} s of {} (CFL {:.6g} > {:.6g} = nu_max / max|Ghat|dx, "
      "max|Ghat|dx = {:.6g}); --allow-unstable overrides",
      c.dt, r.dt_limit, to_string(c.integrator), r.cfl, r.cfl_limit, r.max_symbol_norm));
}

namespace {

Kernel resolve_kernel_or_throw(const std::string& name) {
  try {
    return resolve_kernel(name);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("--kernel: {}", e.what()));
  }
}

int resolve_threads(unsigned threads) {
  if (threads > 0) return static_cast<int>(threads);
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

} // namespace

DuctSolver::DuctSolver(const DuctConfig& config)
    : config_(config), kernel_(resolve_kernel_or_throw(config.kernel)) {
  validate(config_);
  if (!kernel_.supports_dim(2))
    throw std::invalid_argument(fmt::format("--kernel: '{}' is not defined in 2D", kernel_.name()));
  symbol_op_ = sph_gradient(kernel_, config_.q, Lattice(LatticeKind::square));
  stability_ = stability_report(config_, symbol_op_);
  enforce_stability(config_, stability_);
  scene_ = std::make_unique<DuctScene>(config_, kernel_.support_factor() * config_.q);
  threads_ = resolve_threads(config_.threads);
  parallel_ = threads_ > 1 && scene_->size() >= 32768;
  op_ = make_operator(config_.op, *scene_, kernel_, config_.q, symbol_op_, config_.threads);
  pulse_ = pulse_of(config_);
  const std::size_t n = scene_->size();
  p_.assign(n, 0.0);
  u_.assign(n, 0.0);
  v_.assign(n, 0.0);
  py_.assign(n - scene_->first_pml(), 0.0);
  gx_.assign(n, 0.0);
  gy_.assign(n, 0.0);
  divx_.assign(n, 0.0);
  divy_.assign(n, 0.0);
  half_decay_.resize(static_cast<std::size_t>(scene_->nx()));
  for (int ix = 0; ix < scene_->nx(); ++ix)
    half_decay_[static_cast<std::size_t>(ix)] = std::exp(-0.5 * scene_->sigma(ix) * config_.dt);
  impose_zone_pressure(p_, 0.0);
  impose_zone_velocity(u_, v_, config_.integrator == Integrator::leapfrog ? -0.5 * config_.dt : 0.0);
}

void DuctSolver::set_state(std::vector<double> p, std::vector<double> u, std::vector<double> v) {
  const std::size_t n = scene_->size();
  if (p.size() != n || u.size() != n || v.size() != n)
    throw std::invalid_argument(fmt::format("set_state: expected {} values per field", n));
  p_ = std::move(p);
  u_ = std::move(u);
  v_ = std::move(v);
  std::fill(py_.begin(), py_.end(), 0.0);
}

void DuctSolver::impose_zone_pressure(std::vector<double>& p, double t) const {
  const DuctScene& s = *scene_;
  for (int ix = 0; ix < s.zone_columns(); ++ix) {
    const double value = pulse_.pressure(t, s.x(ix));
    for (int iy = 0; iy < s.ny(); ++iy) p[s.index(ix, iy)] = value;
  }
}

void DuctSolver::impose_zone_velocity(std::vector<double>& u, std::vector<double>& v, double t) const {
  const DuctScene& s = *scene_;
  for (int ix = 0; ix < s.zone_columns(); ++ix) {
    const double value = pulse_.velocity(t, s.x(ix));
    for (int iy = 0; iy < s.ny(); ++iy) {
      u[s.index(ix, iy)] = value;
      v[s.index(ix, iy)] = 0.0;
    }
  }
}

void DuctSolver::step() {
  if (config_.integrator == Integrator::leapfrog) step_leapfrog();
  else step_rk4();
  ++steps_;
}

void DuctSolver::step_leapfrog() {
  const DuctScene& s = *scene_;
  const double dt = config_.dt, rho = config_.rho0, k = rho * config_.c0 * config_.c0;
  const double t = time();
  const auto first = static_cast<std::ptrdiff_t>(s.first_active());
  const auto pml = static_cast<std::ptrdiff_t>(s.first_pml());
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  const std::size_t ny = static_cast<std::size_t>(s.ny());
  double* p = p_.data();
  double* u = u_.data();
  double* v = v_.data();
  double* py = py_.data();
  const double* gx = gx_.data();
  const double* gy = gy_.data();
  const double* dvx = divx_.data();
  const double* dvy = divy_.data();
  const double* a = half_decay_.data();

  op_->gradient(p, gx_.data(), gy_.data());
#pragma omp parallel for schedule(static) num_threads(threads_) if (parallel_)
  for (std::ptrdiff_t i = first; i < pml; ++i) {
    u[i] -= dt / rho * gx[i];
    v[i] -= dt / rho * gy[i];
  }
#pragma omp parallel for schedule(static) num_threads(threads_) if (parallel_)
  for (std::ptrdiff_t i = pml; i < n; ++i) {
    const double ai = a[static_cast<std::size_t>(i) / ny];
    u[i] = ai * (ai * u[i] - dt / rho * gx[i]);
    v[i] -= dt / rho * gy[i];
  }
  impose_zone_velocity(u_, v_, t + 0.5 * dt);

  op_->divergence(u, v, divx_.data(), divy_.data());
#pragma omp parallel for schedule(static) num_threads(threads_) if (parallel_)
  for (std::ptrdiff_t i = first; i < pml; ++i) p[i] -= dt * k * (dvx[i] + dvy[i]);
#pragma omp parallel for schedule(static) num_threads(threads_) if (parallel_)
  for (std::ptrdiff_t i = pml; i < n; ++i) {
    const double ai = a[static_cast<std::size_t>(i) / ny];
    double& pyi = py[i - pml];
    const double px = ai * (ai * (p[i] - pyi) - dt * k * dvx[i]);
    pyi -= dt * k * dvy[i];
    p[i] = px + pyi;
  }
  impose_zone_pressure(p_, t + dt);
}

void DuctSolver::rhs(const std::vector<double>& p, const std::vector<double>& py, const std::vector<double>& u,
                     const std::vector<double>& v, std::vector<double>& kp, std::vector<double>& kpy,
                     std::vector<double>& ku, std::vector<double>& kv) {
  const DuctScene& s = *scene_;
  const double rho = config_.rho0, k = rho * config_.c0 * config_.c0;
  const auto first = static_cast<std::ptrdiff_t>(s.first_active());
  const auto pml = static_cast<std::ptrdiff_t>(s.first_pml());
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  const std::size_t ny = static_cast<std::size_t>(s.ny());
  op_->gradient(p.data(), gx_.data(), gy_.data());
  op_->divergence(u.data(), v.data(), divx_.data(), divy_.data());
  const double* sg = s.sigma_profile().data();
#pragma omp parallel for schedule(static) num_threads(threads_) if (parallel_)
  for (std::ptrdiff_t i = first; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    kp[iu] = -k * (divx_[iu] + divy_[iu]);
    ku[iu] = -gx_[iu] / rho;
    kv[iu] = -gy_[iu] / rho;
    if (i >= pml) {
      const double sigma = sg[iu / ny];
      const std::size_t j = iu - static_cast<std::size_t>(pml);
      const double px = p[iu] - py[j];
      kpy[j] = -k * divy_[iu];
      kp[iu] = -k * divx_[iu] - sigma * px + kpy[j]; // d(p_x + p_y)/dt
      ku[iu] -= sigma * u[iu];
    }
  }
  // Zone rows are imposed, not integrated.
  for (std::ptrdiff_t i = 0; i < first; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    kp[iu] = ku[iu] = kv[iu] = 0.0;
  }
}

void DuctSolver::step_rk4() {
  const std::size_t n = scene_->size(), npml = py_.size();
  const double dt = config_.dt, t = time();
  auto ensure = [](std::vector<double>& w, std::size_t m) { if (w.size() != m) w.assign(m, 0.0); };
  for (auto* w : {&p0_, &u0_, &v0_, &ps_, &us_, &vs_, &kp_, &ku_, &kv_, &ap_, &au_, &av_}) ensure(*w, n);
  for (auto* w : {&py0_, &pys_, &kpy_, &apy_}) ensure(*w, npml);
  p0_ = p_; u0_ = u_; v0_ = v_; py0_ = py_;
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  std::fill(ap_.begin(), ap_.end(), 0.0);
  std::fill(au_.begin(), au_.end(), 0.0);
  std::fill(av_.begin(), av_.end(), 0.0);
  std::fill(apy_.begin(), apy_.end(), 0.0);
  for (int stage = 0; stage < 4; ++stage) {
    const double h = c[stage] * dt;
    if (stage == 0) {
      ps_ = p0_; us_ = u0_; vs_ = v0_; pys_ = py0_;
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        ps_[i] = p0_[i] + h * kp_[i];
        us_[i] = u0_[i] + h * ku_[i];
        vs_[i] = v0_[i] + h * kv_[i];
      }
      for (std::size_t j = 0; j < npml; ++j) pys_[j] = py0_[j] + h * kpy_[j];
    }
    impose_zone_pressure(ps_, t + h);
    impose_zone_velocity(us_, vs_, t + h);
    rhs(ps_, pys_, us_, vs_, kp_, kpy_, ku_, kv_);
    for (std::size_t i = 0; i < n; ++i) {
      ap_[i] += b[stage] * kp_[i];
      au_[i] += b[stage] * ku_[i];
      av_[i] += b[stage] * kv_[i];
    }
    for (std::size_t j = 0; j < npml; ++j) apy_[j] += b[stage] * kpy_[j];
  }
  for (std::size_t i = 0; i < n; ++i) {
    p_[i] = p0_[i] + dt * ap_[i];
    u_[i] = u0_[i] + dt * au_[i];
    v_[i] = v0_[i] + dt * av_[i];
  }
  for (std::size_t j = 0; j < npml; ++j) py_[j] = py0_[j] + dt * apy_[j];
  impose_zone_pressure(p_, t + dt);
  impose_zone_velocity(u_, v_, t + dt);
}

double DuctSolver::acoustic_energy() const {
  const double vol = config_.dx * config_.dx, rho = config_.rho0, k = rho * config_.c0 * config_.c0;
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += p_[i] * p_[i] / (2.0 * k) + 0.5 * rho * (u_[i] * u_[i] + v_[i] * v_[i]);
  return e * vol;
}

std::string DuctSolver::check_blowup() const {
  const DuctScene& s = *scene_;
  const double bound = config_.blowup_factor * config_.amplitude;
  const std::size_t n = p_.size(), pml = s.first_pml();
  auto where = [&](std::size_t i) {
    return fmt::format("particle {} (x {:.4g} m, y {:.4g} m)", i, s.x(s.column(i)), s.y(s.row(i)));
  };
  double pmax = 0.0;
  std::size_t imax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::abs(p_[i]);
    // !(a <= inf) is true for NaN: non-finite p, u, v in one branch-free test per particle.
    if (!(a <= std::numeric_limits<double>::max()) || !std::isfinite(u_[i] + v_[i]) ||
        (i >= pml && !std::isfinite(py_[i - pml]))) {
      const char* f = !std::isfinite(p_[i]) ? "p" : !std::isfinite(u_[i]) ? "u" : !std::isfinite(v_[i]) ? "v" : "p_y";
      return fmt::format("non-finite {} at {}", f, where(i));
    }
    if (a > pmax) {
      pmax = a;
      imax = i;
    }
  }
  if (pmax > bound)
    return fmt::format("max |p| = {:.4g} Pa > {:g} x A = {:.4g} Pa at {}", pmax, config_.blowup_factor, bound,
                       where(imax));
  return {};
}

double DuctSolver::bytes_per_step() const {
  const double n = static_cast<double>(scene_->size());
  const int stages = config_.integrator == Integrator::leapfrog ? 1 : 4;
  // Leapfrog updates: u, v (read u, v, gx, gy; write u, v) and p (read p, div_x, div_y; write p).
  const double updates = config_.integrator == Integrator::leapfrog ? n * (48.0 + 32.0) : n * 8.0 * 3.0 * 12.0;
  return stages * op_->bytes_per_application_pair() + updates;
}

RunResult run(DuctSolver& solver, const RunCallbacks& cb) {
  using clock = std::chrono::steady_clock;
  const DuctConfig& c = solver.config();
  const DuctScene& s = solver.scene();
  const double t_end = c.effective_t_end();
  const long steps = std::max(1L, static_cast<long>(std::ceil(t_end / c.dt - 1e-9)));
  RunResult r;
  r.steps = steps;
  r.steps_planned = steps;
  for (const auto& pr : c.effective_probes()) {
    ProbeSeries ps;
    ps.requested = pr;
    ps.index = s.nearest(pr.x, pr.y);
    ps.x = s.x(s.column(ps.index));
    ps.y = s.y(s.row(ps.index));
    ps.p.reserve(static_cast<std::size_t>(steps));
    ps.u.reserve(static_cast<std::size_t>(steps) + 1);
    ps.v.reserve(static_cast<std::size_t>(steps) + 1);
    r.probes.push_back(std::move(ps));
  }
  const bool leapfrog = c.integrator == Integrator::leapfrog;
  const auto start = clock::now();
  const long report_every = std::max(1L, steps / 20);
  for (long n = 0; n < steps; ++n) {
    r.t.push_back(solver.time());
    for (auto& ps : r.probes) {
      ps.p.push_back(solver.p()[ps.index]);
      ps.u.push_back(solver.u()[ps.index]);
      ps.v.push_back(solver.v()[ps.index]);
    }
    if (cb.snapshot && c.vtk_every > 0 && n % c.vtk_every == 0) cb.snapshot(solver);
    solver.step();
    if ((n + 1) % blowup_check_interval == 0 || n + 1 == steps) {
      const std::string why = solver.check_blowup();
      if (!why.empty()) {
        const StabilityReport& st = solver.stability();
        r.complete = false;
        r.steps = n + 1;
        r.stopped_reason = fmt::format("blow-up at step {} (t = {:.6g} s): {}; CFL used {:.6g}, computed limit {:.6g}",
                                       n + 1, solver.time(), why, st.cfl, st.cfl_limit);
        break;
      }
    }
    if (cb.progress && ((n + 1) % report_every == 0 || n + 1 == steps))
      cb.progress(n + 1, steps, std::chrono::duration<double>(clock::now() - start).count());
  }
  r.wall_s = std::chrono::duration<double>(clock::now() - start).count();
  if (cb.snapshot && c.vtk_every > 0) cb.snapshot(solver);
  if (leapfrog) {
    // u recorded at n is u^{n-1/2}; append u^{N-1/2} and average neighbours to get u(t_n).
    for (auto& ps : r.probes) {
      ps.u.push_back(solver.u()[ps.index]);
      ps.v.push_back(solver.v()[ps.index]);
      for (std::size_t k = 0; k + 1 < ps.u.size(); ++k) {
        ps.u[k] = 0.5 * (ps.u[k] + ps.u[k + 1]);
        ps.v[k] = 0.5 * (ps.v[k] + ps.v[k + 1]);
      }
      ps.u.pop_back();
      ps.v.pop_back();
    }
  }
  return r;
}

ReferenceReflection reference_reflection(const DuctConfig& config, const RunResult& result) {
  DuctConfig ref = config;
  const auto probes = config.effective_probes();
  double x_max = 0.0;
  for (const auto& p : probes) x_max = std::max(x_max, p.x);
  // The rigid end's echo reaches x at t0 + (2 L - x)/c0 at its peak and t0 earlier at 1.6e-9 A:
  // 2 L - x_max > c0 t_end keeps it out of the record; add a margin of 10 dx.
  const double t_end = config.effective_t_end();
  ref.length = std::max(config.length, 0.5 * (config.c0 * t_end + x_max) + 10.0 * config.dx);
  ref.pml_layers = 0;
  ref.vtk_every = 0;
  ref.probes = probes;
  ref.t_end = t_end;
  DuctSolver solver(ref);
  const RunResult r = run(solver);
  ReferenceReflection out;
  out.reference_length = solver.scene().duct_length();
  for (std::size_t i = 0; i < r.probes.size() && i < result.probes.size(); ++i) {
    const auto& a = result.probes[i].p;
    const auto& b = r.probes[i].p;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
      out.reflection = std::max(out.reflection, std::abs(a[k] - b[k]) / config.amplitude);
  }
  return out;
}

} // namespace sphdrp::acoustics
