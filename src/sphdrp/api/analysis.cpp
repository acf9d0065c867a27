#include "sphdrp/api/analysis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/dispersion/stencil.hpp"
#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp::api {

namespace {

std::string dims_of_lattice_kind(int dim) {
  switch (dim) {
    case 1:
      return "line";
    case 2:
      return "square, hex";
    default:
      return "cubic";
  }
}

void check_angle(const char* name, double deg) {
  if (!std::isfinite(deg)) throw invalid_input(name, fmt::format("{} must be finite (an angle in degrees)", deg));
}

std::string form_text(SymbolForm f) {
  return f == SymbolForm::directional ? "directional (Eq. 20: kbar = e.Ghat(k))"
                                      : "acoustic (kbar = |Ghat(k)|, omega = c0 |Ghat| of Eqs. 11-13)";
}

}  // namespace

std::string criterion_text(Criterion c, double tol) {
  switch (c) {
    case Criterion::abs:
      return fmt::format("abs: |kbar dx - k dx| <= {}", tol);
    case Criterion::phase:
      return fmt::format("phase: |kbar/k - 1| <= {}", tol);
    case Criterion::group:
      return fmt::format("group: |d kbar/dk - 1| <= {}", tol);
  }
  return "";
}

Lattice resolve_lattice(std::optional<int> dim, const std::optional<std::string>& lattice) {
  if (dim && (*dim < 1 || *dim > 3)) throw invalid_input("dim", fmt::format("{} is outside 1..3", *dim));
  if (lattice) {
    Lattice l(parse_lattice(*lattice));
    if (dim && l.dim() != *dim)
      throw invalid_input("lattice", fmt::format("'{}' is a {}D lattice but `dim` is {}; valid for `dim` {}: {}",
                                                 *lattice, l.dim(), *dim, *dim, dims_of_lattice_kind(*dim)));
    return l;
  }
  return Lattice(default_lattice(dim.value_or(2)));
}

Lattice resolve_lattice(std::optional<int> dim, const std::optional<std::string>& lattice, const Kernel& kernel,
                        const std::string& file, std::optional<std::string>* warning) {
  const auto design = kernel.design_lattice();
  if (!design) return resolve_lattice(dim, lattice);
  const Lattice own = resolve_lattice(std::nullopt, design);
  const Lattice used = !lattice && (!dim || *dim == own.dim()) ? own : resolve_lattice(dim, lattice);
  if (used.kind() != own.kind() && warning != nullptr)
    *warning = off_design_warning("lattice", used.name(), own.name(), file);
  return used;
}

Json design_json(const Kernel& kernel, const std::string& file) {
  if (!kernel.design_q() || !kernel.design_lattice()) return nullptr;
  Json d = Json::object();
  d["file"] = file;
  d["q"] = *kernel.design_q();
  d["lattice"] = *kernel.design_lattice();
  if (kernel.design_integrator()) d["integrator"] = *kernel.design_integrator();
  if (kernel.design_cfl()) d["cfl"] = *kernel.design_cfl();
  return d;
}

void add_design(Document& doc, const Json& design, const std::vector<std::string>& warnings) {
  if (!design.is_null()) doc.metadata["design"] = design;
  for (const std::string& w : warnings) add_warning(doc, w);
}

std::vector<std::string> ResolvedOperator::warnings() const {
  std::vector<std::string> out;
  if (lattice_warning) out.push_back(*lattice_warning);
  if (q_warning) out.push_back(*q_warning);
  return out;
}

Json ResolvedOperator::fields() const {
  Json f = Json::object();
  f[source_kind] = name;
  if (q) f["q"] = *q;
  f["dim"] = lattice.dim();
  f["lattice"] = lattice.name();
  f["theta_deg"] = theta_deg;
  if (lattice.dim() == 3) f["elevation_deg"] = elevation_deg;
  f["form"] = sphdrp::to_string(form);
  f["correction"] = sphdrp::to_string(correction);
  f["neighbours"] = neighbours;
  return f;
}

void check_values(const OperatorRequest& req) {
  if (req.q) require_q("q", *req.q);
  if (req.dim && (*req.dim < 1 || *req.dim > 3))
    throw invalid_input("dim", fmt::format("{} is outside 1..3", *req.dim));
  check_angle("theta", req.theta_deg);
  check_angle("elevation", req.elevation_deg);
  (void)parse_form(req.form);
  (void)parse_correction(req.correction);
}

void check_exclusions(const OperatorRequest& req) {
  if (req.stencil.empty()) return;
  if (!req.kernel.empty()) throw invalid_input("", "`kernel` excludes `stencil`");
  if (req.q) throw invalid_input("", "`q` excludes `stencil`");
}

ResolvedOperator resolve(const OperatorRequest& req) {
  check_values(req);
  check_exclusions(req);
  ResolvedOperator r;
  r.form = parse_form(req.form);
  r.correction = parse_correction(req.correction);
  std::optional<Kernel> kernel;
  if (req.stencil.empty()) {
    kernel = resolve_kernel(req.kernel.empty() ? std::string("cubic") : req.kernel);
    r.lattice = resolve_lattice(req.dim, req.lattice, *kernel, req.kernel, &r.lattice_warning);
    r.design = design_json(*kernel, req.kernel);
  } else {
    r.lattice = resolve_lattice(req.dim, req.lattice);
  }
  const int dim = r.lattice.dim();
  if (dim == 1 && req.theta_deg != 0.0)
    throw invalid_input("theta", fmt::format("{} must be 0 on the 1D line", req.theta_deg));
  if (dim != 3 && req.elevation_deg != 0.0)
    throw invalid_input("elevation", fmt::format("{} must be 0 below 3D", req.elevation_deg));
  r.theta_deg = req.theta_deg;
  r.elevation_deg = req.elevation_deg;
  r.direction = direction_vector(req.theta_deg, req.elevation_deg);

  if (!req.stencil.empty()) {
    if (req.q) throw invalid_input("q", "applies to kernels only, not to `stencil`");
    const FdStencil s = stencil(req.stencil);
    r.source_kind = "stencil";
    r.name = s.name;
    r.op = stencil_gradient(s, r.lattice);
  } else {
    double q = 0.0;
    if (req.q)
      q = *req.q;
    else if (kernel->design_q())
      q = *kernel->design_q();
    else
      throw invalid_input(
          "q", fmt::format("required for the built-in kernel '{}'; valid: finite q = h/dx > 0", kernel->name()));
    require_q("q", q);
    if (req.q && kernel->design_q() && differs_from_design(*req.q, *kernel->design_q()))
      r.q_warning =
          off_design_warning("q", fmt::format("{}", *req.q), fmt::format("{}", *kernel->design_q()), req.kernel);
    r.source_kind = "kernel";
    r.name = kernel->name();
    r.q = q;
    r.op = sph_gradient(*kernel, q, r.lattice);
  }
  r.neighbours = static_cast<int>(r.op.offsets.size());
  r.op = with_correction(std::move(r.op), r.correction);
  return r;
}

// ---- kernels --------------------------------------------------------------------------------

std::vector<KernelInfo> list_kernels() {
  std::vector<KernelInfo> out;
  for (const std::string& name : builtin_kernel_names()) {
    const Kernel k = builtin_kernel(name);
    KernelInfo info;
    info.name = name;
    info.support_factor = k.support_factor();
    info.source = k.source();
    for (int d = 1; d <= 3; ++d) {
      if (k.supports_dim(d)) {
        info.dims.push_back(d);
        info.sigma_text.push_back(k.sigma_text(d));
        info.sigma.push_back(k.sigma(d));
      } else {
        info.sigma_text.emplace_back();
        info.sigma.push_back(std::numeric_limits<double>::quiet_NaN());
      }
    }
    out.push_back(std::move(info));
  }
  return out;
}

Document kernels_document(const std::vector<KernelInfo>& kernels, const std::string& command_line) {
  Document doc;
  doc.metadata = metadata_json(command_line);
  doc.table_name = "kernels";
  doc.table.columns = {"name",     "support_factor", "dims",           "sigma_1d",       "sigma_2d",
                       "sigma_3d", "sigma_1d_value", "sigma_2d_value", "sigma_3d_value", "source"};
  for (const KernelInfo& k : kernels) {
    std::string dims;
    for (int d : k.dims) {
      if (!dims.empty()) dims += ' ';
      dims += std::to_string(d);
    }
    std::vector<Json> row{k.name, k.support_factor, dims};
    for (const std::string& t : k.sigma_text) row.push_back(t.empty() ? Json(nullptr) : Json(t));
    for (double v : k.sigma) row.push_back(number_or_null(v));
    row.push_back(k.source);
    doc.table.rows.push_back(std::move(row));
  }
  return doc;
}

namespace {

// `dim` as given, else a kernel file's design dimension, else 2.
int eval_dim(const KernelEvalRequest& req, const Kernel& k) {
  if (req.dim) return *req.dim;
  if (const auto design = k.design_lattice()) return resolve_lattice(std::nullopt, design).dim();
  return 2;
}

}  // namespace

std::vector<KernelSample> kernel_eval(const KernelEvalRequest& req) {
  if (req.dim && (*req.dim < 1 || *req.dim > 3))
    throw invalid_input("dim", fmt::format("{} is outside 1..3", *req.dim));
  if (req.at.empty()) throw invalid_input("at", "give at least one q value (comma-separated, finite, >= 0)");
  const Kernel k = resolve_kernel(req.kernel);
  const int dim = eval_dim(req, k);
  if (!k.supports_dim(dim)) throw invalid_input("kernel", fmt::format("'{}' is not defined in {}D", k.name(), dim));
  std::vector<KernelSample> out;
  for (double q : req.at) {
    if (!std::isfinite(q) || q < 0.0) throw invalid_input("at", fmt::format("{} must be finite and >= 0", q));
    out.push_back({q, k.value(q, 1.0, dim), k.derivative(q, 1.0, dim)});
  }
  return out;
}

Document kernel_eval_document(const KernelEvalRequest& req, const std::vector<KernelSample>& samples,
                              const std::string& command_line) {
  Document doc;
  doc.metadata = metadata_json(command_line, Json{{"h", "1 (w = sigma_d w(q), dwdq = dW/dr at h = 1)"}});
  const Kernel k = resolve_kernel(req.kernel);
  doc.fields["kernel"] = k.name();
  doc.fields["dim"] = eval_dim(req, k);
  add_design(doc, design_json(k, req.kernel), {});
  doc.table_name = "samples";
  doc.table.columns = {"q", "w", "dwdq"};
  for (const KernelSample& s : samples) doc.table.rows.push_back({s.q, s.w, s.dwdq});
  return doc;
}

// ---- curve ----------------------------------------------------------------------------------

std::vector<double> curve_grid(const CurveRequest& req) {
  if (!req.kdx.empty()) {
    for (double x : req.kdx)
      if (!std::isfinite(x) || !(x > 0.0) || !(x <= pi))
        throw invalid_input("kdx", fmt::format("{} must be in (0, pi]", x));
    // An explicit list replaces the grid: a grid setting beside it is a conflict (CLI11's wording).
    if (req.n != CurveRequest{}.n) throw invalid_input("", "`kdx` excludes `n`");
    if (req.kdx_max != CurveRequest{}.kdx_max) throw invalid_input("", "`kdx` excludes `kdx_max`");
    return req.kdx;
  }
  if (req.n < 1 || req.n > 10000000) throw invalid_input("n", fmt::format("{} must be in 1..10000000", req.n));
  if (!std::isfinite(req.kdx_max) || !(req.kdx_max > 0.0) || !(req.kdx_max <= pi))
    throw invalid_input("kdx_max", fmt::format("{} must be in (0, pi]", req.kdx_max));
  std::vector<double> x(static_cast<std::size_t>(req.n));
  for (int i = 1; i <= req.n; ++i) x[static_cast<std::size_t>(i - 1)] = i * req.kdx_max / req.n;
  return x;
}

CurveResult curve(const CurveRequest& req) {
  const std::vector<double> x = curve_grid(req);
  CurveResult r{resolve(req.op), 1.0, {}};
  const ModifiedWavenumber mw(r.op.op, r.op.direction, r.op.form);
  r.small_k_slope = mw.small_k_slope();
  std::vector<double> kbar(x.size()), dkbar(x.size());
  mw.evaluate(x, kbar, dkbar);
  r.points.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    r.points.push_back({x[i], kbar[i], kbar[i] - x[i], mw.phase_ratio(x[i]), dkbar[i]});
  return r;
}

Document curve_document(const CurveResult& r, const std::string& command_line) {
  Document doc;
  doc.metadata = metadata_json(
      command_line, Json{{"form", form_text(r.op.form)},
                         {"correction", sphdrp::to_string(r.op.correction)},
                         {"velocities", "phase_velocity = kbar/k, group_velocity = d kbar/dk, ratios to c0"}});
  add_design(doc, r.op.design, r.op.warnings());
  doc.fields = r.op.fields();
  doc.fields["small_k_slope"] = r.small_k_slope;
  doc.table_name = "points";
  doc.table.columns = {"kdx", "kbar_dx", "abs_error", "phase_velocity", "group_velocity"};
  doc.table.rows.reserve(r.points.size());
  for (const CurvePoint& p : r.points)
    doc.table.rows.push_back({p.kdx, p.kbar_dx, p.abs_error, p.phase_velocity, p.group_velocity});
  return doc;
}

// ---- kstar ----------------------------------------------------------------------------------

std::string to_string(DeviationStatus s) {
  switch (s) {
    case DeviationStatus::found:
      return "found";
    case DeviationStatus::fails_at_origin:
      return "fails_at_origin";
    case DeviationStatus::holds_to_limit:
      return "holds_to_limit";
  }
  return "?";
}

KstarResult kstar(const KstarRequest& req) {
  check_values(req.op);
  KstarResult r;
  r.criterion = parse_criterion(req.criterion);
  r.tol = req.tol;
  r.all_directions = req.all_directions;
  DeviationSettings s;
  s.criterion = r.criterion;
  s.tol = req.tol;
  s.kdx_max = req.kdx_max;
  validate(s);
  check_exclusions(req.op);
  if (req.all_directions && req.op.theta_deg != 0.0) throw invalid_input("", "`theta` excludes `all_directions`");
  r.op = resolve(req.op);
  if (req.all_directions) {
    const DirectionalMinimum m = deviating_point_all_directions(r.op.op, r.op.lattice, r.op.form, s,
                                                                req.quiet ? ProgressCallback{} : req.progress);
    r.point = m.point;
    r.theta_deg = m.theta_deg;
    r.elevation_deg = m.elevation_deg;
  } else {
    r.point = deviating_point(r.op.op, r.op.direction, r.op.form, s);
    r.theta_deg = r.op.theta_deg;
    r.elevation_deg = r.op.elevation_deg;
  }
  return r;
}

Document kstar_document(const KstarResult& r, const std::string& command_line) {
  Document doc;
  doc.metadata = metadata_json(command_line, Json{{"form", form_text(r.op.form)},
                                                  {"correction", sphdrp::to_string(r.op.correction)},
                                                  {"criterion", criterion_text(r.criterion, r.tol)}});
  add_design(doc, r.op.design, r.op.warnings());
  Json f = r.op.fields();
  f["theta_deg"] = r.theta_deg;
  if (r.op.lattice.dim() == 3) f["elevation_deg"] = r.elevation_deg;
  f["all_directions"] = r.all_directions;
  f["criterion"] = sphdrp::to_string(r.criterion);
  f["tol"] = r.tol;
  f["kstar_dx"] = r.point.kstar_dx;
  f["ppw"] = number_or_null(r.point.ppw);  // infinite (null) when k*dx = 0
  f["status"] = to_string(r.point.status);
  f["error_at_origin"] = r.point.error_at_origin;
  f["note"] = r.point.note;
  doc.fields = std::move(f);
  return doc;
}

// ---- sweep ----------------------------------------------------------------------------------

SweepOutput run_sweep(const SweepRequest& req) {
  // The values in the CLI's option order, then the relation --theta / --all-directions.
  if (req.dim && (*req.dim < 1 || *req.dim > 3))
    throw invalid_input("dim", fmt::format("{} is outside 1..3", *req.dim));
  check_angle("theta", req.theta_deg);
  check_angle("elevation", req.elevation_deg);
  (void)parse_form(req.form);
  (void)parse_correction(req.correction);
  (void)parse_criterion(req.criterion);
  require_finite_positive("tol", req.tol);
  require_finite_positive("q_min", req.q_min);
  require_finite_positive("q_max", req.q_max);
  require_finite_positive("q_step", req.q_step);
  if (!std::isfinite(req.min_prominence) || req.min_prominence < 0.0)
    throw invalid_input("min_prominence", fmt::format("{} must be finite and >= 0", req.min_prominence));
  if (req.threads < 0 || req.threads > 1024)
    throw invalid_input("threads", fmt::format("{} is outside 0..1024", req.threads));
  if (req.all_directions && req.theta_deg != 0.0) throw invalid_input("", "`theta` excludes `all_directions`");
  (void)resolve_lattice(req.dim, req.lattice);  // the options' own agreement, before the kernel is read
  const Kernel k = resolve_kernel(req.kernel);
  std::optional<std::string> lattice_warning;
  SweepOutput out{
      k.name(), resolve_lattice(req.dim, req.lattice, k, req.kernel, &lattice_warning), req, {}, {}, 0.0, nullptr, {}};
  out.design = design_json(k, req.kernel);
  if (lattice_warning) out.warnings.push_back(*lattice_warning);
  if (out.lattice.dim() == 1 && req.theta_deg != 0.0)
    throw invalid_input("theta", fmt::format("{} must be 0 on the 1D line", req.theta_deg));
  if (out.lattice.dim() != 3 && req.elevation_deg != 0.0)
    throw invalid_input("elevation", fmt::format("{} must be 0 below 3D", req.elevation_deg));
  SweepSettings st;
  st.q_min = req.q_min;
  st.q_max = req.q_max;
  st.q_step = req.q_step;
  st.direction = direction_vector(req.theta_deg, req.elevation_deg);
  st.all_directions = req.all_directions;
  st.form = parse_form(req.form);
  st.correction = parse_correction(req.correction);
  st.deviation.criterion = parse_criterion(req.criterion);
  st.deviation.tol = req.tol;
  st.threads = static_cast<unsigned>(req.threads);
  st.min_prominence = req.min_prominence;
  if (!req.quiet) st.progress = req.progress;
  validate(st.deviation);
  const std::vector<double> grid = sweep_grid(req.q_min, req.q_max, req.q_step);
  out.q_floor = 1.0 / k.support_factor();
  for (double q : grid)
    if (q <= out.q_floor * (1.0 + 1e-15)) out.skipped_q.push_back(q);
  out.result = sweep(k, out.lattice, st);
  return out;
}

Document sweep_document(const SweepOutput& s, const std::string& command_line) {
  const SweepRequest& r = s.request;
  Document doc;
  doc.metadata = metadata_json(
      command_line, Json{{"form", form_text(parse_form(r.form))},
                         {"correction", r.correction},
                         {"criterion", criterion_text(parse_criterion(r.criterion), r.tol)},
                         {"neighbours", "particles inside the support radius kappa h, the particle itself excluded"}});
  add_design(doc, s.design, s.warnings);
  Json& f = doc.fields;
  f["kernel"] = s.kernel;
  f["dim"] = s.lattice.dim();
  f["lattice"] = s.lattice.name();
  if (r.all_directions)
    f["all_directions"] = true;
  else
    f["theta_deg"] = r.theta_deg;
  if (s.lattice.dim() == 3 && !r.all_directions) f["elevation_deg"] = r.elevation_deg;
  f["form"] = r.form;
  f["correction"] = r.correction;
  f["criterion"] = r.criterion;
  f["tol"] = r.tol;
  f["q_min"] = r.q_min;
  f["q_max"] = r.q_max;
  f["q_step"] = r.q_step;
  f["n_points"] = s.result.points.size();
  f["skipped"] = s.skipped_q.size();
  if (!s.skipped_q.empty())
    f["skipped_note"] = fmt::format("{} q values <= {:g} (1/kappa) skipped: no neighbour inside the support",
                                    s.skipped_q.size(), s.q_floor);
  doc.table_name = "points";
  doc.table.columns = {"q", "kstar_dx", "ppw", "neighbours"};
  if (r.all_directions) doc.table.columns.emplace_back("theta_deg");
  for (const SweepPoint& p : s.result.points) {
    std::vector<Json> row{p.q, p.point.kstar_dx, number_or_null(p.point.ppw), p.neighbours};
    if (r.all_directions) row.emplace_back(p.theta_deg);
    doc.table.rows.push_back(std::move(row));
  }
  Json peaks = Json::array();
  for (const SweepPeak& p : s.result.peaks)
    peaks.push_back(
        Json{{"q", p.q}, {"kstar_dx", p.kstar_dx}, {"ppw", number_or_null(p.ppw)}, {"prominence", p.prominence}});
  doc.extra["peaks"] = std::move(peaks);
  doc.extra["min_prominence"] = r.min_prominence;
  return doc;
}

}  // namespace sphdrp::api

// ---- field tables ------------------------------------------------------------------------

namespace sphdrp::api {

FieldInfo kernel_option(std::string default_note) {
  return {.name = "kernel",
          .help =
              "kernel: cubic, quintic, wendland_c2, wendland_c4, wendland_c6, gaussian, cubic_eq4 (the paper's "
              "literal Eq. 4), or a kernel file *.json (run on its design lattice and q; an explicit other `lattice`, "
              "`dim` or `q` runs with a one-line warning, recorded in the metadata)",
          .range = "a built-in name or a kernel file",
          .default_note = std::move(default_note)};
}

FieldInfo dim_option(std::string default_note) {
  return {.name = "dim", .help = "dimension", .range = "an integer in 1..3", .default_note = std::move(default_note)};
}

FieldInfo lattice_option(std::string default_note) {
  return {.name = "lattice",
          .help = "lattice: line (1D), square or hex (2D), cubic (3D)",
          .range = "line, square, hex, cubic",
          .default_note = std::move(default_note)};
}

FieldInfo theta_option() {
  return {.name = "theta",
          .help = "wave direction: azimuth in degrees from the x axis; 0 on the line",
          .range = "finite (an angle in degrees)"};
}

FieldInfo elevation_option() {
  return {.name = "elevation",
          .help = "wave direction: elevation in degrees above the xy-plane (3D only)",
          .range = "finite (an angle in degrees)"};
}

FieldInfo form_option(const std::string& default_form) {
  return {.name = "form",
          .help =
              "directional: kbar = e.Ghat(k) (Eq. 20 itself); acoustic: kbar = |Ghat(k)| (the dispersion of the "
              "linearised Euler system, Eqs. 11-13)",
          .range = "directional, acoustic",
          .default_value = default_form};
}

FieldInfo correction_option() {
  return {.name = "correction",
          .help = "none, or first-moment: the gradient times M^-1, M = sum_j V_j (x_j - x_i) (x) grad W (Bonet & Lok)",
          .range = "none, first-moment"};
}

FieldInfo criterion_option() {
  return {
      .name = "criterion",
      .help = "abs: |kbar dx - k dx| <= tol (Tam & Webb); phase: |kbar/k - 1| <= tol; group: |d kbar/dk - 1| <= tol",
      .range = "abs, phase, group"};
}

FieldInfo tol_option() { return {.name = "tol", .help = "tolerance of the criterion", .range = "> 0"}; }

FieldInfo quiet_option() {
  return {.name = "quiet", .help = "no progress lines on stderr (rate, elapsed, ETA)", .range = "a flag"};
}

FieldInfo all_directions_option(std::string help) {
  return {.name = "all_directions", .help = std::move(help), .range = "a flag", .excludes = {"theta"}};
}

const FieldTable<KernelEvalRequest>& kernel_eval_fields() {
  using R = KernelEvalRequest;
  static const FieldTable<R> t{
      "kernels eval",
      "evaluate a normalised kernel at h = 1: columns q, w = sigma_d w(q), dwdq = dW/dr",
      {
          bind<R>(
              {.name = "kernel",
               .help = "kernel name or kernel file *.json",
               .range = "a built-in name or a kernel file"},
              [](auto& r) -> auto& { return r.kernel; }),
          bind<R>(
              dim_option("2, or a kernel file's design dimension"), [](auto& r) -> auto& { return r.dim; }),
          bind<R>(
              {.name = "at",
               .help = "q values, comma-separated (required)",
               .range = "each finite and >= 0",
               .default_note = "required"},
              [](auto& r) -> auto& { return r.at; }),
      }};
  return t;
}

const FieldTable<CurveRequest>& curve_fields() {
  using R = CurveRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{"curve",
                    "modified wavenumber kbar dx against k dx (Eq. 20; Figures 2-3). CSV columns "
                    "kdx,kbar_dx,abs_error,phase_velocity,group_velocity (velocities as ratios to c0)",
                    {}};
    add_operator_fields(t.fields);
    t.fields.push_back(bind<R>(
        {.name = "kdx",
         .help = "explicit k dx values, comma-separated",
         .range = "each in (0, pi]",
         .excludes = {"n", "kdx_max"},
         .default_note = "the grid i kdx_max / n"},
        [](auto& r) -> auto& { return r.kdx; }));
    t.fields.push_back(bind<R>(
        {.name = "n", .help = "number of samples k dx = i X/N, i = 1..N", .range = "an integer in 1..10000000"},
        [](auto& r) -> auto& { return r.n; }));
    t.fields.push_back(bind<R>(
        {.name = "kdx_max",
         .help = "X, the largest k dx of the grid",
         .range = "in (0, pi]",
         .default_note = "pi (Nyquist)"},
        [](auto& r) -> auto& { return r.kdx_max; }));
    return t;
  }();
  return tbl;
}

const FieldTable<KstarRequest>& kstar_fields() {
  using R = KstarRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{"kstar",
                    "deviating point k*dx: the smallest k dx > 0 where the criterion fails, and PPW = 2 pi / k*dx. "
                    "JSON keys kstar_dx, ppw (null when k*dx = 0), status (found|fails_at_origin|holds_to_limit), "
                    "note, criterion, tol, kernel, q, dim, lattice, theta_deg",
                    {}};
    add_operator_fields(t.fields);
    t.fields.push_back(bind<R>(
        criterion_option(), [](auto& r) -> auto& { return r.criterion; }));
    t.fields.push_back(bind<R>(
        tol_option(), [](auto& r) -> auto& { return r.tol; }));
    t.fields.push_back(bind<R>(
        {.name = "kdx_max", .help = "end of the search", .range = "in (0, pi]", .default_note = "pi (Nyquist)"},
        [](auto& r) -> auto& { return r.kdx_max; }));
    t.fields.push_back(bind<R>(
        all_directions_option("minimum of k*dx over all wave directions (the lattice's "
                              "symmetry sector, refined); theta_deg then reports the "
                              "minimising direction"),
        [](auto& r) -> auto& { return r.all_directions; }));
    t.fields.push_back(bind<R>(
        quiet_option(), [](auto& r) -> auto& { return r.quiet; }));
    return t;
  }();
  return tbl;
}

const FieldTable<SweepRequest>& sweep_fields() {
  using R = SweepRequest;
  static const FieldTable<R> t{
      "sweep",
      "k*dx against q = h/dx (Figure 4). CSV columns q,kstar_dx,ppw,neighbours (ppw empty when k*dx = 0); JSON "
      "adds peaks. q values <= 1/kappa (no neighbour in the support) are skipped and counted",
      {
          bind<R>(
              kernel_option(), [](auto& r) -> auto& { return r.kernel; }),
          bind<R>(
              dim_option("2, or the dimension of `lattice` (a kernel file: its design lattice)"),
              [](auto& r) -> auto& { return r.dim; }),
          bind<R>(
              lattice_option("line|square|cubic by `dim` (a kernel file: its design lattice)"),
              [](auto& r) -> auto& { return r.lattice; }),
          bind<R>(
              theta_option(), [](auto& r) -> auto& { return r.theta_deg; }),
          bind<R>(
              elevation_option(), [](auto& r) -> auto& { return r.elevation_deg; }),
          bind<R>(
              all_directions_option("minimum over directions at every q (slower)"),
              [](auto& r) -> auto& { return r.all_directions; }),
          bind<R>(
              form_option("directional"), [](auto& r) -> auto& { return r.form; }),
          bind<R>(
              correction_option(), [](auto& r) -> auto& { return r.correction; }),
          bind<R>(
              criterion_option(), [](auto& r) -> auto& { return r.criterion; }),
          bind<R>(
              tol_option(), [](auto& r) -> auto& { return r.tol; }),
          bind<R>(
              {.name = "q_min", .help = "first q", .range = "in (0, 20]"}, [](auto& r) -> auto& { return r.q_min; }),
          bind<R>(
              {.name = "q_max", .help = "last q", .range = "finite, >= `q_min` and <= 20"},
              [](auto& r) -> auto& { return r.q_max; }),
          bind<R>(
              {.name = "q_step", .help = "q step; at most 1e7 points", .range = "> 0"},
              [](auto& r) -> auto& { return r.q_step; }),
          bind<R>(
              {.name = "min_prominence", .help = "a peak must stand this far above its surroundings", .range = ">= 0"},
              [](auto& r) -> auto& { return r.min_prominence; }),
          bind<R>(
              {.name = "threads",
               .help = "worker threads, 0 = all cores (the result does not depend on it)",
               .range = "an integer in 0..1024"},
              [](auto& r) -> auto& { return r.threads; }),
          bind<R>(
              quiet_option(), [](auto& r) -> auto& { return r.quiet; }),
      }};
  return t;
}

}  // namespace sphdrp::api
