#include "sphdrp/common/fields.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace sphdrp {

std::string to_string(FieldType t) {
  switch (t) {
    case FieldType::flag:
      return "flag";
    case FieldType::integer:
      return "integer";
    case FieldType::real:
      return "real";
    case FieldType::text:
      return "text";
    case FieldType::reals:
      return "reals";
    case FieldType::texts:
      return "texts";
  }
  return "";
}

namespace detail {

namespace {

[[noreturn]] void wrong_type(const FieldInfo& f, std::string_view what) {
  throw invalid_input(f.name, fmt::format("must be {}", what));
}

}  // namespace

long long to_integer(const Value& v, const FieldInfo& f) {
  if (const auto* i = std::get_if<long long>(&v)) return *i;
  wrong_type(f, fmt::format("an integer; valid: {}", f.range));
}

double to_real(const Value& v, const FieldInfo& f) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  wrong_type(f, fmt::format("a number; valid: {}", f.range));
}

std::string to_text(const Value& v, const FieldInfo& f) {
  if (const auto* s = std::get_if<std::string>(&v)) {
    // An empty name or path given is never meant (`out ''` would be standard output or the
    // current directory, `kernel ''` no kernel): refused, here for every text field and item.
    if (s->empty())
      throw invalid_input(f.name, f.range.empty() ? std::string("must not be empty")
                                                  : fmt::format("must not be empty; valid: {}", f.range));
    if (!f.choices.empty()) {
      bool known = false;
      for (const auto& c : f.choices) known = known || c == *s;
      if (!known) {
        std::string valid;
        for (const auto& c : f.choices) valid += (valid.empty() ? "" : ", ") + c;
        throw invalid_input(f.name, fmt::format("unknown '{}'; valid: {}", *s, valid));
      }
    }
    return *s;
  }
  wrong_type(f, "a string");
}

bool to_flag(const Value& v, const FieldInfo& f) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  wrong_type(f, "true or false");
}

std::vector<double> to_reals(const Value& v, const FieldInfo& f) {
  if (const auto* l = std::get_if<std::vector<double>>(&v)) {
    if (l->empty()) throw invalid_input(f.name, fmt::format("give at least one value; valid: {}", f.range));
    return *l;
  }
  if (const auto* d = std::get_if<double>(&v)) return {*d};
  if (const auto* i = std::get_if<long long>(&v)) return {static_cast<double>(*i)};
  wrong_type(f, fmt::format("a list of numbers; valid: each {}", f.range));
}

std::vector<std::string> to_texts(const Value& v, const FieldInfo& f) {
  std::vector<std::string> out;
  if (const auto* l = std::get_if<std::vector<std::string>>(&v)) {
    if (l->empty()) throw invalid_input(f.name, fmt::format("give at least one value; valid: {}", f.range));
    out = *l;
  } else if (const auto* s = std::get_if<std::string>(&v))
    out = {*s};
  else
    wrong_type(f, "a list of strings");
  for (const auto& s : out) (void)to_text(Value(s), f);  // each a valid name, none empty
  return out;
}

long long narrow(long long v, long long lo, long long hi, const FieldInfo& f) {
  if (v < lo || v > hi) throw invalid_input(f.name, fmt::format("'{}' is not an integer; valid: {}", v, f.range));
  return v;
}

}  // namespace detail

namespace {

double parse_real(const FieldInfo& f, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0')
    throw invalid_input(f.name, fmt::format("'{}' is not a number; valid: {}", s, f.range));
  return v;
}

long long parse_integer(const FieldInfo& f, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end == s.c_str() || *end != '\0' || errno == ERANGE)
    throw invalid_input(f.name, fmt::format("'{}' is not an integer; valid: {}", s, f.range));
  return v;
}

}  // namespace

Value parse_text(const FieldInfo& f, const std::vector<std::string>& texts) {
  switch (f.type) {
    case FieldType::flag:
      return !f.negated;
    case FieldType::integer:
      if (texts.size() != 1) throw invalid_input(f.name, "takes one value");
      return parse_integer(f, texts.front());
    case FieldType::real:
      if (texts.size() != 1) throw invalid_input(f.name, "takes one value");
      return parse_real(f, texts.front());
    case FieldType::text:
      if (texts.size() != 1) throw invalid_input(f.name, "takes one value");
      return texts.front();
    case FieldType::reals: {
      std::vector<double> out;
      for (const auto& s : texts) out.push_back(parse_real(f, s));
      return out;
    }
    case FieldType::texts:
      return texts;
  }
  return texts;
}

FieldJson to_json(const FieldInfo& f) {
  FieldJson j = FieldJson::object();
  j["name"] = f.name;
  j["type"] = to_string(f.type);
  j["help"] = f.help;
  j["range"] = f.range;
  j["choices"] = f.choices;
  j["excludes"] = f.excludes;
  j["default"] = f.default_value;
  j["default_note"] = f.default_note;
  j["negated"] = f.negated;
  j["repeatable"] = f.repeatable;
  j["toml"] = f.toml;
  return j;
}

}  // namespace sphdrp
