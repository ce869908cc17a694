// Placeholder until the sequence subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_sequence(CLI::App& app, int& status) {
  app.add_subcommand("sequence", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'sequence' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
