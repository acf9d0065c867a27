#include "sphdrp/acoustics/duct_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sphdrp/acoustics/duct_scene.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/common/sha256.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp::acoustics {
namespace {

void require_positive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw invalid_input(name, fmt::format("{} must be finite and > 0", v));
}

double parse_number(std::string_view text, const char* name) {
  std::string s(text);
  // trim
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  if (b == std::string::npos) throw invalid_input(name, "empty number");
  s = s.substr(b, e - b + 1);
  std::size_t pos = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &pos);
  } catch (const std::exception&) {
    throw invalid_input(name, fmt::format("'{}' is not a number", s));
  }
  if (pos != s.size()) throw invalid_input(name, fmt::format("'{}' is not a number", s));
  return v;
}

}  // namespace

OperatorKind parse_operator_kind(const std::string& name) {
  if (name == "assembled") return OperatorKind::assembled;
  if (name == "naive") return OperatorKind::naive;
  throw invalid_input("operator", fmt::format("unknown '{}'; valid: assembled, naive", name));
}

std::string to_string(OperatorKind k) { return k == OperatorKind::assembled ? "assembled" : "naive"; }

Precision parse_precision(const std::string& name, std::string_view option) {
  if (name == "double") return Precision::double_precision;
  if (name == "single") return Precision::single_precision;
  throw invalid_input(std::string(option), fmt::format("unknown '{}'; valid: double, single", name));
}

SourceKind parse_source_kind(const std::string& name) {
  if (name == "gaussian") return SourceKind::gaussian;
  if (name == "tone-burst") return SourceKind::tone_burst;
  throw invalid_input("source", fmt::format("unknown '{}'; valid: gaussian, tone-burst", name));
}

std::string to_string(SourceKind k) { return k == SourceKind::gaussian ? "gaussian" : "tone-burst"; }

double DuctConfig::source_spectrum_at_nyquist() const {
  if (source == SourceKind::gaussian) {  // the closed form, as before the tone burst
    const double w = sphdrp::pi / dt;
    return std::exp(-w * w / (4.0 * bandwidth * bandwidth));
  }
  return pulse_of(*this).spectrum_at_nyquist(dt);
}

std::string to_string(Precision p) { return p == Precision::double_precision ? "double" : "single"; }

DuctConfig closed_box(double length, double height) {
  DuctConfig c;
  c.length = length;
  c.height = height;
  c.x_boundary = XBoundary::walls;
  c.y_boundary = YBoundary::walls;
  c.pml_layers = 0;
  c.quiet = true;
  return c;
}

ProbePosition parse_probe(std::string_view text) {
  const auto comma = text.find(',');
  if (comma == std::string_view::npos || text.find(',', comma + 1) != std::string_view::npos)
    throw invalid_input("probe", fmt::format("'{}' must be X,Y in metres", text));
  ProbePosition p;
  p.x = parse_number(text.substr(0, comma), "probe");
  p.y = parse_number(text.substr(comma + 1), "probe");
  return p;
}

std::vector<ProbePosition> DuctConfig::effective_probes() const {
  if (!probes.empty()) return probes;
  return {ProbePosition{0.5 * length, 0.5 * height}};
}

double DuctConfig::effective_t_end() const {
  if (t_end) return *t_end;
  double xmax = 0.0;
  for (const auto& p : effective_probes()) xmax = std::max(xmax, p.x);
  if (source == SourceKind::tone_burst)  // the burst's end, plus two periods for the dispersive tail
    return source_delay() + xmax / c0 + (burst_cycles() + 2.0) / burst_frequency();
  return 2.0 * source_delay() + xmax / c0 + 1.0 / bandwidth;
}

namespace {

/// The option that makes the duct too large: `dx` when it is below its default, else the longer
/// of `length` and `height` in particles.
const char* size_driver(const DuctConfig& c) {
  if (c.dx < DuctConfig{}.dx) return "dx";
  return c.length >= c.height ? "length" : "height";
}

}  // namespace

void validate(const DuctConfig& c) {
  require_q("q", c.q);
  require_positive("dx", c.dx);
  require_positive("dt", c.dt);
  require_positive("length", c.length);
  require_positive("height", c.height);
  require_positive("rho0", c.rho0);
  require_positive("c0", c.c0);
  // Bounded (limits.hpp), so that rho0 c0^2 and p / rho0 stay finite: an unbounded density or
  // speed of sound blows the run up, or reports it against `dt`.
  for (const auto& [name, v] : {std::pair{"rho0", c.rho0}, std::pair{"c0", c.c0}})
    if (v < min_physical_scale || v > max_physical_scale)
      throw invalid_input(name, fmt::format("{} is outside [1e-12, 1e12]", v));
  require_positive("amplitude", c.amplitude);
  require_positive("bandwidth", c.bandwidth);
  require_positive("pml_alpha", c.pml_alpha);
  if (c.t0) {
    if (!(*c.t0 >= 0.0) || !std::isfinite(*c.t0))
      throw invalid_input("t0", fmt::format("{} must be finite and >= 0", *c.t0));
  }
  if (c.source == SourceKind::gaussian) {
    if (c.frequency) throw invalid_input("frequency", "needs `source` tone-burst");
    if (c.cycles) throw invalid_input("cycles", "needs `source` tone-burst");
  } else {
    const double nyquist = 0.5 / c.dt;
    if (const double f = c.burst_frequency(); !(f > 0.0) || !std::isfinite(f) || !(f < nyquist))
      throw invalid_input(
          "frequency", fmt::format("{} must be finite, > 0 and below the step's Nyquist frequency 1/(2 dt) = {:.6g} Hz",
                                   f, nyquist));
    if (const int n = c.burst_cycles(); n < 1 || n > 1000)
      throw invalid_input("cycles", fmt::format("{} is outside 1..1000", n));
    if (c.x_boundary == XBoundary::walls)
      throw invalid_input("source", "tone-burst needs the duct's inflow zone, not `closed`");
  }
  if (c.correction != Correction::none && c.op != OperatorKind::assembled)
    throw invalid_input("correction", "first-moment needs `operator` assembled");
  if (c.t_end) require_positive("t_end", *c.t_end);
  if (c.kernel_sha256 && !is_sha256_hex(*c.kernel_sha256))
    throw invalid_input("kernel_sha256", fmt::format("'{}' must be 64 hexadecimal digits", *c.kernel_sha256));
  if (!(c.blowup_factor > 1.0) || !std::isfinite(c.blowup_factor))
    throw invalid_input("blowup_factor", fmt::format("{} must be finite and > 1", c.blowup_factor));
  if (c.pml_layers < 0 || c.pml_layers > 10000)
    throw invalid_input("pml_layers", fmt::format("{} is outside 0..10000", c.pml_layers));
  if (c.pml_order < 1 || c.pml_order > 8)
    throw invalid_input("pml_order", fmt::format("{} is outside 1..8", c.pml_order));
  if (c.vtk_every < 0 || c.vtk_every > 1000000000)
    throw invalid_input("vtk_every", fmt::format("{} is outside 0..1000000000", c.vtk_every));
  if (c.checkpoint_every && (*c.checkpoint_every < 1 || *c.checkpoint_every > 1000000000))
    throw invalid_input("checkpoint_every", fmt::format("{} is outside 1..1000000000", *c.checkpoint_every));
  if (c.resume && c.resume->empty()) throw invalid_input("resume", "the run's directory must not be empty");
  if (c.threads > 1024) throw invalid_input("threads", fmt::format("{} is outside 0..1024", c.threads));
  if (c.precision == Precision::single_precision && c.op != OperatorKind::assembled)
    throw invalid_input("precision", "single needs `operator` assembled (the naive baseline is double only)");
  if (c.out.empty()) throw invalid_input("out", "the output directory must not be empty");
  const double nx = c.length / c.dx, ny = c.height / c.dx;
  if (nx < 1.0 || ny < 1.0)
    throw invalid_input("dx",
                        fmt::format("{} must not exceed the duct's length {} and height {}", c.dx, c.length, c.height));
  if (nx * ny > 2.0e8)
    throw invalid_input(size_driver(c), fmt::format("{} m x {} m at dx {} m gives {:.3g} particles; at most 2e8",
                                                    c.length, c.height, c.dx, nx * ny));
  const double steps = c.effective_t_end() / c.dt;
  if (steps > 1.0e9)
    throw invalid_input("t_end", fmt::format("{} needs {:.3g} steps of dt; at most 1e9", c.effective_t_end(), steps));
  if (c.probes.size() > static_cast<std::size_t>(max_probes))
    throw invalid_input("probe", fmt::format("{} probes; at most {}", c.probes.size(), max_probes));
  for (const auto& p : c.probes) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x < 0.0 || p.x > c.length || p.y < 0.0 || p.y > c.height)
      throw invalid_input(
          "probe", fmt::format("({}, {}) lies outside the duct [0, {}] x [0, {}]", p.x, p.y, c.length, c.height));
  }
}

const FieldTable<DuctConfig>& duct_fields() {
  using C = DuctConfig;
  static const FieldTable<C> tbl = [] {
    FieldTable<C> t{
        "duct",
        "2D linearised-Euler SPH duct (Section 5, Figure 6): a Gaussian pulse (or a tone burst: `source`) between "
        "mirror walls into a PML; per "
        "probe rel_l2_error against the exact pulse and prediction_rel_diff against the dispersion analysis. "
        "Defaults: Table 1 (dx 0.03 m, cubic, q 1.02, dt 4.4e-5 s), duct 6 m x 0.3 m, 20 PML layers. Exit status 3: "
        "the run blew up (see `blowup_factor`); the outputs so far are written, marked \"complete\": false",
        {}};
    auto add = [&](FieldInfo info, auto member) {
      info.toml = true;
      t.fields.push_back(bind<C>(std::move(info), member));
    };
    auto add_custom = [&](FieldInfo info, std::function<void(C&, const Value&)> set,
                          std::function<FieldJson(const C&)> get) {
      info.toml = true;
      t.fields.push_back(custom<C>(std::move(info), std::move(set), std::move(get)));
    };
    t.fields.push_back(custom<C>(
        {.name = "config",
         .type = FieldType::text,
         .help = "TOML file with these keys (option names without the leading --); options given override it",
         .range = "a readable TOML file",
         .default_note = "none"},
        [](C&, const Value&) {},  // read first, by resolve_config
        [](const C&) { return FieldJson(nullptr); }));
    add(
        {.name = "kernel",
         .help = "built-in kernel name or kernel file (.json); a file runs as designed (its q and, if fully discrete, "
                 "its integrator and dt = C dx / c0) unless `q`, `integrator` or `dt` is given, which then warns (also "
                 "in summary.json); refused unless designed for the square lattice",
         .range = "a built-in name or a kernel file"},
        [](auto& c) -> auto& { return c.kernel; });
    add(
        {.name = "kernel_sha256",
         .help = "the SHA-256 the kernel file must have (run.toml records it): a file with other bytes is refused",
         .range = "64 hexadecimal digits, with a kernel file",
         .default_note = "not checked"},
        [](auto& c) -> auto& { return c.kernel_sha256; });
    add(
        {.name = "q", .help = "h/dx", .range = "in (0, 20]", .default_note = "1.02, or a kernel file's design q"},
        [](auto& c) -> auto& { return c.q; });
    add(
        {.name = "dx", .help = "particle spacing dx = dy (m)", .range = "> 0"}, [](auto& c) -> auto& { return c.dx; });
    add(
        {.name = "dt",
         .help = "time step (s); refused above the computed stability limit",
         .range = "> 0",
         .default_note = "4.4e-5, or C dx / c0 with the C of a fully discrete kernel file"},
        [](auto& c) -> auto& { return c.dt; });
    add_custom(
        {.name = "integrator",
         .type = FieldType::text,
         .help = "time integrator: leapfrog (staggered) | rk4",
         .range = "leapfrog, rk4",
         .choices = {"leapfrog", "rk4"},
         .default_value = "leapfrog",
         .default_note = "leapfrog, or a fully discrete kernel file's integrator"},
        [](C& c, const Value& v) { c.integrator = parse_integrator(detail::to_text(v, {.name = "integrator"})); },
        [](const C& c) { return FieldJson(to_string(c.integrator)); });
    add(
        {.name = "length", .help = "duct length without the PML (m)", .range = "> 0"},
        [](auto& c) -> auto& { return c.length; });
    add(
        {.name = "height", .help = "duct height (m)", .range = "> 0"}, [](auto& c) -> auto& { return c.height; });
    add(
        {.name = "pml_layers", .help = "PML columns beyond `length`", .range = "an integer in 0..10000"},
        [](auto& c) -> auto& { return c.pml_layers; });
    add(
        {.name = "pml_alpha", .help = "PML peak damping, nepers per dx", .range = "> 0"},
        [](auto& c) -> auto& { return c.pml_alpha; });
    add(
        {.name = "pml_order", .help = "PML grading exponent m", .range = "an integer in 1..8"},
        [](auto& c) -> auto& { return c.pml_order; });
    add_custom(
        {.name = "probe",
         .type = FieldType::texts,
         .help = "probe X,Y in metres (repeatable; TOML: [x, y], [[x, y], ...] or \"x,y\")",
         .range = "X,Y inside the duct; at most 100 probes",
         .default_note = "the duct's centre",
         .repeatable = true},
        [](C& c, const Value& v) {
          c.probes.clear();
          for (const auto& p : detail::to_texts(v, {.name = "probe"})) c.probes.push_back(parse_probe(p));
        },
        [](const C& c) {
          FieldJson a = FieldJson::array();
          for (const auto& p : c.effective_probes()) a.push_back({p.x, p.y});
          return a;
        });
    add(
        {.name = "t_end", .help = "end time (s)", .range = "> 0", .default_note = "2 t0 + x_probe/c0 + 1/B"},
        [](auto& c) -> auto& { return c.t_end; });
    add_custom(
        {.name = "operator",
         .type = FieldType::text,
         .help = "assembled (CSR, built once) | naive (per-step pairs, baseline)",
         .range = "assembled, naive",
         .choices = {"assembled", "naive"},
         .default_value = "assembled"},
        [](C& c, const Value& v) { c.op = parse_operator_kind(detail::to_text(v, {.name = "operator"})); },
        [](const C& c) { return FieldJson(to_string(c.op)); });
    add_custom(
        {.name = "precision",
         .type = FieldType::text,
         .help = "scalar type of the fields, weights and time stepping: double | single (float; assembly, "
                 "exact solution and outputs stay double; assembled operator only)",
         .range = "double, single",
         .default_value = "double"},
        [](C& c, const Value& v) {
          c.precision = parse_precision(detail::to_text(v, {.name = "precision"}), "precision");
        },
        [](const C& c) { return FieldJson(to_string(c.precision)); });
    add(
        {.name = "threads", .help = "threads (0: all)", .range = "an integer in 0..1024"},
        [](auto& c) -> auto& { return c.threads; });
    add(
        {.name = "vtk_every",
         .help = "write a .vtu snapshot every N steps (0: none)",
         .range = "an integer in 0..1000000000"},
        [](auto& c) -> auto& { return c.vtk_every; });
    add(
        {.name = "out", .help = "output directory", .range = "a directory path, not empty"},
        [](auto& c) -> auto& { return c.out; });
    // Not a TOML key: replacing earlier results is asked for where the run is started, not
    // kept in a reusable config file (and not recorded in the summary's inputs).
    t.fields.push_back(bind<C>(
        {.name = "overwrite",
         .help = "replace the contents of a non-empty `out` (without it such a directory "
                 "is refused and left untouched)",
         .range = "a flag"},
        [](auto& c) -> auto& { return c.overwrite; }));
    add(
        {.name = "quiet", .help = "no progress on stderr", .range = "a flag"},
        [](auto& c) -> auto& { return c.quiet; });
    add(
        {.name = "checkpoint_every",
         .help = "write checkpoint.bin into `out` atomically every N steps and when stopped by SIGINT/SIGTERM, "
                 "so that `resume` can continue the run (removed when the run completes)",
         .range = "an integer in 1..1000000000",
         .default_note = "no checkpoint; with `resume` the checkpointed run's N"},
        [](auto& c) -> auto& { return c.checkpoint_every; });
    // Not a TOML key (like `config`): which run to continue is said where it is continued.
    t.fields.push_back(bind<C>(
        {.name = "resume",
         .help = "continue the run in this directory from its checkpoint.bin (`checkpoint_every`) with its "
                 "run.toml's options, to the probe records an uninterrupted run writes; only `quiet` and "
                 "`checkpoint_every` may be given with it",
         .range = "the directory of a run stopped after a checkpoint",
         .default_note = "none"},
        [](auto& c) -> auto& { return c.resume; }));
    add(
        {.name = "allow_unstable", .help = "run even above the stability limit", .range = "a flag"},
        [](auto& c) -> auto& { return c.allow_unstable; });
    add(
        {.name = "rho0", .help = "air density (kg/m^3)", .range = "in [1e-12, 1e12]"},
        [](auto& c) -> auto& { return c.rho0; });
    add(
        {.name = "c0", .help = "sound speed (m/s)", .range = "in [1e-12, 1e12]"},
        [](auto& c) -> auto& { return c.c0; });
    add(
        {.name = "amplitude", .help = "source amplitude A (Pa)", .range = "> 0"},
        [](auto& c) -> auto& { return c.amplitude; });
    add(
        {.name = "bandwidth",
         .help = "Gaussian bandwidth B (1/s) of p = A exp(-(B (t - t0 - x/c0))^2); `source` gaussian only",
         .range = "> 0"},
        [](auto& c) -> auto& { return c.bandwidth; });
    add(
        {.name = "t0",
         .help = "source delay (s)",
         .range = "finite >= 0",
         .default_note = "4.5 / B (gaussian), 0 (tone-burst)"},
        [](auto& c) -> auto& { return c.t0; });
    add_custom(
        {.name = "source",
         .type = FieldType::text,
         .help = "incident signal: gaussian (A exp(-(B (t - t0 - x/c0))^2)) | tone-burst (A sin(2 pi F tau) 0.5 (1 - "
                 "cos(2 pi F tau / N)) for 0 <= tau = t - x/c0 - t0 <= N/F, else 0)",
         .range = "gaussian, tone-burst",
         .choices = {"gaussian", "tone-burst"},
         .default_value = "gaussian"},
        [](C& c, const Value& v) { c.source = parse_source_kind(detail::to_text(v, {.name = "source"})); },
        [](const C& c) { return FieldJson(to_string(c.source)); });
    add(
        {.name = "frequency",
         .help = "tone burst frequency F (Hz); `source` tone-burst only",
         .range = "finite > 0 and < 1/(2 dt)",
         .default_note = "500 with `source` tone-burst"},
        [](auto& c) -> auto& { return c.frequency; });
    add(
        {.name = "cycles",
         .help = "tone burst length N in cycles of F; `source` tone-burst only",
         .range = "an integer in 1..1000",
         .default_note = "4 with `source` tone-burst"},
        [](auto& c) -> auto& { return c.cycles; });
    add_custom(
        {.name = "correction",
         .type = FieldType::text,
         .help = "gradient correction of the pressure gradient and the velocity divergence: none | first-moment "
                 "(Bonet & Lok: M^-1 applied per particle; assembled operator only)",
         .range = "none, first-moment",
         .choices = {"none", "first-moment"},
         .default_value = "none"},
        [](C& c, const Value& v) { c.correction = parse_correction(detail::to_text(v, {.name = "correction"})); },
        [](const C& c) { return FieldJson(to_string(c.correction)); });
    add(
        {.name = "blowup_factor",
         .help = "stop when max |p| exceeds this many times A or a field is non-finite (checked every 16 steps)",
         .range = "finite > 1"},
        [](auto& c) -> auto& { return c.blowup_factor; });
    add_custom(
        {.name = "closed",
         .type = FieldType::flag,
         .help = "a closed box: mirror walls on all four sides, no inflow zone, no PML; an initial Gaussian "
                 "bump at rest",
         .range = "a flag",
         .default_value = false},
        [](C& c, const Value& v) {
          if (detail::to_flag(v, {.name = "closed"})) {
            c.x_boundary = XBoundary::walls;
            c.y_boundary = YBoundary::walls;
            c.pml_layers = 0;
          } else if (c.x_boundary == XBoundary::walls) {
            c.x_boundary = XBoundary::duct;
          }
        },
        [](const C& c) { return FieldJson(c.x_boundary == XBoundary::walls); });
    add(
        {.name = "pml_reference",
         .help = "also run a duct long enough that nothing returns before t_end and write pml_reflection_reference = "
                 "max |p - p_ref| / A",
         .range = "a flag"},
        [](auto& c) -> auto& { return c.pml_reference; });
    return t;
  }();
  return tbl;
}

std::vector<std::string> config_keys() {
  std::vector<std::string> keys;
  for (const auto& f : duct_fields().fields)
    if (f.info.toml) keys.push_back(spell_parameter(f.info.name, Spelling::toml));
  return keys;
}

namespace {

/// A TOML value as the Value of field f (numbers, strings, booleans, arrays of them).
Value toml_value(const toml::node& n, const FieldInfo& f) {
  auto number = [&](const toml::node& e) -> double {
    if (auto v = e.value<double>()) return *v;
    throw invalid_input(f.name, "must be a number");
  };
  switch (f.type) {
    case FieldType::flag:
      if (n.is_boolean()) return *n.value<bool>();
      throw invalid_input(f.name, "must be true or false");
    case FieldType::integer:
      if (n.is_integer()) return *n.value<long long>();
      throw invalid_input(f.name, "must be an integer");
    case FieldType::real:
      return number(n);
    case FieldType::text:
      if (n.is_string()) return *n.value<std::string>();
      throw invalid_input(f.name, "must be a string");
    case FieldType::reals: {
      std::vector<double> out;
      if (const auto* a = n.as_array())
        for (const auto& e : *a) out.push_back(number(e));
      else
        out.push_back(number(n));
      return out;
    }
    case FieldType::texts: {
      // probe: [x, y], [[x, y], ...], "x,y" or ["x,y", ...]
      auto text_of = [&](const toml::node& e) -> std::string {
        if (e.is_string()) return *e.value<std::string>();
        if (const auto* pair = e.as_array(); pair != nullptr && pair->size() == 2)
          return fmt::format("{},{}", number(*pair->get(0)), number(*pair->get(1)));
        throw invalid_input(f.name, "each entry must be [x, y] or \"x,y\" (metres)");
      };
      std::vector<std::string> out;
      const auto* a = n.as_array();
      if (a != nullptr && !a->empty() && (a->get(0)->is_array() || a->get(0)->is_string())) {
        for (const auto& e : *a) out.push_back(text_of(e));
      } else {
        out.push_back(text_of(n));
      }
      return out;
    }
  }
  throw invalid_input(f.name, "unsupported value");
}

}  // namespace

std::vector<std::string> apply_toml_text(DuctConfig& c, std::string_view text, std::string_view source_name,
                                         std::map<std::string, std::string>* where_of) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw invalid_input("config", fmt::format("{}:{}:{}: {}", source_name, e.source().begin.line,
                                              e.source().begin.column, e.description()));
  }
  const auto& table = duct_fields();
  std::vector<std::string> set;
  for (auto&& [k, node] : tbl) {
    const std::string key(k.str());
    const auto where =
        fmt::format("{}:{}:{}: key '{}'", source_name, node.source().begin.line, node.source().begin.column, key);
    const Field<DuctConfig>* field = nullptr;
    for (const auto& f : table.fields)
      if (f.info.toml && spell_parameter(f.info.name, Spelling::toml) == key) field = &f;
    if (field == nullptr) {
      std::string valid;
      for (const auto& name : config_keys()) valid += (valid.empty() ? "" : ", ") + name;
      throw invalid_input("config", fmt::format("{}: unknown key; valid: {}", where, valid));
    }
    try {
      field->set(c, toml_value(node, field->info));
    } catch (const invalid_input& e) {
      throw invalid_input("config", fmt::format("{}: {}", where, spell_references(e.detail(), Spelling::toml)));
    } catch (const std::invalid_argument& e) {  // a parser that names no parameter
      throw invalid_input("config", fmt::format("{}: {}", where, message_of(e, Spelling::toml)));
    }
    set.push_back(field->info.name);
    if (where_of != nullptr) (*where_of)[field->info.name] = where;
  }
  return set;
}

std::vector<std::string> apply_toml_file(DuctConfig& c, const std::filesystem::path& path,
                                         std::map<std::string, std::string>* where_of) {
  const std::string text =
      read_input_file("config", path.string(), max_config_file_bytes, fmt::format("'{}': ", path.string()));
  std::vector<std::string> set = apply_toml_text(c, text, path.string(), where_of);
  // A kernel file named by a relative path is where the TOML file says, not where it is read from.
  const bool kernel_file = c.kernel.ends_with(".json") || c.kernel.find('/') != std::string::npos;
  if (std::find(set.begin(), set.end(), "kernel") != set.end() && kernel_file &&
      std::filesystem::path(c.kernel).is_relative() && !path.parent_path().empty())
    c.kernel = (path.parent_path() / c.kernel).string();
  return set;
}

std::string kernel_file_bytes(const DuctConfig& c) {
  const std::string bytes =
      read_input_file("kernel", c.kernel, max_kernel_file_bytes, fmt::format("{}: (file): ", c.kernel));
  if (c.kernel_sha256) {
    std::string want = *c.kernel_sha256;
    std::transform(want.begin(), want.end(), want.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (const std::string digest = sha256_hex(bytes); digest != want)
      throw invalid_input("kernel", fmt::format("'{}' has SHA-256 {}, not the {} of `kernel_sha256` (the file's bytes "
                                                "are not the recorded file's)",
                                                c.kernel, digest, want));
  }
  return bytes;
}

void apply_kernel_design(DuctConfig& c, const std::vector<std::string>& given) {
  const Kernel k = resolve_kernel(c.kernel);
  if (!k.design_q() || !k.design_lattice()) {  // a built-in kernel
    if (c.kernel_sha256)
      throw invalid_input("kernel_sha256",
                          fmt::format("applies to a kernel file; `kernel` is the built-in '{}'", c.kernel));
    return;
  }
  require_design_lattice(k, c.kernel, "square", "the duct");
  const std::string digest = sha256_hex(kernel_file_bytes(c));  // refused when not kernel_sha256
  c.kernel_sha256 = digest;
  auto was_given = [&](const char* name) { return std::find(given.begin(), given.end(), name) != given.end(); };
  KernelFileDesign d{c.kernel, *k.design_q(), *k.design_lattice(), k.design_integrator(), k.design_cfl(), digest};
  if (!was_given("q"))
    c.q = d.q;
  else if (differs_from_design(c.q, d.q))
    c.warnings.push_back(off_design_warning("q", fmt::format("{}", c.q), fmt::format("{}", d.q), d.file));
  if (d.integrator) {
    const Integrator designed = parse_integrator(*d.integrator);
    if (!was_given("integrator"))
      c.integrator = designed;
    else if (c.integrator != designed)
      c.warnings.push_back(off_design_warning("integrator", to_string(c.integrator), *d.integrator, d.file));
  }
  // dt = C dx / c0 (when dx and c0 are valid: otherwise validate() names them).
  const bool scales_valid = c.dx > 0.0 && std::isfinite(c.dx) && c.c0 > 0.0 && std::isfinite(c.c0);
  if (d.cfl && scales_valid) {
    if (!was_given("dt")) {
      c.dt = *d.cfl * c.dx / c.c0;
    } else if (const double used = c.c0 * c.dt / c.dx; std::abs(used / *d.cfl - 1.0) > 1e-6) {
      c.warnings.push_back(
          off_design_warning("c0 dt/dx", fmt::format("{:.6g}", used), fmt::format("{}", *d.cfl), d.file));
    }
  }
  c.design = std::move(d);
}

DuctConfig resolve_config(const Given& given) {
  for (const auto& [name, value] : given) {
    if (name != "resume") continue;
    // The run's own options, from its record; only how loudly and how often to checkpoint here.
    const std::string dir = detail::to_text(value, {.name = "resume"});
    if (dir.empty()) throw invalid_input("resume", "the run's directory must not be empty");
    for (const auto& g : given)
      if (g.first != "resume" && g.first != "quiet" && g.first != "checkpoint_every")
        throw invalid_input("resume", fmt::format("takes no other option but `quiet` and `checkpoint_every` (the "
                                                  "run's options are its run.toml's); `{}` was given",
                                                  g.first));
    const std::filesystem::path record = std::filesystem::path(dir) / run_record_name;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw invalid_input("resume", fmt::format("'{}' is not a directory", dir));
    if (!std::filesystem::is_regular_file(record, ec))
      throw invalid_input(
          "resume", fmt::format("'{}' holds no {}: not the directory of a `sphdrp duct` run", dir, run_record_name));
    Given inner = {{"config", record.string()}, {"out", dir}};
    for (const auto& g : given)
      if (g.first != "resume") inner.push_back(g);
    DuctConfig c = resolve_config(inner);
    c.resume = dir;
    return c;
  }
  DuctConfig c;  // defaults, then the config file, then the values given, then the kernel file's design
  std::vector<std::string> set;
  std::map<std::string, std::string> in_file;  // field -> "file:line:col: key 'k'" of the config file
  for (const auto& [name, value] : given)
    if (name == "config") set = apply_toml_file(c, detail::to_text(value, {.name = "config"}), &in_file);
  duct_fields().apply(c, given);
  auto is_given = [&](std::string_view name) {
    return std::any_of(given.begin(), given.end(), [&](const auto& g) { return g.first == name; });
  };
  // A value of the config file found bad by the checks below is the file's: its error names the
  // file, line and key (`config`), not an option that was not given.
  auto checked = [&](auto&& check) {
    try {
      check();
    } catch (const invalid_input& e) {
      const auto it = in_file.find(e.parameter());
      if (it == in_file.end() || is_given(e.parameter())) throw;
      throw invalid_input("config", fmt::format("{}: {}", it->second, spell_references(e.detail(), Spelling::toml)));
    }
  };
  // The file's kernel_sha256 is its kernel's: a kernel given over the file's is not checked by it.
  if (is_given("kernel") && !is_given("kernel_sha256")) c.kernel_sha256.reset();
  for (const auto& [name, value] : given) set.push_back(name);
  if (c.source == SourceKind::tone_burst && std::find(set.begin(), set.end(), "bandwidth") != set.end())
    checked([] {
      throw invalid_input("bandwidth",
                          "applies to `source` gaussian only (the tone burst's spectrum is set by `frequency` and "
                          "`cycles`)");
    });
  checked([&] { validate(c); });  // the values given first, as named; then what the kernel file changes
  checked([&] { apply_kernel_design(c, set); });
  checked([&] { validate(c); });
  checked([&] { require_fits_in_memory(c); });
  // `overwrite` empties `out`: never a directory that holds an input of the run.
  if (c.overwrite) {
    std::vector<std::pair<std::string, std::string>> inputs;
    for (const auto& [name, value] : given)
      if (name == "config") inputs.emplace_back("config", detail::to_text(value, {.name = "config"}));
    if (c.design) inputs.emplace_back("kernel", c.kernel);
    std::error_code ec;
    const std::filesystem::path out = std::filesystem::weakly_canonical(c.out, ec);
    for (const auto& [name, path] : inputs) {
      std::error_code ec2;
      const std::filesystem::path in = std::filesystem::weakly_canonical(path, ec2);
      if (ec || ec2 || out.empty()) continue;
      const auto [o, i] = std::mismatch(out.begin(), out.end(), in.begin(), in.end());
      if (o == out.end() || (o->empty() && std::next(o) == out.end()))
        throw invalid_input("overwrite", fmt::format("`out` '{}' holds the `{}` file '{}': `overwrite` would delete "
                                                     "it (give another `out`)",
                                                     c.out, name, path));
    }
  }
  return c;
}

double estimated_bytes(const DuctConfig& c, double support_factor, double* records) {
  // Measured (Release, 2D, leapfrog, assembled operator): 560 B per particle with the 12
  // neighbours of cubic q = 1.02, 1665 B with the 50 of q = 2 (about 29 B per neighbour), RK4
  // 95 B more; 228 B per step for one probe (time, p, u, v and the probe file's row). Rounded up.
  const double nx = std::round(c.length / c.dx) + c.pml_layers, ny = std::max(1.0, std::round(c.height / c.dx));
  const double neighbours = static_cast<double>(Lattice(LatticeKind::square).neighbours(support_factor * c.q).size());
  const double per_particle = (c.integrator == Integrator::rk4 ? 400.0 : 300.0) + 32.0 * (neighbours + 1.0);
  const double steps = std::ceil(c.effective_t_end() / c.dt);
  const double probes = static_cast<double>(c.effective_probes().size());
  const double r = steps * (16.0 + 240.0 * probes);
  if (records != nullptr) *records = r;
  return nx * ny * per_particle + r;
}

void require_fits_in_memory(const DuctConfig& c) {
  double records = 0.0;
  const double bytes = estimated_bytes(c, resolve_kernel(c.kernel).support_factor(), &records);
  if (records > 0.5 * bytes)  // the probe records (a row per step) drive it
    require_fits("t_end", bytes,
                 fmt::format("{:.3g} steps of dt recorded at {} probe(s)", std::ceil(c.effective_t_end() / c.dt),
                             c.effective_probes().size()),
                 "shorten `t_end`, raise `dt` or give fewer `probe` options");
  else
    require_fits(size_driver(c), bytes,
                 fmt::format("{:.3g} particles",
                             (std::round(c.length / c.dx) + c.pml_layers) * std::max(1.0, std::round(c.height / c.dx))),
                 "raise `dx`, or shrink `length`, `height`, `pml_layers` or `q`");
}

bool describes_the_run(const FieldInfo& f) {
  return f.toml && f.name != "out" && f.name != "quiet" && f.name != "checkpoint_every";
}

FieldJson recorded_options(const DuctConfig& config, const std::optional<std::string>& kernel_path) {
  DuctConfig c = config;  // the values as used
  c.t_end = config.effective_t_end();
  c.t0 = config.source_delay();
  if (kernel_path) c.kernel = *kernel_path;
  FieldJson out = FieldJson::object();
  for (const auto& f : duct_fields().fields)
    if (describes_the_run(f.info)) out[spell_parameter(f.info.name, Spelling::toml)] = f.get(c);
  // The Gaussian's bandwidth does not apply to a tone burst (and is refused with it): not set.
  if (c.source == SourceKind::tone_burst) out[spell_parameter("bandwidth", Spelling::toml)] = nullptr;
  return out;
}

namespace {

/// A TOML basic string.
std::string record_toml_string(const std::string& s) {
  std::string q = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\')
      q += std::string("\\") + ch;
    else if (u < 0x20 || u == 0x7f)
      q += fmt::format("\\u{:04X}", u);
    else
      q += ch;
  }
  return q + "\"";
}

/// A value of recorded_options as TOML: numbers by fmt "{}" (a float always with a '.' or an
/// exponent, so that it reads back as a float), strings quoted, arrays in brackets.
std::string record_toml_text(const FieldJson& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<unsigned long long>());
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string t = fmt::format("{}", x);
    if (t.find_first_of(".e") == std::string::npos) t += ".0";
    return t;
  }
  if (v.is_string()) return record_toml_string(v.get<std::string>());
  if (v.is_array()) {
    std::string t = "[";
    for (std::size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + record_toml_text(v[i]);
    return t + "]";
  }
  throw std::logic_error("run.toml: a value that is not a boolean, number, string or array");
}

std::string record_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

}  // namespace

std::string run_toml(const DuctConfig& c, const std::string& version, const std::string& command_line,
                     const std::optional<std::string>& kernel_path) {
  std::string t = fmt::format(
      "# The record of a `sphdrp duct` run (sphdrp {}): every option as resolved. The same duct again:\n"
      "#   sphdrp duct --config run.toml --out DIR   (options given override these)\n"
      "# command line: {}\n",
      record_line(version), record_line(command_line));
  if (c.design && kernel_path)
    t += fmt::format("# kernel: {}, a copy of the kernel file '{}' (kernel-sha256 its SHA-256)\n", *kernel_path,
                     record_line(c.design->file));
  const FieldJson values = recorded_options(c, kernel_path);
  for (const auto& f : duct_fields().fields) {
    if (!f.info.toml) continue;
    const std::string key = spell_parameter(f.info.name, Spelling::toml);
    if (!describes_the_run(f.info)) {  // where, how loudly, how safely: given where the run is started
      const FieldJson v = f.get(c);
      if (v.is_null())
        t += fmt::format("# {}: not set\n", key);
      else
        t += fmt::format("# {} = {}\n", key, record_line(record_toml_text(v)));
      continue;
    }
    const FieldJson& v = values.at(key);
    if (v.is_null())
      t += fmt::format("# {}: not set\n", key);
    else
      t += fmt::format("{} = {}\n", key, record_toml_text(v));
  }
  return t;
}

}  // namespace sphdrp::acoustics
