#include "sphdrp/api/paper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sphdrp/api/analysis.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"

namespace sphdrp::api {

namespace {

std::string num(double x) { return fmt::format("{}", x); }
std::string fixed(double x, int digits = 3) { return std::isfinite(x) ? fmt::format("{:.{}f}", x, digits) : "-"; }

/// One way of reading "the deviating point at h = 1.02 dx".
struct Setting {
  std::string kernel = "cubic";
  std::string lattice = "square";
  bool all_directions = false;
  std::string form = "directional";
  std::string criterion = "abs";
  std::string correction = "none";
  double tol = 0.005;
  double q = 1.02;

  [[nodiscard]] std::string command() const {
    return fmt::format(
        "sphdrp kstar --kernel {} --q {} --lattice {}{} --form {} --criterion {} --tol {} "
        "--correction {} --format json",
        kernel, num(q), lattice, all_directions ? " --all-directions" : " --theta 0", form, criterion, num(tol),
        correction);
  }
  [[nodiscard]] KstarRequest request() const {
    KstarRequest r;
    r.op.kernel = kernel;
    r.op.q = q;
    r.op.lattice = lattice;
    r.op.form = form;
    r.op.correction = correction;
    r.criterion = criterion;
    r.tol = tol;
    r.all_directions = all_directions;
    return r;
  }
};

std::string sweep_command(const std::string& lattice, const std::string& criterion, double tol, double step,
                          const std::string& format) {
  return fmt::format(
      "sphdrp sweep --kernel cubic --lattice {} --theta 0 --criterion {} --tol {} --q-min 0.5 "
      "--q-max 5 --q-step {} --format {}",
      lattice, criterion, num(tol), num(step), format);
}

std::string curve_command(const std::string& lattice, double q, int n) {
  return fmt::format("sphdrp curve --kernel cubic --q {} --lattice {} --theta 0 --n {}", num(q), lattice, n);
}

/// Runs of consecutive sweep points (by index) where pred holds: [q_first, q_last].
template <class Pred>
Json runs(const std::vector<SweepPoint>& pts, Pred pred) {
  Json out = Json::array();
  std::size_t i = 0;
  while (i < pts.size()) {
    if (!pred(pts[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < pts.size() && pred(pts[j + 1])) ++j;
    out.push_back(Json::array({pts[i].q, pts[j].q}));
    i = j + 1;
  }
  return out;
}

const SweepPoint& nearest_point(const std::vector<SweepPoint>& pts, double q) {
  if (pts.empty()) throw invalid_input("q_step", "the sweep has no point with a neighbour");
  return *std::min_element(pts.begin(), pts.end(), [q](const SweepPoint& a, const SweepPoint& b) {
    return std::abs(a.q - q) < std::abs(b.q - q);
  });
}

struct RangeStats {
  double min_kstar = std::numeric_limits<double>::infinity();
  double max_kstar = 0.0;
  double q_at_min = 0.0;
  int zeros = 0;
  int count = 0;
};

RangeStats range_stats(const std::vector<SweepPoint>& pts, double lo, bool lo_open, double hi) {
  RangeStats s;
  for (const SweepPoint& p : pts) {
    const bool in = (lo_open ? p.q > lo + 1e-9 : p.q >= lo - 1e-9) && p.q <= hi + 1e-9;
    if (!in) continue;
    ++s.count;
    if (p.point.kstar_dx == 0.0) ++s.zeros;
    if (p.point.kstar_dx < s.min_kstar) {
      s.min_kstar = p.point.kstar_dx;
      s.q_at_min = p.q;
    }
    s.max_kstar = std::max(s.max_kstar, p.point.kstar_dx);
  }
  return s;
}

Json peaks_json(const std::vector<SweepPeak>& peaks) {
  Json a = Json::array();
  for (const SweepPeak& p : peaks)
    a.push_back(
        Json{{"q", p.q}, {"kstar_dx", p.kstar_dx}, {"ppw", number_or_null(p.ppw)}, {"prominence", p.prominence}});
  return a;
}

std::string csv_of(const Document& d) { return render(d, Format::csv); }

std::string inline_runs_text(const Json& runs) {
  if (runs.empty()) return "none";
  std::string s;
  for (const auto& r : runs)
    s += fmt::format("{}[{:.3f}, {:.3f}]", s.empty() ? "" : ", ", r[0].get<double>(), r[1].get<double>());
  return s;
}

}  // namespace

PaperOutput paper(const PaperRequest& req, const std::string& command_line) {
  if (!std::isfinite(req.q_step) || !(req.q_step > 0.0) || req.q_step > 0.5)
    throw invalid_input("q_step", fmt::format("{} must be finite and in (0, 0.5]", req.q_step));
  if (!std::isfinite(req.tol) || !(req.tol > 0.0))
    throw invalid_input("tol", fmt::format("{} must be finite and > 0", req.tol));
  if (req.curve_n < 2 || req.curve_n > 100000)
    throw invalid_input("n", fmt::format("{} is outside 2..100000", req.curve_n));
  if (req.threads < 0 || req.threads > 1024)
    throw invalid_input("threads", fmt::format("{} is outside 0..1024", req.threads));
  if (req.out.empty()) throw invalid_input("out", "the output directory must not be empty");

  PaperOutput out;
  const double q0 = req.paper_q;
  const double paper_k = req.paper_kstar;
  std::string md;
  md += "# sphdrp: reproduction of the paper's dispersion results\n\n";
  md += fmt::format(
      "Generated by `{}` (sphdrp {}). Conventions: dx = 1 (lattice units), q = h/dx, kernels "
      "normalised over their actual support, modified wavenumber of Eq. 20; deviating point k*dx = the "
      "smallest k dx > 0 where the criterion fails. Each number below is followed by the command that "
      "reproduces it.\n\n",
      command_line, version());

  // ---- Figure 2 -----------------------------------------------------------------------------
  {
    CurveRequest sq, ln;
    sq.op.kernel = ln.op.kernel = "cubic";
    sq.op.q = ln.op.q = q0;
    sq.op.lattice = "square";
    ln.op.lattice = "line";
    sq.n = ln.n = req.curve_n;
    const CurveResult a = curve(sq), b = curve(ln);
    Document d;
    d.metadata =
        metadata_json(command_line, Json{{"figure", "Figure 2: cubic spline, h = 1.02 dx, kbar dx against k dx"},
                                         {"reproduce_square", curve_command("square", q0, req.curve_n)},
                                         {"reproduce_line", curve_command("line", q0, req.curve_n)}});
    d.fields = Json{{"kernel", "cubic"},
                    {"q", q0},
                    {"theta_deg", 0},
                    {"form", "directional"},
                    {"correction", "none"},
                    {"small_k_slope_square", a.small_k_slope},
                    {"small_k_slope_line", b.small_k_slope}};
    d.table_name = "points";
    d.table.columns = {
        "kdx",          "kbar_dx_square", "abs_error_square",    "phase_velocity_square", "group_velocity_square",
        "kbar_dx_line", "abs_error_line", "phase_velocity_line", "group_velocity_line"};
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const CurvePoint &p = a.points[i], &r = b.points[i];
      d.table.rows.push_back({p.kdx, p.kbar_dx, p.abs_error, p.phase_velocity, p.group_velocity, r.kbar_dx, r.abs_error,
                              r.phase_velocity, r.group_velocity});
    }
    out.files.emplace_back("fig2_curve.csv", csv_of(d));
    const double peak_sq = std::max_element(a.points.begin(), a.points.end(), [](auto& x, auto& y) {
                             return x.kbar_dx < y.kbar_dx;
                           })->kbar_dx;
    md += "## Figure 2 (fig2_curve.csv)\n\n";
    md += fmt::format(
        "- Cubic spline, q = {}: small-k slope kbar/k -> {:.5f} on the 2D square lattice along x and "
        "{:.5f} on the 1D line (1 would be exact; the error does not vanish as dx -> 0 at fixed q). "
        "`{}` and `{}`\n",
        num(q0), a.small_k_slope, b.small_k_slope, curve_command("square", q0, req.curve_n),
        curve_command("line", q0, req.curve_n));
    md += fmt::format(
        "- The curve returns to kbar dx = 0 at k dx = pi (odd-even decoupling); its maximum is "
        "kbar dx = {:.4f} on the square lattice.\n\n",
        peak_sq);
  }

  // ---- Figure 3 -----------------------------------------------------------------------------
  const std::vector<double> fig3_q{0.8, 1.0, 1.02, 1.5, 2.02, 2.5, 3.02, 4.02, 5.0};
  {
    Document d;
    d.metadata = metadata_json(
        command_line, Json{{"figure", "Figure 3: cubic spline, kbar dx against k dx for several q (long format)"},
                           {"reproduce", curve_command("square", 2.02, req.curve_n) + " (one q, one lattice)"}});
    d.fields = Json{{"kernel", "cubic"}, {"theta_deg", 0}, {"form", "directional"}, {"correction", "none"}};
    d.table_name = "points";
    d.table.columns = {"lattice", "q", "kdx", "kbar_dx", "abs_error", "phase_velocity", "group_velocity"};
    for (const char* lat : {"square", "line"}) {
      for (double q : fig3_q) {
        CurveRequest c;
        c.op.kernel = "cubic";
        c.op.q = q;
        c.op.lattice = lat;
        c.n = req.curve_n;
        for (const CurvePoint& p : curve(c).points)
          d.table.rows.push_back({lat, q, p.kdx, p.kbar_dx, p.abs_error, p.phase_velocity, p.group_velocity});
      }
    }
    out.files.emplace_back("fig3_curves.csv", csv_of(d));
    md += "## Figure 3 (fig3_curves.csv)\n\n";
    md += "Deviating points of the Figure 3 curves (square lattice along x, abs criterion, tol " + num(req.tol) +
          "): the paper's statement that k*dx moves towards the origin as h grows.\n\n";
    md += "| q | k*dx square | k*dx line | command (square) |\n|---|---|---|---|\n";
    for (double q : fig3_q) {
      Setting s;
      s.q = q;
      s.tol = req.tol;
      const KstarResult a = kstar(s.request());
      Setting l = s;
      l.lattice = "line";
      const KstarResult b = kstar(l.request());
      md += fmt::format("| {} | {} | {} | `{}` |\n", num(q), fixed(a.point.kstar_dx), fixed(b.point.kstar_dx),
                        s.command());
    }
    md += "\n";
  }

  // ---- Figure 4 -----------------------------------------------------------------------------
  Json fig4 = Json::object();
  Json claims = Json::object();
  std::string md4;
  {
    SweepRequest base;
    base.kernel = "cubic";
    base.q_min = 0.5;
    base.q_max = 5.0;
    base.q_step = req.q_step;
    base.tol = req.tol;
    base.threads = req.threads;
    SweepRequest line_req = base, square_req = base;
    line_req.lattice = "line";
    square_req.lattice = "square";
    const SweepOutput line = run_sweep(line_req), square = run_sweep(square_req);
    Document line_doc = sweep_document(line, command_line), square_doc = sweep_document(square, command_line);
    line_doc.metadata["figure"] = square_doc.metadata["figure"] = "Figure 4: k*dx against q = h/dx, cubic spline";
    line_doc.metadata["reproduce"] = sweep_command("line", "abs", req.tol, req.q_step, "csv");
    square_doc.metadata["reproduce"] = sweep_command("square", "abs", req.tol, req.q_step, "csv");
    out.files.emplace_back("fig4_sweep_line.csv", csv_of(line_doc));
    out.files.emplace_back("fig4_sweep_square.csv", csv_of(square_doc));
    SweepRequest line_phase = line_req, square_phase = square_req;
    line_phase.criterion = square_phase.criterion = "phase";
    const SweepOutput lp = run_sweep(line_phase), sp = run_sweep(square_phase);

    md4 += "## Figure 4 (fig4_sweep_line.csv, fig4_sweep_square.csv, fig4_peaks.json)\n\n";
    const std::vector<double> targets{1.02, 2.02, 3.02, 4.02};
    bool all_decreasing = true;
    struct Named {
      const char* name;
      const SweepOutput* abs;
      const SweepOutput* phase;
    };
    for (const Named& n : {Named{"line", &line, &lp}, Named{"square", &square, &sp}}) {
      const auto& pts = n.abs->result.points;
      const std::vector<SweepPeak> minor = find_peaks(pts, 1e-4);
      Json f = Json::object();
      f["command"] = sweep_command(n.name, "abs", req.tol, req.q_step, "json");
      f["skipped"] = n.abs->skipped_q.size();
      f["peaks"] = peaks_json(n.abs->result.peaks);
      f["min_prominence"] = n.abs->request.min_prominence;
      f["local_maxima_prominence_1e-4"] = peaks_json(minor);
      bool decreasing = true;
      for (std::size_t i = 1; i < n.abs->result.peaks.size(); ++i)
        if (!(n.abs->result.peaks[i].kstar_dx < n.abs->result.peaks[i - 1].kstar_dx)) decreasing = false;
      all_decreasing = all_decreasing && decreasing;
      f["peaks_decreasing"] = decreasing;
      Json near = Json::array();
      for (double t : targets) {
        const auto best = std::min_element(minor.begin(), minor.end(), [t](const SweepPeak& a, const SweepPeak& b) {
          return std::abs(a.q - t) < std::abs(b.q - t);
        });
        const SweepPoint& at = nearest_point(pts, t);
        Json e = Json{{"target_q", t}, {"kstar_dx_at_target", at.point.kstar_dx}};
        if (best != minor.end()) {
          e["nearest_local_maximum_q"] = best->q;
          e["nearest_local_maximum_kstar_dx"] = best->kstar_dx;
          e["distance"] = std::abs(best->q - t);
        }
        near.push_back(std::move(e));
      }
      f["peaks_near_paper_q"] = near;
      const RangeStats low = range_stats(pts, 0.5, true, 1.0), mid = range_stats(pts, 1.89, false, 2.0);
      f["abs_zero_runs"] = runs(pts, [](const SweepPoint& p) { return p.point.kstar_dx == 0.0; });
      f["abs_min_kstar_on_(0.5,1]"] =
          Json{{"kstar_dx", low.min_kstar}, {"q", low.q_at_min}, {"zeros", low.zeros}, {"points", low.count}};
      f["abs_min_kstar_on_[1.89,2]"] =
          Json{{"kstar_dx", mid.min_kstar}, {"q", mid.q_at_min}, {"zeros", mid.zeros}, {"points", mid.count}};
      f["abs_below_0.05_runs"] = runs(pts, [](const SweepPoint& p) { return p.point.kstar_dx < 0.05; });
      f["phase_zero_runs"] = runs(n.phase->result.points, [](const SweepPoint& p) { return p.point.kstar_dx == 0.0; });
      f["phase_command"] = sweep_command(n.name, "phase", req.tol, req.q_step, "json");
      fig4[n.name] = f;

      md4 += fmt::format("### {} lattice\n\n", n.name);
      md4 += fmt::format("- Peaks (prominence >= {}):", num(n.abs->request.min_prominence));
      for (const SweepPeak& p : n.abs->result.peaks) md4 += fmt::format(" q = {:.3f} (k*dx {:.4f});", p.q, p.kstar_dx);
      md4 += fmt::format(" decreasing with q: {}. `{}`\n", decreasing ? "yes" : "no",
                         sweep_command(n.name, "abs", req.tol, req.q_step, "json"));
      md4 += "- Near the paper's q values (local maxima of any prominence >= 1e-4):";
      for (const auto& e : near) {
        md4 += fmt::format(" {}: k*dx {:.4f}", num(e["target_q"].get<double>()), e["kstar_dx_at_target"].get<double>());
        if (e.contains("nearest_local_maximum_q"))
          md4 += fmt::format(", nearest maximum at q = {:.3f} ({:+.3f})", e["nearest_local_maximum_q"].get<double>(),
                             e["nearest_local_maximum_q"].get<double>() - e["target_q"].get<double>());
        md4 += ";";
      }
      md4 += " Within 0.1 in q of a local maximum:";
      for (const auto& e : near)
        md4 += fmt::format(" {} {};", num(e["target_q"].get<double>()),
                           e.contains("distance") && e["distance"].get<double>() <= 0.1 ? "yes" : "no");
      md4 += "\n";
      md4 += fmt::format(
          "- Claim \"k*dx = 0 for q in (0.5, 1] and [1.89, 2]\" under abs, tol {}: on (0.5, 1] the "
          "smallest k*dx is {:.4f} (q = {:.3f}), {} of {} points are 0; on [1.89, 2] the smallest is "
          "{:.4f} (q = {:.3f}), {} of {} are 0. The claim is {}. `{}`\n",
          num(req.tol), low.min_kstar, low.q_at_min, low.zeros, low.count, mid.min_kstar, mid.q_at_min, mid.zeros,
          mid.count, (low.zeros == low.count && mid.zeros == mid.count) ? "confirmed" : "false",
          sweep_command(n.name, "abs", req.tol, req.q_step, "csv"));
      md4 += fmt::format(
          "- Under abs, k*dx is small but never 0 (|kbar dx - k dx| -> 0 as k dx -> 0): it stays below "
          "0.05 on the q runs {}.\n",
          inline_runs_text(f["abs_below_0.05_runs"]));
      md4 += fmt::format(
          "- With the phase criterion (tol {}), k*dx = 0 (fails as k dx -> 0, because kbar/k -> slope "
          "!= 1) on the q runs {}. `{}`\n\n",
          num(req.tol), inline_runs_text(f["phase_zero_runs"]),
          sweep_command(n.name, "phase", req.tol, req.q_step, "json"));
    }
    // q = 1 on the line: kbar dx = sin(k dx), the cd2 stencil (docs/references.md).
    Setting at1;
    at1.q = 1.0;
    at1.lattice = "line";
    at1.tol = req.tol;
    const KstarResult k1 = kstar(at1.request());
    KstarRequest cd2;
    cd2.op.stencil = "cd2";
    cd2.op.lattice = "line";
    cd2.tol = req.tol;
    const KstarResult kc = kstar(cd2);
    claims["q1_line"] = Json{
        {"kstar_dx", k1.point.kstar_dx},
        {"cd2_kstar_dx", kc.point.kstar_dx},
        {"command", at1.command()},
        {"cd2_command", fmt::format("sphdrp kstar --stencil cd2 --lattice line --tol {} --format json", num(req.tol))}};
    claims["peaks_decreasing"] = all_decreasing;
    md4 += fmt::format(
        "- At q = 1 on the line kbar dx = sin(k dx) exactly (the cd2 stencil): k*dx = {:.4f} (cd2: "
        "{:.4f}), not 0, so the claim fails at the end point q = 1 of (0.5, 1]. `{}` and `sphdrp kstar "
        "--stencil cd2 --lattice line --tol {} --format json`\n\n",
        k1.point.kstar_dx, kc.point.kstar_dx, at1.command(), num(req.tol));
    fig4["claims"] = claims;
  }

  // ---- k*dx at q = 1.02 under each setting ---------------------------------------------------
  Json settings = Json::array();
  std::vector<std::pair<Setting, KstarResult>> rows;
  for (const char* kernel : {"cubic", "cubic_eq4"})
    for (const char* lattice : {"line", "square"})
      for (bool all : {false, true}) {
        if (all && std::string(lattice) == "line") continue;
        for (const char* form : {"directional", "acoustic"})
          for (const char* criterion : {"abs", "phase", "group"})
            for (const char* correction : {"none", "first-moment"}) {
              Setting s{kernel, lattice, all, form, criterion, correction, req.tol, q0};
              rows.emplace_back(s, kstar(s.request()));
            }
      }
  double best_diff = std::numeric_limits<double>::infinity();
  std::size_t best = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& [s, r] = rows[i];
    const double diff = r.point.kstar_dx - paper_k;
    Json e = Json{{"kernel", s.kernel},
                  {"lattice", s.lattice},
                  {"all_directions", s.all_directions},
                  {"theta_deg", r.theta_deg},
                  {"form", s.form},
                  {"criterion", s.criterion},
                  {"tol", s.tol},
                  {"correction", s.correction},
                  {"kstar_dx", r.point.kstar_dx},
                  {"ppw", number_or_null(r.point.ppw)},
                  {"status", to_string(r.point.status)},
                  {"minus_paper", diff},
                  {"command", s.command()}};
    settings.push_back(std::move(e));
    if (r.point.status == DeviationStatus::found && std::abs(diff) < best_diff) {
      best_diff = std::abs(diff);
      best = i;
    }
  }

  // The abs tolerance at which the square lattice (cubic, along x) gives k*dx = paper_k:
  // kstar(tol) is the first k dx where |kbar dx - k dx| exceeds tol, so the wanted tol is
  // max |e| over (0, paper_k], attained at paper_k when |e| is increasing there.
  Json tol_json = Json::object();
  {
    CurveRequest c;
    c.op.kernel = "cubic";
    c.op.q = q0;
    c.op.lattice = "square";
    c.n = 20000;
    c.kdx_max = paper_k;
    const CurveResult cr = curve(c);
    double running = 0.0;
    for (const CurvePoint& p : cr.points) running = std::max(running, std::abs(p.abs_error));
    const double at_paper = std::abs(cr.points.back().abs_error);
    const bool increasing_to_end = running <= at_paper * (1.0 + 1e-12);
    Setting s;
    s.q = q0;
    s.tol = at_paper;
    const KstarResult check = kstar(s.request());
    tol_json = Json{{"lattice", "square"},
                    {"kernel", "cubic"},
                    {"criterion", "abs"},
                    {"tol", at_paper},
                    {"max_abs_error_on_(0,kstar]", running},
                    {"attained_at_paper_kstar", increasing_to_end},
                    {"kstar_dx_with_this_tol", check.point.kstar_dx},
                    {"curve_command", fmt::format("sphdrp curve --kernel cubic --q {} --lattice square --kdx {}",
                                                  num(q0), num(paper_k))},
                    {"command", s.command()}};
  }

  const auto& [bs, br] = rows[best];
  Json values = Json::object();
  values["metadata"] = metadata_json(command_line, Json{{"paper",
                                                         "Zhang, Yang, Zhang: Analysis of spatial resolution in the "
                                                         "wave propagation simulation with SPH (paper.md)"}});
  values["paper"] = Json{{"q", q0}, {"kstar_dx", paper_k}, {"where", "Section 3, Figure 2"}};
  values["settings"] = settings;
  values["closest"] = settings[best];
  values["abs_tol_for_paper_value"] = tol_json;
  values["figure4"] = fig4;
  out.values = values;

  // ---- report.md: Section 3 ----------------------------------------------------------------
  std::string md3 = fmt::format("## The deviating point at h = {} dx (paper: k*dx = {})\n\n", num(q0), num(paper_k));
  md3 += fmt::format(
      "The paper does not state its criterion. Each row is one reading (tol {}); "
      "`minus paper` = k*dx - {}.\n\n",
      num(req.tol), num(paper_k));
  md3 +=
      "| kernel | lattice | direction | form | criterion | correction | k*dx | PPW | status | minus paper | command "
      "|\n";
  md3 += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [s, r] : rows) {
    md3 +=
        fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:+.3f} | `{}` |\n", s.kernel, s.lattice,
                    s.all_directions ? fmt::format("min over all (theta {:.2f})", r.theta_deg) : std::string("theta 0"),
                    s.form, s.criterion, s.correction, fixed(r.point.kstar_dx),
                    std::isfinite(r.point.ppw) ? fixed(r.point.ppw, 2) : std::string("-"), to_string(r.point.status),
                    r.point.kstar_dx - paper_k, s.command());
  }
  md3 += fmt::format(
      "\n**Closest setting**: {} kernel, {} lattice, {}, {} form, {} criterion, correction {}: "
      "k*dx = {:.4f}, {:+.4f} ({:+.2f} %) from the paper's {}. `{}`\n\n",
      bs.kernel, bs.lattice, bs.all_directions ? "minimum over directions" : "along x", bs.form, bs.criterion,
      bs.correction, br.point.kstar_dx, br.point.kstar_dx - paper_k, 100.0 * (br.point.kstar_dx - paper_k) / paper_k,
      num(paper_k), bs.command());
  md3 += fmt::format(
      "**The abs tolerance that gives exactly {}** on the square lattice along x (cubic, q = {}): "
      "tol = |kbar dx - k dx| at k dx = {} = {:.6f}{}; with it, k*dx = {:.6f}. `{}` then `{}`\n\n",
      num(paper_k), num(q0), num(paper_k), tol_json["tol"].get<double>(),
      tol_json["attained_at_paper_kstar"].get<bool>()
          ? " (|error| increases up to there, so this is the tolerance)"
          : fmt::format(" (but |error| peaks earlier at {:.6f}: no tolerance gives exactly {})",
                        tol_json["max_abs_error_on_(0,kstar]"].get<double>(), num(paper_k)),
      tol_json["kstar_dx_with_this_tol"].get<double>(), tol_json["curve_command"].get<std::string>(),
      tol_json["command"].get<std::string>());

  // ---- summary at the top --------------------------------------------------------------------
  {
    auto find_row = [&](const char* lattice, const char* kernel = "cubic",
                        const char* correction = "none") -> const std::pair<Setting, KstarResult>& {
      for (const auto& r : rows)
        if (r.first.kernel == kernel && r.first.lattice == lattice && !r.first.all_directions &&
            r.first.form == "directional" && r.first.criterion == "abs" && r.first.correction == correction)
          return r;
      return rows.front();
    };
    const auto& sq = find_row("square");
    const auto& ln = find_row("line");
    std::string sum = "## Summary\n\n";
    sum += fmt::format(
        "- k*dx at h = {} dx, cubic spline, abs criterion tol {}: {:.4f} on the 2D square lattice along x "
        "({:+.2f} % from the paper's {}), {:.4f} on the 1D line ({:+.2f} %). `{}`\n",
        num(q0), num(req.tol), sq.second.point.kstar_dx, 100.0 * (sq.second.point.kstar_dx - paper_k) / paper_k,
        num(paper_k), ln.second.point.kstar_dx, 100.0 * (ln.second.point.kstar_dx - paper_k) / paper_k,
        sq.first.command());
    sum += fmt::format(
        "- Closest of the {} readings tried: {} lattice, {}, {} form, {} criterion, correction {}, kernel "
        "{}: {:.4f} ({:+.4f}).\n",
        rows.size(), bs.lattice, bs.all_directions ? "minimum over directions" : "along x", bs.form, bs.criterion,
        bs.correction, bs.kernel, br.point.kstar_dx, br.point.kstar_dx - paper_k);
    {
      const auto& eq4 = find_row("square", "cubic_eq4");
      const auto& fm = find_row("square", "cubic", "first-moment");
      sum += fmt::format(
          "- The paper's literal Eq. 4 (integral 1.5, so kbar/k -> about 1.5) gives k*dx = {:.4f} on the square "
          "lattice: the paper cannot have used it as printed. `{}`\n",
          eq4.second.point.kstar_dx, eq4.first.command());
      sum += fmt::format(
          "- The first-moment correction (small-k slope exactly 1) lowers the square-lattice k*dx to {:.4f}: "
          "the uncorrected value owes part of its reach to its fast small-k slope (see Figure 2 below), which "
          "makes kbar dx - k dx rise, pass through zero and only then fall to -tol. `{}`\n",
          fm.second.point.kstar_dx, fm.first.command());
    }
    sum += fmt::format("- The abs criterion on the square lattice gives exactly {} for tol = {:.6f} instead of {}.\n",
                       num(paper_k), tol_json["tol"].get<double>(), num(req.tol));
    {
      const bool abs_false =
          fig4["square"]["abs_min_kstar_on_(0.5,1]"]["zeros"] != fig4["square"]["abs_min_kstar_on_(0.5,1]"]["points"] ||
          fig4["line"]["abs_min_kstar_on_(0.5,1]"]["zeros"] != fig4["line"]["abs_min_kstar_on_(0.5,1]"]["points"];
      const double mid_min = std::min(fig4["square"]["abs_min_kstar_on_[1.89,2]"]["kstar_dx"].get<double>(),
                                      fig4["line"]["abs_min_kstar_on_[1.89,2]"]["kstar_dx"].get<double>());
      sum += fmt::format(
          "- Figure 4's \"k*dx = 0 on (0.5, 1] and [1.89, 2]\" under abs tol {}: {} (k*dx is small but "
          "nonzero just above q = 0.5, k*dx at q = 1 on the line is the cd2 value {:.4f}, and on [1.89, 2] "
          "k*dx >= {:.4f}). Under the phase criterion k*dx = 0 on the q runs {} (square) and {} (line).\n",
          num(req.tol), abs_false ? "false" : "confirmed", fig4["claims"]["q1_line"]["kstar_dx"].get<double>(), mid_min,
          inline_runs_text(fig4["square"]["phase_zero_runs"]), inline_runs_text(fig4["line"]["phase_zero_runs"]));
    }
    sum += fmt::format("- Peaks decrease with q: {}. Local maxima near q = 1.02, 2.02, 3.02, 4.02 (within 0.1): ",
                       fig4["claims"]["peaks_decreasing"].get<bool>() ? "yes" : "no");
    for (const char* lat : {"square", "line"}) {
      sum += fmt::format("{} lattice", lat);
      for (const auto& e : fig4[lat]["peaks_near_paper_q"])
        sum += fmt::format(" {}", e.contains("distance") && e["distance"].get<double>() <= 0.1 ? "yes" : "no");
      sum += std::string(lat) == "square" ? "; " : ".\n\n";
    }
    const auto at = md.find("## Figure 2");
    md.insert(at == std::string::npos ? md.size() : at, sum);
  }

  md += md3 + md4;
  md +=
      "## Files\n\n- fig2_curve.csv, fig3_curves.csv: curves (kdx, kbar_dx, abs_error, phase and group velocity "
      "ratios).\n"
      "- fig4_sweep_line.csv, fig4_sweep_square.csv: q, kstar_dx, ppw, neighbours.\n"
      "- fig4_peaks.json: peaks, local maxima, zero runs, claims.\n"
      "- paper_values.json: every setting above, the closest, the tolerance.\n";

  Json peaks_file = Json::object();
  peaks_file["metadata"] =
      metadata_json(command_line, Json{{"criterion", fmt::format("abs: |kbar dx - k dx| <= {}", num(req.tol))}});
  for (auto it = fig4.begin(); it != fig4.end(); ++it) peaks_file[it.key()] = it.value();
  out.files.emplace_back("fig4_peaks.json", to_json_text(peaks_file));
  out.files.emplace_back("paper_values.json", to_json_text(values));
  out.files.emplace_back("report.md", md);
  return out;
}

}  // namespace sphdrp::api

namespace sphdrp::api {

const FieldTable<PaperRequest>& paper_fields() {
  using R = PaperRequest;
  static const FieldTable<R> t{
      "paper",
      "reproduce the paper: DIR/fig2_curve.csv, fig3_curves.csv, fig4_sweep_line.csv, fig4_sweep_square.csv, "
      "fig4_peaks.json, paper_values.json, report.md (the paper's numbers beside ours, with commands)",
      {
          bind<R>(
              {.name = "out",
               .help = "output directory (created if needed; refused when it is not empty, unless `overwrite`; "
                       "files are written to a temporary directory inside it, then renamed in)",
               .range = "a directory path, not empty"},
              [](auto& r) -> auto& { return r.out; }),
          bind<R>(
              {.name = "overwrite",
               .help = "replace the contents of a non-empty `out` (without it such a directory is refused and "
                       "left untouched)",
               .range = "a flag"},
              [](auto& r) -> auto& { return r.overwrite; }),
          bind<R>(
              {.name = "q_step", .help = "Figure 4 sweep step", .range = "in (0, 0.5]"},
              [](auto& r) -> auto& { return r.q_step; }),
          bind<R>(
              {.name = "tol", .help = "abs criterion tolerance", .range = "> 0"},
              [](auto& r) -> auto& { return r.tol; }),
          bind<R>(
              {.name = "n", .help = "samples per curve (k dx = i pi / n)", .range = "an integer in 2..100000"},
              [](auto& r) -> auto& { return r.curve_n; }),
          bind<R>(
              {.name = "threads", .help = "sweep threads, 0 = all cores", .range = "an integer in 0..1024"},
              [](auto& r) -> auto& { return r.threads; }),
      }};
  return t;
}

}  // namespace sphdrp::api
