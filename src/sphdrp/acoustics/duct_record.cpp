// The record of a run: its resolved options in the TOML spelling (recorded_options) and the
// run.toml that replays it (run_toml).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sphdrp/acoustics/duct_config.hpp"
#include "sphdrp/common/errors.hpp"

namespace sphdrp::acoustics {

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
