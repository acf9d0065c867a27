#pragma once
// The request of `sphdrp rank` and the Document it produces: every built-in kernel (but the
// paper's mis-normalised cubic_eq4, unless named; and the kernel files of `kernel_dir`
// designed for the lattice) swept over q = h/dx on one lattice, and
// for each criterion (abs, phase, group) the q of largest k*dx per kernel, its k*dx, PPW and
// neighbour count, and the robustness band: the interval of q around the best where k*dx stays
// within `band` percent of its best. Kernels are ranked per criterion by that best k*dx (larger
// first; ties: fewer neighbours, then the name). q values with fewer than `min_neighbours`
// neighbours are left out of the best and of the band.
//
// Each (kernel, criterion) is one sweep (sphdrp/dispersion/sweep.hpp) with the same settings as
// `sphdrp sweep --kernel K --criterion C ...`, so a rank's best k*dx is that sweep's largest
// (tests/apps/rank_test.cpp checks it against `sweep` and `kstar`).
//
// Table `ranking`: criterion, rank, kernel, q, kstar_dx, ppw, neighbours, band_q_min,
// band_q_max, note (a kernel with no admissible q: rank, q and the numbers null, the note says
// why; a best at the end of the range says so: widen it). With `curves`, the member `curves`
// (every sweep: kernel, criterion, design_q, q, kstar_dx, neighbours); with kernel_dir,
// `skipped_kernels`.

#include <optional>
#include <string>
#include <vector>

#include "sphdrp/api/document.hpp"
#include "sphdrp/common/fields.hpp"
#include "sphdrp/common/progress.hpp"

namespace sphdrp::api {

struct RankRequest {
  std::vector<std::string> kernels;    ///< built-in names and kernel files; default: every built-in but cubic_eq4
  std::string kernel_dir;              ///< also every *.json kernel file here designed for the lattice
  std::optional<int> dim;              ///< 1..3; default 2, or the lattice's dimension
  std::optional<std::string> lattice;  ///< line|square|hex|cubic; default by dim
  std::vector<std::string> criteria{"abs", "phase", "group"};
  double tol = 0.005;               ///< of every criterion
  std::string form = "acoustic";    ///< acoustic (|Ghat|, the linearised Euler system) | directional (Eq. 20)
  std::string correction = "none";  ///< none | first-moment
  bool all_directions = true;       ///< the minimum over directions (false: along x)
  double q_min = 0.6;
  double q_max = 2.5;
  double q_step = 0.02;
  int min_neighbours = 0;  ///< q values with fewer neighbours are left out
  double band = 5.0;       ///< robustness band: k*dx within this percentage of the best
  int threads = 0;         ///< 0..1024 (0: all cores)
  bool curves = false;     ///< add `curves` (every sweep's q, kstar_dx, neighbours) to the output
  bool quiet = false;      ///< no progress (the (kernel, criterion, q) points done)
  /// Where progress goes (progress.hpp), unless quiet; set by the front end, not a field.
  ProgressCallback progress;
};

/// Runs the sweeps and lays out the ranking. Throws sphdrp::invalid_input naming the first bad
/// option (checked before any sweep runs).
[[nodiscard]] Document rank(const RankRequest& req, const std::string& command_line);

/// The options of `sphdrp rank` (fields.hpp).
[[nodiscard]] const FieldTable<RankRequest>& rank_fields();

}  // namespace sphdrp::api
