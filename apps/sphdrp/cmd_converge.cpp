// `sphdrp converge`: the duct at successive dx at fixed q and C = c0 dt / dx, the measured error
// beside the dispersion analysis's predicted one, the observed order and (two or more q) the dx
// where their ordering reverses. Options and the study: api::converge_fields(), api::converge()
// (converge.hpp). Every level is checked (ranges, memory, stability) before the first run.
// SIGINT or SIGTERM stops the run going on at its next step: the rows of the runs finished so
// far are written (stdout or --out; "complete": false, "interrupted": true), one line on
// stderr, and the process ends by the signal (a shell reports 130 / 143), as `sphdrp duct`.
// A blow-up ends the study the same way with exit status 3.

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "common.hpp"
#include "progress_cli.hpp"
#include "signals.hpp"
#include "sphdrp/api/converge.hpp"
#include "sphdrp/api/output.hpp"

void register_converge(CLI::App& app) {
  namespace api = sphdrp::api;
  struct State {
    sphdrp::cli::FieldOptions fields;
    sphdrp::cli::OutputOptions out;
  };
  auto state = std::make_shared<State>();
  const auto& table = api::converge_fields();
  CLI::App* sub = app.add_subcommand(table.command, table.summary);
  state->fields.add(*sub, table.infos());
  sphdrp::cli::add_output_options(*sub, state->out);
  sub->callback([state] {
    api::ConvergeRequest req;
    const sphdrp::Given given = state->fields.given();
    api::converge_fields().apply(req, given);
    sphdrp::cli::refuse_input_as_output(given, state->out.out);
    if (!state->out.out.empty()) api::check_output_file(state->out.out);  // before minutes of runs
    (void)api::parse_format(state->out.format);
    if (!req.quiet) req.progress = sphdrp::cli::stderr_progress();
    const sphdrp::cli::StopOnSignal signals;
    req.stop = [] { return sphdrp::cli::StopOnSignal::answer(); };
    const api::Document doc = api::converge(req, sphdrp::cli::command_line());
    sphdrp::cli::print_warnings(api::converge_fields().command, doc.warnings);
    sphdrp::cli::emit(doc, state->out);
    const bool complete = doc.fields.at("complete").get<bool>();
    const auto done = doc.fields.at("runs_completed").get<long long>();
    const auto planned = doc.fields.at("runs_planned").get<long long>();
    if (const int sig = sphdrp::cli::StopOnSignal::received(); sig != 0) {
      sphdrp::cli::end_progress_line();
      std::fputs(complete ? fmt::format("sphdrp converge: {} received after the last run; all {} rows written\n",
                                        sphdrp::cli::signal_name(sig), done)
                                .c_str()
                          : fmt::format("sphdrp converge: stopped by {}: {} of {} runs finished, their rows written "
                                        "(\"complete\": false, \"interrupted\": true)\n",
                                        sphdrp::cli::signal_name(sig), done, planned)
                                .c_str(),
                 stderr);
      sphdrp::cli::exit_by_signal(sig);
    }
    if (!complete) {
      sphdrp::cli::end_progress_line();
      std::fputs(fmt::format("sphdrp converge: {}; {} of {} runs finished, their rows written (\"complete\": false)\n",
                             doc.fields.at("stopped_reason").get<std::string>(), done, planned)
                     .c_str(),
                 stderr);
      std::fflush(stdout);
      std::fflush(stderr);
      std::exit(3);
    }
  });
}
