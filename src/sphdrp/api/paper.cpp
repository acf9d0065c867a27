#include "sphdrp/api/paper.hpp"

#include "sphdrp/api/paper_results.hpp"

namespace sphdrp::api {

PaperOutput paper(const PaperRequest& req, const std::string& command_line) {
  return render_paper(paper_results(req), command_line);
}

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
