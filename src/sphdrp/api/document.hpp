#pragma once
// The results of an sphdrp request as one format-neutral document, rendered as CSV, JSON or
// text. The `sphdrp` command line and the Python bindings both go through this, so a value
// printed by one is the value seen by the other.
//
// Numbers are written with fmt "{}" (the shortest string that round-trips the double), so a
// reader that parses them gets the exact double the library computed. Non-finite values are
// written as JSON null and as an empty CSV cell.
//
// Every document carries a metadata block (metadata_json): tool version, command line, and the
// conventions of docs/conventions.md (dx = 1 lattice units, q = h/dx, kernels normalised over their
// actual support, the Eq. 20 form used, the deviating-point criterion).

#include <nlohmann/json.hpp>  // PUBLIC: documents are nlohmann::ordered_json values (header-only)
#include <string>
#include <vector>

namespace sphdrp::api {

using Json = nlohmann::ordered_json;

/// A rectangular table: column names and rows of scalar cells (numbers, strings, null).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Json>> rows;
};

/// One request's output.
///  - metadata: written under "metadata" (JSON), as leading "# key: value" lines (CSV), or as a
///    header (text);
///  - fields: the scalar results and parameters, in order;
///  - table (optional, named table_name): the rows of a curve, sweep or listing;
///  - extra: further JSON-only members (e.g. sweep peaks), also summarised in CSV comments;
///  - warnings: one line each, for the user (a kernel file run off its design, files skipped): the
///    front ends show them (the CLI on stderr as "<command>: warning: <line>", Python as
///    warnings.warn(line, UserWarning)); add_warning also records them in metadata "warnings".
///  - units: the unit of a name whose meaning here differs from common/quantities.hpp's (rarely needed).
/// Every rendering (and the Python bindings) adds metadata "units": {name: unit} for every
/// name of the output (table columns, fields, the members of objects and lists of objects), from
/// common/quantities.hpp (with_units()); in CSV one "# units.<name>: <unit>" line each.
struct Document {
  Json metadata = Json::object();
  Json fields = Json::object();
  std::string table_name;  ///< empty: no table
  Table table;
  Json extra = Json::object();
  std::vector<std::string> warnings;
  Json units = Json::object();
};

/// {name: unit} for every name of the document's output, in order of appearance: its own
/// `units` first, else common/quantities.hpp's entry; a name without either is left out (and
/// tests/apps/units_test.cpp fails on it).
[[nodiscard]] Json units_of(const Document& doc);

/// The output names of `doc` that have no unit (the ones units_of() leaves out).
[[nodiscard]] std::vector<std::string> names_without_units(const Document& doc);

/// doc.metadata with "units" (units_of(doc)) appended: the metadata every rendering writes.
[[nodiscard]] Json with_units(const Document& doc);

/// Appends a one-line warning to doc.warnings and to the array metadata["warnings"].
void add_warning(Document& doc, const std::string& line);

enum class Format { csv, json, text };

/// Parses "csv", "json", "text". Throws std::invalid_argument naming --format.
[[nodiscard]] Format parse_format(const std::string& name);

/// The tool version (the CMake project version).
[[nodiscard]] std::string version();

/// The metadata block: tool, version, command line, conventions, and `settings` (form,
/// criterion, ... as strings) merged in.
[[nodiscard]] Json metadata_json(const std::string& command_line, const Json& settings = Json::object());

/// Renders a document.
///  CSV: "# key: value" lines for metadata and, when there is a table, for fields and extra;
///       then the table's header and rows. Without a table, the fields are one header line and
///       one row.
///  JSON: {"metadata": ..., fields..., table_name: [{column: value}, ...], extra...}.
///  text: a header, the fields as "key: value", the table in aligned columns.
[[nodiscard]] std::string render(const Document& doc, Format format);

/// A JSON value written with fmt "{}" numbers (shortest round-trip), 2-space indentation, and
/// arrays of scalars or of flat objects kept one element per line.
[[nodiscard]] std::string to_json_text(const Json& value);

/// One scalar as a CSV cell: numbers by fmt "{}", strings quoted when they need it, null empty.
[[nodiscard]] std::string csv_cell(const Json& value);

/// A double as a JSON value: null when not finite.
[[nodiscard]] Json number_or_null(double x);

}  // namespace sphdrp::api
