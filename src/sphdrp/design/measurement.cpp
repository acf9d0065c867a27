#include "sphdrp/design/measurement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/dispersion/fully_discrete.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/dispersion/resolution.hpp"
#include "sphdrp/dispersion/spectral_radius.hpp"
#include "sphdrp/kernels/spline_kernel.hpp"

namespace sphdrp::design {

namespace detail {

Kernel make_kernel_for(const DesignProblem& pb, const std::vector<double>& p) {
  std::string name = pb.req.name.empty() ? fmt::format("designed_{}", pb.lattice.name()) : pb.req.name;
  std::optional<std::string> integrator;
  std::optional<double> cfl;
  if (pb.req.integrator) {
    integrator = sphdrp::to_string(*pb.req.integrator);
    cfl = pb.cfl;
  }
  return make_spline_kernel(SplineKernelInfo{name, "sphdrp design", {pb.dim}, pb.q, pb.lattice.name(), integrator, cfl},
                            pb.model->knots(p));
}

DirectionalMinimum fully_discrete_measure(const DesignProblem& pb, const GradientOperator& op) {
  const DesignRequest& r = pb.req;
  return r.accumulated
             ? fully_discrete_reach_all_directions(op, pb.lattice, r.form, *r.integrator, pb.cfl, r.tol)
             : fully_discrete_deviating_point_all_directions(op, pb.lattice, r.form, *r.integrator, pb.cfl, r.tol);
}

double measure_kstar(const DesignProblem& pb, const Kernel& k, double qh) {
  const GradientOperator op = sph_gradient(k, qh, pb.lattice);
  if (pb.req.integrator) return fully_discrete_measure(pb, op).point.kstar_dx;
  DeviationSettings s;
  s.criterion = pb.req.criterion;
  s.tol = pb.req.tol;
  if (pb.dim == 1) return deviating_point(op, Vec3{1.0, 0.0, 0.0}, pb.req.form, s).kstar_dx;
  return deviating_point_all_directions(op, pb.lattice, pb.req.form, s).point.kstar_dx;
}

Worst worst_case(const DesignProblem& pb, const std::vector<double>& p) {
  const Kernel k = make_kernel_for(pb, p);
  Worst w;
  w.kstar = std::numeric_limits<double>::infinity();
  const std::vector<double> qs = pb.robust ? robust_q_samples(pb.q, *pb.req.robust_q) : std::vector<double>{pb.q};
  DeviationSettings s;
  s.criterion = pb.req.criterion;
  s.tol = pb.req.tol;
  for (double qh : qs) {
    const GradientOperator op = sph_gradient(k, qh, pb.lattice);
    DirectionalMinimum m;
    if (pb.req.integrator)
      m = fully_discrete_measure(pb, op);
    else if (pb.dim == 1)
      m.point = deviating_point(op, Vec3{1.0, 0.0, 0.0}, pb.req.form, s);
    else
      m = deviating_point_all_directions(op, pb.lattice, pb.req.form, s);
    if (m.point.kstar_dx < w.kstar) w = {m.point.kstar_dx, qh, m.theta_deg, m.elevation_deg};
  }
  return w;
}

DesignResult measured_result(const DesignProblem& pb, const std::vector<double>& p, std::optional<double> eta) {
  const DesignRequest& req = pb.req;
  DesignResult out{KernelFile{}, make_kernel_for(pb, p), {}, 0};
  KernelFile& f = out.file;
  const auto knots = pb.model->knots(p);
  f.name = out.kernel.name();
  f.description = fmt::format("DRP-style SPH kernel designed with sphdrp design for the {} lattice, R = {} dx",
                              pb.lattice.name(), req.radius);
  f.valid_dims = {pb.dim};
  f.support_factor = pb.kappa;
  f.design_q = pb.q;
  f.design_lattice = pb.lattice.name();
  f.design_radius = pb.kappa * pb.q;
  f.knots = knots;
  f.sigma[pb.dim] = out.kernel.sigma(pb.dim);
  f.objective.kind = to_string(req.objective);
  f.objective.criterion = sphdrp::to_string(req.criterion);
  f.objective.tol = req.tol;
  f.objective.form = sphdrp::to_string(req.form);
  f.objective.eta = eta;
  f.objective.directions = static_cast<int>(pb.directions.size());
  f.objective.robust_q = req.robust_q;
  f.objective.consistency = req.consistency;
  f.objective.nonneg = req.nonneg;
  f.objective.max_symbol_norm = req.max_symbol_norm;
  if (req.integrator) {
    f.objective.integrator = sphdrp::to_string(*req.integrator);
    f.objective.cfl = pb.cfl;
    f.objective.accumulated = req.accumulated;
  }
  f.achieved =
      measure(out.kernel, pb.q, pb.lattice, req.criterion, req.tol, req.form, req.integrator, pb.cfl, req.accumulated);
  if (req.integrator && *f.achieved.cfl_limit < pb.cfl)
    throw computation_error(
        fmt::format("design: the designed kernel is unstable at `cfl` {}: its exact limit is C_max = {:.6g} for {} "
                    "(max |Ghat| dx = {:.6g} exceeds the sampled bound between the Brillouin-zone samples)",
                    pb.cfl, *f.achieved.cfl_limit, sphdrp::to_string(*req.integrator), f.achieved.max_symbol_norm));
  if (pb.robust) {
    f.achieved.robust_q_samples = robust_q_samples(pb.q, *req.robust_q);
    double mn = std::numeric_limits<double>::infinity();
    for (double qs : f.achieved.robust_q_samples) {
      const double k = measure_kstar(pb, out.kernel, qs);
      f.achieved.robust_kstar_dx.push_back(k);
      mn = std::min(mn, k);
    }
    f.achieved.robust_min_kstar_dx = mn;
  }
  return out;
}

}  // namespace detail

KernelAchieved measure(const Kernel& kernel, double q, const Lattice& lattice, Criterion criterion, double tol,
                       SymbolForm form, std::optional<Integrator> integrator, double cfl, bool accumulated) {
  KernelAchieved a;
  a.criterion = sphdrp::to_string(criterion);
  a.tol = tol;
  a.form = sphdrp::to_string(form);
  const GradientOperator op = sph_gradient(kernel, q, lattice);
  DeviationSettings s;
  s.criterion = criterion;
  s.tol = tol;
  if (integrator) {
    const DirectionalMinimum m =
        accumulated ? fully_discrete_reach_all_directions(op, lattice, form, *integrator, cfl, tol)
                    : fully_discrete_deviating_point_all_directions(op, lattice, form, *integrator, cfl, tol);
    a.kstar_dx = m.point.kstar_dx;
    a.theta_deg = m.theta_deg;
  } else if (lattice.dim() == 1) {
    a.kstar_dx = deviating_point(op, Vec3{1.0, 0.0, 0.0}, form, s).kstar_dx;
  } else {
    const DirectionalMinimum m = deviating_point_all_directions(op, lattice, form, s);
    a.kstar_dx = m.point.kstar_dx;
    a.theta_deg = m.theta_deg;
    a.elevation_deg = m.elevation_deg;
  }
  a.ppw = points_per_wavelength(a.kstar_dx);  // resolution.hpp; a kernel file stores infinity as 0
  a.max_symbol_norm = max_symbol_norm(op, lattice);
  if (integrator) a.cfl_limit = stability_limit_cfl(*integrator, a.max_symbol_norm);
  a.neighbours = static_cast<int>(lattice.neighbours(kernel.support_radius(q)).size());
  a.small_k_slope = ModifiedWavenumber(op, Vec3{1.0, 0.0, 0.0}, SymbolForm::directional).small_k_slope();
  return a;
}

}  // namespace sphdrp::design
