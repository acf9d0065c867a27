// `sphdrp stability`: the exact stability limit of the fully discrete scheme for a kernel (or
// FD stencil), q, lattice and integrator, and the fully discrete dispersion (the SPH symbol
// times the integrator's amplification factor) against k dx and the CFL number (issue 6).
//
//   C_max = nu_max / max_k |Ghat(k)| dx      (nu_max: leapfrog 2, rk4 2 sqrt 2)
//   c_num/c0 = arg(lambda(nu)) / (C k dx),  c_g/c0 = arg(lambda)'(nu) d(kbar dx)/d(k dx),
//   nu = C kbar dx.
// Library: sphdrp/dispersion/{spectral_radius,time_integrator,fully_discrete}.hpp.
// Modes: one operator (--q) gives the limits and, for each integrator and CFL number, the
// dispersion table; --q-min/--q-max/--q-step gives the limits against q instead.

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "sphdrp/dispersion/fully_discrete.hpp"
#include "sphdrp/dispersion/sweep.hpp"

namespace {

using sphdrp::api::Json;

struct StabilityOptions {
  sphdrp::cli::OperatorOptions op;
  sphdrp::cli::OutputOptions out;
  std::string integrator = "all";
  std::vector<double> cfl;          ///< absolute CFL numbers c0 dt/dx
  std::vector<double> cfl_fraction{0.5}; ///< fractions of each integrator's limit
  std::vector<double> kdx;
  int n = 100;
  double kdx_max = 3.14159265358979323846;
  double q_min = 0.0, q_max = 0.0, q_step = 0.0;
  double c0 = 0.0, dx = 0.0;
  CLI::Option* form_opt = nullptr;
  CLI::Option* cfl_opt = nullptr;
  CLI::Option* q_min_opt = nullptr;
  CLI::Option* c0_opt = nullptr;
  CLI::Option* dx_opt = nullptr;
};

std::vector<sphdrp::Integrator> selected_integrators(const std::string& name) {
  if (name == "all") return sphdrp::all_integrators();
  return {sphdrp::parse_integrator(name)};
}

// dt_max = C_max dx / c0 when both are given.
Json dt_max(const StabilityOptions& o, double cfl_max) {
  if (o.c0 > 0.0 && o.dx > 0.0) return cfl_max * o.dx / o.c0;
  return nullptr;
}

void add_symbol_fields(Json& f, const sphdrp::SymbolNormMaximum& s) {
  f["max_symbol_norm"] = s.value;
  f["kdx_at_max_x"] = s.kdx[0];
  f["kdx_at_max_y"] = s.kdx[1];
  f["kdx_at_max_z"] = s.kdx[2];
  f["grid_maximum"] = s.grid_maximum;
  f["upper_bound"] = s.upper_bound;
  f["used_point_group"] = s.used_point_group;
}

sphdrp::api::Document single(const StabilityOptions& o, sphdrp::api::OperatorRequest req) {
  using namespace sphdrp;
  if (o.form_opt->count() == 0) req.form = "acoustic"; // the p-u system propagates with |Ghat|
  const api::ResolvedOperator r = api::resolve(req);
  const StabilityReport rep = stability_report(r.op, r.lattice);
  const ModifiedWavenumber mw(r.op, r.direction, r.form);

  std::vector<double> grid = o.kdx;
  if (grid.empty())
    for (int i = 1; i <= o.n; ++i) grid.push_back(o.kdx_max * i / o.n);
  for (double x : grid)
    if (!(x > 0.0) || !(x <= 3.14159265358979323846 + 1e-12))
      throw std::invalid_argument(fmt::format("--kdx: {} must be in (0, pi]", x));

  api::Document doc;
  doc.metadata = api::metadata_json(
      cli::command_line(),
      Json{{"form", to_string(r.form)},
           {"correction", to_string(r.correction)},
           {"cfl", "C = c0 dt / dx; nu = omega dt = C kbar dx"},
           {"stability", "C_max = nu_max / max_k |Ghat(k)| dx over the Brillouin zone; leapfrog nu_max = 2, "
                         "rk4 nu_max = 2 sqrt(2)"},
           {"velocities", "fully discrete phase_velocity = arg(lambda)/(C k dx), group_velocity = "
                          "d arg(lambda)/dnu * d kbar/dk; semi_* without the integrator; ratios to c0"}});
  doc.fields = r.fields();
  add_symbol_fields(doc.fields, rep.symbol);
  Json limits = Json::array();
  for (const StabilityLimit& l : rep.limits) {
    doc.fields["cfl_max_" + to_string(l.integrator)] = l.cfl_max;
    limits.push_back({{"integrator", to_string(l.integrator)},
                      {"nu_max", l.nu_max},
                      {"cfl_max", l.cfl_max},
                      {"dt_max", dt_max(o, l.cfl_max)}});
  }
  doc.extra["limits"] = limits;

  doc.table_name = "points";
  doc.table.columns = {"integrator",  "cfl",     "cfl_fraction",   "kdx",           "kbar_dx",
                       "nu",          "amplification", "kbar_eff_dx", "phase_velocity", "group_velocity",
                       "semi_phase_velocity", "semi_group_velocity", "stable"};
  for (Integrator integ : selected_integrators(o.integrator)) {
    const double limit = stability_limit_cfl(integ, rep.symbol.value);
    std::vector<double> cfls = o.cfl;
    if (o.cfl_opt->count() == 0) {
      cfls.clear();
      for (double f : o.cfl_fraction) cfls.push_back(f * limit);
    }
    for (double c : cfls)
      for (const FullyDiscretePoint& p : fully_discrete_curve(mw, integ, c, grid))
        doc.table.rows.push_back({to_string(integ), c, c / limit, p.kdx, p.kbar_dx, p.nu, p.amplification,
                                  p.kbar_eff_dx, p.phase_velocity, api::number_or_null(p.group_velocity),
                                  p.semi_phase_velocity, p.semi_group_velocity, p.stable});
  }
  return doc;
}

sphdrp::api::Document against_q(const StabilityOptions& o, sphdrp::api::OperatorRequest req) {
  using namespace sphdrp;
  if (!req.stencil.empty()) throw std::invalid_argument("--q-min: a q sweep needs a kernel, not --stencil");
  if (req.q) throw std::invalid_argument("--q-min: give either --q or --q-min/--q-max/--q-step");
  if (o.form_opt->count() == 0) req.form = "acoustic";
  const std::vector<double> qs = sweep_grid(o.q_min, o.q_max, o.q_step);
  api::Document doc;
  doc.metadata = api::metadata_json(
      cli::command_line(),
      Json{{"correction", req.correction},
           {"stability", "C_max = nu_max / max_k |Ghat(k)| dx over the Brillouin zone; leapfrog nu_max = 2, "
                         "rk4 nu_max = 2 sqrt(2)"}});
  doc.table_name = "limits";
  doc.table.columns = {"q", "neighbours", "max_symbol_norm", "kdx_at_max_x", "kdx_at_max_y", "kdx_at_max_z",
                       "upper_bound", "cfl_max_leapfrog", "cfl_max_rk4"};
  bool first = true;
  for (double q : qs) {
    req.q = q;
    api::ResolvedOperator r;
    try {
      r = api::resolve(req);
    } catch (const std::invalid_argument&) {
      continue; // q <= 1/kappa: no neighbour inside the support (as in `sphdrp sweep`)
    }
    if (first) {
      doc.fields = r.fields();
      doc.fields.erase("q");
      doc.fields.erase("neighbours"); // per q: a table column
      doc.fields["q_min"] = o.q_min;
      doc.fields["q_max"] = o.q_max;
      doc.fields["q_step"] = o.q_step;
      first = false;
    }
    const StabilityReport rep = stability_report(r.op, r.lattice);
    doc.table.rows.push_back({q, r.neighbours, rep.symbol.value, rep.symbol.kdx[0], rep.symbol.kdx[1],
                              rep.symbol.kdx[2], rep.symbol.upper_bound, rep.limits[0].cfl_max,
                              rep.limits[1].cfl_max});
  }
  if (doc.table.rows.empty())
    throw std::invalid_argument("--q-min: no q in the range has a neighbour inside the kernel's support");
  return doc;
}

} // namespace

void register_stability(CLI::App& app) {
  auto opt = std::make_shared<StabilityOptions>();
  CLI::App* sub = app.add_subcommand(
      "stability",
      "exact stability limit C_max = nu_max / max|Ghat| dx (CFL number c0 dt/dx) per kernel, q, lattice and "
      "integrator, and the fully discrete dispersion (symbol x integrator) against k dx and the CFL number. "
      "JSON keys max_symbol_norm, kdx_at_max_*, upper_bound, cfl_max_leapfrog, cfl_max_rk4, limits, points; "
      "with --q-min/--q-max/--q-step the table `limits` against q. --form defaults to acoustic here");
  opt->op.add(*sub);
  opt->form_opt = sub->get_option("--form");
  sub->add_option("--integrator", opt->integrator, "leapfrog, rk4 or all")
      ->check(CLI::IsMember({"leapfrog", "rk4", "all"}))
      ->capture_default_str();
  opt->cfl_opt = sub->add_option("--cfl", opt->cfl, "CFL numbers c0 dt/dx of the dispersion table, finite > 0 "
                                                    "(comma-separated); default: --cfl-fraction of each limit")
                     ->delimiter(',')
                     ->check(sphdrp::cli::positive());
  auto* frac = sub->add_option("--cfl-fraction", opt->cfl_fraction,
                               "fractions of each integrator's C_max (comma-separated, > 0; > 1 shows the growth)")
                   ->delimiter(',')
                   ->check(sphdrp::cli::positive())
                   ->capture_default_str();
  frac->excludes(opt->cfl_opt);
  auto* kdx = sub->add_option("--kdx", opt->kdx, "k dx values in (0, pi], comma-separated")->delimiter(',');
  sub->add_option("--n", opt->n, "number of k dx samples i kdx_max / n, i = 1..n")
      ->check(sphdrp::cli::integer_range(1, 1000000))
      ->capture_default_str()
      ->excludes(kdx);
  sub->add_option("--kdx-max", opt->kdx_max, "end of the k dx grid, in (0, pi]")
      ->check(sphdrp::cli::kdx_range())
      ->excludes(kdx);
  opt->q_min_opt = sub->add_option("--q-min", opt->q_min, "start of a q sweep of the limits, finite > 0")
                       ->check(sphdrp::cli::positive());
  auto* qmax = sub->add_option("--q-max", opt->q_max, "end of the q sweep")->check(sphdrp::cli::positive());
  auto* qstep = sub->add_option("--q-step", opt->q_step, "step of the q sweep")->check(sphdrp::cli::positive());
  opt->q_min_opt->needs(qmax)->needs(qstep);
  qmax->needs(opt->q_min_opt);
  qstep->needs(opt->q_min_opt);
  opt->c0_opt = sub->add_option("--c0", opt->c0, "sound speed (m/s) for dt_max = C_max dx / c0")
                    ->check(sphdrp::cli::positive());
  opt->dx_opt = sub->add_option("--dx", opt->dx, "particle spacing (m) for dt_max")->check(sphdrp::cli::positive());
  opt->c0_opt->needs(opt->dx_opt);
  opt->dx_opt->needs(opt->c0_opt);
  sphdrp::cli::add_output_options(*sub, opt->out);
  sub->callback([opt] {
    const sphdrp::api::OperatorRequest req = opt->op.request();
    const auto doc = opt->q_min_opt->count() > 0 ? against_q(*opt, req) : single(*opt, req);
    sphdrp::cli::emit(doc, opt->out);
  });
}
