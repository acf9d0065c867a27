// `sphdrp rank`: every kernel on a lattice, ranked per criterion by its largest k*dx over
// q = h/dx, with the best q, its PPW and neighbours, and the robustness band of q. Options,
// checks and the Document's layout: api::rank_fields(), api::rank() (rank.hpp).

#include "common.hpp"
#include "sphdrp/api/rank.hpp"

void register_rank(CLI::App& app) {
  namespace api = sphdrp::api;
  sphdrp::cli::add_document_command(
      app, "rank", api::rank_fields(),
      [](const api::RankRequest& req, const std::string& command_line) { return api::rank(req, command_line); });
}
