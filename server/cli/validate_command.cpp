// mpseq validate --grammar G [--library L]: every problem of a grammar (and, with a library, every
// terminal whose primitive it lacks); exit 0 and the canonical forms when there are none.
#include <memory>
#include <string>

#include "api/grammar_handlers.hpp"
#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "api/problem.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct ValidateArgs {
  std::string grammar, library;
};

int run_validate(const ValidateArgs& args) {
  auto document = read_input_file(args.grammar);
  if (!document) return emit_error(document.error());
  std::shared_ptr<const primitives::Library> library;
  if (!args.library.empty()) {
    auto text = read_input_file(args.library);
    if (!text) return emit_error(text.error());
    auto json = api::parse_json_body(*text);
    if (!json) return emit(api::problem(json.error()));
    auto loaded = api::library_from_json(*json);
    if (!loaded) return emit(api::problem(loaded.error()));
    library = *loaded;
  }
  return emit(api::handle_validate(*document, library.get()));
}

}  // namespace

void add_validate(CLI::App& app, int& status) {
  auto args = std::make_shared<ValidateArgs>();
  auto* cmd =
      app.add_subcommand("validate", "check a grammar (text notation, NLTK or JSON) and list every problem");
  cmd->add_option("--grammar", args->grammar, "grammar file")->required();
  cmd->add_option("--library", args->library,
                  "library JSON file: also check every terminal has its primitive");
  cmd->callback([args, &status] { status = run_validate(*args); });
}

}  // namespace mpseq::cli
