// `sphdrp paper --out DIR`: the paper's Figures 2-4 and its stated numbers beside ours
// (sphdrp::api::paper); all files are written into DIR atomically. Options: api::paper_fields().
// A non-empty DIR is refused before anything is computed unless --overwrite (api/output.hpp).
// SIGINT/SIGTERM while computing end the process at once (nothing is written yet); during the
// writes they are held until the files are all in place (signals.hpp: DeferSignals).

#include <fmt/format.h>

#include <memory>

#include "common.hpp"
#include "signals.hpp"
#include "sphdrp/api/paper.hpp"

void register_paper(CLI::App& app) {
  namespace api = sphdrp::api;
  const auto& table = api::paper_fields();
  auto fields = std::make_shared<sphdrp::cli::FieldOptions>();
  CLI::App* sub = app.add_subcommand(table.command, table.summary);
  fields->add(*sub, table.infos());
  sub->callback([fields, &table] {
    api::PaperRequest req;
    table.apply(req, fields->given());
    api::check_output_directory(req.out, req.overwrite);  // before the computation: nothing touched
    const api::PaperOutput result = api::paper(req, sphdrp::cli::command_line());
    {
      const sphdrp::cli::DeferSignals whole_or_nothing;
      api::write_files_atomically(req.out, result.files, req.overwrite);
    }
    std::string list;
    for (const auto& f : result.files) list += (list.empty() ? "" : ", ") + f.first;
    fmt::print("sphdrp paper: wrote {} files to {}: {}\n", result.files.size(), req.out, list);
  });
}
