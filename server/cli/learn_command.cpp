// Placeholder until the learn subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_learn(CLI::App& app, int& status) {
  app.add_subcommand("learn", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'learn' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
