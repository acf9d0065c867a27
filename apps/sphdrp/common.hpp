#pragma once
// Shared pieces of the `sphdrp` subcommands: the output options (--format, --out), the
// command line as typed, and add_document_command (a subcommand whose options are one field
// table and whose result is one Document).
//
// Error contract (docs/conventions.md, "Exit status and errors"): the library throws
// sphdrp::invalid_input naming the parameter; main() prints "sphdrp <subcommand>: --option: ..."
// on stderr and exits 2 (1 for a computation error, 3 for a blow-up). Results are computed
// before anything is written, and --out files are written to a temporary file in the same
// directory and renamed (api/output.hpp), so a failure never leaves a partial file.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fields_cli.hpp"
#include "progress_cli.hpp"
#include "sphdrp/api/analysis.hpp"
#include "sphdrp/api/document.hpp"
#include "sphdrp/api/output.hpp"
#include "sphdrp/common/fields.hpp"

namespace sphdrp::cli {

/// The command line as typed (shell-quoted where needed), for the metadata block.
[[nodiscard]] const std::string& command_line();
void set_command_line(int argc, char** argv);

struct OutputOptions {
  std::string format = "csv";
  std::string out;  ///< empty: stdout
};

/// Adds --format csv|json|text (default csv) and --out FILE.
void add_output_options(CLI::App& sub, OutputOptions& options);

/// Renders `doc` in the chosen format and writes it (atomically to --out, or to stdout), with
/// SIGINT/SIGTERM held during the write (signals.hpp).
void emit(const api::Document& doc, const OutputOptions& options);

/// Refuses (invalid_input on "out") an --out FILE that is one of the input files given (a
/// --kernel FILE.json, a --config): writing it would destroy the input.
void refuse_input_as_output(const Given& given, const std::string& out);

using api::write_files_atomically;
using api::write_output;

/// Prints each warning as one line "<command>: warning: <line>" on stderr.
void print_warnings(const std::string& command, const std::vector<std::string>& warnings);

/// The help text's shared description of the conventions.
[[nodiscard]] std::string conventions_help();

/// A subcommand `name` of `parent` whose options are `table`'s fields plus --format/--out, and
/// whose result is one Document: run(request, command_line) after FieldTable::apply. A request
/// with members `quiet` and `progress` gets stderr_progress() unless quiet.
template <class Req, class Run>
CLI::App* add_document_command(CLI::App& parent, const std::string& name, const FieldTable<Req>& table, Run run) {
  struct State {
    FieldOptions fields;
    OutputOptions out;
  };
  auto state = std::make_shared<State>();
  CLI::App* sub = parent.add_subcommand(name, table.summary);
  state->fields.add(*sub, table.infos());
  add_output_options(*sub, state->out);
  sub->callback([state, &table, run] {
    Req req{};
    const Given given = state->fields.given();
    table.apply(req, given);
    refuse_input_as_output(given, state->out.out);
    // A long computation's progress on stderr (progress_cli.hpp) unless --quiet; its checks
    // come first, so bad input prints its one line and no progress.
    if constexpr (requires {
                    req.progress = ProgressCallback{};
                    req.quiet;
                  })
      if (!req.quiet) req.progress = stderr_progress();
    const api::Document doc = run(req, command_line());
    print_warnings(table.command, doc.warnings);
    emit(doc, state->out);
  });
  return sub;
}

}  // namespace sphdrp::cli
