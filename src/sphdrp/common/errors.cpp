#include "sphdrp/common/errors.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace sphdrp {

namespace {

std::string what_text(const std::string& parameter, const std::string& detail) {
  const std::string d = spell_references(detail, Spelling::neutral);
  return parameter.empty() ? d : parameter + ": " + d;
}

}  // namespace

std::string spell_parameter(std::string_view parameter, Spelling spelling) {
  std::string name(parameter);
  switch (spelling) {
    case Spelling::neutral:
    case Spelling::python:
      return name;  // Python: the keyword argument's own name
    case Spelling::cli:
    case Spelling::toml: {
      for (char& c : name)
        if (c == '_') c = '-';
      return spelling == Spelling::cli ? "--" + name : name;
    }
  }
  return name;
}

std::string spell_references(std::string_view text, Spelling spelling) {
  std::string out;
  out.reserve(text.size() + 8);
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('`', i);
    if (open == std::string_view::npos) break;
    const std::size_t close = text.find('`', open + 1);
    if (close == std::string_view::npos) break;
    out.append(text.substr(i, open - i));
    out += spell_parameter(text.substr(open + 1, close - open - 1), spelling);
    i = close + 1;
  }
  out.append(text.substr(i));
  return out;
}

invalid_input::invalid_input(std::string parameter, std::string detail)
    : std::invalid_argument(what_text(parameter, detail)),
      parameter_(std::move(parameter)),
      detail_(std::move(detail)) {}

std::string invalid_input::render(Spelling spelling) const {
  const std::string d = spell_references(detail_, spelling);
  return parameter_.empty() ? d : spell_parameter(parameter_, spelling) + ": " + d;
}

std::string message_of(const std::exception& e, Spelling spelling) {
  if (const auto* bad = dynamic_cast<const invalid_input*>(&e)) return bad->render(spelling);
  return spell_references(e.what(), spelling);
}

void require_finite_positive(const std::string& parameter, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw invalid_input(parameter, fmt::format("{} must be finite and > 0", value));
}

}  // namespace sphdrp
