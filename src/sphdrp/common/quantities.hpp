#pragma once
// The names of sphdrp's outputs, declared once with their unit and a one-line description: every
// table column, scalar field and member (of a JSON object or a list of objects) that any
// Document carries. From this one table come
//   - the `units` block of every Document's metadata (JSON "metadata": {"units": {...}}, CSV
//     "# units.<name>: <unit>" lines; document.hpp), so a file says what its numbers measure
//     while its column names stay as scripts read them;
//   - the numpydoc "Returns" sections of the Python functions (python/sphdrp/_api.py, through
//     sphdrp._core.quantities()).
// A name means the same in every command (q is h/dx everywhere, dx is the particle spacing in
// metres wherever it is an output). A Document whose name means something else sets its own
// unit in Document::units. A name qualified by a lattice or integrator suffix
// ("kbar_dx_square", "cfl_max_rk4") takes the unqualified name's entry.
// tests/apps/units_test.cpp runs every subcommand and fails on a name without an entry.
// (In sphdrp::core, not sphdrp::api, so that the duct's own CSV files use it too.)

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sphdrp {

/// One output name: its unit ("1" dimensionless, "m", "s", "Hz", "rad", "deg", "-" for a name,
/// a flag or a text) and what it is.
struct Quantity {
  std::string name;
  std::string unit;
  std::string description;
};

/// Every declared output name, in a stable order.
[[nodiscard]] const std::vector<Quantity>& quantities();

/// The entry of `name`: its own, else that of `name` without a qualifying suffix (_square,
/// _line, _hex, _cubic, _leapfrog, _rk4, _x, _y, _z); nullopt for an undeclared name.
[[nodiscard]] std::optional<Quantity> find_quantity(std::string_view name);

/// "# units.<column>: <unit>" lines (one per column with an entry) for a CSV written by hand
/// (the duct's probe and dispersion files), the same lines a Document's CSV carries.
[[nodiscard]] std::string csv_unit_lines(const std::vector<std::string>& columns);

}  // namespace sphdrp
