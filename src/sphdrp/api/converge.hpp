#pragma once
// `sphdrp converge` (issue 15, item 6): the duct of `sphdrp duct` run at successive dx at fixed
// q and fixed CFL number C = c0 dt / dx (dt = C dx / c0 scales with dx), with the dispersion
// analysis's predicted error beside the measured one at each dx. Shared by
// apps/sphdrp/cmd_converge.cpp and the Python binding sphdrp.converge().
//
// Each run is api::run_duct(config, ..., DuctFiles::memory): no file is written. Its errors are
// the duct summary's own, at probe 0 (the duct's centre unless `probe` is given):
//   measured_error  = rel_l2_error           = ||p - p_exact|| / ||p_exact||,
//   predicted_error = predicted_rel_l2_error = ||p_predicted - p_exact|| / ||p_exact||,
// over the pulse window (acoustics/duct_report.hpp), p_predicted the waveform the fully
// discrete dispersion relation predicts (acoustics/prediction.hpp). Between successive dx of
// one q the observed order is log(e_{i-1} / e_i) / log(dx_{i-1} / dx_i) (measured and
// predicted). With two or more q, `crossings` gives for each consecutive pair the dx where the
// ordering of their errors reverses (interpolated linearly in log e against log dx between
// the two levels where the sign of log e_a - log e_b changes), measured and predicted.
//
// Every level's configuration is resolved (acoustics::resolve_config: ranges, memory) and every
// q's coarsest solver built (stability limit) before the first run: bad input or a level that
// cannot fit is refused (invalid_input naming the option of this request: `dx`, `dx_max`,
// `levels`, `cfl`, ...) before anything runs. `stop` (asked before every step) ends the study at
// the next step: the rows of the runs finished so far are kept, the run it stopped is dropped,
// and the Document says "complete": false, "interrupted": true.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sphdrp/api/document.hpp"
#include "sphdrp/common/fields.hpp"
#include "sphdrp/common/progress.hpp"

namespace sphdrp::api {

/// The most levels (dx values) of one study.
inline constexpr int max_converge_levels = 12;

/// Table 1's CFL number: c0 dt / dx = 340 x 4.4e-5 / 0.03 = 0.49867.
inline constexpr double table1_cfl = 340.0 * 4.4e-5 / 0.03;

struct ConvergeRequest {
  std::optional<std::vector<double>> q;   ///< h/dx, one or more; default 1.02 (or a kernel file's design q)
  std::optional<double> cfl;              ///< C = c0 dt / dx; default table1_cfl
  std::optional<std::vector<double>> dx;  ///< the dx values, coarse to fine; excludes dx_max, levels, ratio
  std::optional<double> dx_max;           ///< default 0.03 m: the coarsest dx of dx_max / ratio^i
  std::optional<int> levels;              ///< default 3
  std::optional<double> ratio;            ///< default 2
  bool quiet = false;
  /// The options passed on to the duct as given (kernel, integrator, length, height, ...): the
  /// fields of converge_fields() taken from acoustics::duct_fields().
  Given duct;
  /// Not fields: set by the front end.
  ProgressCallback progress;          ///< each run's steps (acoustics::step_tick), unless quiet
  std::function<std::string()> stop;  ///< asked before every step; non-empty: stop (the answer is the reason)
};

/// The dx values of the study, coarse to fine; throws invalid_input naming the option when they
/// are not finite, > 0, strictly decreasing and at most max_converge_levels.
[[nodiscard]] std::vector<double> converge_dx(const ConvergeRequest& req);

/// Runs the study and lays out its Document: fields (kernel, integrator, cfl, probe, complete,
/// interrupted, stopped_reason, runs_completed, runs_planned, wall_s), table `levels` (q, dx,
/// dt, particles, steps, measured_error, predicted_error, error_ratio, observed_order,
/// predicted_order, prediction_rel_diff, cfl_limit, wall_s), extra `crossings` (two or more q).
[[nodiscard]] Document converge(const ConvergeRequest& req, const std::string& command_line);

/// The options of `sphdrp converge` (fields.hpp).
[[nodiscard]] const FieldTable<ConvergeRequest>& converge_fields();

}  // namespace sphdrp::api
