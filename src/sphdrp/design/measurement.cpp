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

namespace {

/// The design's resolution criterion (semi- or fully discrete), measured by the one k*dx
/// measurement of dispersion/resolution.hpp.
ResolutionCriterion criterion_of(const DesignRequest& r, double cfl) {
  return ResolutionCriterion{r.criterion, r.tol, pi, r.integrator, cfl, r.accumulated};
}

}  // namespace

DirectionalMinimum fully_discrete_measure(const DesignProblem& pb, const GradientOperator& op) {
  return criterion_of(pb.req, pb.cfl).measure(op, pb.lattice, pb.req.form);
}

double measure_kstar(const DesignProblem& pb, const Kernel& k, double qh) {
  return criterion_of(pb.req, pb.cfl).measure(sph_gradient(k, qh, pb.lattice), pb.lattice, pb.req.form).point.kstar_dx;
}

Worst worst_case(const DesignProblem& pb, const std::vector<double>& p) {
  const Kernel k = make_kernel_for(pb, p);
  Worst w;
  w.kstar = std::numeric_limits<double>::infinity();
  const std::vector<double> qs = pb.robust ? robust_q_samples(pb.q, *pb.req.robust_q) : std::vector<double>{pb.q};
  const ResolutionCriterion rc = criterion_of(pb.req, pb.cfl);
  for (double qh : qs) {
    const DirectionalMinimum m = rc.measure(sph_gradient(k, qh, pb.lattice), pb.lattice, pb.req.form);
    if (m.point.kstar_dx < w.kstar) w = {m.point.kstar_dx, qh, m.theta_deg, m.elevation_deg};
  }
  return w;
}

DesignResult measured_result(const DesignProblem& pb, const std::vector<double>& p, std::optional<double> eta) {
  const DesignRequest& req = pb.req;
  DesignResult out{KernelFile{}, make_kernel_for(pb, p), {}, 0, {}};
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
  const DirectionalMinimum m =
      ResolutionCriterion{criterion, tol, pi, integrator, cfl, accumulated}.measure(op, lattice, form);
  a.kstar_dx = m.point.kstar_dx;
  a.theta_deg = m.theta_deg;
  a.elevation_deg = m.elevation_deg;
  a.ppw = points_per_wavelength(a.kstar_dx);  // resolution.hpp; a kernel file stores infinity as 0
  a.max_symbol_norm = max_symbol_norm(op, lattice);
  if (integrator) a.cfl_limit = stability_limit_cfl(*integrator, a.max_symbol_norm);
  a.neighbours = static_cast<int>(lattice.neighbours(kernel.support_radius(q)).size());
  a.small_k_slope = ModifiedWavenumber(op, Vec3{1.0, 0.0, 0.0}, SymbolForm::directional).small_k_slope();
  return a;
}

}  // namespace sphdrp::design
