#pragma once
// Kernels loaded from a self-describing JSON file (written by `sphdrp design`).
// The file format and its checks are documented in data/kernels/README.md.
//
// A file holds: format tag and version, name, valid dimensions, support factor kappa, the
// design q = h/dx, lattice and support radius R = kappa q (units of dx), the shape as a quintic
// Hermite spline in q = r/h (kernels/spline_kernel.hpp), sigma_d per valid dimension, the
// objective and constraints it was designed for, what it achieves (k*dx, PPW, largest |Ghat| dx)
// and its provenance (command line, NLopt algorithm, seed). Doubles are written with the
// shortest representation that reads back to the same double, so a round trip is exact.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/kernels/spline_kernel.hpp"

namespace sphdrp {

/// What the kernel was optimised for (`sphdrp design` options).
struct KernelObjective {
  std::string kind;               ///< "tam-webb", "minimax" or "kstar"
  std::string criterion = "abs";  ///< deviating-point criterion
  double tol = 0.005;
  std::string form = "acoustic";          ///< symbol form of the criterion
  std::optional<double> eta;              ///< upper end of the integrated error's interval
  int directions = 1;                     ///< directions sampled over the lattice's symmetry sector
  std::optional<double> robust_q;         ///< DELTA: the objective holds over q in [q(1-DELTA), q(1+DELTA)]
  bool consistency = true;                ///< small-k slope exactly 1 at the design q
  bool nonneg = false;                    ///< w >= 0 imposed
  std::optional<double> max_symbol_norm;  ///< imposed bound on max |Ghat| dx
  /// Fully discrete design: the time integrator ("leapfrog", "rk4") and CFL number c0 dt/dx
  /// whose phase speed the criterion bounds (absent: the semi-discrete symbol).
  std::optional<std::string> integrator;
  std::optional<double> cfl;
  bool accumulated = false;  ///< tol bounds x |c_num/c0 - 1| / X (the band's accumulated error)
};

/// What the kernel achieves at its design q and lattice, measured by the core library.
struct KernelAchieved {
  std::string criterion = "abs";
  double tol = 0.005;
  std::string form = "acoustic";
  double kstar_dx = 0.0;   ///< minimum over directions (2D/3D) of k*dx
  double ppw = 0.0;        ///< points_per_wavelength(kstar_dx): infinity when kstar_dx = 0, stored as 0 in a file
  double theta_deg = 0.0;  ///< minimising direction
  double elevation_deg = 0.0;
  double max_symbol_norm = 0.0;               ///< max over the Brillouin zone of |Ghat| dx
  std::optional<double> cfl_limit;            ///< fully discrete designs: the exact C_max of objective.integrator
  int neighbours = 0;                         ///< particles inside the support, the particle excluded
  double small_k_slope = 1.0;                 ///< lim kbar/k along x
  std::optional<double> robust_min_kstar_dx;  ///< min k*dx over the q band (robust designs)
  std::vector<double> robust_q_samples;       ///< q values where it was checked
  std::vector<double> robust_kstar_dx;        ///< k*dx at each of them
};

struct KernelProvenance {
  std::string command;    ///< the command line that regenerates the file
  std::string algorithm;  ///< NLopt algorithm(s)
  std::uint64_t seed = 0;
  std::string tool;  ///< "sphdrp <version>"
  double elapsed_s = 0.0;
};

/// One support radius a target-PPW design tried (`sphdrp design --target-ppw`).
struct RadiusTrial {
  double radius = 0.0;             ///< support radius R, units of dx
  int shells = 0;                  ///< distinct lattice distances inside R
  int neighbours = 0;              ///< particles inside the support, the particle excluded
  std::optional<double> kstar_dx;  ///< the design's measured k*dx (empty: the design failed)
  std::string failure;             ///< why the design failed (empty when it did not)
  /// Not designed (square, cubic): the line design with the same axis harmonics, an upper bound
  /// of k*dx, is short of the target; `skipped` says so.
  std::optional<double> axis_bound_kstar_dx;
  std::string skipped;
  double elapsed_s = 0.0;  ///< wall seconds of this design
};

/// The radius search of a target-PPW design: one lattice shell after the other, smallest first,
/// until a design's k*dx >= target_kstar_dx = 2 pi / target_ppw; the last trial is the file's.
struct RadiusSearch {
  double target_ppw = 0.0;
  double target_kstar_dx = 0.0;
  double max_radius = 0.0;  ///< the cap of the search, units of dx
  std::vector<RadiusTrial> tried;
};

/// The whole content of a kernel file.
struct KernelFile {
  std::string name;
  std::string description;
  std::vector<int> valid_dims;
  double support_factor = 0.0;  ///< kappa = last knot
  double design_q = 0.0;
  std::string design_lattice;  ///< line, square, hex, cubic
  double design_radius = 0.0;  ///< kappa * design_q, units of dx
  HermiteKnots knots;
  std::map<int, double> sigma;  ///< sigma_d by dimension
  KernelObjective objective;
  KernelAchieved achieved;
  KernelProvenance provenance;
  /// Notes for the reader (which criterion suits time-domain runs; a radius that adds no lattice
  /// shell over a smaller one). Written only when not empty.
  std::vector<std::string> notes;
  std::optional<RadiusSearch> radius_search;  ///< target-PPW designs only
};

/// The format tag written to and required in every file.
inline constexpr const char* kernel_file_format = "sphdrp-kernel";
inline constexpr int kernel_file_version = 1;

/// Parses and validates kernel-file text. `origin` names the file in messages.
/// Throws sphdrp::invalid_input on "kernel" with the detail "<origin>: <field>: <what is wrong>" (one line): missing or
/// mistyped field, non-finite number, unknown dimension, knots not increasing, a support factor that is not the last
/// knot or a radius that is not kappa q, non-zero slope at 0, w, w', w'' not vanishing at the support, sigma_d with
/// |sigma_d S_d int w q^(d-1) dq - 1| > 1e-10.
[[nodiscard]] KernelFile parse_kernel_file(const std::string& text, const std::string& origin);

/// Reads and validates a kernel file (see parse_kernel_file).
[[nodiscard]] KernelFile read_kernel_file(const std::filesystem::path& path);

/// The file's JSON text (pretty-printed, shortest round-trip doubles, trailing newline).
[[nodiscard]] std::string to_json(const KernelFile& file);

/// The kernel a file describes. Throws sphdrp::invalid_input if the data are inconsistent.
[[nodiscard]] Kernel make_kernel(const KernelFile& file);

/// Loads and validates a kernel file. Throws sphdrp::invalid_input on "kernel" with one line naming the file,
/// the field and what is wrong.
[[nodiscard]] Kernel load_kernel_file(const std::filesystem::path& path);

}  // namespace sphdrp
