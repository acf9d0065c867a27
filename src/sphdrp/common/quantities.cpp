#include "sphdrp/common/quantities.hpp"

#include <array>

namespace sphdrp {

namespace {

// Units: "1" a dimensionless number (k dx, a ratio, a count), "m", "s", "Hz", "m/s", "rad",
// "deg", "-" a name, flag, list or text. Lattice units: dx = 1, so k dx is the wavenumber in
// radians per particle spacing.
std::vector<Quantity> make_quantities() {
  return {
      // The tables (JSON: a list of rows under the table's name).
      {"points", "-", "the table: one row per point (JSON: a list of rows)"},
      {"samples", "-", "the table: one row per sample (JSON: a list of rows)"},
      {"kernels", "-", "the table: one row per kernel (JSON: a list of rows)"},
      {"validation", "-", "the table: one row per validation run (JSON: a list of rows)"},
      // The selection (every analysis command).
      {"kernel", "-", "the kernel: a built-in name or the name of a kernel file"},
      {"stencil", "-", "the finite-difference stencil analysed instead of a kernel"},
      {"q", "1", "q = h/dx, the smoothing length in particle spacings (kernels eval: r/h at h = 1)"},
      {"dim", "1", "spatial dimension (1, 2 or 3)"},
      {"lattice", "-", "the particle lattice: line (1D), square or hex (2D), cubic (3D)"},
      {"theta_deg", "deg", "wave direction: azimuth from the x axis"},
      {"elevation_deg", "deg", "wave direction: elevation above the xy-plane (3D)"},
      {"all_directions", "-", "whether the worst direction over all directions was taken"},
      {"form", "-", "modified-wavenumber form: directional (e.Ghat) or acoustic (|Ghat|)"},
      {"correction", "-", "kernel-gradient correction: none or first-moment"},
      {"neighbours", "1", "particles inside the support radius kappa h, the particle itself excluded"},
      {"lattice_neighbours", "1", "neighbours on the infinite lattice, without walls"},
      {"criterion", "-", "deviating-point criterion: abs, phase or group"},
      {"tol", "1", "the criterion's tolerance (abs: on |kbar dx - k dx|; phase, group: on |ratio - 1|)"},
      // Dispersion curves.
      {"kdx", "1", "k dx, the wavenumber times the particle spacing (rad per particle spacing)"},
      {"kbar_dx", "1", "kbar dx, the modified wavenumber times the particle spacing (Eq. 20)"},
      {"abs_error", "1", "kbar dx - k dx"},
      {"phase_velocity", "1", "phase velocity as a ratio to c0 (kbar/k; fully discrete: arg(lambda)/(C k dx))"},
      {"group_velocity", "1", "group velocity as a ratio to c0 (d kbar/dk)"},
      {"semi_phase_velocity", "1", "semi-discrete phase velocity (no time integrator), a ratio to c0"},
      {"semi_group_velocity", "1", "semi-discrete group velocity (no time integrator), a ratio to c0"},
      {"small_k_slope", "1", "kbar/k as k dx -> 0 (1 is exact)"},
      // The deviating point.
      {"kstar_dx", "1", "k* dx, the smallest k dx > 0 where the criterion fails"},
      {"ppw", "particles per wavelength", "points per wavelength, 2 pi / (k dx)"},
      {"status", "-", "found, fails_at_origin or holds_to_limit"},
      {"error_at_origin", "1", "the criterion's error as k dx -> 0"},
      {"note", "-", "a remark on the result (empty when there is none)"},
      // Sweeps.
      {"q_min", "1", "smallest q = h/dx of the sweep"},
      {"q_max", "1", "largest q = h/dx of the sweep"},
      {"q_step", "1", "step in q = h/dx"},
      {"n_points", "1", "number of q values computed"},
      {"skipped", "1", "number of q values skipped (no neighbour inside the support)"},
      {"skipped_note", "-", "which q values were skipped and why"},
      {"peaks", "-", "local maxima of k* dx against q (q, kstar_dx, ppw, prominence each)"},
      {"prominence", "1", "a peak's height in k* dx above the higher of its neighbouring minima"},
      {"min_prominence", "1", "smallest prominence in k* dx for a peak to be listed"},
      // Kernels.
      {"name", "-", "the kernel's name"},
      {"support_factor", "1", "kappa: the support radius over h"},
      {"dims", "-", "the dimensions the kernel is defined in"},
      {"sigma", "-", "the normalisation constant sigma_d in closed form"},
      {"sigma_1d_value", "1", "the normalisation constant sigma_1 (W = sigma_d w(q) / h^d)"},
      {"sigma_2d_value", "1", "the normalisation constant sigma_2 (W = sigma_d w(q) / h^d)"},
      {"sigma_3d_value", "1", "the normalisation constant sigma_3 (W = sigma_d w(q) / h^d)"},
      {"source", "-", "where the kernel comes from"},
      {"w", "1/h^d", "W(r = q h, h = 1) = sigma_d w(q), the normalised kernel at h = 1"},
      {"dwdq", "1/h^(d+1)", "dW/dr at h = 1"},
      // Stability.
      {"max_symbol_norm", "1", "max over k of |Ghat(k)| dx, the spatial operator's largest symbol"},
      {"kdx_at_max", "1", "the k dx component where |Ghat| dx is largest"},
      {"grid_maximum", "1", "the largest |Ghat| dx on the dense search grid (a lower bound)"},
      {"upper_bound", "1",
       "a proven upper bound on max |Ghat| dx (grid maximum + Lipschitz constant x covering radius)"},
      {"used_point_group", "-", "whether the search was restricted to the lattice's irreducible wedge"},
      {"cfl_max", "1", "the exact stability limit C_max = nu_max / max |Ghat| dx of the CFL number"},
      {"limits", "-", "the stability limit of each integrator (integrator, nu_max, cfl_max, dt_max)"},
      {"integrator", "-", "the time integrator: leapfrog or rk4"},
      {"nu_max", "1", "the integrator's stability limit of nu = omega dt on the imaginary axis"},
      {"dt_max", "s", "the largest stable time step, C_max dx / c0 (null without dx and c0)"},
      {"cfl", "1", "CFL number C = c0 dt / dx"},
      {"cfl_fraction", "1", "C as a fraction of the stability limit C_max"},
      {"nu", "rad", "nu = omega dt = C kbar dx, the phase advance of one time step"},
      {"amplification", "1", "|lambda|, the amplification factor of one step (1: neutral)"},
      {"kbar_eff_dx", "1", "the fully discrete scheme's effective modified wavenumber, theta(nu) / C"},
      {"stable", "-", "whether the step is stable (|lambda| <= 1)"},
      // Planning.
      {"fmax", "Hz", "highest frequency of interest"},
      {"c0", "m/s", "sound speed"},
      {"distance", "m", "propagation distance"},
      {"wavelengths", "1", "distance in wavelengths at fmax"},
      {"max_phase_error", "rad", "the largest phase error allowed over the distance at fmax"},
      {"domain_measure", "m^d", "the domain's length (1D, m), area (2D, m^2) or volume (3D, m^3)"},
      {"time_span", "s", "simulated time (default: the distance over c0)"},
      {"combinations", "1", "number of kernel, q and integrator combinations enumerated"},
      {"refinement_trials", "1", "number of settings tried by the pattern search"},
      {"cost_t_particle", "s", "cost model: wall time per particle and step"},
      {"cost_t_pair", "s", "cost model: wall time per neighbour pair and step"},
      {"recommendation", "-", "the cheapest setting that meets the error (members as the front's columns)"},
      {"best_builtin", "-", "the cheapest built-in kernel setting that meets the error (null: see builtin_reason)"},
      {"builtin_reason", "-", "why no built-in kernel meets the error"},
      {"speedup_vs_builtin", "1", "predicted wall time of best_builtin over that of the recommendation"},
      {"front", "-", "the Pareto front of predicted error against predicted wall time"},
      {"infeasible", "-", "kernel choices that cannot meet the error at any dx (kernel, q, floor_error, reason)"},
      {"kernel_source", "-", "the kernel before its correction variant"},
      {"builtin", "-", "whether the kernel is a built-in one"},
      {"dx", "m", "particle spacing"},
      {"dt", "s", "time step"},
      {"cfl_limit", "1", "the stability limit C_max of the setting"},
      {"kdx_max", "1", "k dx at fmax"},
      {"particles", "1", "number of particles"},
      {"steps", "1", "number of time steps"},
      {"predicted_error", "rad", "predicted phase error over the distance at fmax"},
      {"predicted_wall_s", "s", "predicted wall time"},
      {"floor_error", "rad", "the phase error the kernel's small-k speed error alone gives, at any dx"},
      {"reason", "-", "why a choice or file was left out"},
      {"skipped_kernels", "-", "kernel files left out (file, reason)"},
      {"file", "-", "a file's path"},
      {"validation_runs", "1", "number of duct runs made to validate the predictions"},
      {"validation_within_targets", "1", "validation runs within the targets (error ratio 1.5x, wall ratio 2x)"},
      {"role", "-", "why the setting was validated: front, recommendation or best_builtin"},
      {"probe_distance", "m", "distance between the two probes of a validation run"},
      {"measured_error", "rad", "measured phase error over the distance at fmax"},
      {"error_ratio", "1", "measured_error / predicted_error"},
      {"predicted_error_fmax", "rad", "predicted phase error at fmax between the probes"},
      {"measured_error_fmax", "rad", "measured phase error at fmax between the probes"},
      {"mode_error", "rad", "max over f <= fmax of the exact duct mode's phase error"},
      {"measurement_uncertainty", "rad", "uncertainty of the measured phase error (max over the band)"},
      {"source_bandwidth", "1/s", "the validation pulse's Gaussian bandwidth B of exp(-(B t)^2)"},
      {"measured_wall_s", "s", "measured wall time"},
      {"wall_ratio", "1", "measured_wall_s / predicted_wall_s"},
      {"meets_e", "-", "whether the measured error is <= max_phase_error"},
      {"within_targets", "-", "whether the error and wall ratios are within the targets"},
      // The duct's records (probe_<i>.csv, dispersion_measured.csv).
      {"t", "s", "time"},
      {"p", "Pa", "acoustic pressure at the probe"},
      {"p_exact", "Pa", "the exact pulse's pressure at the probe (empty in a closed box)"},
      {"p_predicted", "Pa", "the pressure the dispersion analysis predicts at the probe"},
      {"u", "m/s", "particle velocity, x component"},
      {"v", "m/s", "particle velocity, y component"},
      {"omega", "rad/s", "angular frequency"},
      {"f_hz", "Hz", "frequency"},
      {"c_measured", "1", "phase speed measured between the first two probes, a ratio to c0"},
      {"c_theory", "1", "phase speed the dispersion analysis predicts, omega / (k_num c0)"},
      {"weight", "1", "|P1(omega)| / max |P1|, the frequency's amplitude at the first probe"},
      {"phase", "rad", "the unwrapped arg(P1 conj(P2)) = k_num times the probe distance"},
      {"ambiguous", "-", "1 where the phase unwrapping is ambiguous"},
  };
}

constexpr std::array<std::string_view, 12> qualifiers{"_square", "_line", "_hex", "_cubic", "_leapfrog", "_rk4",
                                                      "_x",      "_y",    "_z",   "_1d",    "_2d",       "_3d"};

}  // namespace

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> all = make_quantities();
  return all;
}

std::optional<Quantity> find_quantity(std::string_view name) {
  for (const Quantity& q : quantities())
    if (q.name == name) return q;
  for (const std::string_view suffix : qualifiers)
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix)
      return find_quantity(name.substr(0, name.size() - suffix.size()));
  return std::nullopt;
}

std::string csv_unit_lines(const std::vector<std::string>& columns) {
  std::string out;
  for (const std::string& c : columns)
    if (const auto q = find_quantity(c)) out += "# units." + c + ": " + q->unit + "\n";
  return out;
}

}  // namespace sphdrp
