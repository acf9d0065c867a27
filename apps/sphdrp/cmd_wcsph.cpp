// `sphdrp wcsph`: the linear dispersion and damping of weakly-compressible SPH with moving
// particles (issue 12). Options, checks and layout: api::wcsph_fields(), api::wcsph() (wcsph.hpp).

#include "common.hpp"
#include "sphdrp/api/wcsph.hpp"

void register_wcsph(CLI::App& app) {
  namespace api = sphdrp::api;
  sphdrp::cli::add_document_command(
      app, "wcsph", api::wcsph_fields(),
      [](const api::WcsphRequest& req, const std::string& command_line) { return api::wcsph(req, command_line); });
}
