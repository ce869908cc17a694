#pragma once
// The CLI is a thin transport: each subcommand reads its files once, hands what it read to the same
// api handler the HTTP route calls (`sequence` through a catalog of its files, as the server resolves
// stored resources), and prints the response. One file per subcommand.
#include <CLI/CLI.hpp>

namespace mpseq::cli {

// Each adds its subcommand to `app`; when run, the subcommand stores its exit status in `status`.
void add_validate(CLI::App& app, int& status);
void add_sample(CLI::App& app, int& status);
void add_parse(CLI::App& app, int& status);
void add_condition(CLI::App& app, int& status);
void add_learn(CLI::App& app, int& status);
void add_induce(CLI::App& app, int& status);
void add_sequence(CLI::App& app, int& status);
void add_serve(CLI::App& app, int& status);

}  // namespace mpseq::cli
