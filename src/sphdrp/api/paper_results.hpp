#pragma once
// The numbers of `sphdrp paper` as plain values (paper.hpp describes what is reproduced).
// paper_results() computes them from sphdrp::api (curve, kstar, run_sweep) and builds no text;
// render_paper() turns them into the seven files, reading only these fields.

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sphdrp/api/analysis.hpp"
#include "sphdrp/api/paper.hpp"

namespace sphdrp::api {

/// One way of reading "the deviating point at h = 1.02 dx": the options of one `sphdrp kstar`.
struct PaperSetting {
  std::string kernel = "cubic";
  std::string lattice = "square";
  bool all_directions = false;  ///< false: along x (theta 0)
  std::string form = "directional";
  std::string criterion = "abs";
  std::string correction = "none";
  double tol = 0.005;
  double q = 1.02;
};

/// The kstar request of a setting.
[[nodiscard]] KstarRequest kstar_request(const PaperSetting& s);

/// A setting and what kstar gives for it.
struct PaperSettingRow {
  PaperSetting setting;
  KstarResult result;
};

/// Figure 2: the cubic spline's curve at the paper's q on the square lattice (along x) and the line.
struct PaperFigure2 {
  CurveResult square;
  CurveResult line;
  double max_kbar_dx_square = 0.0;  ///< the curve's maximum on the square lattice
};

/// One curve of Figure 3.
struct PaperFigure3Curve {
  std::string lattice;
  double q = 0.0;
  CurveResult curve;
};

/// The deviating points of one Figure 3 q (abs criterion, along x).
struct PaperFigure3Row {
  PaperSetting square;  ///< the square-lattice setting; the line one differs only in lattice
  double kstar_dx_square = 0.0;
  double kstar_dx_line = 0.0;
};

struct PaperFigure3 {
  std::vector<PaperFigure3Curve> curves;  ///< every lattice (square, line) times every q
  std::vector<PaperFigure3Row> rows;      ///< one per q
};

/// A run of consecutive sweep points where a property holds, by its first and last q.
struct PaperQRun {
  double q_first = 0.0;
  double q_last = 0.0;
};

/// k*dx over the sweep points with q in a range.
struct PaperRangeStats {
  double min_kstar_dx = std::numeric_limits<double>::infinity();
  double q_at_min = 0.0;
  int zeros = 0;   ///< points with k*dx = 0
  int points = 0;  ///< points in the range
};

/// k*dx over the points with q in (lo, hi] (lo_open) or [lo, hi], with 1e-9 slack in q.
[[nodiscard]] PaperRangeStats paper_range_stats(const std::vector<SweepPoint>& pts, double lo, bool lo_open, double hi);

/// The local maximum of k*dx(q) nearest to a q the paper names.
struct PaperNearestMaximum {
  double q = 0.0;
  double kstar_dx = 0.0;
  double distance = 0.0;  ///< |q - target|
};

/// k*dx at one of the paper's q values (1.02, 2.02, 3.02, 4.02), and the local maximum nearest it.
struct PaperNearTarget {
  double target_q = 0.0;
  double kstar_dx_at_target = 0.0;  ///< at the sweep point nearest target_q
  std::optional<PaperNearestMaximum> nearest_maximum;
};

/// Figure 4 on one lattice: the abs sweep and what is read off it and off the phase sweep.
struct PaperFigure4Lattice {
  std::string lattice;
  SweepOutput abs;                      ///< the abs-criterion sweep (its peaks, CSV rows)
  std::vector<SweepPeak> local_maxima;  ///< maxima of prominence >= 1e-4
  bool peaks_decreasing = true;         ///< abs.result.peaks strictly decrease in k*dx
  std::vector<PaperNearTarget> near_paper_q;
  std::vector<PaperQRun> abs_zero_runs;  ///< k*dx = 0 under abs
  PaperRangeStats abs_low;               ///< q in (0.5, 1]
  PaperRangeStats abs_mid;               ///< q in [1.89, 2]
  std::vector<PaperQRun> abs_below_0_05_runs;
  SweepOutput phase;                       ///< the same sweep under the phase criterion
  std::vector<PaperQRun> phase_zero_runs;  ///< k*dx = 0 under the phase criterion
};

/// Figure 4's claims checked beyond its lattices: q = 1 on the line is the cd2 stencil.
struct PaperClaims {
  PaperSetting q1_line;  ///< cubic, q = 1, line, abs
  double q1_line_kstar_dx = 0.0;
  double cd2_kstar_dx = 0.0;     ///< the cd2 stencil on the line, same tolerance
  bool peaks_decreasing = true;  ///< on both lattices
};

struct PaperFigure4 {
  PaperFigure4Lattice line;
  PaperFigure4Lattice square;
  PaperClaims claims;
};

/// The abs tolerance at which the square lattice (cubic, along x) gives the paper's k*dx.
struct PaperTolerance {
  PaperSetting setting;                  ///< its tol is |kbar dx - k dx| at the paper's k*dx
  double max_abs_error = 0.0;            ///< max |kbar dx - k dx| over (0, paper k*dx]
  bool attained_at_paper_kstar = false;  ///< the maximum is at the paper's k*dx (|error| increasing)
  double kstar_dx_with_this_tol = 0.0;
};

struct PaperResults {
  PaperRequest request;
  PaperFigure2 figure2;
  PaperFigure3 figure3;
  PaperFigure4 figure4;
  std::vector<PaperSettingRow> settings;  ///< every reading of k*dx at the paper's q
  std::size_t closest = 0;                ///< the found row nearest the paper's k*dx
  PaperTolerance tolerance;
};

/// Computes every figure and value. Throws sphdrp::invalid_input for bad settings.
[[nodiscard]] PaperResults paper_results(const PaperRequest& req);

/// The seven files of `sphdrp paper` and paper_values.json's contents, from typed results.
[[nodiscard]] PaperOutput render_paper(const PaperResults& r, const std::string& command_line);

}  // namespace sphdrp::api
