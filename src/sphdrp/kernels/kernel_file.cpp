#include "sphdrp/kernels/kernel_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp {
namespace {

using json = nlohmann::json;

// Normalisation tolerance of the loader (issue 3: "checks normalisation (1e-10)").
constexpr double normalisation_tol = 1e-10;

// One-line error "<origin>: <field>: <what>".
[[noreturn]] void fail(const std::string& origin, const std::string& field, const std::string& what) {
  throw invalid_input("kernel", fmt::format("{}: {}: {}", origin, field, what));
}

struct Reader {
  const std::string& origin;

  const json& member(const json& obj, const std::string& parent, const char* key) const {
    const std::string field = parent.empty() ? key : parent + "." + key;
    if (!obj.is_object()) fail(origin, parent.empty() ? "(top level)" : parent, "must be a JSON object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(origin, field, "missing required field");
    return *it;
  }
  const json* optional_member(const json& obj, const char* key) const {
    const auto it = obj.find(key);
    return it == obj.end() || it->is_null() ? nullptr : &*it;
  }
  static std::string join(const std::string& parent, const char* key) {
    return parent.empty() ? key : parent + "." + key;
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(origin, field, fmt::format("must be a number, got {}", v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(origin, field, "must be finite");
    return x;
  }
  double number(const json& obj, const std::string& parent, const char* key) const {
    return number(member(obj, parent, key), join(parent, key));
  }
  std::optional<double> optional_number(const json& obj, const std::string& parent, const char* key) const {
    const json* v = optional_member(obj, key);
    if (v == nullptr) return std::nullopt;
    return number(*v, join(parent, key));
  }
  std::string string(const json& obj, const std::string& parent, const char* key) const {
    const json& v = member(obj, parent, key);
    if (!v.is_string()) fail(origin, join(parent, key), fmt::format("must be a string, got {}", v.type_name()));
    return v.get<std::string>();
  }
  bool boolean(const json& obj, const std::string& parent, const char* key) const {
    const json& v = member(obj, parent, key);
    if (!v.is_boolean()) fail(origin, join(parent, key), fmt::format("must be true or false, got {}", v.type_name()));
    return v.get<bool>();
  }
  long long integer(const json& obj, const std::string& parent, const char* key) const {
    const json& v = member(obj, parent, key);
    if (!v.is_number_integer())
      fail(origin, join(parent, key), fmt::format("must be an integer, got {}", v.type_name()));
    return v.get<long long>();
  }
  std::vector<double> numbers(const json& obj, const std::string& parent, const char* key) const {
    const json& v = member(obj, parent, key);
    const std::string field = join(parent, key);
    if (!v.is_array()) fail(origin, field, fmt::format("must be an array of numbers, got {}", v.type_name()));
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], fmt::format("{}[{}]", field, i)));
    return out;
  }
};

KernelFile parse(const json& j, const std::string& origin) {
  const Reader rd{origin};
  KernelFile f;
  const std::string format = rd.string(j, "", "format");
  if (format != kernel_file_format) fail(origin, "format", fmt::format("'{}' is not '{}'", format, kernel_file_format));
  const long long version = rd.integer(j, "", "version");
  if (version != kernel_file_version)
    fail(origin, "version",
         fmt::format("{} is not supported (this build reads version {})", version, kernel_file_version));
  f.name = rd.string(j, "", "name");
  if (f.name.empty()) fail(origin, "name", "must not be empty");
  if (const json* d = rd.optional_member(j, "description"); d != nullptr && d->is_string())
    f.description = d->get<std::string>();

  const json& dims = rd.member(j, "", "valid_dims");
  if (!dims.is_array() || dims.empty()) fail(origin, "valid_dims", "must be a non-empty array of dimensions 1, 2, 3");
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (!dims[i].is_number_integer()) fail(origin, fmt::format("valid_dims[{}]", i), "must be an integer 1, 2 or 3");
    const long long d = dims[i].get<long long>();
    if (d < 1 || d > 3)
      fail(origin, fmt::format("valid_dims[{}]", i), fmt::format("unknown dimension {}; valid: 1, 2, 3", d));
    f.valid_dims.push_back(static_cast<int>(d));
  }

  f.support_factor = rd.number(j, "", "support_factor");
  if (!(f.support_factor > 0.0)) fail(origin, "support_factor", fmt::format("{} must be > 0", f.support_factor));

  const json& design = rd.member(j, "", "design");
  f.design_q = rd.number(design, "design", "q");
  if (!(f.design_q > 0.0)) fail(origin, "design.q", fmt::format("{} must be > 0", f.design_q));
  f.design_lattice = rd.string(design, "design", "lattice");
  int lattice_dim = 0;
  try {
    lattice_dim = Lattice(parse_lattice(f.design_lattice)).dim();
  } catch (const std::invalid_argument&) {
    fail(origin, "design.lattice",
         fmt::format("unknown lattice '{}'; valid: line, square, hex, cubic", f.design_lattice));
  }
  if (std::find(f.valid_dims.begin(), f.valid_dims.end(), lattice_dim) == f.valid_dims.end())
    fail(origin, "valid_dims",
         fmt::format("must include {}, the dimension of the design lattice '{}'", lattice_dim, f.design_lattice));
  f.design_radius = rd.number(design, "design", "radius");
  if (std::abs(f.design_radius - f.support_factor * f.design_q) > 1e-9 * std::max(1.0, f.design_radius))
    fail(origin, "design.radius",
         fmt::format("{} is not support_factor * q = {} (wrong support)", f.design_radius,
                     f.support_factor * f.design_q));

  const json& rep = rd.member(j, "", "representation");
  const std::string type = rd.string(rep, "representation", "type");
  if (type != "quintic_hermite")
    fail(origin, "representation.type", fmt::format("'{}' is unknown; valid: quintic_hermite", type));
  f.knots.t = rd.numbers(rep, "representation", "q");
  f.knots.w = rd.numbers(rep, "representation", "w");
  f.knots.dw = rd.numbers(rep, "representation", "dwdq");
  f.knots.d2w = rd.numbers(rep, "representation", "d2wdq2");
  const std::size_t n = f.knots.t.size();
  if (n < 2) fail(origin, "representation.q", "needs at least 2 knots");
  if (f.knots.w.size() != n || f.knots.dw.size() != n || f.knots.d2w.size() != n)
    fail(origin, "representation", "q, w, dwdq and d2wdq2 must have the same length");
  if (f.knots.t.front() != 0.0) fail(origin, "representation.q[0]", fmt::format("{} must be 0", f.knots.t.front()));
  for (std::size_t i = 1; i < n; ++i)
    if (!(f.knots.t[i] > f.knots.t[i - 1]))
      fail(origin, fmt::format("representation.q[{}]", i), "knots must increase strictly");
  if (std::abs(f.knots.t.back() - f.support_factor) > 1e-12 * f.support_factor)
    fail(origin, "support_factor",
         fmt::format("{} is not the last knot {} (wrong support)", f.support_factor, f.knots.t.back()));

  const json& sig = rd.member(j, "", "sigma");
  if (!sig.is_object()) fail(origin, "sigma", "must be an object {\"<dim>\": sigma_d}");
  for (int d : f.valid_dims) {
    const std::string key = std::to_string(d);
    f.sigma[d] = rd.number(sig, "sigma", key.c_str());
  }

  const json& obj = rd.member(j, "", "objective");
  f.objective.kind = rd.string(obj, "objective", "kind");
  f.objective.criterion = rd.string(obj, "objective", "criterion");
  f.objective.tol = rd.number(obj, "objective", "tol");
  f.objective.form = rd.string(obj, "objective", "form");
  f.objective.eta = rd.optional_number(obj, "objective", "eta");
  f.objective.directions = static_cast<int>(rd.integer(obj, "objective", "directions"));
  f.objective.robust_q = rd.optional_number(obj, "objective", "robust_q");
  f.objective.consistency = rd.boolean(obj, "objective", "consistency");
  f.objective.nonneg = rd.boolean(obj, "objective", "nonneg");
  f.objective.max_symbol_norm = rd.optional_number(obj, "objective", "max_symbol_norm");
  if (const json* v = rd.optional_member(obj, "integrator"); v != nullptr) {
    const std::string name = rd.string(obj, "objective", "integrator");
    if (name != "leapfrog" && name != "rk4")
      fail(origin, "objective.integrator", "must be leapfrog or rk4, got " + name);
    f.objective.integrator = name;
    f.objective.cfl = rd.optional_number(obj, "objective", "cfl");
    if (rd.optional_member(obj, "accumulated") != nullptr)
      f.objective.accumulated = rd.boolean(obj, "objective", "accumulated");
    if (!f.objective.cfl || !(*f.objective.cfl > 0.0))
      fail(origin, "objective.cfl", "must be a number > 0 when objective.integrator is set");
  }

  const json& ach = rd.member(j, "", "achieved");
  f.achieved.criterion = rd.string(ach, "achieved", "criterion");
  f.achieved.tol = rd.number(ach, "achieved", "tol");
  f.achieved.form = rd.string(ach, "achieved", "form");
  f.achieved.kstar_dx = rd.number(ach, "achieved", "kstar_dx");
  f.achieved.ppw = rd.number(ach, "achieved", "ppw");
  if (f.achieved.ppw == 0.0) f.achieved.ppw = std::numeric_limits<double>::infinity();  // the file's 0: k*dx = 0
  f.achieved.theta_deg = rd.number(ach, "achieved", "theta_deg");
  f.achieved.elevation_deg = rd.number(ach, "achieved", "elevation_deg");
  f.achieved.max_symbol_norm = rd.number(ach, "achieved", "max_symbol_norm");
  f.achieved.cfl_limit = rd.optional_number(ach, "achieved", "cfl_limit");
  f.achieved.neighbours = static_cast<int>(rd.integer(ach, "achieved", "neighbours"));
  f.achieved.small_k_slope = rd.number(ach, "achieved", "small_k_slope");
  f.achieved.robust_min_kstar_dx = rd.optional_number(ach, "achieved", "robust_min_kstar_dx");
  if (rd.optional_member(ach, "robust_q_samples") != nullptr) {
    f.achieved.robust_q_samples = rd.numbers(ach, "achieved", "robust_q_samples");
    f.achieved.robust_kstar_dx = rd.numbers(ach, "achieved", "robust_kstar_dx");
    if (f.achieved.robust_q_samples.size() != f.achieved.robust_kstar_dx.size())
      fail(origin, "achieved.robust_kstar_dx", "must have one entry per robust_q_samples entry");
  }

  const json& prov = rd.member(j, "", "provenance");
  f.provenance.command = rd.string(prov, "provenance", "command");
  f.provenance.algorithm = rd.string(prov, "provenance", "algorithm");
  const json& seed = rd.member(prov, "provenance", "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    fail(origin, "provenance.seed", "must be a non-negative integer");
  f.provenance.seed = seed.get<std::uint64_t>();
  f.provenance.tool = rd.string(prov, "provenance", "tool");
  f.provenance.elapsed_s = rd.number(prov, "provenance", "elapsed_s");

  if (const json* notes = rd.optional_member(j, "notes"); notes != nullptr) {
    if (!notes->is_array())
      fail(origin, "notes", fmt::format("must be an array of strings, got {}", notes->type_name()));
    for (std::size_t i = 0; i < notes->size(); ++i) {
      if (!(*notes)[i].is_string()) fail(origin, fmt::format("notes[{}]", i), "must be a string");
      f.notes.push_back((*notes)[i].get<std::string>());
    }
  }
  if (const json* rs = rd.optional_member(j, "radius_search"); rs != nullptr) {
    RadiusSearch s;
    s.target_ppw = rd.number(*rs, "radius_search", "target_ppw");
    s.target_kstar_dx = rd.number(*rs, "radius_search", "target_kstar_dx");
    s.max_radius = rd.number(*rs, "radius_search", "max_radius");
    const json& tried = rd.member(*rs, "radius_search", "tried");
    if (!tried.is_array()) fail(origin, "radius_search.tried", "must be an array of objects");
    for (std::size_t i = 0; i < tried.size(); ++i) {
      const std::string at = fmt::format("radius_search.tried[{}]", i);
      RadiusTrial t;
      t.radius = rd.number(tried[i], at, "radius");
      t.shells = static_cast<int>(rd.integer(tried[i], at, "shells"));
      t.neighbours = static_cast<int>(rd.integer(tried[i], at, "neighbours"));
      t.kstar_dx = rd.optional_number(tried[i], at, "kstar_dx");
      if (const json* fl = rd.optional_member(tried[i], "failure"); fl != nullptr)
        t.failure = rd.string(tried[i], at, "failure");
      t.axis_bound_kstar_dx = rd.optional_number(tried[i], at, "axis_bound_kstar_dx");
      if (rd.optional_member(tried[i], "skipped") != nullptr) t.skipped = rd.string(tried[i], at, "skipped");
      t.elapsed_s = rd.number(tried[i], at, "elapsed_s");
      s.tried.push_back(std::move(t));
    }
    f.radius_search = std::move(s);
  }

  // The shape's own checks (zero slope at 0, smooth decay at the support, positive integral).
  std::shared_ptr<SplineKernelShape> shape;
  try {
    shape = std::make_shared<SplineKernelShape>(
        SplineKernelInfo{f.name, "", f.valid_dims, f.design_q, f.design_lattice}, f.knots);
  } catch (const std::invalid_argument& e) {
    fail(origin, "representation", e.what());
  }
  // Normalisation: the stated sigma_d must make the integral of W exactly 1 (to 1e-10).
  for (int d : f.valid_dims) {
    const double integral = f.sigma[d] * sphere_measure(d) * shape->spline().radial_moment(d);
    if (!(std::abs(integral - 1.0) <= normalisation_tol))
      fail(origin, fmt::format("sigma.{}", d),
           fmt::format("not normalised: the integral of W in {}D is {:.15g}, not 1 within {:g}", d, integral,
                       normalisation_tol));
  }
  return f;
}

json numbers_json(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(x);
  return a;
}

/// Refuses, before parsing, JSON nested deeper than a kernel file is (4 levels; at most 32 are
/// read): 8 MiB of '[' would otherwise take 10 s and 330 MB to parse into nothing.
void check_nesting(const std::string& text, const std::string& origin) {
  constexpr int max_depth = 32;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char ch : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (ch == '\\')
        escaped = true;
      else if (ch == '"')
        in_string = false;
      continue;
    }
    if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > max_depth)
        throw invalid_input(
            "kernel", fmt::format("{}: (file): nested deeper than {} levels; not a kernel file", origin, max_depth));
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
}

}  // namespace

KernelFile parse_kernel_file(const std::string& text, const std::string& origin) {
  check_nesting(text, origin);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw invalid_input("kernel", fmt::format("{}: (file): not valid JSON (NaN and Infinity are not JSON numbers): {}",
                                              origin, e.what()));
  }
  if (!j.is_object()) fail(origin, "(top level)", "must be a JSON object");
  return parse(j, origin);
}

KernelFile read_kernel_file(const std::filesystem::path& path) {
  // Only a regular file of sane size is read: a FIFO would block forever, /dev/zero never end.
  return parse_kernel_file(
      read_input_file("kernel", path.string(), max_kernel_file_bytes, fmt::format("{}: (file): ", path.string())),
      path.string());
}

std::string to_json(const KernelFile& f) {
  json j;
  j["format"] = kernel_file_format;
  j["version"] = kernel_file_version;
  j["name"] = f.name;
  j["description"] = f.description;
  j["valid_dims"] = f.valid_dims;
  j["support_factor"] = f.support_factor;
  j["design"] = {{"q", f.design_q}, {"lattice", f.design_lattice}, {"radius", f.design_radius}};
  j["representation"] = {{"type", "quintic_hermite"},        {"variable", "q = r/h; W(r, h) = sigma_d / h^d w(r/h)"},
                         {"q", numbers_json(f.knots.t)},     {"w", numbers_json(f.knots.w)},
                         {"dwdq", numbers_json(f.knots.dw)}, {"d2wdq2", numbers_json(f.knots.d2w)}};
  json sig = json::object();
  for (const auto& [d, s] : f.sigma) sig[std::to_string(d)] = s;
  j["sigma"] = sig;
  json o;
  o["kind"] = f.objective.kind;
  o["criterion"] = f.objective.criterion;
  o["tol"] = f.objective.tol;
  o["form"] = f.objective.form;
  o["eta"] = f.objective.eta ? json(*f.objective.eta) : json(nullptr);
  o["directions"] = f.objective.directions;
  o["robust_q"] = f.objective.robust_q ? json(*f.objective.robust_q) : json(nullptr);
  o["consistency"] = f.objective.consistency;
  o["nonneg"] = f.objective.nonneg;
  o["max_symbol_norm"] = f.objective.max_symbol_norm ? json(*f.objective.max_symbol_norm) : json(nullptr);
  if (f.objective.integrator) {
    o["integrator"] = *f.objective.integrator;
    o["cfl"] = f.objective.cfl ? json(*f.objective.cfl) : json(nullptr);
    o["accumulated"] = f.objective.accumulated;
  }
  j["objective"] = o;
  json a;
  a["criterion"] = f.achieved.criterion;
  a["tol"] = f.achieved.tol;
  a["form"] = f.achieved.form;
  a["kstar_dx"] = f.achieved.kstar_dx;
  a["ppw"] = std::isfinite(f.achieved.ppw) ? f.achieved.ppw : 0.0;  // k*dx = 0: 0, as JSON has no infinity
  a["theta_deg"] = f.achieved.theta_deg;
  a["elevation_deg"] = f.achieved.elevation_deg;
  a["max_symbol_norm"] = f.achieved.max_symbol_norm;
  if (f.achieved.cfl_limit) a["cfl_limit"] = *f.achieved.cfl_limit;
  a["neighbours"] = f.achieved.neighbours;
  a["small_k_slope"] = f.achieved.small_k_slope;
  a["robust_min_kstar_dx"] = f.achieved.robust_min_kstar_dx ? json(*f.achieved.robust_min_kstar_dx) : json(nullptr);
  if (!f.achieved.robust_q_samples.empty()) {
    a["robust_q_samples"] = numbers_json(f.achieved.robust_q_samples);
    a["robust_kstar_dx"] = numbers_json(f.achieved.robust_kstar_dx);
  }
  j["achieved"] = a;
  j["provenance"] = {{"command", f.provenance.command},
                     {"algorithm", f.provenance.algorithm},
                     {"seed", f.provenance.seed},
                     {"tool", f.provenance.tool},
                     {"elapsed_s", f.provenance.elapsed_s}};
  if (!f.notes.empty()) j["notes"] = f.notes;
  if (f.radius_search) {
    const RadiusSearch& s = *f.radius_search;
    json tried = json::array();
    for (const RadiusTrial& t : s.tried) {
      json e;
      e["radius"] = t.radius;
      e["shells"] = t.shells;
      e["neighbours"] = t.neighbours;
      e["kstar_dx"] = t.kstar_dx ? json(*t.kstar_dx) : json(nullptr);
      // PPW = 2 pi / k*dx, for the reader (null when the design failed or k*dx is 0).
      e["ppw"] = t.kstar_dx && *t.kstar_dx > 0.0 ? json(2.0 * pi / *t.kstar_dx) : json(nullptr);
      if (!t.failure.empty()) e["failure"] = t.failure;
      if (t.axis_bound_kstar_dx) e["axis_bound_kstar_dx"] = *t.axis_bound_kstar_dx;
      if (!t.skipped.empty()) e["skipped"] = t.skipped;
      e["elapsed_s"] = t.elapsed_s;
      tried.push_back(e);
    }
    j["radius_search"] = {{"target_ppw", s.target_ppw},
                          {"target_kstar_dx", s.target_kstar_dx},
                          {"max_radius", s.max_radius},
                          {"tried", tried}};
  }
  return j.dump(2) + "\n";
}

Kernel make_kernel(const KernelFile& f) {
  std::string source = f.description.empty() ? "designed kernel file" : f.description;
  if (!f.provenance.command.empty()) source += "; regenerate: " + f.provenance.command;
  return make_spline_kernel(SplineKernelInfo{f.name, source, f.valid_dims, f.design_q, f.design_lattice,
                                             f.objective.integrator, f.objective.cfl},
                            f.knots);
}

Kernel load_kernel_file(const std::filesystem::path& path) {
  const KernelFile f = read_kernel_file(path);
  try {
    return make_kernel(f);
  } catch (const std::invalid_argument& e) {
    throw invalid_input("kernel", fmt::format("{}: representation: {}", path.string(), e.what()));
  }
}

}  // namespace sphdrp
