#include "sphdrp/api/converge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "sphdrp/acoustics/duct_config.hpp"
#include "sphdrp/acoustics/duct_solver.hpp"
#include "sphdrp/api/duct.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"

namespace sphdrp::api {

namespace ac = sphdrp::acoustics;

namespace {

/// The duct options a study passes on as given (their FieldInfo is the duct table's).
/// The duct options after `ratio`, in table order, with the help that replaces the duct's.
const std::vector<std::pair<std::string, std::string>>& converge_duct_options_after_dx() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"correction", ""},
      {"length", ""},
      {"height", ""},
      {"pml_layers", ""},
      {"pml_alpha", ""},
      {"probe", "probe X,Y in metres (repeatable); the errors are those of the first"},
      {"t_end", ""},
      {"amplitude", ""},
      {"bandwidth", "Gaussian bandwidth B (1/s) of the pulse p = A exp(-(B (t - t0 - x/c0))^2)"},
      {"c0", ""},
      {"rho0", ""},
      {"threads", ""}};
  return names;
}

Json converge_value_json(const Value& v) {
  return std::visit(
      [](const auto& x) -> Json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>)
          return number_or_null(x);
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          Json a = Json::array();
          for (double d : x) a.push_back(number_or_null(d));
          return a;
        } else
          return Json(x);
      },
      v);
}

const Value* converge_given(const Given& given, const std::string& name) {
  for (const auto& [n, v] : given)
    if (n == name) return &v;
  return nullptr;
}

/// A duct field passed on as given: same name, help, range and default as `sphdrp duct`'s.
/// `help`, when given, replaces the duct's where it names what this command does not have (a
/// TOML file, `dt`, `source`).
Field<ConvergeRequest> converge_passed_on(const std::string& name, const std::string& help = "") {
  const auto* f = ac::duct_fields().find(name);
  FieldInfo info = f->info;
  info.toml = false;
  if (!help.empty()) info.help = help;
  return custom<ConvergeRequest>(
      info,
      [name](ConvergeRequest& r, const Value& v) {
        for (auto& [n, old] : r.duct)
          if (n == name) {
            old = v;
            return;
          }
        r.duct.emplace_back(name, v);
      },
      [name, info](const ConvergeRequest& r) {
        const Value* v = converge_given(r.duct, name);
        return v != nullptr ? FieldJson(converge_value_json(*v)) : info.default_value;
      });
}

/// The option of this request that sets a level's dx (for a refusal of that level).
std::string dx_option(const ConvergeRequest& req, std::size_t level) {
  if (req.dx) return "dx";
  return level == 0 ? "dx_max" : "levels";
}

/// A duct refusal for level (q, dx) rethrown naming this request's option.
[[noreturn]] void converge_refuse(const ConvergeRequest& req, const invalid_input& e, std::size_t level, double dx,
                                  std::size_t levels, const std::optional<double>& q) {
  std::string p = e.parameter();
  if (p == "dx" || (p == "t_end" && converge_given(req.duct, "t_end") == nullptr))
    p = dx_option(req, level);
  else if (p == "dt")
    p = "cfl";
  else if (p == "length" || p == "height")
    p = converge_given(req.duct, p) != nullptr ? p : dx_option(req, level);
  const std::string where = q ? fmt::format("the run at q {} and dx {} m (level {} of {})", *q, dx, level + 1, levels)
                              : fmt::format("the run at dx {} m (level {} of {})", dx, level + 1, levels);
  throw invalid_input(p, fmt::format("{}: {}", where, e.detail()));
}

double converge_c0(const ConvergeRequest& req) {
  if (const Value* v = converge_given(req.duct, "c0")) return detail::to_real(*v, ac::duct_fields().find("c0")->info);
  return ac::DuctConfig{}.c0;
}

/// log(a_prev / a) / log(dx_prev / dx), null unless both errors are finite and > 0.
Json converge_order(double e_prev, double e, double dx_prev, double dx) {
  if (!(std::isfinite(e_prev) && std::isfinite(e) && e_prev > 0.0 && e > 0.0)) return nullptr;
  return number_or_null(std::log(e_prev / e) / std::log(dx_prev / dx));
}

struct ConvergeRow {
  double q = 0.0, dx = 0.0, dt = 0.0;
  long long particles = 0, steps = 0;
  double measured = 0.0, predicted = 0.0, prediction_rel_diff = 0.0, cfl_limit = 0.0, wall_s = 0.0;
};

/// The dx where the ordering of two q's errors reverses, interpolated in log e against log dx
/// between the first two successive levels where the sign of log e_a - log e_b changes.
Json converge_crossing(const std::vector<const ConvergeRow*>& a, const std::vector<const ConvergeRow*>& b,
                       bool predicted) {
  const std::size_t n = std::min(a.size(), b.size());
  auto diff = [&](std::size_t i) {
    const double ea = predicted ? a[i]->predicted : a[i]->measured;
    const double eb = predicted ? b[i]->predicted : b[i]->measured;
    return ea > 0.0 && eb > 0.0 ? std::log(ea) - std::log(eb) : std::nan("");
  };
  for (std::size_t i = 1; i < n; ++i) {
    const double d0 = diff(i - 1), d1 = diff(i);
    if (!std::isfinite(d0) || !std::isfinite(d1) || d0 == 0.0 || (d0 > 0.0) == (d1 > 0.0)) continue;
    const double t = d0 / (d0 - d1);
    const double l0 = std::log(a[i - 1]->dx), l1 = std::log(a[i]->dx);
    return Json{{"dx", std::exp(l0 + t * (l1 - l0))}, {"between", Json::array({a[i - 1]->dx, a[i]->dx})}};
  }
  return nullptr;
}

}  // namespace

std::vector<double> converge_dx(const ConvergeRequest& req) {
  std::vector<double> dx;
  if (req.dx) {
    dx = *req.dx;
    if (dx.empty()) throw invalid_input("dx", "give at least one value; valid: each finite > 0, coarse to fine");
    if (dx.size() > static_cast<std::size_t>(max_converge_levels))
      throw invalid_input("dx", fmt::format("{} values; at most {}", dx.size(), max_converge_levels));
    for (std::size_t i = 0; i < dx.size(); ++i) {
      if (!std::isfinite(dx[i]) || !(dx[i] > 0.0))
        throw invalid_input("dx", fmt::format("{} must be finite and > 0", dx[i]));
      if (i > 0 && dx[i] == dx[i - 1]) throw invalid_input("dx", fmt::format("{} is given twice", dx[i]));
      if (i > 0 && dx[i] > dx[i - 1])
        throw invalid_input(
            "dx", fmt::format("{} follows {}: give the values coarse to fine (decreasing)", dx[i], dx[i - 1]));
    }
    return dx;
  }
  const double dx_max = req.dx_max.value_or(ac::DuctConfig{}.dx);
  const int levels = req.levels.value_or(3);
  const double ratio = req.ratio.value_or(2.0);
  if (!std::isfinite(dx_max) || !(dx_max > 0.0))
    throw invalid_input("dx_max", fmt::format("{} must be finite and > 0", dx_max));
  if (levels < 1 || levels > max_converge_levels)
    throw invalid_input("levels", fmt::format("{} is outside 1..{}", levels, max_converge_levels));
  if (!std::isfinite(ratio) || !(ratio > 1.0) || ratio > 16.0)
    throw invalid_input("ratio", fmt::format("{} is outside (1, 16]", ratio));
  for (int i = 0; i < levels; ++i) dx.push_back(dx_max / std::pow(ratio, i));
  return dx;
}

Document converge(const ConvergeRequest& req, const std::string& command_line) {
  const std::vector<double> dxs = converge_dx(req);
  std::vector<std::optional<double>> qs;
  if (req.q) {
    if (req.q->empty()) throw invalid_input("q", fmt::format("give at least one value; valid: {}", q_range));
    if (req.q->size() > 8) throw invalid_input("q", fmt::format("{} values; at most 8", req.q->size()));
    for (std::size_t i = 0; i < req.q->size(); ++i) {
      require_q("q", (*req.q)[i]);
      for (std::size_t j = 0; j < i; ++j)
        if ((*req.q)[j] == (*req.q)[i]) throw invalid_input("q", fmt::format("{} is given twice", (*req.q)[i]));
      qs.emplace_back((*req.q)[i]);
    }
  } else {
    qs.emplace_back(std::nullopt);
  }
  const double cfl = req.cfl.value_or(table1_cfl);
  if (!std::isfinite(cfl) || !(cfl > 0.0)) throw invalid_input("cfl", fmt::format("{} must be finite and > 0", cfl));
  // c0 sets every level's dt = C dx / c0: checked here, as the duct checks it, so that a bad c0
  // is not reported as the dt (`cfl`) it makes.
  const double c0 = converge_c0(req);
  require_finite_positive("c0", c0);
  if (c0 < min_physical_scale || c0 > max_physical_scale)
    throw invalid_input("c0", fmt::format("{} is outside [1e-12, 1e12]", c0));

  // Every level resolved (ranges, memory) and every q's stability checked before the first run.
  std::vector<std::vector<ac::DuctConfig>> configs(qs.size());
  std::vector<double> cfl_limit(qs.size(), 0.0);
  std::vector<std::string> warnings;
  for (std::size_t iq = 0; iq < qs.size(); ++iq) {
    for (std::size_t il = 0; il < dxs.size(); ++il) {
      Given g = req.duct;
      if (qs[iq]) g.emplace_back("q", *qs[iq]);
      g.emplace_back("dx", dxs[il]);
      g.emplace_back("dt", cfl * dxs[il] / c0);
      g.emplace_back("quiet", true);
      try {
        configs[iq].push_back(ac::resolve_config(g));
      } catch (const invalid_input& e) {
        converge_refuse(req, e, il, dxs[il], dxs.size(), qs[iq]);
      }
      for (const auto& w : configs[iq].back().warnings)
        if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
    }
    try {  // the coarsest solver: the stability limit (and the RK4 PML check), as `sphdrp duct` refuses
      const ac::DuctSolver probe_solver(configs[iq].front());
      cfl_limit[iq] = probe_solver.stability().cfl_limit;
    } catch (const invalid_input& e) {
      converge_refuse(req, e, 0, dxs.front(), dxs.size(), qs[iq]);
    }
  }

  const auto t_start = std::chrono::steady_clock::now();
  std::vector<ConvergeRow> rows;
  const std::size_t planned = qs.size() * dxs.size();
  bool interrupted = false, complete = true;
  std::string stopped_reason;
  for (std::size_t iq = 0; iq < qs.size() && complete; ++iq) {
    for (std::size_t il = 0; il < dxs.size() && complete; ++il) {
      const ac::DuctConfig& c = configs[iq][il];
      const std::string label =
          fmt::format("converge run {}/{} (q {:.4g}, dx {:.4g} m)", rows.size() + 1, planned, c.q, c.dx);
      DuctProgress progress;
      if (req.progress)
        progress.ticks = [&](const ProgressTick& t) {
          ProgressTick u = t;
          u.what = label;
          req.progress(u);
        };
      progress.stop = req.stop;
      const auto t0 = std::chrono::steady_clock::now();
      const DuctRun r = run_duct(c, progress, DuctFiles::memory, command_line);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!r.complete) {  // a stopped run's row is dropped: its error covers part of the pulse
        complete = false;
        interrupted = r.interrupted;
        stopped_reason = r.interrupted ? r.stopped_reason
                                       : fmt::format("the run at q {} and dx {} m: {}", c.q, c.dx, r.stopped_reason);
        break;
      }
      const auto s = nlohmann::json::parse(r.summary_json);
      const auto& p0 = s.at("probes").at(0);
      auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
      ConvergeRow row;
      row.q = c.q;
      row.dx = c.dx;
      row.dt = c.dt;
      row.particles = s.at("particles").get<long long>();
      row.steps = s.at("steps").get<long long>();
      row.measured = num(p0.at("rel_l2_error"));
      row.predicted = num(p0.at("predicted_rel_l2_error"));
      row.prediction_rel_diff = num(p0.at("prediction_rel_diff"));
      row.cfl_limit = cfl_limit[iq];
      row.wall_s = wall;
      rows.push_back(row);
    }
  }
  const double wall_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  const ac::DuctConfig& c0cfg = configs.front().front();
  Document doc;
  doc.metadata = metadata_json(
      command_line,
      Json{{"study",
            "the duct of `sphdrp duct` at successive dx, fixed q and fixed C = c0 dt / dx (dt = C dx / c0), "
            "each run in memory"},
           {"lengths", "dx, the probe and the crossings in metres (the duct's units, not lattice units)"},
           {"measured_error",
            "the duct summary's probes[0].rel_l2_error: ||p - p_exact|| / ||p_exact|| over the pulse window at "
            "probe 0"},
           {"predicted_error",
            "the duct summary's probes[0].predicted_rel_l2_error: ||p_predicted - p_exact|| / ||p_exact||, "
            "p_predicted the waveform of the fully discrete dispersion relation (kernel and integrator)"},
           {"observed_order", "log(e_{i-1} / e_i) / log(dx_{i-1} / dx_i) between successive dx of one q"},
           {"crossings",
            "for consecutive q: the dx where the ordering of their errors reverses, linear in log e against log dx "
            "between the two levels where it changes; null when it does not change over the dx given"}});
  doc.units = Json{{"q", "1 (h/dx)"},
                   {"dx", "m"},
                   {"dt", "s"},
                   {"particles", "count"},
                   {"steps", "count"},
                   {"measured_error", "1 (relative L2)"},
                   {"predicted_error", "1 (relative L2)"},
                   {"error_ratio", "1 (measured / predicted)"},
                   {"observed_order", "1"},
                   {"predicted_order", "1"},
                   {"prediction_rel_diff", "1 (||p - p_predicted|| / ||p_exact||)"},
                   {"cfl", "1 (c0 dt / dx)"},
                   {"cfl_limit", "1 (c0 dt / dx)"},
                   {"wall_s", "s"},
                   {"probe", "m"}};
  for (const auto& w : warnings) add_warning(doc, w);
  doc.fields = {{"kernel", c0cfg.kernel},
                {"integrator", to_string(c0cfg.integrator)},
                {"cfl", cfl},
                {"probe", Json::array({c0cfg.effective_probes().front().x, c0cfg.effective_probes().front().y})},
                {"complete", complete},
                {"interrupted", interrupted},
                {"stopped_reason", complete ? Json(nullptr) : Json(stopped_reason)},
                {"runs_completed", rows.size()},
                {"runs_planned", planned},
                {"wall_s", wall_total}};
  doc.table_name = "levels";
  doc.table.columns = {"q",
                       "dx",
                       "dt",
                       "particles",
                       "steps",
                       "measured_error",
                       "predicted_error",
                       "error_ratio",
                       "observed_order",
                       "predicted_order",
                       "prediction_rel_diff",
                       "cfl_limit",
                       "wall_s"};
  std::vector<std::vector<const ConvergeRow*>> by_q(qs.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ConvergeRow& r = rows[i];
    const std::size_t iq = i / dxs.size();
    by_q[iq].push_back(&r);
    const bool first = i % dxs.size() == 0;
    const ConvergeRow* prev = first ? nullptr : &rows[i - 1];
    doc.table.rows.push_back({r.q, r.dx, r.dt, r.particles, r.steps, number_or_null(r.measured),
                              number_or_null(r.predicted),
                              r.predicted > 0.0 ? number_or_null(r.measured / r.predicted) : Json(nullptr),
                              prev ? converge_order(prev->measured, r.measured, prev->dx, r.dx) : Json(nullptr),
                              prev ? converge_order(prev->predicted, r.predicted, prev->dx, r.dx) : Json(nullptr),
                              number_or_null(r.prediction_rel_diff), r.cfl_limit, r.wall_s});
  }
  if (qs.size() >= 2) {
    Json crossings = Json::array();
    for (std::size_t iq = 1; iq < qs.size(); ++iq)
      crossings.push_back({{"q_a", configs[iq - 1].front().q},
                           {"q_b", configs[iq].front().q},
                           {"measured", converge_crossing(by_q[iq - 1], by_q[iq], false)},
                           {"predicted", converge_crossing(by_q[iq - 1], by_q[iq], true)}});
    doc.extra["crossings"] = crossings;
  }
  return doc;
}

const FieldTable<ConvergeRequest>& converge_fields() {
  using R = ConvergeRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{
        "converge",
        "Convergence of the duct (`sphdrp duct`, Table 1 defaults) as dx shrinks at fixed q and CFL number C = "
        "c0 dt / dx: each run in memory, its measured error (the duct's rel_l2_error at the centre probe) "
        "beside the dispersion analysis's predicted error, the observed order between successive dx and, for "
        "two or more q, the dx where the ordering of their errors reverses",
        {}};
    t.fields.push_back(converge_passed_on(
        "kernel",
        "built-in kernel name or kernel file (.json), as `sphdrp duct`'s: a file runs at its design q unless `q` is "
        "given (which then warns); refused unless designed for the square lattice"));
    t.fields.push_back(bind<R>(
        {.name = "q",
         .help = "h/dx, one or more (comma-separated): a study per q",
         .range = "each finite, in (0, 20], distinct; at most 8",
         .default_note = "1.02, or a kernel file's design q"},
        [](auto& r) -> auto& { return r.q; }));
    t.fields.push_back(converge_passed_on("integrator"));
    t.fields.push_back(bind<R>(
        {.name = "cfl",
         .help = "CFL number C = c0 dt / dx, fixed: dt = C dx / c0 at every dx",
         .range = "finite > 0, at most the stability limit",
         .default_note = "0.49867 (Table 1: 340 m/s x 4.4e-5 s / 0.03 m)"},
        [](auto& r) -> auto& { return r.cfl; }));
    t.fields.push_back(bind<R>(
        {.name = "dx",
         .help = "particle spacings (m), coarse to fine (comma-separated)",
         .range = "each finite > 0, strictly decreasing; at most 12",
         .excludes = {"dx_max", "levels", "ratio"},
         .default_note = "dx_max / ratio^i, i = 0 .. levels - 1"},
        [](auto& r) -> auto& { return r.dx; }));
    t.fields.push_back(bind<R>(
        {.name = "dx_max",
         .help = "the coarsest dx (m) of dx_max / ratio^i",
         .range = "finite > 0",
         .default_note = "0.03 (Table 1)"},
        [](auto& r) -> auto& { return r.dx_max; }));
    t.fields.push_back(bind<R>(
        {.name = "levels", .help = "number of dx values", .range = "an integer in 1..12", .default_note = "3"},
        [](auto& r) -> auto& { return r.levels; }));
    t.fields.push_back(bind<R>(
        {.name = "ratio", .help = "dx_{i} / dx_{i+1} of successive levels", .range = "in (1, 16]", .default_note = "2"},
        [](auto& r) -> auto& { return r.ratio; }));
    for (const auto& [name, help] : converge_duct_options_after_dx())
      t.fields.push_back(converge_passed_on(name, help));
    t.fields.push_back(bind<R>(
        {.name = "quiet", .help = "no progress on stderr", .range = "a flag"},
        [](auto& r) -> auto& { return r.quiet; }));
    return t;
  }();
  return tbl;
}

}  // namespace sphdrp::api
