#pragma once
// Requests (the options of `sphdrp kernels|curve|kstar|sweep`) and the functions that turn
// them into results and results into Documents. Thin over sphdrp::core: every number comes
// from the library (sph_gradient, ModifiedWavenumber, deviating_point, sweep); this layer only
// resolves names, applies the CLI's defaults and checks, and lays the results out.
//
// Every check throws std::invalid_argument with one line that starts with the option name and
// states the valid range (the CLI maps it to exit status 2).

#include <optional>
#include <string>
#include <vector>

#include "sphdrp/api/document.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/fields.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/common/progress.hpp"
#include "sphdrp/dispersion/deviating_point.hpp"
#include "sphdrp/dispersion/sweep.hpp"
#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp::api {

/// Selects an operator: a kernel (built-in name or kernel file) at q = h/dx, or an FD stencil.
struct OperatorRequest {
  std::string kernel;                  ///< built-in name or *.json file; "cubic" when neither is given
  std::string stencil;                 ///< FD stencil name; excludes `kernel`
  std::optional<double> q;             ///< required for built-in kernels; a file kernel's design_q() otherwise
  std::optional<int> dim;              ///< 1..3; default 2, or the lattice's dimension
  std::optional<std::string> lattice;  ///< line|square|hex|cubic; default default_lattice(dim)
  double theta_deg = 0.0;              ///< azimuth of the wave direction (degrees from x)
  double elevation_deg = 0.0;          ///< elevation above the xy-plane (3D only)
  std::string form = "directional";    ///< directional (Eq. 20) | acoustic (|Ghat|)
  std::string correction = "none";     ///< none | first-moment
};

/// A resolved operator with the settings it came from.
struct ResolvedOperator {
  GradientOperator op;
  Lattice lattice{LatticeKind::square};
  SymbolForm form = SymbolForm::directional;
  Correction correction = Correction::none;
  std::string source_kind;  ///< "kernel" or "stencil"
  std::string name;         ///< kernel or stencil name
  std::optional<double> q;  ///< kernels only
  double theta_deg = 0.0;
  double elevation_deg = 0.0;
  Vec3 direction{1.0, 0.0, 0.0};
  int neighbours = 0;  ///< particles (or stencil points) with a nonzero weight
  /// A kernel file's design (design_json); null for a built-in kernel or a stencil.
  Json design = nullptr;
  /// An explicit `lattice` (or `dim`) other than the kernel file's design lattice: one line.
  std::optional<std::string> lattice_warning;
  /// An explicit `q` other than the kernel file's design q: one line.
  std::optional<std::string> q_warning;

  /// The selection as JSON fields (kernel|stencil, q, dim, lattice, theta_deg, form, correction).
  [[nodiscard]] Json fields() const;
  /// lattice_warning and q_warning, those that are set.
  [[nodiscard]] std::vector<std::string> warnings() const;
};

/// The option values of a request, in the CLI's option order: --q finite > 0 (when given),
/// --dim 1..3, --theta and --elevation finite, --form and --correction known names.
void check_values(const OperatorRequest& req);
/// The relations of the options (CLI11's wording): "--kernel excludes --stencil",
/// "--q excludes --stencil".
void check_exclusions(const OperatorRequest& req);

/// Resolves names and defaults and builds the gradient operator (check_values and
/// check_exclusions first).
[[nodiscard]] ResolvedOperator resolve(const OperatorRequest& req);

/// Resolves --dim/--lattice: the lattice named, else default_lattice(dim); they must agree.
[[nodiscard]] Lattice resolve_lattice(std::optional<int> dim, const std::optional<std::string>& lattice);

/// The lattice of a request on `kernel`: as resolve_lattice, except that without `lattice` a
/// kernel file runs on its design lattice unless `dim` names another dimension. An explicit
/// lattice (or dim) other than the design's is run, and `warning` (when not null) receives the
/// one line that says so (off_design_warning naming `file`).
[[nodiscard]] Lattice resolve_lattice(std::optional<int> dim, const std::optional<std::string>& lattice,
                                      const Kernel& kernel, const std::string& file,
                                      std::optional<std::string>* warning);

/// A kernel file's design as JSON: {"file", "q", "lattice"} and, for a fully discrete design,
/// "integrator" and "cfl" (C = c0 dt/dx); null for a built-in kernel.
[[nodiscard]] Json design_json(const Kernel& kernel, const std::string& file);

/// The criterion in words with its tolerance ("phase: |kbar/k - 1| <= 0.001"), as the metadata
/// of kstar, sweep and rank states it.
[[nodiscard]] std::string criterion_text(Criterion c, double tol);

/// Records a kernel file's design in the document's metadata "design" (when not null) and adds
/// the warnings (add_warning).
void add_design(Document& doc, const Json& design, const std::vector<std::string>& warnings);

// ---- kernels --------------------------------------------------------------------------------

struct KernelInfo {
  std::string name;
  double support_factor = 0.0;
  std::string source;
  std::vector<int> dims;                ///< dimensions the kernel is defined in
  std::vector<std::string> sigma_text;  ///< per dimension 1..3 ("" when not defined)
  std::vector<double> sigma;            ///< per dimension 1..3 (NaN when not defined)
};

[[nodiscard]] std::vector<KernelInfo> list_kernels();
[[nodiscard]] Document kernels_document(const std::vector<KernelInfo>& kernels, const std::string& command_line);

struct KernelEvalRequest {
  std::string kernel = "cubic";
  std::optional<int> dim;  ///< 1..3; default 2, or a kernel file's design dimension
  std::vector<double> at;  ///< q values >= 0
};
struct KernelSample {
  double q = 0.0;
  double w = 0.0;     ///< W(r = q, h = 1) = sigma_d w(q)
  double dwdq = 0.0;  ///< dW/dr (r = q, h = 1)
};
[[nodiscard]] std::vector<KernelSample> kernel_eval(const KernelEvalRequest& req);
[[nodiscard]] Document kernel_eval_document(const KernelEvalRequest& req, const std::vector<KernelSample>& samples,
                                            const std::string& command_line);

// ---- curve ----------------------------------------------------------------------------------

struct CurveRequest {
  OperatorRequest op;
  std::vector<double> kdx;      ///< explicit values in (0, pi]; when empty the grid i kdx_max / n
  int n = 200;                  ///< 1..1e7
  double kdx_max = sphdrp::pi;  ///< (0, pi]
};
struct CurvePoint {
  double kdx = 0.0;
  double kbar_dx = 0.0;
  double abs_error = 0.0;       ///< kbar dx - k dx
  double phase_velocity = 0.0;  ///< kbar/k (ratio to c0)
  double group_velocity = 0.0;  ///< d kbar/dk (ratio to c0)
};
struct CurveResult {
  ResolvedOperator op;
  double small_k_slope = 1.0;
  std::vector<CurvePoint> points;
};
/// The k dx samples of a request: the explicit list, or i kdx_max / n for i = 1..n.
[[nodiscard]] std::vector<double> curve_grid(const CurveRequest& req);
[[nodiscard]] CurveResult curve(const CurveRequest& req);
[[nodiscard]] Document curve_document(const CurveResult& r, const std::string& command_line);

// ---- kstar ----------------------------------------------------------------------------------

struct KstarRequest {
  OperatorRequest op;
  std::string criterion = "abs";
  double tol = 0.005;
  bool all_directions = false;
  double kdx_max = sphdrp::pi;
  bool quiet = false;  ///< no progress (a 3D all_directions search counts its directions)
  /// Where progress goes (progress.hpp), unless quiet; set by the front end, not a field.
  ProgressCallback progress;
};
struct KstarResult {
  ResolvedOperator op;
  Criterion criterion = Criterion::abs;
  double tol = 0.005;
  bool all_directions = false;
  DeviatingPoint point;
  double theta_deg = 0.0;  ///< the (minimising) direction
  double elevation_deg = 0.0;
};
[[nodiscard]] KstarResult kstar(const KstarRequest& req);
[[nodiscard]] std::string to_string(DeviationStatus s);
[[nodiscard]] Document kstar_document(const KstarResult& r, const std::string& command_line);

// ---- sweep ----------------------------------------------------------------------------------

struct SweepRequest {
  std::string kernel = "cubic";
  std::optional<int> dim;
  std::optional<std::string> lattice;
  double theta_deg = 0.0;
  double elevation_deg = 0.0;
  bool all_directions = false;
  std::string form = "directional";
  std::string correction = "none";
  std::string criterion = "abs";
  double tol = 0.005;
  double q_min = 0.5;
  double q_max = 5.0;
  double q_step = 0.01;
  double min_prominence = 0.005;
  int threads = 0;     ///< 0..1024 (0: all cores)
  bool quiet = false;  ///< no progress (the q values done)
  /// Where progress goes (progress.hpp), unless quiet; set by the front end, not a field.
  ProgressCallback progress;
};
struct SweepOutput {
  std::string kernel;
  Lattice lattice{LatticeKind::square};
  SweepRequest request;
  SweepResult result;
  std::vector<double> skipped_q;      ///< grid values with no neighbour inside the support (q <= 1/kappa)
  double q_floor = 0.0;               ///< 1/kappa
  Json design = nullptr;              ///< a kernel file's design (design_json)
  std::vector<std::string> warnings;  ///< an explicit lattice other than the kernel file's design lattice
};
[[nodiscard]] SweepOutput run_sweep(const SweepRequest& req);
[[nodiscard]] Document sweep_document(const SweepOutput& s, const std::string& command_line);

// ---- field tables (fields.hpp): each option declared once ----------------------------------

[[nodiscard]] const FieldTable<KernelEvalRequest>& kernel_eval_fields();
[[nodiscard]] const FieldTable<CurveRequest>& curve_fields();
[[nodiscard]] const FieldTable<KstarRequest>& kstar_fields();
[[nodiscard]] const FieldTable<SweepRequest>& sweep_fields();

/// The options several subcommands share, described once (their request members differ, so each
/// table binds them to its own member).
[[nodiscard]] FieldInfo kernel_option(std::string default_note = "cubic");
[[nodiscard]] FieldInfo dim_option(std::string default_note);
[[nodiscard]] FieldInfo lattice_option(std::string default_note);
[[nodiscard]] FieldInfo theta_option();
[[nodiscard]] FieldInfo elevation_option();
[[nodiscard]] FieldInfo form_option(const std::string& default_form);
[[nodiscard]] FieldInfo correction_option();
[[nodiscard]] FieldInfo criterion_option();
[[nodiscard]] FieldInfo tol_option();
[[nodiscard]] FieldInfo all_directions_option(std::string help);
[[nodiscard]] FieldInfo quiet_option();

/// The operator selection fields (kernel, q, dim, lattice, stencil, theta, elevation, form,
/// correction) of a request whose member `op` is an OperatorRequest.
template <class Req>
void add_operator_fields(std::vector<Field<Req>>& out, bool with_stencil = true, bool with_theta = true,
                         const std::string& form_default = "directional") {
  const std::vector<std::string> not_with_stencil =
      with_stencil ? std::vector<std::string>{"stencil"} : std::vector<std::string>{};
  FieldInfo kernel = kernel_option();
  kernel.excludes = not_with_stencil;
  out.push_back(bind<Req>(
      kernel, [](auto& r) -> auto& { return r.op.kernel; }));
  out.push_back(bind<Req>(
      {.name = "q",
       .help = "q = h/dx; required for built-in kernels, default for a kernel file: its design q",
       .range = q_range,
       .excludes = not_with_stencil,
       .default_note = "a kernel file's design q"},
      [](auto& r) -> auto& { return r.op.q; }));
  out.push_back(bind<Req>(
      dim_option("2, or the dimension of `lattice` (a kernel file: its design lattice)"),
      [](auto& r) -> auto& { return r.op.dim; }));
  out.push_back(bind<Req>(
      lattice_option("line|square|cubic by `dim` (a kernel file: its design lattice)"),
      [](auto& r) -> auto& { return r.op.lattice; }));
  if (with_stencil)
    out.push_back(bind<Req>(
        {.name = "stencil",
         .help = "finite-difference stencil instead of a kernel (line, square, cubic lattices)",
         .range = "cd2, cd4, cd6, cd8, cd10, drp_tw1993, drp_tam7, drp_tam9, bb_fdo9p, "
                  "bb_fdo11p, bb_fdo13p",
         .default_note = "none (a kernel)"},
        [](auto& r) -> auto& { return r.op.stencil; }));
  if (with_theta) {
    out.push_back(bind<Req>(
        theta_option(), [](auto& r) -> auto& { return r.op.theta_deg; }));
    out.push_back(bind<Req>(
        elevation_option(), [](auto& r) -> auto& { return r.op.elevation_deg; }));
  }
  out.push_back(bind<Req>(
      form_option(form_default), [](auto& r) -> auto& { return r.op.form; }));
  out.push_back(bind<Req>(
      correction_option(), [](auto& r) -> auto& { return r.op.correction; }));
}

}  // namespace sphdrp::api
