#pragma once
// `sphdrp paper`: the reproduction of the paper's dispersion results on built-in defaults.
//   Figure 2  cubic spline, q = h/dx = 1.02, kbar dx against k dx (2D square along x; 1D line)
//   Figure 3  the same for several q (long format, a q column)
//   Figure 4  k*dx against q, q = 0.5..5 (abs criterion, tol 0.005), line and square, peaks
//   Section 3 the stated k*dx = 0.372 at q = 1.02 set beside what each plausible setting
//             gives (lattice, direction, form, criterion, first-moment correction, cubic vs the
//             literal Eq. 4), the closest setting, and the abs tolerance that would give 0.372;
//             Figure 4's claims (k*dx = 0 on (0.5, 1] and [1.89, 2], decreasing peaks, peaks near
//             1.02, 2.02, 3.02, 4.02) checked.
// Every number comes from sphdrp::api (curve, kstar, run_sweep), and every statement carries
// the `sphdrp ...` command that reproduces it. paper_results.hpp holds the numbers as typed
// values (paper_results()) and the renderer of the files (render_paper()).

#include <string>
#include <utility>
#include <vector>

#include "sphdrp/api/document.hpp"
#include "sphdrp/common/fields.hpp"

namespace sphdrp::api {

struct PaperRequest {
  double q_step = 0.001;       ///< Figure 4 sweep step
  double tol = 0.005;          ///< Tam & Webb's abs tolerance
  int curve_n = 400;           ///< samples of the curves, k dx = i pi / n
  double paper_q = 1.02;       ///< the paper's h/dx for Figure 2
  double paper_kstar = 0.372;  ///< the paper's stated k*dx at h = 1.02 dx
  int threads = 0;             ///< sweep threads, 0..1024 (0: all cores)
  std::string out = "out";     ///< the directory the front end writes the files into
  bool overwrite = false;      ///< replace the contents of a non-empty `out` (api/output.hpp)
};

struct PaperOutput {
  /// File name -> contents: fig2_curve.csv, fig3_curves.csv, fig4_sweep_line.csv,
  /// fig4_sweep_square.csv, fig4_peaks.json, paper_values.json, report.md.
  std::vector<std::pair<std::string, std::string>> files;
  Json values;  ///< the contents of paper_values.json
};

/// Computes every figure and value: render_paper(paper_results(req), command_line). Throws
/// sphdrp::invalid_input for bad settings.
[[nodiscard]] PaperOutput paper(const PaperRequest& req, const std::string& command_line);

/// The options of `sphdrp paper` (fields.hpp).
[[nodiscard]] const FieldTable<PaperRequest>& paper_fields();

}  // namespace sphdrp::api
