// `sphdrp plan`: the cheapest kernel, q, dx, dt and integrator whose predicted phase error over
// the propagation distance at f_max stays below --max-phase-error, with the Pareto front of
// predicted error against predicted wall time (issue 6, item 3). Library: sphdrp/plan/.
// JSON keys: recommendation, best_builtin (null with builtin_reason), speedup_vs_builtin,
// front (the Pareto list), infeasible (kernel choices that cannot meet E and why).
// Refuses (exit 2) when no enumerated setting meets E, with the smallest reachable error.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "sphdrp/plan/planner.hpp"
#include "sphdrp/plan/validation.hpp"

namespace {

using sphdrp::api::Json;

struct PlanCliOptions {
  sphdrp::plan::Problem problem;
  int dim = 2;
  std::string lattice;
  std::vector<std::string> kernels;
  std::string kernel_dir;
  std::vector<double> q;
  std::string correction = "both";
  std::vector<std::string> integrators{"leapfrog", "rk4"};
  std::vector<double> cfl_fractions{0.1, 0.2, 0.3, 0.5, 0.7, 0.9};
  double kdx_min = 0.01;
  bool calibrate = false;
  int validate = 0;
  double validate_max_wall = 120.0;
  unsigned threads = 0;
  sphdrp::cli::OutputOptions out;
  CLI::Option* lattice_opt = nullptr;
  CLI::Option* dim_opt = nullptr;
};

Json setting_json(const sphdrp::plan::Setting& s) {
  using sphdrp::api::number_or_null;
  return Json{{"kernel", s.kernel},
              {"kernel_source", s.kernel_source},
              {"builtin", s.builtin},
              {"correction", sphdrp::to_string(s.correction)},
              {"q", s.q},
              {"integrator", sphdrp::to_string(s.integrator)},
              {"dx", s.dx},
              {"dt", s.dt},
              {"cfl", s.cfl},
              {"cfl_fraction", s.cfl_fraction},
              {"cfl_limit", s.cfl_limit},
              {"kdx_max", s.kdx_max},
              {"ppw", s.ppw},
              {"neighbours", s.neighbours},
              {"particles", s.particles},
              {"steps", s.steps},
              {"small_k_slope", s.small_k_slope},
              {"predicted_error", number_or_null(s.predicted_error)},
              {"predicted_wall_s", number_or_null(s.predicted_wall_s)}};
}

// --validate N: N settings of the front (uncorrected kernels: the duct solver has no
// correction; predicted error between E/4 and 2.5 rad, where the measured phase needs no
// unwrapping; predicted wall <= --validate-max-wall), spread evenly, plus the recommendation
// and the best built-in setting when they qualify; each run on the duct (validation.hpp). The
// table becomes `validation`; the front moves to the JSON member `front`.
void validate(const PlanCliOptions& o, const sphdrp::plan::PlanResult& r, const sphdrp::plan::CostModel& cost,
              sphdrp::api::Document& doc) {
  using namespace sphdrp;
  const double e = r.problem.max_phase_error;
  auto qualifies = [&](const plan::Setting& s) {
    return s.correction == Correction::none && s.predicted_wall_s <= o.validate_max_wall &&
           s.predicted_error >= e / 4 && s.predicted_error <= 2.5;
  };
  std::vector<const plan::Setting*> pool;
  for (const auto& s : r.front)
    if (qualifies(s)) pool.push_back(&s);
  std::vector<std::pair<std::string, plan::Setting>> chosen;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(o.validate), pool.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = n == 1 ? 0 : i * (pool.size() - 1) / (n - 1);
    chosen.emplace_back("front", *pool[at]);
  }
  auto add = [&](const char* role, const std::optional<plan::Setting>& s) {
    if (s && s->correction == Correction::none && s->predicted_wall_s <= o.validate_max_wall) chosen.emplace_back(role, *s);
  };
  add("recommendation", r.recommendation);
  add("best_builtin", r.best_builtin);
  if (chosen.empty())
    throw std::invalid_argument(fmt::format(
        "--validate: no front setting qualifies (uncorrected kernel, predicted error in [E/4, 2.5] rad, predicted "
        "wall <= --validate-max-wall {} s)",
        o.validate_max_wall));
  Json front = Json::array();
  for (const auto& row : doc.table.rows) {
    Json obj = Json::object();
    for (std::size_t c = 0; c < doc.table.columns.size(); ++c) obj[doc.table.columns[c]] = row[c];
    front.push_back(obj);
  }
  doc.extra["front"] = front;
  doc.table_name = "validation";
  doc.table.columns = {"role",          "kernel",           "q",
                       "integrator",    "cfl_fraction",     "dx",
                       "dt",            "ppw",              "particles",
                       "steps",         "probe_distance",   "predicted_error",
                       "measured_error", "error_ratio",     "predicted_error_fmax",
                       "measured_error_fmax", "predicted_wall_s", "measured_wall_s",
                       "wall_ratio",    "within_targets"};
  doc.table.rows.clear();
  int within = 0;
  for (const auto& [role, s] : chosen) {
    const plan::ValidationRun v = plan::validate_on_duct(r.problem, s, cost);
    const bool ok = v.error_ratio() <= 1.5 && v.error_ratio() >= 1 / 1.5 && v.wall_ratio() <= 2 && v.wall_ratio() >= 0.5;
    within += ok ? 1 : 0;
    doc.table.rows.push_back({role, s.kernel, s.q, to_string(s.integrator), s.cfl_fraction, s.dx, s.dt, s.ppw,
                              v.particles, v.steps, v.probe_distance, v.predicted_error, v.measured_error,
                              v.error_ratio(), v.predicted_error_fmax, v.measured_error_fmax, v.predicted_wall_s,
                              v.measured_wall_s, v.wall_ratio(), ok});
  }
  doc.fields["validation_runs"] = chosen.size();
  doc.fields["validation_within_targets"] = within;
  doc.metadata["validation"] =
      "duct (sphdrp::acoustics, 1 thread), probes on the axis --distance apart, source bandwidth B = pi fmax; "
      "phase error max over 48 frequencies <= fmax of |arg(P2 conj(P1) exp(-i omega d/c0))|; targets: error ratio "
      "within 1.5x, wall ratio within 2x";
}

sphdrp::api::Document run(PlanCliOptions& o) {
  using namespace sphdrp;
  const Lattice lattice = api::resolve_lattice(o.dim_opt->count() ? std::optional<int>(o.dim) : std::nullopt,
                                               o.lattice_opt->count() ? std::optional<std::string>(o.lattice)
                                                                      : std::nullopt);
  o.problem.lattice = lattice.kind();
  plan::PlanOptions po;
  std::vector<std::string> names = o.kernels;
  if (!o.kernel_dir.empty()) {
    if (!std::filesystem::is_directory(o.kernel_dir))
      throw std::invalid_argument(fmt::format("--kernel-dir: '{}' is not a directory", o.kernel_dir));
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(o.kernel_dir))
      if (e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (names.empty()) names = {"cubic", "quintic", "wendland_c2"};
    names.insert(names.end(), files.begin(), files.end());
  }
  for (const std::string& n : names) {
    auto more = plan::choices_for(n);
    for (auto& ch : more)
      if (ch.builtin && !o.q.empty()) ch.q_values = o.q;
    po.kernels.insert(po.kernels.end(), more.begin(), more.end());
  }
  if (po.kernels.empty() && !o.q.empty()) {
    po.kernels = plan::builtin_choices();
    for (auto& ch : po.kernels) ch.q_values = o.q;
  }
  if (po.kernels.empty() && o.correction != "both") po.kernels = plan::builtin_choices();
  if (o.correction != "both") {
    const Correction keep = parse_correction(o.correction);
    std::erase_if(po.kernels, [&](const plan::KernelChoice& ch) { return ch.correction != keep; });
  }
  po.integrators.clear();
  for (const std::string& i : o.integrators) po.integrators.push_back(parse_integrator(i));
  po.cfl_fractions = o.cfl_fractions;
  po.kdx_min = o.kdx_min;
  po.threads = o.threads;
  if (o.calibrate) po.cost = plan::calibrate_cost_model();
  const plan::PlanResult r = plan::make_plan(o.problem, po);

  api::Document doc;
  doc.metadata = api::metadata_json(
      cli::command_line(),
      Json{{"error_model", "E(dx) = max over 0 < k <= k_max of D k |c_num(k dx)/c0 - 1|, c_num the fully discrete "
                           "phase speed (acoustic symbol along x times the integrator's phase), k_max = 2 pi fmax/c0"},
           {"cost_model", "wall = particles x steps x stages x (t_particle + t_pair x neighbours); particles = "
                          "domain / dx^d, steps = ceil(T / dt), dt = C dx / c0, stages: leapfrog 1, rk4 4"},
           {"cost_provenance", r.cost_provenance},
           {"cfl", "C = c0 dt / dx, a fraction of the exact stability limit (sphdrp stability)"}});
  const auto& p = r.problem;
  doc.fields = Json{{"fmax", p.fmax},
                    {"c0", p.c0},
                    {"distance", p.distance},
                    {"wavelengths", p.distance * p.fmax / p.c0},
                    {"max_phase_error", p.max_phase_error},
                    {"dim", lattice.dim()},
                    {"lattice", lattice.name()},
                    {"domain_measure", p.domain_measure()},
                    {"time_span", p.effective_time_span()},
                    {"combinations", r.combinations},
                    {"cost_t_particle", po.cost.t_particle},
                    {"cost_t_pair", po.cost.t_pair}};
  doc.fields["recommendation"] = setting_json(*r.recommendation);
  doc.fields["best_builtin"] = r.best_builtin ? setting_json(*r.best_builtin) : Json(nullptr);
  doc.fields["builtin_reason"] = r.best_builtin ? Json(nullptr) : Json(r.builtin_reason);
  doc.fields["speedup_vs_builtin"] = r.speedup_vs_builtin ? Json(*r.speedup_vs_builtin) : Json(nullptr);
  doc.table_name = "front";
  doc.table.columns = {"kernel", "q",        "integrator", "cfl_fraction", "dx",       "dt",
                       "ppw",    "particles", "steps",     "predicted_error", "predicted_wall_s"};
  for (const auto& s : r.front)
    doc.table.rows.push_back({s.kernel, s.q, to_string(s.integrator), s.cfl_fraction, s.dx, s.dt, s.ppw, s.particles,
                              s.steps, s.predicted_error, s.predicted_wall_s});
  Json inf = Json::array();
  for (const auto& i : r.infeasible)
    inf.push_back({{"kernel", i.kernel}, {"q", i.q}, {"floor_error", i.floor_error}, {"reason", i.reason}});
  doc.extra["infeasible"] = inf;
  if (o.validate > 0) validate(o, r, po.cost, doc);
  return doc;
}

} // namespace

void register_plan(CLI::App& app) {
  auto o = std::make_shared<PlanCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "resolution planner: the cheapest kernel, q, dx, dt and integrator whose predicted phase error over --distance "
      "at --fmax is <= --max-phase-error; the Pareto front of predicted error against predicted wall time. JSON keys "
      "recommendation, best_builtin (null with builtin_reason), speedup_vs_builtin, front, infeasible");
  sub->add_option("--fmax", o->problem.fmax, "highest frequency of interest (Hz), finite > 0")
      ->required()
      ->check(sphdrp::cli::positive());
  sub->add_option("--c0", o->problem.c0, "sound speed (m/s)")->check(sphdrp::cli::positive())->capture_default_str();
  sub->add_option("--distance", o->problem.distance, "propagation distance (m), finite > 0")
      ->required()
      ->check(sphdrp::cli::positive());
  sub->add_option("--max-phase-error", o->problem.max_phase_error, "E: largest phase error accepted (rad), > 0")
      ->required()
      ->check(sphdrp::cli::positive());
  o->dim_opt = sub->add_option("--dim", o->dim, "dimension 1..3 (default 2)")->check(sphdrp::cli::integer_range(1, 3));
  o->lattice_opt = sub->add_option("--lattice", o->lattice, "line|square|hex|cubic (default by --dim)");
  sub->add_option("--kernels", o->kernels,
                  "kernels to enumerate, comma-separated: built-in names (each with and without the first-moment "
                  "correction) and kernel files *.json (at their design q); default cubic, quintic, wendland_c2")
      ->delimiter(',');
  sub->add_option("--kernel-dir", o->kernel_dir, "also enumerate every *.json kernel file in this directory");
  sub->add_option("--q", o->q, "q values for the built-in kernels, comma-separated (default 0.6, 0.65, ..., 2.5)")
      ->delimiter(',')
      ->check(sphdrp::cli::positive());
  sub->add_option("--correction", o->correction,
                  "which variants of every kernel to enumerate: none, first-moment or both")
      ->check(CLI::IsMember({"none", "first-moment", "both"}))
      ->capture_default_str();
  sub->add_option("--integrators", o->integrators, "leapfrog, rk4 (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember({"leapfrog", "rk4"}))
      ->capture_default_str();
  sub->add_option("--cfl-fractions", o->cfl_fractions, "CFL numbers as fractions of the exact limit, in (0, 1]")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--length", o->problem.length, "domain length along the propagation (m); default --distance")
      ->check(sphdrp::cli::positive());
  sub->add_option("--width", o->problem.width, "domain width (m; 2D, 3D)")
      ->check(sphdrp::cli::positive())
      ->capture_default_str();
  sub->add_option("--depth", o->problem.depth, "domain depth (m; 3D)")->check(sphdrp::cli::positive())->capture_default_str();
  sub->add_option("--time-span", o->problem.time_span, "simulated time (s); default distance / c0")
      ->check(sphdrp::cli::positive());
  sub->add_option("--kdx-min", o->kdx_min, "smallest k_max dx enumerated, in (0, pi)")->capture_default_str();
  sub->add_flag("--calibrate", o->calibrate,
                "time the duct solver now (two short runs, one thread) instead of the built-in cost constants");
  sub->add_option("--validate", o->validate,
                  "run N front settings (and the recommendation and best built-in setting) on the duct and compare "
                  "predicted with measured phase error and wall time; the table becomes `validation`")
      ->check(sphdrp::cli::integer_range(0, 100));
  sub->add_option("--validate-max-wall", o->validate_max_wall, "largest predicted wall time (s) of a validation run")
      ->check(sphdrp::cli::positive())
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "threads for the enumeration (0: all)")
      ->check(sphdrp::cli::integer_range(0, 1024));
  sphdrp::cli::add_output_options(*sub, o->out);
  sub->callback([o] { sphdrp::cli::emit(run(*o), o->out); });
}
