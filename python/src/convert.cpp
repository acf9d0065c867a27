#include "convert.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <cstdint>

namespace sphdrp::python {

using api::Json;

py::object to_python(const Json& v) {
  switch (v.type()) {
    case Json::value_t::boolean:
      return py::bool_(v.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(v.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(v.get<std::uint64_t>());
    case Json::value_t::number_float: {
      const double d = v.get<double>();
      if (!std::isfinite(d)) return py::none();
      return py::float_(d);
    }
    case Json::value_t::string:
      return py::str(v.get<std::string>());
    case Json::value_t::array: {
      py::list l;
      for (const auto& e : v) l.append(to_python(e));
      return l;
    }
    case Json::value_t::object: {
      py::dict d;
      for (auto it = v.begin(); it != v.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    default:
      return py::none();
  }
}

namespace {

/// A table column: float64 array when every cell is a number or null (null -> NaN), else a list.
py::object column(const api::Table& t, std::size_t c) {
  bool numeric = true;
  for (const auto& row : t.rows) {
    const Json& cell = row[c];
    if (!(cell.is_number() || cell.is_null())) {
      numeric = false;
      break;
    }
  }
  if (numeric) {
    py::array_t<double> a(static_cast<py::ssize_t>(t.rows.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const Json& cell = t.rows[i][c];
      m(static_cast<py::ssize_t>(i)) = cell.is_null() ? std::nan("") : cell.get<double>();
    }
    return a;
  }
  py::list l;
  for (const auto& row : t.rows) l.append(to_python(row[c]));
  return l;
}

[[noreturn]] void type_error(const FieldInfo& f, const py::handle& obj, const std::string& function,
                             const std::string& expected) {
  throw py::type_error(fmt::format("{}() argument '{}' must be {}, not {}", function, f.name, expected,
                                   std::string(py::str(py::type::handle_of(obj).attr("__name__")))));
}

bool is_number(const py::handle& o) {
  if (py::isinstance<py::bool_>(o) || py::isinstance<py::str>(o)) return false;
  if (py::isinstance<py::int_>(o) || py::isinstance<py::float_>(o)) return true;
  // NumPy scalars (float32, int64, ...) convert; arrays (which also define __float__) do not.
  return py::hasattr(o, "__float__") && !py::hasattr(o, "__len__");
}

double number(const FieldInfo& f, const py::handle& o, const std::string& function) {
  if (!is_number(o)) type_error(f, o, function, "a number");
  return o.cast<double>();
}

long long integer(const FieldInfo& f, const py::handle& o, const std::string& function) {
  if (py::isinstance<py::bool_>(o) || !py::hasattr(o, "__index__")) type_error(f, o, function, "an integer");
  try {
    return py::reinterpret_borrow<py::object>(o).attr("__index__")().cast<long long>();
  } catch (const py::cast_error&) {
    throw invalid_input(f.name, fmt::format("'{}' is not an integer; valid: {}", std::string(py::str(o)), f.range));
  }
}

bool is_sequence(const py::handle& o) {
  return !py::isinstance<py::str>(o) && !py::isinstance<py::bytes>(o) && py::hasattr(o, "__iter__") &&
         !py::isinstance<py::dict>(o);
}

}  // namespace

py::dict to_python(const api::Document& doc) {
  py::dict d;
  d["metadata"] = to_python(api::with_units(doc));  // with "units", as every rendering
  for (auto it = doc.fields.begin(); it != doc.fields.end(); ++it) d[py::str(it.key())] = to_python(it.value());
  if (!doc.table_name.empty()) {
    py::dict cols;
    for (std::size_t c = 0; c < doc.table.columns.size(); ++c)
      cols[py::str(doc.table.columns[c])] = column(doc.table, c);
    d[py::str(doc.table_name)] = cols;
    d["table"] = py::str(doc.table_name);
  }
  for (auto it = doc.extra.begin(); it != doc.extra.end(); ++it) d[py::str(it.key())] = to_python(it.value());
  return d;
}

Value to_value(const FieldInfo& f, const py::handle& o, const std::string& function) {
  switch (f.type) {
    case FieldType::flag:
      if (!py::isinstance<py::bool_>(o)) type_error(f, o, function, "a bool");
      return o.cast<bool>();
    case FieldType::integer:
      return integer(f, o, function);
    case FieldType::real:
      return number(f, o, function);
    case FieldType::text:
      if (!py::isinstance<py::str>(o)) {
        if (f.name == "eta" && is_number(o)) return fmt::format("{}", number(f, o, function));  // eta=1.2
        if (py::hasattr(o, "__fspath__")) return std::string(py::str(o.attr("__fspath__")()));
        type_error(f, o, function, "a str");
      }
      return o.cast<std::string>();
    case FieldType::reals: {
      if (is_number(o)) return std::vector<double>{number(f, o, function)};
      if (!is_sequence(o)) type_error(f, o, function, "a sequence of numbers");
      std::vector<double> out;
      for (const auto& e : o) out.push_back(number(f, e, function));
      return out;
    }
    case FieldType::texts: {
      std::vector<std::string> out;
      if (py::isinstance<py::str>(o)) {
        const std::string s = o.cast<std::string>();
        if (f.repeatable) return std::vector<std::string>{s};  // one "x,y" probe
        std::size_t start = 0;                                 // a comma-separated string, as on the command line
        while (start <= s.size()) {
          const std::size_t comma = s.find(',', start);
          const std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
          out.push_back(item);  // an empty item is kept (and refused), as on the command line
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
        return out;
      }
      if (!is_sequence(o)) type_error(f, o, function, "a str or a sequence of str");
      const py::sequence seq = py::reinterpret_borrow<py::sequence>(o);
      // probe=(x, y): one pair of numbers
      if (f.repeatable && py::len(seq) == 2 && is_number(seq[0]) && is_number(seq[1]))
        return std::vector<std::string>{fmt::format("{},{}", number(f, seq[0], function), number(f, seq[1], function))};
      for (const auto& e : seq) {
        if (py::isinstance<py::str>(e)) {
          out.push_back(e.cast<std::string>());
        } else if (f.repeatable && is_sequence(e) && py::len(e) == 2) {
          const py::sequence p = py::reinterpret_borrow<py::sequence>(e);
          out.push_back(fmt::format("{},{}", number(f, p[0], function), number(f, p[1], function)));
        } else if (py::hasattr(e, "__fspath__")) {
          out.push_back(std::string(py::str(e.attr("__fspath__")())));
        } else {
          type_error(f, e, function, f.repeatable ? "\"x,y\" or (x, y)" : "a str");
        }
      }
      return out;
    }
  }
  type_error(f, o, function, "a supported value");
}

Given to_given(const std::vector<FieldInfo>& fields, const py::dict& kwargs, const std::string& function) {
  Given given;
  for (const auto& item : kwargs) {
    const std::string name = py::str(item.first);
    const FieldInfo* field = nullptr;
    for (const auto& f : fields)
      if (f.name == name) field = &f;
    if (field == nullptr)
      throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}'", function, name));
    if (item.second.is_none()) continue;  // None: not given, the default applies
    given.emplace_back(name, to_value(*field, item.second, function));
  }
  return given;
}

}  // namespace sphdrp::python
