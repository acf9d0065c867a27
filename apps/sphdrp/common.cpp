#include "common.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "signals.hpp"
#include "sphdrp/common/errors.hpp"

namespace sphdrp::cli {

namespace fs = std::filesystem;

namespace {

std::string& command_line_storage() {
  static std::string s = "sphdrp";
  return s;
}

std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.,/=:+%@") ==
                        std::string::npos)
    return a;
  if (a.find_first_of("\n\r") != std::string::npos) {  // $'...': the line stays one line
    std::string q = "$'";
    for (char c : a) {
      if (c == '\n')
        q += "\\n";
      else if (c == '\r')
        q += "\\r";
      else if (c == '\'' || c == '\\')
        q += std::string("\\") + c;
      else
        q += c;
    }
    return q + "'";
  }
  std::string q = "'";
  for (char c : a) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

}  // namespace

const std::string& command_line() { return command_line_storage(); }

void set_command_line(int argc, char** argv) {
  std::string s = "sphdrp";
  for (int i = 1; i < argc; ++i) s += " " + shell_quote(argv[i]);
  command_line_storage() = s;
}

void add_output_options(CLI::App& sub, OutputOptions& o) {
  sub.add_option("--format", o.format, "output format: csv (with '# ' metadata lines), json (key \"metadata\"), text")
      ->check(CLI::IsMember({"csv", "json", "text"}))
      ->capture_default_str();
  sub.add_option("--out", o.out,
                 "write to FILE (atomically: a temporary file in the same directory, then rename; "
                 "nothing is left on error); not a symbolic link, FIFO or device; default: stdout")
      ->check(CLI::Validator(
          [](const std::string& value) {
            return value.empty() ? std::string("must not be empty (omit --out for standard output)") : std::string();
          },
          "FILE"));
}

void emit(const api::Document& doc, const OutputOptions& o) {
  const std::string text = api::render(doc, api::parse_format(o.format));
  const DeferSignals whole_or_nothing;  // a signal during the write leaves no temporary file
  write_output(text, o.out);
}

void refuse_input_as_output(const Given& given, const std::string& out) {
  if (out.empty()) return;
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  auto check = [&](const std::string& name, const std::string& value) {
    if (value.empty()) return;
    // An existing file in a directory of inputs (--kernel-dir) is one of its inputs.
    if (fs::is_directory(value, ec)) {
      const fs::path parent = fs::path(out).parent_path().empty() ? fs::path(".") : fs::path(out).parent_path();
      if (fs::equivalent(value, parent, ec) && !ec && fs::path(out).extension() == ".json")
        throw invalid_input("out", fmt::format("'{}' is a kernel file of the directory given as `{}`; writing it "
                                               "would replace an input (give another file name)",
                                               out, name));
      return;
    }
    if (!fs::is_regular_file(value, ec)) return;
    if (fs::equivalent(value, out, ec) && !ec)
      throw invalid_input("out", fmt::format("'{}' is the file given as `{}`; writing it would replace the input "
                                             "(give another file name)",
                                             out, name));
  };
  for (const auto& [name, value] : given) {
    if (const auto* text = std::get_if<std::string>(&value)) check(name, *text);
    if (const auto* texts = std::get_if<std::vector<std::string>>(&value))
      for (const auto& t : *texts) check(name, t);
  }
}

void print_warnings(const std::string& command, const std::vector<std::string>& warnings) {
  if (!warnings.empty()) end_progress_line();
  // A warning names parameters in backticks (`width`); spelled here as the options (--width).
  for (const std::string& w : warnings)
    std::fputs(fmt::format("{}: warning: {}\n", command, spell_references(w, Spelling::cli)).c_str(), stderr);
}

std::string conventions_help() {
  return "Conventions: dx = 1 (lattice units), q = h/dx, kernels normalised over their actual support, "
         "modified wavenumber of Eq. 20.";
}

}  // namespace sphdrp::cli
