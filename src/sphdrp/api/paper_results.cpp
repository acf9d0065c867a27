// paper_results(): every number of `sphdrp paper` from sphdrp::api (curve, kstar, run_sweep).
// No text is built here; paper_report.cpp renders these values.

#include "sphdrp/api/paper_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sphdrp/common/errors.hpp"

namespace sphdrp::api {

KstarRequest kstar_request(const PaperSetting& s) {
  KstarRequest r;
  r.op.kernel = s.kernel;
  r.op.q = s.q;
  r.op.lattice = s.lattice;
  r.op.form = s.form;
  r.op.correction = s.correction;
  r.criterion = s.criterion;
  r.tol = s.tol;
  r.all_directions = s.all_directions;
  return r;
}

PaperRangeStats paper_range_stats(const std::vector<SweepPoint>& pts, double lo, bool lo_open, double hi) {
  PaperRangeStats s;
  for (const SweepPoint& p : pts) {
    const bool in = (lo_open ? p.q > lo + 1e-9 : p.q >= lo - 1e-9) && p.q <= hi + 1e-9;
    if (!in) continue;
    ++s.points;
    if (p.point.kstar_dx == 0.0) ++s.zeros;
    if (p.point.kstar_dx < s.min_kstar_dx) {
      s.min_kstar_dx = p.point.kstar_dx;
      s.q_at_min = p.q;
    }
  }
  return s;
}

namespace {

void validate(const PaperRequest& req) {
  if (!std::isfinite(req.q_step) || !(req.q_step > 0.0) || req.q_step > 0.5)
    throw invalid_input("q_step", fmt::format("{} must be finite and in (0, 0.5]", req.q_step));
  if (!std::isfinite(req.tol) || !(req.tol > 0.0))
    throw invalid_input("tol", fmt::format("{} must be finite and > 0", req.tol));
  if (req.curve_n < 2 || req.curve_n > 100000)
    throw invalid_input("n", fmt::format("{} is outside 2..100000", req.curve_n));
  if (req.threads < 0 || req.threads > 1024)
    throw invalid_input("threads", fmt::format("{} is outside 0..1024", req.threads));
  if (req.out.empty()) throw invalid_input("out", "the output directory must not be empty");
}

/// The cubic spline's curve at q along x on a lattice.
CurveResult cubic_curve(double q, const std::string& lattice, int n) {
  CurveRequest c;
  c.op.kernel = "cubic";
  c.op.q = q;
  c.op.lattice = lattice;
  c.n = n;
  return curve(c);
}

double kstar_dx(const PaperSetting& s) { return kstar(kstar_request(s)).point.kstar_dx; }

PaperFigure2 figure2(const PaperRequest& req) {
  PaperFigure2 f;
  f.square = cubic_curve(req.paper_q, "square", req.curve_n);
  f.line = cubic_curve(req.paper_q, "line", req.curve_n);
  const auto& pts = f.square.points;
  f.max_kbar_dx_square =
      std::max_element(pts.begin(), pts.end(), [](auto& x, auto& y) { return x.kbar_dx < y.kbar_dx; })->kbar_dx;
  return f;
}

PaperFigure3 figure3(const PaperRequest& req) {
  const std::vector<double> qs{0.8, 1.0, 1.02, 1.5, 2.02, 2.5, 3.02, 4.02, 5.0};
  PaperFigure3 f;
  for (const char* lattice : {"square", "line"})
    for (double q : qs) f.curves.push_back({lattice, q, cubic_curve(q, lattice, req.curve_n)});
  for (double q : qs) {
    PaperFigure3Row row;
    row.square.q = q;
    row.square.tol = req.tol;
    PaperSetting line = row.square;
    line.lattice = "line";
    row.kstar_dx_square = kstar_dx(row.square);
    row.kstar_dx_line = kstar_dx(line);
    f.rows.push_back(row);
  }
  return f;
}

/// Runs of consecutive sweep points (by index) where pred holds.
template <class Pred>
std::vector<PaperQRun> runs(const std::vector<SweepPoint>& pts, Pred pred) {
  std::vector<PaperQRun> out;
  std::size_t i = 0;
  while (i < pts.size()) {
    if (!pred(pts[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < pts.size() && pred(pts[j + 1])) ++j;
    out.push_back({pts[i].q, pts[j].q});
    i = j + 1;
  }
  return out;
}

bool zero(const SweepPoint& p) { return p.point.kstar_dx == 0.0; }

const SweepPoint& nearest_point(const std::vector<SweepPoint>& pts, double q) {
  if (pts.empty()) throw invalid_input("q_step", "the sweep has no point with a neighbour");
  return *std::min_element(pts.begin(), pts.end(), [q](const SweepPoint& a, const SweepPoint& b) {
    return std::abs(a.q - q) < std::abs(b.q - q);
  });
}

PaperNearTarget near_target(const std::vector<SweepPoint>& pts, const std::vector<SweepPeak>& maxima, double t) {
  PaperNearTarget e{t, nearest_point(pts, t).point.kstar_dx, std::nullopt};
  const auto best = std::min_element(maxima.begin(), maxima.end(), [t](const SweepPeak& a, const SweepPeak& b) {
    return std::abs(a.q - t) < std::abs(b.q - t);
  });
  if (best != maxima.end()) e.nearest_maximum = PaperNearestMaximum{best->q, best->kstar_dx, std::abs(best->q - t)};
  return e;
}

bool strictly_decreasing(const std::vector<SweepPeak>& peaks) {
  for (std::size_t i = 1; i < peaks.size(); ++i)
    if (!(peaks[i].kstar_dx < peaks[i - 1].kstar_dx)) return false;
  return true;
}

/// The abs and phase sweeps of the cubic spline over q = 0.5..5 on one lattice.
PaperFigure4Lattice figure4_lattice(const PaperRequest& req, const std::string& lattice) {
  SweepRequest s;
  s.kernel = "cubic";
  s.lattice = lattice;
  s.q_min = 0.5;
  s.q_max = 5.0;
  s.q_step = req.q_step;
  s.tol = req.tol;
  s.threads = req.threads;
  PaperFigure4Lattice f;
  f.lattice = lattice;
  f.abs = run_sweep(s);
  s.criterion = "phase";
  f.phase = run_sweep(s);
  f.phase_zero_runs = runs(f.phase.result.points, zero);

  const auto& pts = f.abs.result.points;
  f.local_maxima = find_peaks(pts, 1e-4);
  f.peaks_decreasing = strictly_decreasing(f.abs.result.peaks);
  for (double t : {1.02, 2.02, 3.02, 4.02}) f.near_paper_q.push_back(near_target(pts, f.local_maxima, t));
  f.abs_zero_runs = runs(pts, zero);
  f.abs_low = paper_range_stats(pts, 0.5, true, 1.0);
  f.abs_mid = paper_range_stats(pts, 1.89, false, 2.0);
  f.abs_below_0_05_runs = runs(pts, [](const SweepPoint& p) { return p.point.kstar_dx < 0.05; });
  return f;
}

/// q = 1 on the line: kbar dx = sin(k dx), the cd2 stencil (docs/references.md).
PaperClaims claims(const PaperRequest& req, bool peaks_decreasing) {
  PaperClaims c;
  c.q1_line.q = 1.0;
  c.q1_line.lattice = "line";
  c.q1_line.tol = req.tol;
  c.q1_line_kstar_dx = kstar_dx(c.q1_line);
  KstarRequest cd2;
  cd2.op.stencil = "cd2";
  cd2.op.lattice = "line";
  cd2.tol = req.tol;
  c.cd2_kstar_dx = kstar(cd2).point.kstar_dx;
  c.peaks_decreasing = peaks_decreasing;
  return c;
}

PaperFigure4 figure4(const PaperRequest& req) {
  PaperFigure4 f;
  f.line = figure4_lattice(req, "line");
  f.square = figure4_lattice(req, "square");
  f.claims = claims(req, f.line.peaks_decreasing && f.square.peaks_decreasing);
  return f;
}

/// Every reading: kernel (cubic, literal Eq. 4) x lattice and direction x form x criterion x
/// first-moment correction.
std::vector<PaperSettingRow> settings(const PaperRequest& req) {
  std::vector<PaperSettingRow> rows;
  for (const char* kernel : {"cubic", "cubic_eq4"})
    for (const char* lattice : {"line", "square"})
      for (bool all : {false, true}) {
        if (all && std::string(lattice) == "line") continue;
        for (const char* form : {"directional", "acoustic"})
          for (const char* criterion : {"abs", "phase", "group"})
            for (const char* correction : {"none", "first-moment"}) {
              const PaperSetting s{kernel, lattice, all, form, criterion, correction, req.tol, req.paper_q};
              rows.push_back({s, kstar(kstar_request(s))});
            }
      }
  return rows;
}

/// The found row whose k*dx is nearest paper_kstar (the first of equals; row 0 if none is found).
std::size_t closest(const std::vector<PaperSettingRow>& rows, double paper_kstar) {
  double best_diff = std::numeric_limits<double>::infinity();
  std::size_t best = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DeviatingPoint& p = rows[i].result.point;
    const double diff = std::abs(p.kstar_dx - paper_kstar);
    if (p.status == DeviationStatus::found && diff < best_diff) {
      best_diff = diff;
      best = i;
    }
  }
  return best;
}

/// kstar(tol) is the first k dx where |kbar dx - k dx| exceeds tol, so the tol that gives
/// paper_kstar is max |e| over (0, paper_kstar], attained there when |e| is increasing.
PaperTolerance tolerance(const PaperRequest& req) {
  CurveRequest c;
  c.op.kernel = "cubic";
  c.op.q = req.paper_q;
  c.op.lattice = "square";
  c.n = 20000;
  c.kdx_max = req.paper_kstar;
  const CurveResult cr = curve(c);
  PaperTolerance t;
  for (const CurvePoint& p : cr.points) t.max_abs_error = std::max(t.max_abs_error, std::abs(p.abs_error));
  const double at_paper = std::abs(cr.points.back().abs_error);
  t.attained_at_paper_kstar = t.max_abs_error <= at_paper * (1.0 + 1e-12);
  t.setting.q = req.paper_q;
  t.setting.tol = at_paper;
  t.kstar_dx_with_this_tol = kstar_dx(t.setting);
  return t;
}

}  // namespace

PaperResults paper_results(const PaperRequest& req) {
  validate(req);
  PaperResults r;
  r.request = req;
  r.figure2 = figure2(req);
  r.figure3 = figure3(req);
  r.figure4 = figure4(req);
  r.settings = settings(req);
  r.closest = closest(r.settings, req.paper_kstar);
  r.tolerance = tolerance(req);
  return r;
}

}  // namespace sphdrp::api
