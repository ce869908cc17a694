// `mpseq serve`: the HTTP service (server/serve.cpp) with its options (server/config.cpp).
#include <memory>

#include "server/cli/commands.hpp"
#include "server/config.hpp"
#include "server/serve.hpp"

namespace mpseq::cli {

void add_serve(CLI::App& app, int& status) {
  auto config = std::make_shared<server::ServerConfig>();
  auto* command =
      app.add_subcommand("serve", "the HTTP service (docs/api.md), with the SQLite store in --data-dir");
  server::add_serve_options(*command, *config);
  command->callback([config, &status] { status = server::serve(*config); });
}

}  // namespace mpseq::cli
