// Placeholder until the condition subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_condition(CLI::App& app, int& status) {
  app.add_subcommand("condition", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'condition' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
