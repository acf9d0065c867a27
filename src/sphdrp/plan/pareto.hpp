#pragma once
// Internal to sphdrp::plan: the Pareto front of predicted error against predicted wall time
// (planner.hpp), the one filter for the grid's points and for the front with the refined
// settings joined.

#include <cstddef>
#include <optional>
#include <vector>

#include "sphdrp/plan/enumeration.hpp"

namespace sphdrp::plan::detail {

/// A candidate of the front: its wall time, its error and what it stands for.
struct FrontPoint {
  double wall = 0.0;
  double error = 0.0;
  std::size_t index = 0;  ///< the caller's
};

/// The Pareto filter: the points sorted by (wall, error); a point stays when its error is at
/// most max_error (if given) and below that of every cheaper point kept (by a relative
/// 1e-12). Returns the indices of the kept points, by increasing wall time.
[[nodiscard]] std::vector<std::size_t> pareto_front(std::vector<FrontPoint> points, std::optional<double> max_error);

/// The front of the enumeration's grid: every combination at every enumerated X, filtered with
/// errors beyond a full cycle (2 pi rad, which carry no information) left off. Filtered on the
/// grid's upper bounds of E; each setting kept carries its exact E (predicted_phase_error) and
/// the result is filtered again on those.
[[nodiscard]] std::vector<Setting> grid_front(const Enumeration& en);

/// Keeps a front readable: at most ~60 settings, thinned evenly (by index) when longer, always
/// keeping those with errors within a factor 3 of e_max and the last one.
[[nodiscard]] std::vector<Setting> thin_front(std::vector<Setting> front, double e_max);

/// `front` with `more` joined, Pareto-filtered again (no error bound).
[[nodiscard]] std::vector<Setting> join_front(std::vector<Setting> front, const std::vector<Setting>& more);

}  // namespace sphdrp::plan::detail
