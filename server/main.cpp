// mpseq: one binary, the CLI subcommands and the HTTP service over the same api/ handlers.
#include <exception>
#include <iostream>

#include "server/cli/commands.hpp"
#include "server/malloc_tuning.hpp"

int main(int argc, char** argv) {
  mpseq::server::tune_malloc(argc, argv);  // may re-execute `serve` once (server/malloc_tuning.hpp)
  CLI::App app{"mpseq: sequence robot movement primitives with attribute grammars"};
  app.require_subcommand(1);
  int status = 0;
  mpseq::cli::add_serve(app, status);
  mpseq::cli::add_validate(app, status);
  mpseq::cli::add_sequence(app, status);
  mpseq::cli::add_parse(app, status);
  mpseq::cli::add_sample(app, status);
  mpseq::cli::add_condition(app, status);
  mpseq::cli::add_learn(app, status);
  mpseq::cli::add_induce(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
  return status;
}
