// Placeholder until the parse subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_parse(CLI::App& app, int& status) {
  app.add_subcommand("parse", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'parse' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
