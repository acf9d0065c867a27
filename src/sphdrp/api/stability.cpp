#include "sphdrp/api/stability.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/dispersion/fully_discrete.hpp"
#include "sphdrp/dispersion/sweep.hpp"

namespace sphdrp::api {

namespace {

// CLI11's wording for Option::excludes and Option::needs, so that the message does not depend
// on which front end found the conflict.
void excludes(bool first_given, const char* first, bool second_given, const char* second) {
  if (first_given && second_given) throw invalid_input("", fmt::format("`{}` excludes `{}`", first, second));
}
void requires_(bool given, const char* name, bool other_given, const char* other) {
  if (given && !other_given) throw invalid_input("", fmt::format("`{}` requires `{}`", name, other));
}

std::vector<Integrator> selected_integrators(const std::string& name) {
  if (name == "all") return all_integrators();
  return {parse_integrator(name)};
}

// dt_max = C_max dx / c0 when both are given.
Json dt_max(const StabilityRequest& req, double cfl_max) {
  if (req.c0 && req.dx) return cfl_max * *req.dx / *req.c0;
  return nullptr;
}

void add_symbol_fields(Json& f, const SymbolNormMaximum& s) {
  f["max_symbol_norm"] = s.value;
  f["kdx_at_max_x"] = s.kdx[0];
  f["kdx_at_max_y"] = s.kdx[1];
  f["kdx_at_max_z"] = s.kdx[2];
  f["grid_maximum"] = s.grid_maximum;
  f["upper_bound"] = s.upper_bound;
  f["used_point_group"] = s.used_point_group;
}

const char* stability_text() {
  return "C_max = nu_max / max_k |Ghat(k)| dx over the Brillouin zone; leapfrog nu_max = 2, rk4 nu_max = 2 sqrt(2)";
}

// One operator: the limits and the fully discrete dispersion table.
Document single(const StabilityRequest& req, const std::string& command_line) {
  const ResolvedOperator r = resolve(req.op);
  const StabilityReport rep = stability_report(r.op, r.lattice);
  const ModifiedWavenumber mw(r.op, r.direction, r.form);

  std::vector<double> grid = req.kdx;
  if (grid.empty()) {
    const int n = req.n.value_or(100);
    const double kdx_max = req.kdx_max.value_or(pi);
    for (int i = 1; i <= n; ++i) grid.push_back(kdx_max * i / n);
  }

  Document doc;
  doc.metadata =
      metadata_json(command_line, Json{{"form", to_string(r.form)},
                                       {"correction", to_string(r.correction)},
                                       {"cfl", "C = c0 dt / dx; nu = omega dt = C kbar dx"},
                                       {"stability", stability_text()},
                                       {"velocities",
                                        "fully discrete phase_velocity = arg(lambda)/(C k dx), group_velocity = "
                                        "d arg(lambda)/dnu * d kbar/dk; semi_* without the integrator; ratios to c0"}});
  add_design(doc, r.design, r.warnings());
  doc.fields = r.fields();
  add_symbol_fields(doc.fields, rep.symbol);
  Json limits = Json::array();
  for (const StabilityLimit& l : rep.limits) {
    doc.fields["cfl_max_" + to_string(l.integrator)] = l.cfl_max;
    limits.push_back({{"integrator", to_string(l.integrator)},
                      {"nu_max", l.nu_max},
                      {"cfl_max", l.cfl_max},
                      {"dt_max", dt_max(req, l.cfl_max)}});
  }
  doc.extra["limits"] = limits;

  doc.table_name = "points";
  doc.table.columns = {"integrator",
                       "cfl",
                       "cfl_fraction",
                       "kdx",
                       "kbar_dx",
                       "nu",
                       "amplification",
                       "kbar_eff_dx",
                       "phase_velocity",
                       "group_velocity",
                       "semi_phase_velocity",
                       "semi_group_velocity",
                       "stable"};
  const std::vector<double> fractions = req.cfl_fraction.value_or(std::vector<double>{0.5});
  for (Integrator integ : selected_integrators(req.integrator)) {
    const double limit = stability_limit_cfl(integ, rep.symbol.value);
    std::vector<double> cfls = req.cfl;
    if (cfls.empty())
      for (double f : fractions) cfls.push_back(f * limit);
    for (double c : cfls)
      for (const FullyDiscretePoint& p : fully_discrete_curve(mw, integ, c, grid))
        doc.table.rows.push_back({to_string(integ), c, c / limit, p.kdx, p.kbar_dx, p.nu, p.amplification,
                                  p.kbar_eff_dx, p.phase_velocity, number_or_null(p.group_velocity),
                                  p.semi_phase_velocity, p.semi_group_velocity, p.stable});
  }
  return doc;
}

// The limits against q (table `limits`).
Document against_q(const StabilityRequest& req, const std::string& command_line) {
  OperatorRequest op = req.op;
  const double q_min = *req.q_min, q_max = *req.q_max, q_step = *req.q_step;
  const std::vector<double> qs = sweep_grid(q_min, q_max, q_step);
  Document doc;
  doc.metadata = metadata_json(command_line, Json{{"correction", op.correction}, {"stability", stability_text()}});
  doc.table_name = "limits";
  doc.table.columns = {
      "q",           "neighbours",       "max_symbol_norm", "kdx_at_max_x", "kdx_at_max_y", "kdx_at_max_z",
      "upper_bound", "cfl_max_leapfrog", "cfl_max_rk4"};
  bool first = true;
  for (double q : qs) {
    op.q = q;
    ResolvedOperator r;
    try {
      r = resolve(op);
    } catch (const invalid_input& e) {
      // q <= 1/kappa: no neighbour inside the support (as in `sphdrp sweep`). A singular first
      // moment (parameter "correction") is an answer about the kernel, not a q to skip.
      if (e.parameter() == "correction") throw;
      continue;
    }
    if (first) {
      // The q is swept (no q warning); a lattice other than a kernel file's design is one.
      std::vector<std::string> warnings;
      if (r.lattice_warning) warnings.push_back(*r.lattice_warning);
      add_design(doc, r.design, warnings);
      doc.fields = r.fields();
      doc.fields.erase("q");
      doc.fields.erase("neighbours");  // per q: a table column
      doc.fields["q_min"] = q_min;
      doc.fields["q_max"] = q_max;
      doc.fields["q_step"] = q_step;
      first = false;
    }
    const StabilityReport rep = stability_report(r.op, r.lattice);
    doc.table.rows.push_back({q, r.neighbours, rep.symbol.value, rep.symbol.kdx[0], rep.symbol.kdx[1],
                              rep.symbol.kdx[2], rep.symbol.upper_bound, rep.limits[0].cfl_max, rep.limits[1].cfl_max});
  }
  if (doc.table.rows.empty())
    throw invalid_input("q_min", "no q in the range has a neighbour inside the kernel's support");
  return doc;
}

}  // namespace

void validate(const StabilityRequest& req) {
  // Values first, in the CLI's option order; then the relations between options, option by
  // option in the same order (CLI11: required, needs, excludes of each given option).
  check_values(req.op);
  if (req.integrator != "all" && req.integrator != "leapfrog" && req.integrator != "rk4")
    throw invalid_input("integrator", fmt::format("unknown '{}'; valid: leapfrog, rk4, all", req.integrator));
  // Bounded, so that a CFL number (a fraction times the limit) is finite and the amplification
  // |g|^steps stays a number: 100 is far past any integrator's limit (leapfrog 2, RK4 2.83).
  auto in_range = [](const char* name, double v) {
    if (!std::isfinite(v) || !(v > 0.0) || v > 100.0)
      throw invalid_input(name, fmt::format("{} must be finite and in (0, 100]", v));
  };
  for (double c : req.cfl) in_range("cfl", c);
  if (req.cfl_fraction)
    for (double f : *req.cfl_fraction) in_range("cfl_fraction", f);
  for (double x : req.kdx)
    if (!(x > 0.0) || !(x <= pi + 1e-12)) throw invalid_input("kdx", fmt::format("{} must be in (0, pi]", x));
  if (req.n && (*req.n < 1 || *req.n > 1000000))
    throw invalid_input("n", fmt::format("{} is outside 1..1000000", *req.n));
  if (req.kdx_max && (!std::isfinite(*req.kdx_max) || !(*req.kdx_max > 0.0) || !(*req.kdx_max <= pi)))
    throw invalid_input("kdx_max", fmt::format("{} must be finite and in (0, pi]", *req.kdx_max));
  if (req.q_min) require_q("q_min", *req.q_min);
  if (req.q_max) require_q("q_max", *req.q_max);
  if (req.q_step) require_finite_positive("q_step", *req.q_step);
  if (req.c0) require_finite_positive("c0", *req.c0);
  if (req.dx) require_finite_positive("dx", *req.dx);
  check_exclusions(req.op);
  excludes(!req.cfl.empty(), "cfl", req.cfl_fraction.has_value(), "cfl_fraction");
  excludes(!req.kdx.empty(), "kdx", req.n.has_value(), "n");
  excludes(!req.kdx.empty(), "kdx", req.kdx_max.has_value(), "kdx_max");
  requires_(req.q_min.has_value(), "q_min", req.q_max.has_value(), "q_max");
  requires_(req.q_min.has_value(), "q_min", req.q_step.has_value(), "q_step");
  requires_(req.q_max.has_value(), "q_max", req.q_min.has_value(), "q_min");
  requires_(req.q_step.has_value(), "q_step", req.q_min.has_value(), "q_min");
  requires_(req.c0.has_value(), "c0", req.dx.has_value(), "dx");
  requires_(req.dx.has_value(), "dx", req.c0.has_value(), "c0");
  if (req.q_min) {
    if (!req.op.stencil.empty()) throw invalid_input("q_min", "a q sweep needs a kernel, not `stencil`");
    if (req.op.q) throw invalid_input("q_min", "give either `q` or `q_min`/`q_max`/`q_step`");
  }
}

Document stability(const StabilityRequest& req, const std::string& command_line) {
  validate(req);
  return req.q_min ? against_q(req, command_line) : single(req, command_line);
}

}  // namespace sphdrp::api

namespace sphdrp::api {

const FieldTable<StabilityRequest>& stability_fields() {
  using R = StabilityRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{"stability",
                    "exact stability limit C_max = nu_max / max|Ghat| dx (CFL number c0 dt/dx) per kernel, q, lattice "
                    "and integrator, and the fully discrete dispersion (symbol x integrator) against k dx and the CFL "
                    "number. JSON keys max_symbol_norm, kdx_at_max_*, upper_bound, cfl_max_leapfrog, cfl_max_rk4, "
                    "limits, points; with `q_min`/`q_max`/`q_step` the table `limits` against q. `form` defaults to "
                    "acoustic here",
                    {}};
    add_operator_fields(t.fields, true, true, "acoustic");
    auto add = [&](FieldInfo info, auto member) { t.fields.push_back(bind<R>(std::move(info), member)); };
    add(
        {.name = "integrator", .help = "time integrator", .range = "leapfrog, rk4, all"},
        [](auto& r) -> auto& { return r.integrator; });
    add(
        {.name = "cfl",
         .help = "CFL numbers c0 dt/dx of the dispersion table (comma-separated)",
         .range = "each finite, in (0, 100]",
         .excludes = {"cfl_fraction"},
         .default_note = "`cfl_fraction` of each limit"},
        [](auto& r) -> auto& { return r.cfl; });
    add(
        {.name = "cfl_fraction",
         .help = "fractions of each integrator's C_max (comma-separated; > 1 shows the growth)",
         .range = "each finite, in (0, 100]",
         .default_note = "0.5"},
        [](auto& r) -> auto& { return r.cfl_fraction; });
    add(
        {.name = "kdx",
         .help = "k dx values, comma-separated",
         .range = "each in (0, pi]",
         .excludes = {"n", "kdx_max"},
         .default_note = "the grid i kdx_max / n"},
        [](auto& r) -> auto& { return r.kdx; });
    add(
        {.name = "n",
         .help = "number of k dx samples i kdx_max / n, i = 1..n",
         .range = "an integer in 1..1000000",
         .default_note = "100"},
        [](auto& r) -> auto& { return r.n; });
    add(
        {.name = "kdx_max", .help = "end of the k dx grid", .range = "in (0, pi]", .default_note = "pi"},
        [](auto& r) -> auto& { return r.kdx_max; });
    add(
        {.name = "q_min",
         .help = "start of a q sweep of the limits (needs `q_max` and `q_step`)",
         .range = "> 0",
         .default_note = "no sweep"},
        [](auto& r) -> auto& { return r.q_min; });
    add(
        {.name = "q_max", .help = "end of the q sweep", .range = "> 0", .default_note = "no sweep"},
        [](auto& r) -> auto& { return r.q_max; });
    add(
        {.name = "q_step", .help = "step of the q sweep", .range = "> 0", .default_note = "no sweep"},
        [](auto& r) -> auto& { return r.q_step; });
    add(
        {.name = "c0",
         .help = "sound speed (m/s) for dt_max = C_max dx / c0 (needs `dx`)",
         .range = "> 0",
         .default_note = "no dt_max"},
        [](auto& r) -> auto& { return r.c0; });
    add(
        {.name = "dx",
         .help = "particle spacing (m) for dt_max (needs `c0`)",
         .range = "> 0",
         .default_note = "no dt_max"},
        [](auto& r) -> auto& { return r.dx; });
    return t;
  }();
  return tbl;
}

}  // namespace sphdrp::api
