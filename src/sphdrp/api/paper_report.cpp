// render_paper(): the seven files of `sphdrp paper` (CSV curves and sweeps, fig4_peaks.json,
// paper_values.json, report.md) from PaperResults. Every statement carries the `sphdrp ...`
// command that reproduces it; every number is read from a typed field.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sphdrp/api/paper_results.hpp"

namespace sphdrp::api {

namespace {

std::string num(double x) { return fmt::format("{}", x); }
std::string fixed(double x, int digits = 3) { return std::isfinite(x) ? fmt::format("{:.{}f}", x, digits) : "-"; }
std::string yes_no(bool b) { return b ? "yes" : "no"; }
std::string csv_of(const Document& d) { return render(d, Format::csv); }

// ---- the commands that reproduce each number -------------------------------------------------

std::string kstar_command(const PaperSetting& s) {
  return fmt::format(
      "sphdrp kstar --kernel {} --q {} --lattice {}{} --form {} --criterion {} --tol {} "
      "--correction {} --format json",
      s.kernel, num(s.q), s.lattice, s.all_directions ? " --all-directions" : " --theta 0", s.form, s.criterion,
      num(s.tol), s.correction);
}

std::string sweep_command(const std::string& lattice, const std::string& criterion, const PaperRequest& req,
                          const std::string& format) {
  return fmt::format(
      "sphdrp sweep --kernel cubic --lattice {} --theta 0 --criterion {} --tol {} --q-min 0.5 "
      "--q-max 5 --q-step {} --format {}",
      lattice, criterion, num(req.tol), num(req.q_step), format);
}

std::string curve_command(const std::string& lattice, double q, int n) {
  return fmt::format("sphdrp curve --kernel cubic --q {} --lattice {} --theta 0 --n {}", num(q), lattice, n);
}

std::string cd2_command(const PaperRequest& req) {
  return fmt::format("sphdrp kstar --stencil cd2 --lattice line --tol {} --format json", num(req.tol));
}

std::string tolerance_curve_command(const PaperRequest& req) {
  return fmt::format("sphdrp curve --kernel cubic --q {} --lattice square --kdx {}", num(req.paper_q),
                     num(req.paper_kstar));
}

std::string direction_text(const PaperSetting& s) { return s.all_directions ? "minimum over directions" : "along x"; }

double percent_from_paper(double kstar_dx, const PaperRequest& req) {
  return 100.0 * (kstar_dx - req.paper_kstar) / req.paper_kstar;
}

bool within_0_1(const PaperNearTarget& e) { return e.nearest_maximum && e.nearest_maximum->distance <= 0.1; }

// ---- Figures 2 and 3 ---------------------------------------------------------------------------

Document figure2_document(const PaperResults& r, const std::string& command_line) {
  const PaperRequest& req = r.request;
  const PaperFigure2& f = r.figure2;
  Document d;
  d.metadata = metadata_json(command_line, Json{{"figure", "Figure 2: cubic spline, h = 1.02 dx, kbar dx against k dx"},
                                                {"reproduce_square", curve_command("square", req.paper_q, req.curve_n)},
                                                {"reproduce_line", curve_command("line", req.paper_q, req.curve_n)}});
  d.fields = Json{{"kernel", "cubic"},
                  {"q", req.paper_q},
                  {"theta_deg", 0},
                  {"form", "directional"},
                  {"correction", "none"},
                  {"small_k_slope_square", f.square.small_k_slope},
                  {"small_k_slope_line", f.line.small_k_slope}};
  d.table_name = "points";
  d.table.columns = {
      "kdx",          "kbar_dx_square", "abs_error_square",    "phase_velocity_square", "group_velocity_square",
      "kbar_dx_line", "abs_error_line", "phase_velocity_line", "group_velocity_line"};
  for (std::size_t i = 0; i < f.square.points.size(); ++i) {
    const CurvePoint &p = f.square.points[i], &l = f.line.points[i];
    d.table.rows.push_back({p.kdx, p.kbar_dx, p.abs_error, p.phase_velocity, p.group_velocity, l.kbar_dx, l.abs_error,
                            l.phase_velocity, l.group_velocity});
  }
  return d;
}

std::string figure2_markdown(const PaperResults& r) {
  const PaperRequest& req = r.request;
  const PaperFigure2& f = r.figure2;
  std::string md = "## Figure 2 (fig2_curve.csv)\n\n";
  md += fmt::format(
      "- Cubic spline, q = {}: small-k slope kbar/k -> {:.5f} on the 2D square lattice along x and "
      "{:.5f} on the 1D line (1 would be exact; the error does not vanish as dx -> 0 at fixed q). "
      "`{}` and `{}`\n",
      num(req.paper_q), f.square.small_k_slope, f.line.small_k_slope, curve_command("square", req.paper_q, req.curve_n),
      curve_command("line", req.paper_q, req.curve_n));
  md += fmt::format(
      "- The curve returns to kbar dx = 0 at k dx = pi (odd-even decoupling); its maximum is "
      "kbar dx = {:.4f} on the square lattice.\n\n",
      f.max_kbar_dx_square);
  return md;
}

Document figure3_document(const PaperResults& r, const std::string& command_line) {
  Document d;
  d.metadata = metadata_json(
      command_line, Json{{"figure", "Figure 3: cubic spline, kbar dx against k dx for several q (long format)"},
                         {"reproduce", curve_command("square", 2.02, r.request.curve_n) + " (one q, one lattice)"}});
  d.fields = Json{{"kernel", "cubic"}, {"theta_deg", 0}, {"form", "directional"}, {"correction", "none"}};
  d.table_name = "points";
  d.table.columns = {"lattice", "q", "kdx", "kbar_dx", "abs_error", "phase_velocity", "group_velocity"};
  for (const PaperFigure3Curve& c : r.figure3.curves)
    for (const CurvePoint& p : c.curve.points)
      d.table.rows.push_back({c.lattice, c.q, p.kdx, p.kbar_dx, p.abs_error, p.phase_velocity, p.group_velocity});
  return d;
}

std::string figure3_markdown(const PaperResults& r) {
  std::string md = "## Figure 3 (fig3_curves.csv)\n\n";
  md += "Deviating points of the Figure 3 curves (square lattice along x, abs criterion, tol " + num(r.request.tol) +
        "): the paper's statement that k*dx moves towards the origin as h grows.\n\n";
  md += "| q | k*dx square | k*dx line | command (square) |\n|---|---|---|---|\n";
  for (const PaperFigure3Row& row : r.figure3.rows)
    md += fmt::format("| {} | {} | {} | `{}` |\n", num(row.square.q), fixed(row.kstar_dx_square),
                      fixed(row.kstar_dx_line), kstar_command(row.square));
  return md + "\n";
}

// ---- Figure 4 ----------------------------------------------------------------------------------

Document sweep_file(const PaperFigure4Lattice& f, const PaperRequest& req, const std::string& command_line) {
  Document d = sweep_document(f.abs, command_line);
  d.metadata["figure"] = "Figure 4: k*dx against q = h/dx, cubic spline";
  d.metadata["reproduce"] = sweep_command(f.lattice, "abs", req, "csv");
  return d;
}

Json peaks_json(const std::vector<SweepPeak>& peaks) {
  Json a = Json::array();
  for (const SweepPeak& p : peaks)
    a.push_back(
        Json{{"q", p.q}, {"kstar_dx", p.kstar_dx}, {"ppw", number_or_null(p.ppw)}, {"prominence", p.prominence}});
  return a;
}

Json runs_json(const std::vector<PaperQRun>& runs) {
  Json a = Json::array();
  for (const PaperQRun& run : runs) a.push_back(Json::array({run.q_first, run.q_last}));
  return a;
}

std::string runs_text(const std::vector<PaperQRun>& runs) {
  if (runs.empty()) return "none";
  std::string s;
  for (const PaperQRun& run : runs)
    s += fmt::format("{}[{:.3f}, {:.3f}]", s.empty() ? "" : ", ", run.q_first, run.q_last);
  return s;
}

Json near_json(const PaperNearTarget& e) {
  Json j = Json{{"target_q", e.target_q}, {"kstar_dx_at_target", e.kstar_dx_at_target}};
  if (e.nearest_maximum) {
    j["nearest_local_maximum_q"] = e.nearest_maximum->q;
    j["nearest_local_maximum_kstar_dx"] = e.nearest_maximum->kstar_dx;
    j["distance"] = e.nearest_maximum->distance;
  }
  return j;
}

Json range_json(const PaperRangeStats& s) {
  return Json{{"kstar_dx", s.min_kstar_dx}, {"q", s.q_at_min}, {"zeros", s.zeros}, {"points", s.points}};
}

Json lattice_json(const PaperFigure4Lattice& f, const PaperRequest& req) {
  Json j = Json::object();
  j["command"] = sweep_command(f.lattice, "abs", req, "json");
  j["skipped"] = f.abs.skipped_q.size();
  j["peaks"] = peaks_json(f.abs.result.peaks);
  j["min_prominence"] = f.abs.request.min_prominence;
  j["local_maxima_prominence_1e-4"] = peaks_json(f.local_maxima);
  j["peaks_decreasing"] = f.peaks_decreasing;
  j["peaks_near_paper_q"] = Json::array();
  for (const PaperNearTarget& e : f.near_paper_q) j["peaks_near_paper_q"].push_back(near_json(e));
  j["abs_zero_runs"] = runs_json(f.abs_zero_runs);
  j["abs_min_kstar_on_(0.5,1]"] = range_json(f.abs_low);
  j["abs_min_kstar_on_[1.89,2]"] = range_json(f.abs_mid);
  j["abs_below_0.05_runs"] = runs_json(f.abs_below_0_05_runs);
  j["phase_zero_runs"] = runs_json(f.phase_zero_runs);
  j["phase_command"] = sweep_command(f.lattice, "phase", req, "json");
  return j;
}

Json claims_json(const PaperClaims& c, const PaperRequest& req) {
  Json j = Json::object();
  j["q1_line"] = Json{{"kstar_dx", c.q1_line_kstar_dx},
                      {"cd2_kstar_dx", c.cd2_kstar_dx},
                      {"command", kstar_command(c.q1_line)},
                      {"cd2_command", cd2_command(req)}};
  j["peaks_decreasing"] = c.peaks_decreasing;
  return j;
}

Json figure4_json(const PaperResults& r) {
  Json j = Json::object();
  j["line"] = lattice_json(r.figure4.line, r.request);
  j["square"] = lattice_json(r.figure4.square, r.request);
  j["claims"] = claims_json(r.figure4.claims, r.request);
  return j;
}

std::string near_targets_markdown(const PaperFigure4Lattice& f) {
  std::string md = "- Near the paper's q values (local maxima of any prominence >= 1e-4):";
  for (const PaperNearTarget& e : f.near_paper_q) {
    md += fmt::format(" {}: k*dx {:.4f}", num(e.target_q), e.kstar_dx_at_target);
    if (e.nearest_maximum)
      md += fmt::format(", nearest maximum at q = {:.3f} ({:+.3f})", e.nearest_maximum->q,
                        e.nearest_maximum->q - e.target_q);
    md += ";";
  }
  md += " Within 0.1 in q of a local maximum:";
  for (const PaperNearTarget& e : f.near_paper_q) md += fmt::format(" {} {};", num(e.target_q), yes_no(within_0_1(e)));
  return md + "\n";
}

std::string lattice_markdown(const PaperFigure4Lattice& f, const PaperRequest& req) {
  const PaperRangeStats &low = f.abs_low, &mid = f.abs_mid;
  std::string md = fmt::format("### {} lattice\n\n", f.lattice);
  md += fmt::format("- Peaks (prominence >= {}):", num(f.abs.request.min_prominence));
  for (const SweepPeak& p : f.abs.result.peaks) md += fmt::format(" q = {:.3f} (k*dx {:.4f});", p.q, p.kstar_dx);
  md += fmt::format(" decreasing with q: {}. `{}`\n", yes_no(f.peaks_decreasing),
                    sweep_command(f.lattice, "abs", req, "json"));
  md += near_targets_markdown(f);
  md += fmt::format(
      "- Claim \"k*dx = 0 for q in (0.5, 1] and [1.89, 2]\" under abs, tol {}: on (0.5, 1] the "
      "smallest k*dx is {:.4f} (q = {:.3f}), {} of {} points are 0; on [1.89, 2] the smallest is "
      "{:.4f} (q = {:.3f}), {} of {} are 0. The claim is {}. `{}`\n",
      num(req.tol), low.min_kstar_dx, low.q_at_min, low.zeros, low.points, mid.min_kstar_dx, mid.q_at_min, mid.zeros,
      mid.points, (low.zeros == low.points && mid.zeros == mid.points) ? "confirmed" : "false",
      sweep_command(f.lattice, "abs", req, "csv"));
  md += fmt::format(
      "- Under abs, k*dx is small but never 0 (|kbar dx - k dx| -> 0 as k dx -> 0): it stays below "
      "0.05 on the q runs {}.\n",
      runs_text(f.abs_below_0_05_runs));
  md += fmt::format(
      "- With the phase criterion (tol {}), k*dx = 0 (fails as k dx -> 0, because kbar/k -> slope "
      "!= 1) on the q runs {}. `{}`\n\n",
      num(req.tol), runs_text(f.phase_zero_runs), sweep_command(f.lattice, "phase", req, "json"));
  return md;
}

std::string figure4_markdown(const PaperResults& r) {
  const PaperRequest& req = r.request;
  const PaperClaims& c = r.figure4.claims;
  std::string md = "## Figure 4 (fig4_sweep_line.csv, fig4_sweep_square.csv, fig4_peaks.json)\n\n";
  md += lattice_markdown(r.figure4.line, req);
  md += lattice_markdown(r.figure4.square, req);
  md += fmt::format(
      "- At q = 1 on the line kbar dx = sin(k dx) exactly (the cd2 stencil): k*dx = {:.4f} (cd2: "
      "{:.4f}), not 0, so the claim fails at the end point q = 1 of (0.5, 1]. `{}` and `sphdrp kstar "
      "--stencil cd2 --lattice line --tol {} --format json`\n\n",
      c.q1_line_kstar_dx, c.cd2_kstar_dx, kstar_command(c.q1_line), num(req.tol));
  return md;
}

// ---- k*dx at the paper's q under each setting, and the tolerance --------------------------------

Json setting_json(const PaperSettingRow& row, const PaperRequest& req) {
  const PaperSetting& s = row.setting;
  const DeviatingPoint& p = row.result.point;
  return Json{{"kernel", s.kernel},
              {"lattice", s.lattice},
              {"all_directions", s.all_directions},
              {"theta_deg", row.result.theta_deg},
              {"form", s.form},
              {"criterion", s.criterion},
              {"tol", s.tol},
              {"correction", s.correction},
              {"kstar_dx", p.kstar_dx},
              {"ppw", number_or_null(p.ppw)},
              {"status", to_string(p.status)},
              {"minus_paper", p.kstar_dx - req.paper_kstar},
              {"command", kstar_command(s)}};
}

Json tolerance_json(const PaperTolerance& t, const PaperRequest& req) {
  return Json{{"lattice", t.setting.lattice},
              {"kernel", t.setting.kernel},
              {"criterion", t.setting.criterion},
              {"tol", t.setting.tol},
              {"max_abs_error_on_(0,kstar]", t.max_abs_error},
              {"attained_at_paper_kstar", t.attained_at_paper_kstar},
              {"kstar_dx_with_this_tol", t.kstar_dx_with_this_tol},
              {"curve_command", tolerance_curve_command(req)},
              {"command", kstar_command(t.setting)}};
}

Json values_json(const PaperResults& r, const std::string& command_line) {
  const PaperRequest& req = r.request;
  Json settings = Json::array();
  for (const PaperSettingRow& row : r.settings) settings.push_back(setting_json(row, req));
  Json v = Json::object();
  v["metadata"] = metadata_json(command_line, Json{{"paper",
                                                    "Zhang, Yang, Zhang: Analysis of spatial resolution in the "
                                                    "wave propagation simulation with SPH (paper.md)"}});
  v["paper"] = Json{{"q", req.paper_q}, {"kstar_dx", req.paper_kstar}, {"where", "Section 3, Figure 2"}};
  v["settings"] = settings;
  v["closest"] = setting_json(r.settings[r.closest], req);
  v["abs_tol_for_paper_value"] = tolerance_json(r.tolerance, req);
  v["figure4"] = figure4_json(r);
  return v;
}

std::string setting_row_markdown(const PaperSettingRow& row, const PaperRequest& req) {
  const PaperSetting& s = row.setting;
  const DeviatingPoint& p = row.result.point;
  const std::string direction =
      s.all_directions ? fmt::format("min over all (theta {:.2f})", row.result.theta_deg) : std::string("theta 0");
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:+.3f} | `{}` |\n", s.kernel, s.lattice,
                     direction, s.form, s.criterion, s.correction, fixed(p.kstar_dx),
                     std::isfinite(p.ppw) ? fixed(p.ppw, 2) : std::string("-"), to_string(p.status),
                     p.kstar_dx - req.paper_kstar, kstar_command(s));
}

std::string tolerance_markdown(const PaperTolerance& t, const PaperRequest& req) {
  const std::string k = num(req.paper_kstar);
  return fmt::format(
      "**The abs tolerance that gives exactly {}** on the square lattice along x (cubic, q = {}): "
      "tol = |kbar dx - k dx| at k dx = {} = {:.6f}{}; with it, k*dx = {:.6f}. `{}` then `{}`\n\n",
      k, num(req.paper_q), k, t.setting.tol,
      t.attained_at_paper_kstar
          ? " (|error| increases up to there, so this is the tolerance)"
          : fmt::format(" (but |error| peaks earlier at {:.6f}: no tolerance gives exactly {})", t.max_abs_error, k),
      t.kstar_dx_with_this_tol, tolerance_curve_command(req), kstar_command(t.setting));
}

std::string settings_markdown(const PaperResults& r) {
  const PaperRequest& req = r.request;
  const PaperSetting& bs = r.settings[r.closest].setting;
  const double bk = r.settings[r.closest].result.point.kstar_dx;
  std::string md =
      fmt::format("## The deviating point at h = {} dx (paper: k*dx = {})\n\n", num(req.paper_q), num(req.paper_kstar));
  md += fmt::format(
      "The paper does not state its criterion. Each row is one reading (tol {}); "
      "`minus paper` = k*dx - {}.\n\n",
      num(req.tol), num(req.paper_kstar));
  md +=
      "| kernel | lattice | direction | form | criterion | correction | k*dx | PPW | status | minus paper | command "
      "|\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PaperSettingRow& row : r.settings) md += setting_row_markdown(row, req);
  md += fmt::format(
      "\n**Closest setting**: {} kernel, {} lattice, {}, {} form, {} criterion, correction {}: "
      "k*dx = {:.4f}, {:+.4f} ({:+.2f} %) from the paper's {}. `{}`\n\n",
      bs.kernel, bs.lattice, direction_text(bs), bs.form, bs.criterion, bs.correction, bk, bk - req.paper_kstar,
      percent_from_paper(bk, req), num(req.paper_kstar), kstar_command(bs));
  return md + tolerance_markdown(r.tolerance, req);
}

// ---- the summary at the top of report.md -------------------------------------------------------

/// The row of the cubic-family kernel on a lattice, along x, directional, abs (row 0 if absent).
const PaperSettingRow& find_row(const PaperResults& r, const std::string& lattice, const std::string& kernel = "cubic",
                                const std::string& correction = "none") {
  for (const PaperSettingRow& row : r.settings) {
    const PaperSetting& s = row.setting;
    if (s.kernel == kernel && s.lattice == lattice && !s.all_directions && s.form == "directional" &&
        s.criterion == "abs" && s.correction == correction)
      return row;
  }
  return r.settings.front();
}

std::string readings_summary(const PaperResults& r) {
  const PaperRequest& req = r.request;
  const PaperSettingRow &sq = find_row(r, "square"), &ln = find_row(r, "line");
  const PaperSettingRow &eq4 = find_row(r, "square", "cubic_eq4"), &fm = find_row(r, "square", "cubic", "first-moment");
  const PaperSetting& bs = r.settings[r.closest].setting;
  const double bk = r.settings[r.closest].result.point.kstar_dx;
  const double ksq = sq.result.point.kstar_dx, kln = ln.result.point.kstar_dx;
  std::string md = fmt::format(
      "- k*dx at h = {} dx, cubic spline, abs criterion tol {}: {:.4f} on the 2D square lattice along x "
      "({:+.2f} % from the paper's {}), {:.4f} on the 1D line ({:+.2f} %). `{}`\n",
      num(req.paper_q), num(req.tol), ksq, percent_from_paper(ksq, req), num(req.paper_kstar), kln,
      percent_from_paper(kln, req), kstar_command(sq.setting));
  md += fmt::format(
      "- Closest of the {} readings tried: {} lattice, {}, {} form, {} criterion, correction {}, kernel "
      "{}: {:.4f} ({:+.4f}).\n",
      r.settings.size(), bs.lattice, direction_text(bs), bs.form, bs.criterion, bs.correction, bs.kernel, bk,
      bk - req.paper_kstar);
  md += fmt::format(
      "- The paper's literal Eq. 4 (integral 1.5, so kbar/k -> about 1.5) gives k*dx = {:.4f} on the square "
      "lattice: the paper cannot have used it as printed. `{}`\n",
      eq4.result.point.kstar_dx, kstar_command(eq4.setting));
  md += fmt::format(
      "- The first-moment correction (small-k slope exactly 1) lowers the square-lattice k*dx to {:.4f}: "
      "the uncorrected value owes part of its reach to its fast small-k slope (see Figure 2 below), which "
      "makes kbar dx - k dx rise, pass through zero and only then fall to -tol. `{}`\n",
      fm.result.point.kstar_dx, kstar_command(fm.setting));
  md += fmt::format("- The abs criterion on the square lattice gives exactly {} for tol = {:.6f} instead of {}.\n",
                    num(req.paper_kstar), r.tolerance.setting.tol, num(req.tol));
  return md;
}

std::string figure4_summary(const PaperResults& r) {
  const PaperFigure4& f = r.figure4;
  const bool abs_false =
      f.square.abs_low.zeros != f.square.abs_low.points || f.line.abs_low.zeros != f.line.abs_low.points;
  const double mid_min = std::min(f.square.abs_mid.min_kstar_dx, f.line.abs_mid.min_kstar_dx);
  std::string md = fmt::format(
      "- Figure 4's \"k*dx = 0 on (0.5, 1] and [1.89, 2]\" under abs tol {}: {} (k*dx is small but "
      "nonzero just above q = 0.5, k*dx at q = 1 on the line is the cd2 value {:.4f}, and on [1.89, 2] "
      "k*dx >= {:.4f}). Under the phase criterion k*dx = 0 on the q runs {} (square) and {} (line).\n",
      num(r.request.tol), abs_false ? "false" : "confirmed", f.claims.q1_line_kstar_dx, mid_min,
      runs_text(f.square.phase_zero_runs), runs_text(f.line.phase_zero_runs));
  md += fmt::format("- Peaks decrease with q: {}. Local maxima near q = 1.02, 2.02, 3.02, 4.02 (within 0.1): ",
                    yes_no(f.claims.peaks_decreasing));
  for (const PaperFigure4Lattice* lat : {&f.square, &f.line}) {
    md += fmt::format("{} lattice", lat->lattice);
    for (const PaperNearTarget& e : lat->near_paper_q) md += fmt::format(" {}", yes_no(within_0_1(e)));
    md += lat == &f.square ? "; " : ".\n\n";
  }
  return md;
}

std::string report_markdown(const PaperResults& r, const std::string& command_line) {
  std::string md = "# sphdrp: reproduction of the paper's dispersion results\n\n";
  md += fmt::format(
      "Generated by `{}` (sphdrp {}). Conventions: dx = 1 (lattice units), q = h/dx, kernels "
      "normalised over their actual support, modified wavenumber of Eq. 20; deviating point k*dx = the "
      "smallest k dx > 0 where the criterion fails. Each number below is followed by the command that "
      "reproduces it.\n\n",
      command_line, version());
  md += "## Summary\n\n" + readings_summary(r) + figure4_summary(r);
  md += figure2_markdown(r) + figure3_markdown(r) + settings_markdown(r) + figure4_markdown(r);
  md +=
      "## Files\n\n- fig2_curve.csv, fig3_curves.csv: curves (kdx, kbar_dx, abs_error, phase and group velocity "
      "ratios).\n"
      "- fig4_sweep_line.csv, fig4_sweep_square.csv: q, kstar_dx, ppw, neighbours.\n"
      "- fig4_peaks.json: peaks, local maxima, zero runs, claims.\n"
      "- paper_values.json: every setting above, the closest, the tolerance.\n";
  return md;
}

Json peaks_file_json(const PaperResults& r, const std::string& command_line) {
  Json j = Json::object();
  j["metadata"] =
      metadata_json(command_line, Json{{"criterion", fmt::format("abs: |kbar dx - k dx| <= {}", num(r.request.tol))}});
  const Json figure4 = figure4_json(r);
  for (auto it = figure4.begin(); it != figure4.end(); ++it) j[it.key()] = it.value();
  return j;
}

}  // namespace

PaperOutput render_paper(const PaperResults& r, const std::string& command_line) {
  PaperOutput out;
  out.values = values_json(r, command_line);
  out.files.emplace_back("fig2_curve.csv", csv_of(figure2_document(r, command_line)));
  out.files.emplace_back("fig3_curves.csv", csv_of(figure3_document(r, command_line)));
  out.files.emplace_back("fig4_sweep_line.csv", csv_of(sweep_file(r.figure4.line, r.request, command_line)));
  out.files.emplace_back("fig4_sweep_square.csv", csv_of(sweep_file(r.figure4.square, r.request, command_line)));
  out.files.emplace_back("fig4_peaks.json", to_json_text(peaks_file_json(r, command_line)));
  out.files.emplace_back("paper_values.json", to_json_text(out.values));
  out.files.emplace_back("report.md", report_markdown(r, command_line));
  return out;
}

}  // namespace sphdrp::api
