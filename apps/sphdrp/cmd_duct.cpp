// `sphdrp duct`: the 2D linearised-Euler SPH duct of Section 5 of the paper (Figure 6,
// Table 1), compared with the exact pulse and with what the dispersion analysis predicts.
// Options: ac::duct_fields() (the same table gives the TOML keys and the summary's inputs);
// the run: api::run_duct(). Writes run.toml (the record of every option as resolved) first,
// then summary.json, probe_<i>.csv, dispersion_measured.csv (two probes) and optional
// .vtu/.pvd snapshots into --out as the run goes (api/duct.hpp; summary.json last).
// A non-empty --out is refused (exit 2, nothing touched) unless --overwrite.
// A blow-up (non-finite field or max |p| > --blowup-factor x A) stops the run: the record so far
// is written with "complete": false in summary.json, one line on stderr, exit status 3.
// SIGINT or SIGTERM stops it at the next step: the record so far is written ("complete": false,
// "stopped_reason": "SIGTERM"), with --checkpoint-every N first checkpoint.bin (also written
// every N steps), one line on stderr, and the process ends by the signal (a shell reports
// 130 / 143). `sphdrp duct --resume DIR [--quiet] [--checkpoint-every N]` continues such a run
// to the files an uninterrupted run writes (api/duct.hpp).

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "common.hpp"
#include "progress_cli.hpp"
#include "signals.hpp"
#include "sphdrp/acoustics/duct_config.hpp"
#include "sphdrp/api/duct.hpp"
#include "sphdrp/api/output.hpp"

namespace {

namespace ac = sphdrp::acoustics;
namespace api = sphdrp::api;

void run(const sphdrp::cli::FieldOptions& fields) {
  const ac::DuctConfig c = ac::resolve_config(fields.given());
  api::check_duct_outputs(c);                       // refused before any other line (--out, or --resume's checkpoint)
  sphdrp::cli::print_warnings("duct", c.warnings);  // a kernel file run off its design (also in summary.json)
  api::DuctProgress progress;
  if (!c.quiet) {
    progress.say = [](const std::string& line) {
      sphdrp::cli::end_progress_line();
      std::fputs((line + "\n").c_str(), stderr);
    };
    progress.ticks = sphdrp::cli::stderr_progress();  // steps, t, rate, ETA (progress_cli.hpp)
  }
  const sphdrp::cli::StopOnSignal signals;
  progress.stop = [] { return sphdrp::cli::StopOnSignal::answer(); };
  // Checks --out first, then writes as it goes (run.toml first: the record of the options).
  const api::DuctRun r = api::run_duct(c, progress, api::DuctFiles::write, sphdrp::cli::command_line());
  if (const int sig = sphdrp::cli::StopOnSignal::received(); sig != 0) {
    sphdrp::cli::end_progress_line();
    const bool resumable = r.interrupted && (c.checkpoint_every || c.resume);
    const std::string what =
        r.interrupted
            ? fmt::format(
                  "stopped by {} after {} of {} steps; incomplete outputs (summary.json \"complete\": false) in "
                  "{}{}",
                  sphdrp::cli::signal_name(sig), r.steps, r.steps_planned, c.out,
                  resumable ? fmt::format("; `sphdrp duct --resume {}` continues it", c.out) : "")
            : fmt::format("{} received after the run ended; its outputs are in {}", sphdrp::cli::signal_name(sig),
                          c.out);
    std::fputs(fmt::format("sphdrp duct: {}\n", what).c_str(), stderr);
    sphdrp::cli::exit_by_signal(sig);
  }
  if (!r.complete) {
    sphdrp::cli::end_progress_line();
    std::fputs(
        fmt::format("sphdrp duct: {}; incomplete outputs (summary.json \"complete\": false, {} of {} steps) in {}\n",
                    r.stopped_reason, r.steps, r.steps_planned, c.out)
            .c_str(),
        stderr);
    std::fflush(stdout);
    std::fflush(stderr);
    std::exit(3);  // documented in apps/sphdrp/README.md and `sphdrp duct --help`
  }
  if (!c.quiet) {
    sphdrp::cli::end_progress_line();
    for (const auto& line : r.report) std::fputs((line + "\n").c_str(), stderr);
  }
}

}  // namespace

void register_duct(CLI::App& app) {
  const auto& table = ac::duct_fields();
  auto fields = std::make_shared<sphdrp::cli::FieldOptions>();
  CLI::App* sub = app.add_subcommand(table.command, table.summary);
  fields->add(*sub, table.infos());
  sub->callback([fields] { run(*fields); });
}
