// `sphdrp design`: DRP-style kernels optimised with NLopt (the paper's closing step, in the
// spirit of Tam & Webb 1993). Writes a self-describing kernel file (data/kernels/README.md)
// that every --kernel option accepts. Options: api::design_fields(); their conversion into a
// design request: api::design_request().

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>

#include "common.hpp"
#include "progress_cli.hpp"
#include "signals.hpp"
#include "sphdrp/api/design.hpp"
#include "sphdrp/kernels/kernel_file.hpp"

void register_design(CLI::App& app) {
  namespace api = sphdrp::api;
  const auto& table = api::design_fields();
  auto fields = std::make_shared<sphdrp::cli::FieldOptions>();
  CLI::App* sub = app.add_subcommand(table.command, table.summary);
  fields->add(*sub, table.infos());
  sub->callback([fields, &table] {
    api::DesignOptions o;
    table.apply(o, fields->given());
    auto progress = [](const std::string& line) {
      sphdrp::cli::end_progress_line();
      std::fprintf(stderr, "%s\n", line.c_str());
    };
    sphdrp::design::DesignRequest r = api::design_request(
        o, sphdrp::cli::command_line(), o.quiet ? std::function<void(const std::string&)>{} : progress);
    if (!o.quiet) r.ticks = sphdrp::cli::stderr_progress();  // the starts, rate, ETA (progress_cli.hpp)
    sphdrp::cli::refuse_input_as_output(fields->given(), o.out);
    api::check_output_file(o.out);  // a FIFO or device is refused before the optimisation, not replaced
    const sphdrp::design::DesignResult res = sphdrp::design::design_kernel(r);
    sphdrp::cli::print_warnings(table.command, res.warnings);  // also in the file's notes
    {
      const sphdrp::cli::DeferSignals whole_or_nothing;  // the file is replaced whole or not at all
      api::write_output(sphdrp::to_json(res.file), o.out);
    }
    if (!o.out.empty() && !o.quiet)
      std::fprintf(stderr, "%s\n",
                   fmt::format("design: wrote {} (k*dx = {:.4f}, PPW {:.3f}, max |Ghat| dx = {:.4f})", o.out,
                               res.file.achieved.kstar_dx, res.file.achieved.ppw, res.file.achieved.max_symbol_norm)
                       .c_str());
  });
}
