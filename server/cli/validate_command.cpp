// Placeholder until the validate subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_validate(CLI::App& app, int& status) {
  app.add_subcommand("validate", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'validate' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
