// Placeholder until the sample subcommand lands; it says so and fails.
#include <iostream>

#include "server/cli/commands.hpp"

namespace mpseq::cli {

void add_sample(CLI::App& app, int& status) {
  app.add_subcommand("sample", "(not built yet)")->callback([&status] {
    std::cerr << "error: 'sample' is not implemented yet\n";
    status = 1;
  });
}

}  // namespace mpseq::cli
