#pragma once
// sphdrp's error types. The library names parameters, never command-line flags: an
// invalid_input carries the parameter's name as the request field spells it (snake_case, "cfl",
// "kdx_max", "pml_alpha") and a detail ("inf must be finite and > 0"). Whoever shows the
// message spells the name for its user with render(): `--kdx-max` on the command line, the
// keyword `kdx_max` in Python, `kdx-max` in a TOML file.
//
// Inside a detail, another parameter is written in backticks (`stencil`), so that it is
// spelled the same way ("`kernel` excludes `stencil`" -> "--kernel excludes --stencil").
//
// Exit statuses of the command line (apps/sphdrp/main.cpp): invalid_input 2, computation_error
// 1, blow_up 3. Python: invalid_input -> ValueError (TypeError for a wrong type),
// computation_error and blow_up -> RuntimeError.

#include <stdexcept>
#include <string>
#include <string_view>

namespace sphdrp {

/// How a parameter name is written for a reader.
enum class Spelling {
  neutral,  ///< the parameter name itself: "kdx_max"
  cli,      ///< "--kdx-max"
  python,   ///< "kdx_max" (the keyword argument itself)
  toml,     ///< "kdx-max"
};

/// "kdx_max" spelled for a reader.
[[nodiscard]] std::string spell_parameter(std::string_view parameter, Spelling spelling);

/// Spells every backticked parameter name in `text` ("`q` excludes `stencil`").
[[nodiscard]] std::string spell_references(std::string_view text, Spelling spelling);

/// Bad input: a value outside its valid range, an unknown name, a file that cannot be read or
/// parsed, options that exclude each other. Names the parameter, not a flag.
class invalid_input : public std::invalid_argument {
 public:
  /// parameter: the request field ("cfl"); empty when no single parameter is at fault.
  /// detail: what is wrong and the valid range ("inf must be finite and > 0").
  invalid_input(std::string parameter, std::string detail);

  [[nodiscard]] const std::string& parameter() const noexcept { return parameter_; }
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }
  /// "<parameter spelled>: <detail spelled>" (just the detail when there is no parameter).
  [[nodiscard]] std::string render(Spelling spelling) const;

 private:
  std::string parameter_;
  std::string detail_;
};

/// Throws invalid_input(parameter, "<value> must be finite and > 0") unless value is finite and > 0.
void require_finite_positive(const std::string& parameter, double value);

/// A computation that could not be carried out on valid input: an optimiser that failed, a
/// root finder that did not converge, memory exhausted in a step the checks could not foresee.
class computation_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A simulation whose fields became non-finite or grew past their bound.
class blow_up : public computation_error {
 public:
  using computation_error::computation_error;
};

/// The message of any exception for a reader: invalid_input rendered in `spelling`, any other
/// exception's what() with its backticked names spelled.
[[nodiscard]] std::string message_of(const std::exception& e, Spelling spelling);

}  // namespace sphdrp
