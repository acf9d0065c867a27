#pragma once
// k*dx against q = h/dx (Figure 4 of the paper), with local peaks.

#include <vector>

#include "sphdrp/common/progress.hpp"
#include "sphdrp/dispersion/deviating_point.hpp"

namespace sphdrp {

struct SweepSettings {
  double q_min = 0.5;
  double q_max = 5.0;
  double q_step = 0.01;
  Vec3 direction{1.0, 0.0, 0.0};
  bool all_directions = false;  ///< minimum over directions at every q (slower)
  SymbolForm form = SymbolForm::directional;
  Correction correction = Correction::none;
  DeviationSettings deviation;
  unsigned threads = 0;           ///< 0: std::thread::hardware_concurrency()
  double min_prominence = 0.005;  ///< a peak must stand this far above its surroundings
  /// Progress ("sweep", counting q values): called on the calling thread only (progress.hpp);
  /// empty: none.
  ProgressCallback progress;
};

struct SweepPoint {
  double q = 0.0;
  DeviatingPoint point;
  int neighbours = 0;  ///< particles inside the support, the particle itself excluded
  double theta_deg = 0.0;
};

struct SweepPeak {
  double q = 0.0;
  double kstar_dx = 0.0;
  double ppw = 0.0;
  double prominence = 0.0;
};

struct SweepResult {
  std::vector<SweepPoint> points;
  std::vector<SweepPeak> peaks;
};

/// The q values of a sweep: q_min + i q_step for i = 0..n with q <= q_max (1e-9 slack);
/// q values <= 1/kappa (no neighbour) are skipped by sweep(). Throws sphdrp::invalid_input for
/// q_step <= 0, q_min <= 0, q_max < q_min, non-finite values or more than 1e7 points.
[[nodiscard]] std::vector<double> sweep_grid(double q_min, double q_max, double q_step);

/// Runs the sweep on `threads` threads; the result does not depend on the thread count.
[[nodiscard]] SweepResult sweep(const Kernel& kernel, const Lattice& lattice, const SweepSettings& settings);

/// Local maxima of kstar(q) whose topographic prominence is at least min_prominence. A maximum
/// at either end of the sampled range counts as a one-sided peak (widen the range to tell).
[[nodiscard]] std::vector<SweepPeak> find_peaks(const std::vector<SweepPoint>& points, double min_prominence);

}  // namespace sphdrp
