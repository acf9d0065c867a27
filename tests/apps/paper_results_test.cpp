// Tests of sphdrp::api::paper_results() and render_paper() (src/sphdrp/api/paper_results.hpp):
// the typed results meet properties checked here by other means (the closest setting is the
// minimum of |k*dx - 0.372| over the found rows; Figure 4's range statistics and zero runs
// agree with counting the sweep points on the q grid; the tolerance reproduces 0.372), and the
// rendered JSON carries the typed values.

#include "sphdrp/api/paper_results.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/test_support.hpp"

namespace sphdrp::api {
namespace {

using sphdrp::test::IsNear;

/// A coarse paper run (q step 0.01, 60-point curves), computed once for the suite.
const PaperResults& coarse() {
  static const PaperResults r = [] {
    PaperRequest req;
    req.q_step = 0.01;
    req.curve_n = 60;
    req.threads = 1;
    return paper_results(req);
  }();
  return r;
}

TEST(PaperResults, ClosestSettingIsTheFoundRowNearestThePapersValue) {
  const PaperResults& r = coarse();
  // 2 kernels x (line, square along x, square over all directions) x 2 forms x 3 criteria x 2 corrections.
  ASSERT_EQ(r.settings.size(), 72u);
  double best = std::numeric_limits<double>::infinity();
  for (const PaperSettingRow& row : r.settings)
    if (row.result.point.status == DeviationStatus::found)
      best = std::min(best, std::abs(row.result.point.kstar_dx - 0.372));
  ASSERT_LT(r.closest, r.settings.size());
  const DeviatingPoint& c = r.settings[r.closest].result.point;
  EXPECT_EQ(c.status, DeviationStatus::found);
  EXPECT_EQ(std::abs(c.kstar_dx - 0.372), best);
  // Every row ran at the paper's q with the request's tolerance.
  for (const PaperSettingRow& row : r.settings) {
    EXPECT_EQ(row.setting.q, 1.02);
    EXPECT_EQ(row.setting.tol, 0.005);
  }
}

/// The sweep points with q_grid(i) = 0.5 + i 0.01 for i in [first, last], by grid index.
std::vector<const SweepPoint*> on_grid(const std::vector<SweepPoint>& pts, int first, int last) {
  std::vector<const SweepPoint*> out;
  for (const SweepPoint& p : pts) {
    const long i = std::lround((p.q - 0.5) / 0.01);
    if (i >= first && i <= last) out.push_back(&p);
  }
  return out;
}

void expect_range(const PaperRangeStats& s, const std::vector<const SweepPoint*>& pts, const std::string& what) {
  int zeros = 0;
  double min_k = std::numeric_limits<double>::infinity();
  for (const SweepPoint* p : pts) {
    zeros += p->point.kstar_dx == 0.0 ? 1 : 0;
    min_k = std::min(min_k, p->point.kstar_dx);
  }
  EXPECT_EQ(s.points, static_cast<int>(pts.size())) << what;
  EXPECT_EQ(s.zeros, zeros) << what;
  EXPECT_EQ(s.min_kstar_dx, min_k) << what;
  const auto at = std::find_if(pts.begin(), pts.end(), [&](const SweepPoint* p) { return p->q == s.q_at_min; });
  ASSERT_NE(at, pts.end()) << what << ": q_at_min is not a point of the range";
  EXPECT_EQ((*at)->point.kstar_dx, min_k) << what;
}

TEST(PaperResults, Figure4RangeStatsAgreeWithCountingTheSweepPoints) {
  for (const PaperFigure4Lattice* f : {&coarse().figure4.line, &coarse().figure4.square}) {
    const auto& pts = f->abs.result.points;
    // (0.5, 1] is grid indices 1..50, [1.89, 2] is 139..150: 50 and 12 points.
    const auto low = on_grid(pts, 1, 50), mid = on_grid(pts, 139, 150);
    EXPECT_EQ(low.size(), 50u) << f->lattice;
    EXPECT_EQ(mid.size(), 12u) << f->lattice;
    expect_range(f->abs_low, low, f->lattice + " (0.5, 1]");
    expect_range(f->abs_mid, mid, f->lattice + " [1.89, 2]");
  }
}

TEST(PaperResults, RangeStatsCountTheZerosOfThePhaseSweep) {
  // Under the phase criterion k*dx = 0 on part of (0.5, 1] and [1.89, 2], so the zero count is exercised.
  for (const PaperFigure4Lattice* f : {&coarse().figure4.line, &coarse().figure4.square}) {
    const auto& pts = f->phase.result.points;
    const auto low = on_grid(pts, 1, 50), mid = on_grid(pts, 139, 150);
    const PaperRangeStats s = paper_range_stats(pts, 0.5, true, 1.0);
    expect_range(s, low, f->lattice + " phase (0.5, 1]");
    EXPECT_GT(s.zeros, 0) << f->lattice;
    EXPECT_LT(s.zeros, s.points) << f->lattice;
    expect_range(paper_range_stats(pts, 1.89, false, 2.0), mid, f->lattice + " phase [1.89, 2]");
  }
}

/// Whether the runs cover exactly the points where pred holds, each run maximal.
template <class Pred>
::testing::AssertionResult RunsCover(const std::vector<PaperQRun>& runs, const std::vector<SweepPoint>& pts,
                                     Pred pred) {
  std::vector<bool> covered(pts.size(), false);
  for (const PaperQRun& run : runs) {
    if (!(run.q_first <= run.q_last))
      return ::testing::AssertionFailure() << "run " << run.q_first << " > " << run.q_last;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (pts[i].q >= run.q_first && pts[i].q <= run.q_last) covered[i] = true;
  }
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (covered[i] != pred(pts[i]))
      return ::testing::AssertionFailure() << "q = " << pts[i].q << (covered[i] ? " covered" : " not covered");
  for (std::size_t k = 1; k < runs.size(); ++k)  // maximal: runs are separated by a point outside
    if (!(runs[k].q_first > runs[k - 1].q_last + 0.015))
      return ::testing::AssertionFailure() << "runs " << k - 1 << " and " << k << " touch";
  return ::testing::AssertionSuccess();
}

TEST(PaperResults, Figure4RunsAreTheMaximalRunsOfTheirProperty) {
  for (const PaperFigure4Lattice* f : {&coarse().figure4.line, &coarse().figure4.square}) {
    const auto& pts = f->abs.result.points;
    EXPECT_TRUE(RunsCover(f->abs_zero_runs, pts, [](const SweepPoint& p) { return p.point.kstar_dx == 0.0; }))
        << f->lattice;
    EXPECT_TRUE(RunsCover(f->abs_below_0_05_runs, pts, [](const SweepPoint& p) { return p.point.kstar_dx < 0.05; }))
        << f->lattice;
    EXPECT_FALSE(f->phase_zero_runs.empty()) << f->lattice;
    EXPECT_TRUE(RunsCover(f->phase_zero_runs, f->phase.result.points, [](const SweepPoint& p) {
      return p.point.kstar_dx == 0.0;
    })) << f->lattice;
  }
}

TEST(PaperResults, NearTargetsReadTheSweepAtThePapersQ) {
  for (const PaperFigure4Lattice* f : {&coarse().figure4.line, &coarse().figure4.square}) {
    ASSERT_EQ(f->near_paper_q.size(), 4u);
    for (const PaperNearTarget& e : f->near_paper_q) {
      // The grid (step 0.01 from 0.5) holds each target: the sweep point there is k*dx of a direct kstar call.
      PaperSetting s;
      s.q = e.target_q;
      s.lattice = f->lattice;
      EXPECT_TRUE(IsNear(e.kstar_dx_at_target, kstar(kstar_request(s)).point.kstar_dx, 1e-9))
          << f->lattice << " q = " << e.target_q;
      ASSERT_TRUE(e.nearest_maximum.has_value());
      EXPECT_EQ(e.nearest_maximum->distance, std::abs(e.nearest_maximum->q - e.target_q));
      for (const SweepPeak& m : f->local_maxima) EXPECT_GE(std::abs(m.q - e.target_q), e.nearest_maximum->distance);
    }
  }
}

TEST(PaperResults, TheToleranceReproducesThePapersValue) {
  const PaperTolerance& t = coarse().tolerance;
  EXPECT_TRUE(t.attained_at_paper_kstar);
  EXPECT_LE(t.setting.tol, t.max_abs_error);
  EXPECT_TRUE(IsNear(t.kstar_dx_with_this_tol, 0.372, 1e-6));
  // A tolerance 1 % smaller is exceeded earlier.
  PaperSetting tighter = t.setting;
  tighter.tol *= 0.99;
  EXPECT_LT(kstar(kstar_request(tighter)).point.kstar_dx, 0.372);
}

TEST(PaperResults, Figure2ReturnsToZeroAtPi) {
  const PaperFigure2& f = coarse().figure2;
  ASSERT_EQ(f.square.points.size(), 60u);
  EXPECT_TRUE(IsNear(f.square.points.back().kdx, std::numbers::pi, 1e-12));
  EXPECT_TRUE(IsNear(f.square.points.back().kbar_dx, 0.0, 1e-9));
  EXPECT_TRUE(IsNear(f.line.points.back().kbar_dx, 0.0, 1e-9));
  EXPECT_GT(f.max_kbar_dx_square, f.square.points.front().kbar_dx);
}

TEST(PaperReport, TheJsonCarriesTheTypedValues) {
  const PaperResults& r = coarse();
  const PaperOutput out = render_paper(r, "sphdrp paper --q-step 0.01 --n 60 --threads 1");
  ASSERT_EQ(out.files.size(), 7u);
  const Json& v = out.values;
  EXPECT_EQ(v["closest"], v["settings"][r.closest]);
  EXPECT_EQ(v["closest"]["kstar_dx"].get<double>(), r.settings[r.closest].result.point.kstar_dx);
  const Json& sq = v["figure4"]["square"]["abs_min_kstar_on_(0.5,1]"];
  EXPECT_EQ(sq["zeros"].get<int>(), r.figure4.square.abs_low.zeros);
  EXPECT_EQ(sq["points"].get<int>(), r.figure4.square.abs_low.points);
  EXPECT_EQ(v["abs_tol_for_paper_value"]["tol"].get<double>(), r.tolerance.setting.tol);
  EXPECT_EQ(v["figure4"]["line"]["phase_zero_runs"].size(), r.figure4.line.phase_zero_runs.size());
  // fig4_peaks.json is the metadata followed by paper_values.json's figure4 members, in order.
  const Json peaks = Json::parse(out.files[4].second);
  EXPECT_EQ(out.files[4].first, "fig4_peaks.json");
  std::vector<std::string> keys;
  for (auto it = peaks.begin(); it != peaks.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"metadata", "line", "square", "claims"}));
  EXPECT_EQ(peaks["square"], v["figure4"]["square"]);
}

TEST(PaperResults, RefusesBadSettingsNamingTheField) {
  PaperRequest req;
  req.q_step = 0.6;
  try {
    (void)paper_results(req);
    ADD_FAILURE() << "no throw";
  } catch (const invalid_input& e) {
    EXPECT_EQ(e.parameter(), "q_step");
  }
}

}  // namespace
}  // namespace sphdrp::api
