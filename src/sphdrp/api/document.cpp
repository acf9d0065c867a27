#include "sphdrp/api/document.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/quantities.hpp"

#ifndef SPHDRP_VERSION
#define SPHDRP_VERSION "unknown"
#endif

namespace sphdrp::api {

Format parse_format(const std::string& name) {
  if (name == "csv") return Format::csv;
  if (name == "json") return Format::json;
  if (name == "text") return Format::text;
  throw invalid_input("format", fmt::format("unknown '{}'; valid: csv, json, text", name));
}

std::string version() { return SPHDRP_VERSION; }

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json metadata_json(const std::string& command_line, const Json& settings) {
  Json m = Json::object();
  m["tool"] = "sphdrp";
  m["version"] = version();
  m["command_line"] = command_line;
  Json c = Json::object();
  c["dx"] = "1 (all lengths in lattice units of the particle spacing dx)";
  c["q"] = "h/dx";
  c["normalisation"] =
      "each kernel integrates to 1 over its actual support in the chosen dimension "
      "(cubic_eq4: the paper's literal Eq. 4, integral 1.5)";
  c["particle_volume"] = "dx^d (hexagonal lattice: sqrt(3)/2 dx^2)";
  c["modified_wavenumber"] =
      "Eq. 20: Ghat(k) dx = sum_j V_j grad_i W_ij sin(k dx . o_j); directional kbar = e.Ghat, "
      "acoustic kbar = |Ghat|";
  c["criterion"] =
      "deviating point k*dx = smallest k dx > 0 where the criterion fails: abs |kbar dx - k dx| <= tol, "
      "phase |kbar/k - 1| <= tol, group |d kbar/dk - 1| <= tol; PPW = 2 pi / k*dx";
  m["conventions"] = c;
  for (auto it = settings.begin(); it != settings.end(); ++it) m[it.key()] = it.value();
  return m;
}

void add_warning(Document& doc, const std::string& line) {
  doc.warnings.push_back(line);
  if (!doc.metadata.contains("warnings")) doc.metadata["warnings"] = Json::array();
  doc.metadata["warnings"].push_back(line);
}

namespace {

/// Every name of the output once, in order of appearance: fields (and the members of an object
/// or of a list of objects among them), the table's name and columns, the extra members
/// (likewise).
std::vector<std::string> output_names(const Document& doc) {
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  auto members = [&](const Json& obj) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      add(it.key());
      const Json& v = it.value();
      if (v.is_object()) {
        for (auto m = v.begin(); m != v.end(); ++m) add(m.key());
      } else if (v.is_array()) {
        for (const Json& e : v)
          if (e.is_object())
            for (auto m = e.begin(); m != e.end(); ++m) add(m.key());
      }
    }
  };
  members(doc.fields);
  if (!doc.table_name.empty()) add(doc.table_name);
  for (const std::string& c : doc.table.columns) add(c);
  members(doc.extra);
  return names;
}

std::optional<std::string> unit_of(const Document& doc, const std::string& name) {
  if (doc.units.is_object() && doc.units.contains(name) && doc.units[name].is_string())
    return doc.units[name].get<std::string>();
  if (const auto q = find_quantity(name)) return q->unit;
  return std::nullopt;
}

}  // namespace

Json units_of(const Document& doc) {
  Json u = Json::object();
  for (const std::string& n : output_names(doc))
    if (const auto unit = unit_of(doc, n)) u[n] = *unit;
  return u;
}

std::vector<std::string> names_without_units(const Document& doc) {
  std::vector<std::string> out;
  for (const std::string& n : output_names(doc))
    if (!unit_of(doc, n)) out.push_back(n);
  return out;
}

Json with_units(const Document& doc) {
  Json m = doc.metadata;
  m["units"] = units_of(doc);
  return m;
}

namespace {

std::string scalar_text(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
      return fmt::format("{}", v.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return fmt::format("{}", v.get<std::uint64_t>());
    case Json::value_t::number_float: {
      const double d = v.get<double>();
      return std::isfinite(d) ? fmt::format("{}", d) : "null";
    }
    case Json::value_t::string:
      return v.dump();  // JSON string escaping
    default:
      return v.dump();
  }
}

bool is_scalar(const Json& v) { return !v.is_array() && !v.is_object(); }

bool is_flat(const Json& v) {
  if (is_scalar(v)) return true;
  for (const auto& e : v)
    if (!is_scalar(e)) return false;
  return true;
}

std::string inline_json(const Json& v) {
  if (is_scalar(v)) return scalar_text(v);
  std::string s;
  if (v.is_array()) {
    s = "[";
    bool first = true;
    for (const auto& e : v) {
      s += (first ? "" : ", ") + inline_json(e);
      first = false;
    }
    return s + "]";
  }
  s = "{";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    s += (first ? "" : ", ") + Json(it.key()).dump() + ": " + inline_json(it.value());
    first = false;
  }
  return s + "}";
}

void write_json(const Json& v, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string pad2(static_cast<std::size_t>(indent + 2), ' ');
  if (is_scalar(v)) {
    out += scalar_text(v);
    return;
  }
  if (v.empty()) {
    out += v.is_array() ? "[]" : "{}";
    return;
  }
  if (v.is_array()) {
    const bool all_scalar = std::all_of(v.begin(), v.end(), [](const Json& e) { return is_scalar(e); });
    if (all_scalar && v.size() <= 16) {
      out += inline_json(v);
      return;
    }
    out += "[\n";
    bool first = true;
    for (const auto& e : v) {
      if (!first) out += ",\n";
      first = false;
      out += pad2;
      if (is_flat(e))
        out += inline_json(e);
      else
        write_json(e, indent + 2, out);
    }
    out += "\n" + pad + "]";
    return;
  }
  out += "{\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += pad2 + Json(it.key()).dump() + ": ";
    write_json(it.value(), indent + 2, out);
  }
  out += "\n" + pad + "}";
}

/// A metadata value on one "# " line: a string's control characters escaped (\n, \r, \t,
/// \xNN), so that a newline in a kernel file's name or a path cannot end the line and start a
/// row of the table.
std::string one_line(const Json& v) {
  if (!v.is_string()) return inline_json(v);
  std::string out;
  for (const char ch : v.get<std::string>()) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\n')
      out += "\\n";
    else if (ch == '\r')
      out += "\\r";
    else if (ch == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += ch;
  }
  return out;
}

void comment_lines(const std::string& prefix, const Json& obj, std::string& out) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (it.value().is_object()) {
      comment_lines(prefix + it.key() + ".", it.value(), out);
    } else {
      out += "# " + prefix + it.key() + ": " + one_line(it.value()) + "\n";
    }
  }
}

std::string text_cell(const Json& v) {
  if (v.is_number_float()) {
    const double d = v.get<double>();
    return std::isfinite(d) ? fmt::format("{:.6g}", d) : "-";
  }
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  return scalar_text(v);
}

}  // namespace

std::string csv_cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"') q += '"';
      q += ch;
    }
    return q + "\"";
  }
  const std::string t = scalar_text(v);
  return t == "null" ? "" : t;
}

std::string to_json_text(const Json& value) {
  std::string out;
  write_json(value, 0, out);
  return out + "\n";
}

std::string render(const Document& doc, Format format) {
  std::string out;
  switch (format) {
    case Format::json: {
      // Written member by member so that a long table is streamed row by row instead of being
      // built as a JSON value first (a million-row curve would otherwise cost seconds).
      bool first = true;
      auto member = [&](const std::string& key, const Json& value) {
        out += first ? "{\n  " : ",\n  ";
        first = false;
        out += Json(key).dump() + ": ";
        write_json(value, 2, out);
      };
      member("metadata", with_units(doc));
      for (auto it = doc.fields.begin(); it != doc.fields.end(); ++it) member(it.key(), it.value());
      if (!doc.table_name.empty()) {
        out += first ? "{\n  " : ",\n  ";
        first = false;
        out += Json(doc.table_name).dump() + ": ";
        if (doc.table.rows.empty()) {
          out += "[]";
        } else {
          std::vector<std::string> keys;
          for (const auto& c : doc.table.columns) keys.push_back(Json(c).dump() + ": ");
          out += "[\n";
          for (std::size_t r = 0; r < doc.table.rows.size(); ++r) {
            const auto& row = doc.table.rows[r];
            out += r ? ",\n    {" : "    {";
            for (std::size_t c = 0; c < keys.size() && c < row.size(); ++c) {
              if (c) out += ", ";
              out += keys[c];
              out += inline_json(row[c]);
            }
            out += "}";
          }
          out += "\n  ]";
        }
      }
      for (auto it = doc.extra.begin(); it != doc.extra.end(); ++it) member(it.key(), it.value());
      out += first ? "{}\n" : "\n}\n";
      return out;
    }
    case Format::csv: {
      comment_lines("", with_units(doc), out);
      if (doc.table_name.empty()) {
        std::string head, row;
        bool first = true;
        for (auto it = doc.fields.begin(); it != doc.fields.end(); ++it) {
          head += (first ? "" : ",") + it.key();
          row += (first ? "" : ",") +
                 (is_scalar(it.value()) ? csv_cell(it.value()) : csv_cell(Json(inline_json(it.value()))));
          first = false;
        }
        comment_lines("", doc.extra, out);
        return out + head + "\n" + row + "\n";
      }
      comment_lines("", doc.fields, out);
      comment_lines("", doc.extra, out);
      for (std::size_t c = 0; c < doc.table.columns.size(); ++c) out += (c ? "," : "") + doc.table.columns[c];
      out += "\n";
      for (const auto& r : doc.table.rows) {
        for (std::size_t c = 0; c < r.size(); ++c) {
          // Appended one after the other: `"," + csv_cell(...)` trips GCC 12's -Wrestrict
          // false positive (a memcpy of 2^63 bytes it cannot rule out).
          if (c) out += ',';
          out += csv_cell(r[c]);
        }
        out += "\n";
      }
      return out;
    }
    case Format::text: {
      out += fmt::format("sphdrp {} — {}\n", version(),
                         doc.metadata.contains("command_line") ? one_line(doc.metadata["command_line"]) : "");
      out +=
          "conventions: dx = 1 (lattice units), q = h/dx, kernels normalised over their actual support, "
          "Eq. 20 modified wavenumber\n";
      for (auto it = doc.metadata.begin(); it != doc.metadata.end(); ++it) {
        if (it.key() == "tool" || it.key() == "version" || it.key() == "command_line" || it.key() == "conventions" ||
            it.key() == "units")
          continue;
        out += it.key() + ": " + one_line(it.value()) + "\n";
      }
      out += "\n";
      for (auto it = doc.fields.begin(); it != doc.fields.end(); ++it)
        out += it.key() + ": " + (it.value().is_number_float() ? text_cell(it.value()) : one_line(it.value())) + "\n";
      for (auto it = doc.extra.begin(); it != doc.extra.end(); ++it)
        out += it.key() + ": " + one_line(it.value()) + "\n";
      if (!doc.table_name.empty()) {
        std::vector<std::size_t> width(doc.table.columns.size());
        std::vector<std::vector<std::string>> cells;
        for (std::size_t c = 0; c < width.size(); ++c) width[c] = doc.table.columns[c].size();
        for (const auto& r : doc.table.rows) {
          std::vector<std::string> line;
          for (std::size_t c = 0; c < r.size() && c < width.size(); ++c) {
            line.push_back(text_cell(r[c]));
            width[c] = std::max(width[c], line.back().size());
          }
          cells.push_back(std::move(line));
        }
        if (!doc.fields.empty() || !doc.extra.empty()) out += "\n";
        for (std::size_t c = 0; c < width.size(); ++c)
          out += fmt::format("{}{:>{}}", c ? "  " : "", doc.table.columns[c], width[c]);
        out += "\n";
        for (const auto& line : cells) {
          for (std::size_t c = 0; c < line.size(); ++c)
            out += fmt::format("{}{:>{}}", c ? "  " : "", line[c], width[c]);
          out += "\n";
        }
      }
      return out;
    }
  }
  return out;
}

}  // namespace sphdrp::api
