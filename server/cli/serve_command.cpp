// Placeholder until the serve subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_serve(CLI::App& app, int& status) {
  app.add_subcommand("serve", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'serve' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
