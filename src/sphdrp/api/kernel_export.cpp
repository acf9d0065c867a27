#include "sphdrp/api/kernel_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include "sphdrp/api/analysis.hpp"
#include "sphdrp/api/output.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/kernels/builtin.hpp"
#include "sphdrp/kernels/spline_kernel.hpp"

namespace sphdrp::api {

namespace {

// ---- what the other codes call each built-in kernel ------------------------------------------
// From their sources (docs/conventions.md, "Other SPH codes"): PySPH pysph/base/kernels.py,
// DualSPHysics src/source/FunSphKernel.h (Kernel=1 Cubic spline, Kernel=2 Wendland, both with
// support 2h), SPlisHSPlasH SPlisHSPlasH/SPHKernels.h (kernels of the support radius R).

struct OtherNames {
  std::string pysph, dualsphysics, splishsplash;
};

OtherNames other_names(const std::string& kernel, int dim) {
  OtherNames n;
  if (kernel == "cubic") {
    n.pysph = "CubicSpline";
    if (dim >= 2) n.dualsphysics = "Cubic spline (Kernel=1)";
    if (dim >= 2) n.splishsplash = dim == 2 ? "CubicKernel2D" : "CubicKernel";
  } else if (kernel == "quintic") {
    n.pysph = "QuinticSpline";
  } else if (kernel == "wendland_c2") {
    n.pysph = dim == 1 ? "WendlandQuinticC2_1D" : "WendlandQuintic";
    if (dim >= 2) n.dualsphysics = "Wendland (Kernel=2)";
    if (dim >= 2) n.splishsplash = dim == 2 ? "WendlandQuinticC2Kernel2D" : "WendlandQuinticC2Kernel";
  } else if (kernel == "wendland_c4") {
    n.pysph = dim == 1 ? "WendlandQuinticC4_1D" : "WendlandQuinticC4";
  } else if (kernel == "wendland_c6") {
    n.pysph = dim == 1 ? "WendlandQuinticC6_1D" : "WendlandQuinticC6";
  } else if (kernel == "gaussian") {
    n.pysph = "Gaussian";
  }
  return n;
}

// How the other codes' normalisation of the same formula differs from sphdrp's, computed from
// their constants: W_code / W_sphdrp - 1 per dimension (only where it is not exactly 0).
std::vector<std::string> normalisation_notes(const Kernel& k) {
  std::vector<std::string> out;
  const std::string name = k.name();
  if (name == "gaussian") {
    // PySPH: (1/sqrt(pi))^d, the untruncated Gaussian's constant; sphdrp renormalises over q < 3.
    std::string s = "PySPH's Gaussian uses the untruncated constant pi^(-d/2): W_PySPH / W_sphdrp - 1 =";
    for (int d = 1; d <= 3; ++d)
      s += fmt::format("{} {:.3g} ({}D)", d == 1 ? "" : ",", std::pow(pi, -0.5 * d) / k.sigma(d) - 1.0, d);
    out.push_back(s);
  }
  if (name == "wendland_c2") {
    // DualSPHysics GetKernelWendland_Ctes: awen = 0.557 / h^2 (2D), 0.41778 / h^3 (3D).
    out.push_back(fmt::format(
        "DualSPHysics's Wendland rounds sigma to 0.557 (2D) and 0.41778 (3D): W_DualSPHysics / W_sphdrp - 1 = "
        "{:.3g} (2D), {:.3g} (3D)",
        0.557 / k.sigma(2) - 1.0, 0.41778 / k.sigma(3) - 1.0));
  }
  if (name == "cubic_eq4") out.push_back("the paper's Eq. 4 taken literally (integral 1.5): in no other code");
  return out;
}

std::string or_export(const std::string& name, const char* format) {
  return name.empty() ? fmt::format("none (sphdrp kernels export --format {})", format) : name;
}

// ---- first inflection point ------------------------------------------------------------------

// A forward-mode dual number: the built-in shapes are templates, so dw/dq evaluated on it gives
// w'' exactly to rounding.
struct Dual {
  double v = 0.0, d = 0.0;
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: T(1.5) in the shapes
  Dual(double value, double der) : v(value), d(der) {}
  Dual& operator*=(const Dual& o) {
    d = d * o.v + v * o.d;
    v *= o.v;
    return *this;
  }
  Dual& operator+=(const Dual& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
};
Dual operator+(Dual a, const Dual& b) { return a += b; }
Dual operator-(Dual a, const Dual& b) { return a -= b; }
Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
Dual operator*(Dual a, const Dual& b) { return a *= b; }
Dual operator/(const Dual& a, const Dual& b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }

/// w''(q), or nullopt when the shape is not known here.
std::optional<double> second_derivative(const Kernel& k, double q, int dim) {
  if (const auto* s = dynamic_cast<const SplineKernelShape*>(&k.shape())) return s->d2wdq2(q);
  const std::string name = k.name();
  const Dual x(q, 1.0);
  if (name == "cubic" || name == "cubic_eq4") return shapes::cubic_dwdq(x).d;
  if (name == "quintic") return shapes::quintic_dwdq(x).d;
  if (name == "wendland_c2") return shapes::wendland_dwdq(2, dim == 1, x).d;
  if (name == "wendland_c4") return shapes::wendland_dwdq(4, dim == 1, x).d;
  if (name == "wendland_c6") return shapes::wendland_dwdq(6, dim == 1, x).d;
  if (name == "gaussian") return q < 3.0 ? (4.0 * q * q - 2.0) * std::exp(-q * q) : 0.0;
  return std::nullopt;
}

}  // namespace

std::optional<double> first_inflection(const Kernel& k, int dim) {
  const double kappa = k.support_factor();
  constexpr int steps = 4000;
  auto d2 = [&](double q) { return second_derivative(k, q, dim); };
  const auto at0 = d2(kappa * 1e-9);
  if (!at0 || !(*at0 < 0.0)) return std::nullopt;
  double lo = kappa * 1e-9;
  for (int i = 1; i < steps; ++i) {
    const double hi = kappa * i / steps;
    if (!(*d2(hi) < 0.0)) {
      // Bisection to the last bit: w''(lo) < 0 <= w''(hi).
      double a = lo, b = hi;
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        if (m <= a || m >= b) break;
        (*d2(m) < 0.0 ? a : b) = m;
      }
      return 0.5 * (a + b);
    }
    lo = hi;
  }
  return std::nullopt;
}

// ---- conventions ------------------------------------------------------------------------------

namespace {

Json h_definitions() {
  return Json{
      {"sphdrp", "q = h/dx; support radius kappa h (kappa: column kappa)"},
      {"pysph", "h = hdx dx, support radius radius_scale h with radius_scale = kappa: hdx = q"},
      {"dualsphysics",
       "h = coefh sqrt(d dp^2) = coefh sqrt(d) dp (d = 2 or 3, dp the particle spacing), or h = hdp dp; "
       "support 2h (KernelSize = 2h for both its kernels): coefh = q / sqrt(d), hdp = q"},
      {"splishsplash",
       "a kernel takes its support radius R (setRadius(R)) and q = r/R; the code fixes R = 4 particleRadius with "
       "particles 2 particleRadius apart (R = 2 dx): R = kappa q dx, its fixed choice q = 2 / kappa"},
  };
}

}  // namespace

const FieldTable<KernelConventionsRequest>& kernel_conventions_fields() {
  static const FieldTable<KernelConventionsRequest> t{
      "kernels conventions",
      "the smoothing-length conventions of PySPH (hdx), DualSPHysics (coefh, hdp) and SPlisHSPlasH (support "
      "radius) beside sphdrp's q = h/dx, and each built-in kernel's name in those codes",
      {}};
  return t;
}

Document kernel_conventions_document(const std::string& command_line) {
  Document doc;
  doc.metadata = metadata_json(command_line);
  const Json h = h_definitions();
  for (const auto& [code, text] : h.items()) doc.fields["h_" + code] = text;
  doc.table_name = "kernels";
  doc.table.columns = {"kernel",          "kappa",           "pysph_1d", "pysph_2d_3d", "dualsphysics_2d_3d",
                       "splishsplash_2d", "splishsplash_3d", "notes"};
  for (const std::string& name : builtin_kernel_names()) {
    const Kernel k = builtin_kernel(name);
    const OtherNames d1 = other_names(name, 1), d2 = other_names(name, 2), d3 = other_names(name, 3);
    auto cell = [](const std::string& s) { return s.empty() ? Json("-") : Json(s); };
    std::string notes;
    for (const std::string& n : normalisation_notes(k)) notes += (notes.empty() ? "" : "; ") + n;
    doc.table.rows.push_back({name, k.support_factor(), cell(d1.pysph), cell(d2.pysph), cell(d2.dualsphysics),
                              cell(d2.splishsplash), cell(d3.splishsplash), notes});
  }
  return doc;
}

// ---- conversion -------------------------------------------------------------------------------

namespace {

constexpr double max_length = 1e6;

int kernel_dim(std::optional<int> dim, const Kernel& k) {
  if (dim && (*dim < 1 || *dim > 3)) throw invalid_input("dim", fmt::format("{} is outside 1..3", *dim));
  int d = 2;
  if (dim)
    d = *dim;
  else if (const auto design = k.design_lattice())
    d = resolve_lattice(std::nullopt, design).dim();
  if (!k.supports_dim(d)) throw invalid_input("kernel", fmt::format("'{}' is not defined in {}D", k.name(), d));
  return d;
}

void check_length(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0) || !(v <= max_length))
    throw invalid_input(field, fmt::format("{} must be in (0, 1e6]", v));
}

}  // namespace

const FieldTable<KernelConvertRequest>& kernel_convert_fields() {
  using R = KernelConvertRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{
        "kernels convert",
        "one smoothing length in every code's convention: sphdrp's q = h/dx, PySPH's hdx, DualSPHysics's "
        "coefh and hdp, SPlisHSPlasH's support radius, and the kernel's name in each code. Give exactly one "
        "of `q`, `hdx`, `coefh`, `hdp`, `support_radius` (a kernel file: none gives its design q)",
        {}};
    const std::vector<std::string> lengths = {"q", "hdx", "coefh", "hdp", "support_radius"};
    auto others = [&](const std::string& self) {
      std::vector<std::string> o;
      for (const auto& n : lengths)
        if (n != self) o.push_back(n);
      return o;
    };
    t.fields.push_back(bind<R>(
        {.name = "kernel", .help = "kernel name or kernel file *.json", .range = "a built-in name or a kernel file"},
        [](auto& r) -> auto& { return r.kernel; }));
    t.fields.push_back(bind<R>(
        dim_option("2, or a kernel file's design dimension"), [](auto& r) -> auto& { return r.dim; }));
    t.fields.push_back(bind<R>(
        {.name = "q",
         .help = "sphdrp's q = h/dx",
         .range = "in (0, 1e6]",
         .excludes = others("q"),
         .default_note = "a kernel file's design q"},
        [](auto& r) -> auto& { return r.q; }));
    t.fields.push_back(bind<R>(
        {.name = "hdx",
         .help = "PySPH's hdx (h = hdx dx, support radius_scale h)",
         .range = "in (0, 1e6]",
         .excludes = others("hdx"),
         .default_note = "not given"},
        [](auto& r) -> auto& { return r.hdx; }));
    t.fields.push_back(bind<R>(
        {.name = "coefh",
         .help = "DualSPHysics's coefh (h = coefh sqrt(d) dp; `dim` 2 or 3)",
         .range = "in (0, 1e6]",
         .excludes = others("coefh"),
         .default_note = "not given"},
        [](auto& r) -> auto& { return r.coefh; }));
    t.fields.push_back(bind<R>(
        {.name = "hdp",
         .help = "DualSPHysics's hdp (h = hdp dp)",
         .range = "in (0, 1e6]",
         .excludes = others("hdp"),
         .default_note = "not given"},
        [](auto& r) -> auto& { return r.hdp; }));
    t.fields.push_back(bind<R>(
        {.name = "support_radius",
         .help = "SPlisHSPlasH's support radius R = kappa h, in units of the particle spacing dx (its default 4 "
                 "particleRadius = 2 dx)",
         .range = "in (0, 1e6]",
         .excludes = others("support_radius"),
         .default_note = "not given"},
        [](auto& r) -> auto& { return r.support_radius; }));
    return t;
  }();
  return tbl;
}

KernelConversion kernel_convert(const KernelConvertRequest& req) {
  // Values first, in the table's order, then the kernel and the relations.
  if (req.dim && (*req.dim < 1 || *req.dim > 3))
    throw invalid_input("dim", fmt::format("{} is outside 1..3", *req.dim));
  const std::pair<const char*, const std::optional<double>*> lengths[] = {{"q", &req.q},
                                                                          {"hdx", &req.hdx},
                                                                          {"coefh", &req.coefh},
                                                                          {"hdp", &req.hdp},
                                                                          {"support_radius", &req.support_radius}};
  const char* given = nullptr;
  for (const auto& [name, value] : lengths) {
    if (!value->has_value()) continue;
    check_length(name, **value);
    if (given != nullptr) throw invalid_input("", fmt::format("`{}` excludes `{}`", given, name));
    given = name;
  }
  const Kernel k = resolve_kernel(req.kernel);
  const int dim = kernel_dim(req.dim, k);
  KernelConversion c;
  c.kernel = k.name();
  c.dim = dim;
  c.kappa = k.support_factor();
  if (given == nullptr) {
    if (!k.design_q())
      throw invalid_input("q", "give one of `q`, `hdx`, `coefh`, `hdp`, `support_radius` (each in (0, 1e6])");
    c.q = *k.design_q();
    c.given = "design q";
  } else {
    const std::string g = given;
    c.given = g;
    if (g == "q") c.q = *req.q;
    if (g == "hdx") c.q = *req.hdx;
    if (g == "hdp") c.q = *req.hdp;
    if (g == "support_radius") c.q = *req.support_radius / c.kappa;
    if (g == "coefh") {
      if (dim == 1) throw invalid_input("coefh", "DualSPHysics runs in 2D and 3D only; give `dim` 2 or 3");
      c.q = *req.coefh * std::sqrt(static_cast<double>(dim));
    }
  }
  c.support_radius_dx = c.kappa * c.q;
  const OtherNames names = other_names(c.kernel, dim);
  const bool builtin = dynamic_cast<const SplineKernelShape*>(&k.shape()) == nullptr;
  c.pysph_class = builtin ? names.pysph : "";
  c.pysph_hdx = c.q;
  c.pysph_radius_scale = c.kappa;
  c.dualsphysics_kernel = builtin ? names.dualsphysics : "";
  if (dim >= 2) c.dualsphysics_coefh = c.q / std::sqrt(static_cast<double>(dim));
  c.dualsphysics_hdp = c.q;
  c.splishsplash_kernel = builtin ? names.splishsplash : "";
  c.splishsplash_support_radius_dx = c.kappa * c.q;
  c.splishsplash_support_radius_particle_radii = 2.0 * c.kappa * c.q;
  c.splishsplash_default_q = 2.0 / c.kappa;
  c.notes = normalisation_notes(k);
  if (c.kappa != 2.0)
    c.notes.push_back(
        fmt::format("support {} h: DualSPHysics searches neighbours within 2h (GetKernel_Factor), so an "
                    "exported kernel needs that factor set to {}",
                    c.kappa, c.kappa));
  if (dim == 1) c.notes.push_back("DualSPHysics and SPlisHSPlasH run in 2D and 3D only");
  return c;
}

Document kernel_convert_document(const KernelConversion& c, const std::string& command_line) {
  Document doc;
  doc.metadata = metadata_json(command_line);
  Json& f = doc.fields;
  f["kernel"] = c.kernel;
  f["dim"] = c.dim;
  f["kappa"] = c.kappa;
  f["given"] = c.given;
  f["q"] = c.q;
  f["support_radius_dx"] = c.support_radius_dx;
  f["pysph_class"] = or_export(c.pysph_class, "pysph");
  f["pysph_hdx"] = c.pysph_hdx;
  f["pysph_radius_scale"] = c.pysph_radius_scale;
  f["dualsphysics_kernel"] = c.dim == 1 ? Json("none (no 1D)") : Json(or_export(c.dualsphysics_kernel, "c"));
  f["dualsphysics_coefh"] = c.dualsphysics_coefh ? Json(*c.dualsphysics_coefh) : Json(nullptr);
  f["dualsphysics_hdp"] = c.dualsphysics_hdp;
  f["splishsplash_kernel"] = c.dim == 1 ? Json("none (no 1D)") : Json(or_export(c.splishsplash_kernel, "c"));
  f["splishsplash_support_radius_dx"] = c.splishsplash_support_radius_dx;
  f["splishsplash_support_radius_particle_radii"] = c.splishsplash_support_radius_particle_radii;
  f["splishsplash_default_q"] = c.splishsplash_default_q;
  std::string notes;
  for (const std::string& n : c.notes) notes += (notes.empty() ? "" : "; ") + n;
  f["notes"] = notes;
  return doc;
}

// ---- export -----------------------------------------------------------------------------------

namespace {

/// One piece of a piecewise shape: for q below `upper` (and above the previous piece's upper),
/// the locals, then w and dw/dq, as expressions valid in both Python and C.
struct Piece {
  std::string upper;
  std::vector<std::pair<std::string, std::string>> lets;
  std::string w, dw;
};

struct ShapeCode {
  std::vector<Piece> multi;  ///< every dimension, or 2D and 3D when one_d is set
  std::vector<Piece> one_d;  ///< a different 1D form (Wendland); empty: multi in 1D too
  bool uses_exp = false;
};

/// A double as a literal both languages read back to the same double (17 significant digits).
std::string lit(double x) {
  std::string s = fmt::format("{:.17g}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return x < 0.0 ? "(" + s + ")" : s;
}

std::string powers(const std::string& v, int n) {
  std::string s = v;
  for (int i = 1; i < n; ++i) s += " * " + v;
  return s;
}

// The built-in shapes written as in kernels/builtin.hpp, operation for operation, so that the
// exported code rounds as sphdrp does.
std::vector<Piece> wendland_pieces(int order, bool one_d) {
  const std::pair<std::string, std::string> t = {"t", "1.0 - q / 2.0"};
  std::string p, dp;
  int n = 0;
  if (one_d) {
    if (order == 2) n = 3, p = "1.5 * q + 1.0", dp = "1.5";
    if (order == 4) n = 5, p = "2.0 * q * q + 2.5 * q + 1.0", dp = "4.0 * q + 2.5";
    if (order == 6)
      n = 7, p = "21.0 / 8.0 * q * q * q + 19.0 / 4.0 * q * q + 3.5 * q + 1.0",
      dp = "63.0 / 8.0 * q * q + 19.0 / 2.0 * q + 3.5";
  } else {
    if (order == 2) n = 4, p = "2.0 * q + 1.0", dp = "2.0";
    if (order == 4) n = 6, p = "35.0 / 12.0 * q * q + 3.0 * q + 1.0", dp = "35.0 / 6.0 * q + 3.0";
    if (order == 6)
      n = 8, p = "4.0 * q * q * q + 25.0 / 4.0 * q * q + 4.0 * q + 1.0", dp = "12.0 * q * q + 12.5 * q + 4.0";
  }
  // d/dq t^n P = t^(n-1) (-n/2 P + t P'), -n/2 exact
  return {{"2.0",
           {t},
           powers("t", n) + " * (" + p + ")",
           powers("t", n - 1) + " * (" + lit(-n / 2.0) + " * (" + p + ") + t * (" + dp + "))"}};
}

ShapeCode builtin_code(const std::string& name) {
  ShapeCode c;
  if (name == "cubic" || name == "cubic_eq4") {
    c.multi = {{"1.0", {}, "1.0 - 1.5 * q * q + 0.75 * q * q * q", "-3.0 * q + 2.25 * q * q"},
               {"2.0", {{"a", "2.0 - q"}}, "a * a * a / 4.0", "-0.75 * a * a"}};
  } else if (name == "quintic") {
    const std::pair<std::string, std::string> a3{"a3", "3.0 - q"}, a2{"a2", "2.0 - q"}, a1{"a1", "1.0 - q"};
    const std::string w3 = powers("a3", 5), w2 = "6.0 * " + powers("a2", 5), w1 = "15.0 * " + powers("a1", 5);
    const std::string d3 = "-5.0 * " + powers("a3", 4), d2 = "30.0 * " + powers("a2", 4),
                      d1 = "75.0 * " + powers("a1", 4);
    c.multi = {{"1.0", {a3, a2, a1}, w3 + " - " + w2 + " + " + w1, d3 + " + " + d2 + " - " + d1},
               {"2.0", {a3, a2}, w3 + " - " + w2, d3 + " + " + d2},
               {"3.0", {a3}, w3, d3}};
  } else if (name.rfind("wendland_c", 0) == 0) {
    const int order = name.back() - '0';
    c.multi = wendland_pieces(order, false);
    c.one_d = wendland_pieces(order, true);
  } else if (name == "gaussian") {
    c.multi = {{"3.0", {}, "exp(-q * q)", "-2.0 * q * exp(-q * q)"}};
    c.uses_exp = true;
  } else {
    throw invalid_input("kernel", fmt::format("'{}' has no exportable form", name));
  }
  return c;
}

// A kernel file's spline, segment by segment as QuinticHermiteSpline::eval sums it.
ShapeCode spline_code(const SplineKernelShape& s) {
  ShapeCode c;
  const auto& t = s.spline().knots().t;
  const auto& coef = s.spline().coefficients();
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double L = t[i + 1] - t[i];
    const auto& a = coef[i];
    Piece p;
    p.upper = lit(t[i + 1]);
    p.lets = {{"u", "(q - " + lit(t[i]) + ") / " + lit(L)}};
    p.w = fmt::format("{} + u * ({} + u * ({} + u * ({} + u * ({} + u * {}))))", lit(a[0]), lit(a[1]), lit(a[2]),
                      lit(a[3]), lit(a[4]), lit(a[5]));
    p.dw = fmt::format("({} + u * (2.0 * {} + u * (3.0 * {} + u * (4.0 * {} + u * 5.0 * {})))) / {}", lit(a[1]),
                       lit(a[2]), lit(a[3]), lit(a[4]), lit(a[5]), lit(L));
    c.multi.push_back(std::move(p));
  }
  return c;
}

ShapeCode shape_code(const Kernel& k) {
  if (const auto* s = dynamic_cast<const SplineKernelShape*>(&k.shape())) return spline_code(*s);
  return builtin_code(k.name());
}

std::vector<int> valid_dims(const Kernel& k) {
  std::vector<int> d;
  for (int i = 1; i <= 3; ++i)
    if (k.supports_dim(i)) d.push_back(i);
  return d;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; });
}

bool is_keyword(const std::string& s, bool python) {
  static const std::vector<std::string> py = {"False",  "None",   "True",    "and",      "as",       "assert", "async",
                                              "await",  "break",  "class",   "continue", "def",      "del",    "elif",
                                              "else",   "except", "finally", "for",      "from",     "global", "if",
                                              "import", "in",     "is",      "lambda",   "nonlocal", "not",    "or",
                                              "pass",   "raise",  "return",  "try",      "while",    "with",   "yield"};
  static const std::vector<std::string> c = {
      "auto",     "break",   "case",     "char",   "const",  "continue",  "default",  "do",     "double",  "else",
      "enum",     "extern",  "float",    "for",    "goto",   "if",        "inline",   "int",    "long",    "register",
      "restrict", "return",  "short",    "signed", "sizeof", "static",    "struct",   "switch", "typedef", "union",
      "unsigned", "void",    "volatile", "while",  "class",  "namespace", "template", "this",   "new",     "delete",
      "operator", "private", "public",   "bool",   "true",   "false"};
  const auto& list = python ? py : c;
  return std::find(list.begin(), list.end(), s) != list.end();
}

/// "drp_square_abs" -> "SphdrpDrpSquareAbs" (python) or "sphdrp_drp_square_abs" (c).
std::string default_name(const std::string& kernel, bool python) {
  std::string clean;
  for (char ch : kernel) clean += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  if (!python) {
    std::string lower;
    for (char ch : clean) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return "sphdrp_" + lower;
  }
  std::string camel = "Sphdrp";
  bool up = true;
  for (char ch : clean) {
    if (ch == '_') {
      up = true;
      continue;
    }
    camel += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
    up = false;
  }
  return camel;
}

/// The kernel's description lines for a header comment (without comment markers).
std::vector<std::string> describe(const Kernel& k, const std::string& spec, const std::string& command_line) {
  std::vector<std::string> out;
  out.push_back(fmt::format("Kernel '{}' exported by sphdrp {}: {}", k.name(), version(), command_line));
  out.push_back(fmt::format("Source: {}", k.source()));
  out.push_back(fmt::format("Given as: {}", spec));
  if (k.design_q())
    out.push_back(fmt::format(
        "Designed for q = h/dx = {} on the {} lattice{}", *k.design_q(), k.design_lattice().value_or("?"),
        k.design_integrator() ? fmt::format(" ({}, C = {})", *k.design_integrator(), k.design_cfl().value_or(0.0))
                              : std::string()));
  std::string dims;
  for (int d : valid_dims(k)) dims += (dims.empty() ? "" : ", ") + std::to_string(d);
  out.push_back(fmt::format("Defined in dimension(s) {}; support radius {} h.", dims, k.support_factor()));
  return out;
}

std::string sanitize_comment(std::string s) {
  for (char& ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) ch = ' ';
    if (u >= 0x80) ch = '?';  // the file stays ASCII (Python reads its source as UTF-8)
  }
  // No comment terminator inside a C comment, no triple quote inside a docstring.
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 2, "*/") == 0) {
      out += "* /";
      ++i;
      continue;
    }
    if (s[i] == '"' || s[i] == '\\') {
      out += '\'';
      continue;
    }
    out += s[i];
  }
  return out;
}

// ---- Python ----

void py_chain(std::string& o, const std::vector<Piece>& pieces, bool derivative, const std::string& var,
              const std::string& ind) {
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Piece& p = pieces[i];
    o += ind + (i == 0 ? "if" : "elif") + " q < " + p.upper + ":\n";
    for (const auto& [name, expr] : p.lets) o += ind + "    " + name + " = " + expr + "\n";
    o += ind + "    " + var + " = " + (derivative ? p.dw : p.w) + "\n";
  }
}

void py_shape(std::string& o, const ShapeCode& c, bool derivative, const std::string& var, const std::string& ind) {
  o += ind + var + " = 0.0\n";
  if (c.one_d.empty()) {
    py_chain(o, c.multi, derivative, var, ind);
    return;
  }
  o += ind + "if self.dim == 1:\n";
  py_chain(o, c.one_d, derivative, var, ind + "    ");
  o += ind + "else:\n";
  py_chain(o, c.multi, derivative, var, ind + "    ");
}

const char* py_hd =
    "        hd = h\n"
    "        if self.dim == 2:\n"
    "            hd = h * h\n"
    "        elif self.dim == 3:\n"
    "            hd = h * h * h\n";

/// The first inflection point in each valid dimension (1..3; nullopt where undefined or none).
using Deltaps = std::array<std::optional<double>, 3>;

Deltaps deltaps(const Kernel& k) {
  Deltaps d;
  for (int i : valid_dims(k)) d[static_cast<std::size_t>(i - 1)] = first_inflection(k, i);
  return d;
}

std::string python_file(const Kernel& k, const std::string& cls, int default_dim, const Deltaps& deltap,
                        const std::vector<std::string>& about) {
  const ShapeCode c = shape_code(k);
  const std::string kappa = lit(k.support_factor());
  std::string o;
  o += "\"\"\"" + cls + ": an SPH smoothing kernel with the interface of PySPH's kernels.\n\n";
  for (const std::string& line : about) o += sanitize_comment(line) + "\n";
  o += "\n"
       "Conventions (PySPH's, pysph/base/kernels.py): h is the smoothing length, q = rij / h, the\n"
       "support radius is radius_scale * h; with particle spacing dx, PySPH's hdx = h / dx equals\n"
       "sphdrp's q (`sphdrp kernels convert`).\n"
       "  kernel(xij, rij, h)          W = fac / h**dim * w(q); 0 for rij >= radius_scale * h\n"
       "  dwdq(rij, h)                 fac / h**dim * dw/dq (dW/dr = dwdq / h); 0 for rij <= 1e-12\n"
       "  gradient(xij, rij, h, grad)  grad[0:3] = dW/dr * xij / rij: the gradient with respect to xi,\n"
       "                               xij = xi - xj (it points from i towards j where W decreases)\n"
       "  gradient_h(xij, rij, h)      dW/dh\n"
       "  get_deltap()                 the q of the first inflection point of w (w'' = 0)\n"
       "fac is the normalisation sigma_d of dimension dim: W integrates to 1 over the support.\n"
       "Plain scalar Python (module math only), as PySPH's own kernels, so that PySPH's code\n"
       "generator can translate it; sphdrp's arithmetic in sphdrp's order, so the values equal\n"
       "`sphdrp kernels eval` (which prints W and dW/dr at h = 1) to rounding.\n"
       "\"\"\"\n\n";
  if (c.uses_exp) o += "from math import exp\n\n";
  o += "\nclass " + cls + "(object):\n";
  o += "    def __init__(self, dim=" + std::to_string(default_dim) + "):\n";
  o += "        self.radius_scale = " + kappa + "\n";
  o += "        self.dim = dim\n";
  const std::vector<int> dims = valid_dims(k);
  for (std::size_t i = 0; i < dims.size(); ++i) {
    o += std::string("        ") + (i == 0 ? "if" : "elif") + " dim == " + std::to_string(dims[i]) + ":\n";
    o += "            self.fac = " + lit(k.sigma(dims[i])) + "\n";
  }
  std::string valid;
  for (int d : dims) valid += (valid.empty() ? "" : ", ") + std::to_string(d);
  o += "        else:\n";
  o += "            raise ValueError(\"" + cls + ": Dim %d not supported (valid: " + valid + ")\" % dim)\n\n";

  o += "    def get_deltap(self):\n";
  for (std::size_t i = 0; i + 1 < dims.size(); ++i) {
    o += "        if self.dim == " + std::to_string(dims[i]) + ":\n";
    o += "            return " + lit(*deltap[static_cast<std::size_t>(dims[i] - 1)]) + "\n";
  }
  o += "        return " + lit(*deltap[static_cast<std::size_t>(dims.back() - 1)]) + "\n\n";

  o += "    def kernel(self, xij=[0., 0, 0], rij=1.0, h=1.0):\n";
  o += "        if rij >= self.radius_scale * h:\n";
  o += "            return 0.0\n";
  o += "        q = rij / h\n";
  o += py_hd;
  py_shape(o, c, false, "w", "        ");
  o += "        return self.fac / hd * w\n\n";

  o += "    def dwdq(self, rij=1.0, h=1.0):\n";
  o += "        if rij <= 1e-12 or rij >= self.radius_scale * h:\n";
  o += "            return 0.0\n";
  o += "        q = rij / h\n";
  o += py_hd;
  py_shape(o, c, true, "dw", "        ");
  o += "        return self.fac / hd * dw\n\n";

  o += "    def gradient(self, xij=[0., 0, 0], rij=1.0, h=1.0, grad=[0, 0, 0]):\n";
  o += "        tmp = 0.0\n";
  o += "        if rij > 1e-12:\n";
  o += "            tmp = self.dwdq(rij, h) / (h * rij)\n";
  o += "        grad[0] = tmp * xij[0]\n";
  o += "        grad[1] = tmp * xij[1]\n";
  o += "        grad[2] = tmp * xij[2]\n\n";

  o += "    def gradient_h(self, xij=[0., 0, 0], rij=1.0, h=1.0):\n";
  o += "        if rij >= self.radius_scale * h:\n";
  o += "            return 0.0\n";
  o += "        q = rij / h\n";
  o += py_hd;
  py_shape(o, c, false, "w", "        ");
  py_shape(o, c, true, "dw", "        ");
  o += "        return -self.fac / (hd * h) * (dw * q + w * self.dim)\n";
  return o;
}

// ---- C ----

void c_chain(std::string& o, const std::vector<Piece>& pieces, bool derivative, const std::string& ind) {
  for (const Piece& p : pieces) {
    o += ind + "if (q < " + p.upper + ") {\n";
    for (const auto& [name, expr] : p.lets) o += ind + "  const double " + name + " = " + expr + ";\n";
    o += ind + "  return " + (derivative ? p.dw : p.w) + ";\n";
    o += ind + "}\n";
  }
  o += ind + "return 0.0;\n";
}

void c_shape(std::string& o, const ShapeCode& c, bool derivative) {
  if (c.one_d.empty()) {
    o += "  (void)dim;\n";
    c_chain(o, c.multi, derivative, "  ");
    return;
  }
  o += "  if (dim == 1) {\n";
  c_chain(o, c.one_d, derivative, "    ");
  o += "  }\n";
  c_chain(o, c.multi, derivative, "  ");
}

std::string c_header(const Kernel& k, const std::string& p, const Deltaps& deltap,
                     const std::vector<std::string>& about) {
  const ShapeCode c = shape_code(k);
  std::string P;
  for (char ch : p) P += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string fn = P + "_FN";
  std::string o;
  o += "/* " + p + ": an SPH smoothing kernel as a self-contained C header (C99, C++, CUDA).\n";
  for (const std::string& line : about) o += " * " + sanitize_comment(line) + "\n";
  o += " *\n"
       " * q = r/h; W(r, h) = sigma_d / h^d w(r/h), dW/dr = sigma_d / h^(d+1) dw/dq, both zero for\n"
       " * r >= support factor * h; sigma_d normalises W to 1 over its support in dimension d.\n"
       " *   " +
       p + "_w(q, dim), " + p +
       "_dwdq(q, dim)   the shape w and dw/dq (q >= 0)\n"
       " *   " +
       p +
       "_sigma(dim)                 sigma_d; 0 in a dimension the kernel is not defined in\n"
       " *   " +
       p + "_W(r, h, dim), " + p +
       "_dWdr(r, h, dim)   the normalised kernel and dW/dr\n"
       " * The arithmetic is sphdrp's, in sphdrp's order (coefficients with 17 significant digits), so\n"
       " * the values equal `sphdrp kernels eval` (W and dW/dr at h = 1) to rounding.\n"
       " * DualSPHysics: h = coefh sqrt(d) dp (coefh = q / sqrt(d)); its neighbour search reaches\n"
       " * 2h, so a support factor other than 2 needs GetKernel_Factor() set to it.\n"
       " */\n";
  o += "#ifndef " + P + "_H\n#define " + P + "_H\n\n#include <math.h>\n\n";
  o += "#if defined(__CUDACC__)\n#define " + fn + " static inline __host__ __device__\n#else\n#define " + fn +
       " static inline\n#endif\n\n";
  o += "/* kappa: the support radius is kappa h. */\n";
  o += "#define " + P + "_SUPPORT_FACTOR " + lit(k.support_factor()) + "\n";
  o += "\n";
  const std::vector<int> dims = valid_dims(k);
  o += "/* The q of the first inflection point of w in dimension dim (PySPH's get_deltap(), the tensile\n"
       " * correction's dp/h); 0 where w has none or the kernel is not defined. */\n";
  o += fn + " double " + p + "_deltap(int dim) {\n";
  for (int d : dims)
    if (const auto v = deltap[static_cast<std::size_t>(d - 1)])
      o += "  if (dim == " + std::to_string(d) + ") return " + lit(*v) + ";\n";
  o += "  return 0.0;\n}\n\n";
  o += fn + " int " + p + "_supports_dim(int dim) {\n  return ";
  for (std::size_t i = 0; i < dims.size(); ++i)
    o += (i ? " || " : "") + std::string("dim == ") + std::to_string(dims[i]);
  o += ";\n}\n\n";
  o += fn + " double " + p + "_sigma(int dim) {\n";
  for (int d : dims) o += "  if (dim == " + std::to_string(d) + ") return " + lit(k.sigma(d)) + ";\n";
  o += "  return 0.0;\n}\n\n";
  o += fn + " double " + p + "_w(double q, int dim) {\n";
  c_shape(o, c, false);
  o += "}\n\n";
  o += fn + " double " + p + "_dwdq(double q, int dim) {\n";
  c_shape(o, c, true);
  o += "}\n\n";
  o += fn + " double " + p + "_W(double r, double h, int dim) {\n";
  o += "  const double s = " + p + "_sigma(dim);\n";
  o += "  if (fabs(r) >= " + P + "_SUPPORT_FACTOR * h) return 0.0;\n";
  o += "  return s / pow(h, dim) * " + p + "_w(fabs(r) / h, dim);\n}\n\n";
  o += fn + " double " + p + "_dWdr(double r, double h, int dim) {\n";
  o += "  const double s = " + p + "_sigma(dim);\n";
  o += "  if (fabs(r) >= " + P + "_SUPPORT_FACTOR * h) return 0.0;\n";
  o += "  return s / pow(h, dim + 1) * " + p + "_dwdq(fabs(r) / h, dim);\n}\n\n";
  o += "#endif /* " + P + "_H */\n";
  return o;
}

constexpr int default_samples = 201;

}  // namespace

const FieldTable<KernelExportRequest>& kernel_export_fields() {
  using R = KernelExportRequest;
  static const FieldTable<R> t{
      "kernels export",
      "write a kernel (built-in or a kernel file) as code for other SPH codes: pysph, a Python class with PySPH's "
      "kernel interface (Kernel(dim=D), kernel, gradient, dwdq, gradient_h, get_deltap, radius_scale); c, a "
      "self-contained C header; csv, the table q, w, dwdq",
      {
          bind<R>(
              {.name = "kernel",
               .help = "kernel name or kernel file *.json",
               .range = "a built-in name or a kernel file",
               .default_note = "required"},
              [](auto& r) -> auto& { return r.kernel; }),
          bind<R>(
              {.name = "format",
               .help = "pysph: a Python file with one PySPH-style kernel class; c: a C header; csv: q, w, dwdq",
               .range = "pysph, c, csv",
               .choices = {"pysph", "c", "csv"},
               .default_note = "required"},
              [](auto& r) -> auto& { return r.format; }),
          bind<R>(
              {.name = "out",
               .help = "the file to write (atomically: a temporary file, then rename)",
               .range = "a file path whose directory exists",
               .default_note = "standard output"},
              [](auto& r) -> auto& { return r.out; }),
          bind<R>(
              {.name = "name",
               .help = "pysph: the class name; c: the prefix of every function and macro",
               .range = "an identifier [A-Za-z_][A-Za-z0-9_]*, at most 64 characters, not a keyword",
               .default_note = "from the kernel's name: SphdrpWendlandC2, sphdrp_wendland_c2"},
              [](auto& r) -> auto& { return r.name; }),
          bind<R>(
              dim_option("csv only: 2, or a kernel file's design dimension"), [](auto& r) -> auto& { return r.dim; }),
          bind<R>(
              {.name = "n",
               .help = "csv only: points q = i kappa / (n - 1), i = 0..n-1",
               .range = "an integer in 2..1000000",
               .default_note = "201"},
              [](auto& r) -> auto& { return r.n; }),
      }};
  return t;
}

KernelExport kernel_export(const KernelExportRequest& req, const std::string& command_line) {
  if (req.kernel.empty()) throw invalid_input("kernel", "give a built-in name or a kernel file *.json (required)");
  if (req.format.empty()) throw invalid_input("format", "give pysph, c or csv (required)");
  if (req.format != "pysph" && req.format != "c" && req.format != "csv")
    throw invalid_input("format", fmt::format("unknown format '{}'; valid: pysph, c, csv", req.format));
  const bool csv = req.format == "csv";
  if (req.dim && (*req.dim < 1 || *req.dim > 3))
    throw invalid_input("dim", fmt::format("{} is outside 1..3", *req.dim));
  if (req.n && (*req.n < 2 || *req.n > 1000000))
    throw invalid_input("n", fmt::format("{} is outside 2..1000000", *req.n));
  if (!csv && req.dim)
    throw invalid_input("dim",
                        "applies to `format` csv only: the pysph class takes dim when made (Kernel(dim=D)) "
                        "and the C functions take it as an argument");
  if (!csv && req.n) throw invalid_input("n", "applies to `format` csv only");
  if (csv && !req.name.empty()) throw invalid_input("name", "applies to `format` pysph and c only");
  const bool python = req.format == "pysph";
  if (!req.name.empty() && (!is_identifier(req.name) || is_keyword(req.name, python)))
    throw invalid_input("name", fmt::format("'{}' is not a valid name; valid: an identifier [A-Za-z_][A-Za-z0-9_]*, "
                                            "at most 64 characters, not a keyword",
                                            sanitize_comment(req.name)));
  check_output_file(req.out);  // a directory, FIFO or device, or a missing directory: before anything is made
  {
    std::error_code ec;
    if (!req.out.empty() && std::filesystem::exists(req.out, ec) &&
        std::filesystem::equivalent(req.out, req.kernel, ec) && !ec)
      throw invalid_input("out", fmt::format("'{}' is the kernel file given as `kernel`; writing it would replace the "
                                             "input (give another file name)",
                                             sanitize_comment(req.out)));
  }
  const Kernel k = resolve_kernel(req.kernel);
  KernelExport out;
  out.format = req.format;
  if (csv) {
    KernelEvalRequest e;
    e.kernel = req.kernel;
    e.dim = req.dim;
    const int n = req.n.value_or(default_samples);
    const double kappa = k.support_factor();
    e.at.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) e.at.push_back(i == n - 1 ? kappa : kappa * i / (n - 1));
    out.text = render(kernel_eval_document(e, kernel_eval(e), command_line), Format::csv);
    return out;
  }
  const std::vector<int> dims = valid_dims(k);
  const int default_dim = k.design_lattice()  ? resolve_lattice(std::nullopt, k.design_lattice()).dim()
                          : k.supports_dim(2) ? 2
                                              : dims.front();
  const Deltaps deltap = deltaps(k);
  out.name = req.name.empty() ? default_name(k.name(), python) : req.name;
  if (!is_identifier(out.name) || is_keyword(out.name, python))
    throw invalid_input("name", fmt::format("the kernel's name '{}' makes no valid identifier; give `name`",
                                            sanitize_comment(k.name())));
  const std::vector<std::string> about = describe(k, req.kernel, command_line);
  if (python) {
    for (int d : dims)
      if (!deltap[static_cast<std::size_t>(d - 1)])
        throw invalid_input("kernel", fmt::format("'{}' has no inflection point in (0, {}): PySPH's get_deltap() is "
                                                  "undefined (export it as c or csv)",
                                                  k.name(), k.support_factor()));
    out.text = python_file(k, out.name, default_dim, deltap, about);
  } else {
    out.text = c_header(k, out.name, deltap, about);
  }
  return out;
}

}  // namespace sphdrp::api
