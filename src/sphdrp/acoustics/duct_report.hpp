#pragma once
// Comparison of a duct run with the exact solution and with the dispersion analysis's
// prediction, and the text of the outputs (summary JSON, probe CSV, dispersion CSV, VTU/PVD).
// Writing the files (atomically) is the caller's business.
//
// Per probe at the particle position x (the particle nearest to the requested point):
//  - the pulse window: t in [t_c - t0, t_c + t0], t_c = t0 + x/c0 the exact arrival (Gaussian);
//    for the tone burst its support [t0 + x/c0, t0 + x/c0 + N/F] (IncidentPulse::half_width);
//  - rel_l2_error = ||p - p_exact|| / ||p_exact|| over the window (the discrete 2-norm);
//  - peak_error = (max p - max p_exact) / max p_exact;
//  - arrival_shift = t_peak(p) - t_peak(p_exact), peaks located by a parabola through the
//    largest sample and its neighbours;
//  - prediction_rel_diff = ||p - p_predicted|| / ||p_exact|| over the window (prediction.hpp,
//    distance x - x_e from the inflow zone's last column).
// pml_reflection: the largest left-going pressure (p - rho0 c0 u)/2 recorded at any probe,
// divided by A. For a plane wave, p = rho0 c0 u travelling right and p = -rho0 c0 u left, so
// this isolates what comes back from the outlet (and the inflow interface's own error) even
// while the incident pulse passes; `pml_return_recorded` says whether t_end is long enough for
// a reflection from the PML to have reached the probe.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sphdrp/acoustics/duct_solver.hpp"
#include "sphdrp/acoustics/prediction.hpp"

namespace sphdrp::acoustics {

struct ProbeMetrics {
  double distance = 0.0;  ///< x - x_e (m), x_e = DuctScene::inflow_edge()
  double window_begin = 0.0, window_end = 0.0;
  double rel_l2_error = 0.0;
  double peak_error = 0.0;
  double arrival_shift = 0.0;  ///< s; > 0: the numerical pulse is late (slow)
  double prediction_rel_diff = 0.0;
  double predicted_rel_l2_error = 0.0;  ///< ||p_predicted - p_exact|| / ||p_exact||
  double left_going_max = 0.0;          ///< max |p - rho0 c0 u| / 2 (Pa)
};

struct DuctAnalysis {
  std::vector<std::vector<double>> p_exact, p_predicted;  ///< per probe, per recorded step
  std::vector<ProbeMetrics> metrics;
  double pml_reflection = 0.0;
  bool pml_return_recorded = false;
  std::vector<DispersionSample> dispersion;  ///< empty unless two probes at distinct x
  double dispersion_distance = 0.0;
  /// Filled by the caller from reference_reflection() (sphdrp duct --pml-reference).
  std::optional<ReferenceReflection> reference;
};

[[nodiscard]] DuctAnalysis analyse(const DuctSolver& solver, const RunResult& run);

/// Columns t,p,p_exact,p_predicted,u,v.
[[nodiscard]] std::string probe_csv(const RunResult& run, const DuctAnalysis& analysis, std::size_t probe);
/// dispersion_measured.csv (prediction.hpp measure_phase_speed; probes 0 and 1), one row per
/// FFT bin up to the last of weight >= 1e-3:
///   omega (rad/s), f_hz, kdx (the analysis's k_num dx), c_measured and c_theory (phase speeds
///   as ratios to c0), weight (|P1| / max |P1|), phase (rad: the unwrapped arg(P1 conj(P2)) =
///   k_num d, d the probes' distance; c_measured = omega d / (phase c0)), ambiguous (1: the
///   phase may be off by a multiple of 2 pi there: weight < 1e-3, or an unwrapping step above
///   pi/2 at or below this frequency; 0 otherwise).
[[nodiscard]] std::string dispersion_csv(const DuctAnalysis& analysis, double dx);
/// summary.json: inputs, conventions, scene, stability, run figures, source and per-probe metrics;
/// "complete" (false after a blow-up, then "stopped_reason" says why and where, else null) and
/// "steps_completed". An incomplete run's metrics cover the record up to the stop (null when the
/// pulse window was not reached) and it has no dispersion measurement.
/// `files` lists the other files written beside it; the members of `record` are added as they
/// are (api::run_duct: "version", "command_line", "resolved").
[[nodiscard]] std::string summary_json(const DuctSolver& solver, const RunResult& run, const DuctAnalysis& analysis,
                                       const std::vector<std::string>& files,
                                       const FieldJson& record = FieldJson::object());
/// The part of the scene a particle belongs to (the `region` field of the snapshots).
enum class Region : unsigned char { duct = 0, inflow_zone = 1, pml = 2 };
[[nodiscard]] Region vtk_region(const DuctScene& scene, std::size_t particle);
/// A ParaView .vtu (ASCII unstructured grid of vertices) at the solver's time with the point
/// fields p, u = (u, v, 0), region (0 duct, 1 inflow zone, 2 PML: vtk_region) and, unless the
/// scene is a closed box, p_exact: the incident signal (IncidentPulse::pressure) at the
/// particle's x (in the PML the undamped pulse, what would be there without the layer; mask
/// it with region).
[[nodiscard]] std::string vtu_snapshot(const DuctSolver& solver);
/// A ParaView .pvd collection of (time, file) pairs.
[[nodiscard]] std::string pvd_collection(const std::vector<std::pair<double, std::string>>& snapshots);

}  // namespace sphdrp::acoustics
