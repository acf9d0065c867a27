// `sphdrp resolve`: the physical question in, the answer out: points per wavelength, dx and dt
// for a kernel and h, a frequency, a distance and a phase error, with a time-step rule.
// Options, checks and layout: api::resolve_fields(), api::resolve() (resolve.hpp).

#include "common.hpp"
#include "sphdrp/api/resolve.hpp"

void register_resolve(CLI::App& app) {
  namespace api = sphdrp::api;
  sphdrp::cli::add_document_command(
      app, "resolve", api::resolve_fields(),
      [](const api::ResolveRequest& req, const std::string& command_line) { return api::resolve(req, command_line); });
}
