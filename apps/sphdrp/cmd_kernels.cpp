// `sphdrp kernels [list]` and `sphdrp kernels eval`: the built-in kernels (constants and
// their sources in docs/references.md). Options of eval: api::kernel_eval_fields().
// `sphdrp kernels conventions|convert|export`: other SPH codes' conventions, a smoothing length
// in each, and a kernel as code for them (api/kernel_export.hpp; options: its field tables).

#include <memory>

#include "common.hpp"
#include "signals.hpp"
#include "sphdrp/api/kernel_export.hpp"

namespace {

struct KernelsOptions {
  sphdrp::cli::OutputOptions list_out;
  sphdrp::cli::OutputOptions kernels_out;
};

void run_list(const sphdrp::cli::OutputOptions& o) {
  sphdrp::cli::emit(sphdrp::api::kernels_document(sphdrp::api::list_kernels(), sphdrp::cli::command_line()), o);
}

}  // namespace

void register_kernels(CLI::App& app) {
  auto opt = std::make_shared<KernelsOptions>();
  CLI::App* kernels = app.add_subcommand(
      "kernels",
      "list the built-in kernels (name, support factor kappa, normalisation sigma_d per dimension, source); "
      "'kernels eval' samples one");
  kernels->require_subcommand(0, 1);
  sphdrp::cli::add_output_options(*kernels, opt->kernels_out);

  CLI::App* list = kernels->add_subcommand("list", "list the built-in kernels (the default)");
  sphdrp::cli::add_output_options(*list, opt->list_out);
  list->callback([opt] { run_list(opt->list_out); });

  namespace api = sphdrp::api;
  sphdrp::cli::add_document_command(*kernels, "eval", api::kernel_eval_fields(),
                                    [](const api::KernelEvalRequest& req, const std::string& command_line) {
                                      return api::kernel_eval_document(req, api::kernel_eval(req), command_line);
                                    });

  sphdrp::cli::add_document_command(*kernels, "conventions", api::kernel_conventions_fields(),
                                    [](const api::KernelConventionsRequest&, const std::string& command_line) {
                                      return api::kernel_conventions_document(command_line);
                                    });
  sphdrp::cli::add_document_command(*kernels, "convert", api::kernel_convert_fields(),
                                    [](const api::KernelConvertRequest& req, const std::string& command_line) {
                                      return api::kernel_convert_document(api::kernel_convert(req), command_line);
                                    });
  {
    const auto& table = api::kernel_export_fields();
    auto fields = std::make_shared<sphdrp::cli::FieldOptions>();
    CLI::App* sub = kernels->add_subcommand("export", table.summary);
    fields->add(*sub, table.infos());
    sub->callback([fields, &table] {
      api::KernelExportRequest req;
      const sphdrp::Given given = fields->given();
      table.apply(req, given);
      sphdrp::cli::refuse_input_as_output(given, req.out);
      const api::KernelExport e = api::kernel_export(req, sphdrp::cli::command_line());
      const sphdrp::cli::DeferSignals whole_or_nothing;  // the file is replaced whole or not at all
      api::write_output(e.text, req.out);
    });
  }

  kernels->callback([opt, kernels] {
    if (kernels->get_subcommands().empty()) run_list(opt->kernels_out);
  });
}
