// mpseq parse --grammar G --sequence "a b c": inside probability and most probable tree.
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/grammar_handlers.hpp"
#include "api/grammar_json.hpp"
#include "api/problem.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct ParseArgs {
  std::string grammar, sequence;
};

int run_parse(const ParseArgs& args) {
  auto document = read_input_file(args.grammar);
  if (!document) return emit_error(document.error());
  auto grammar = api::load_grammar(*document);
  if (!grammar) return emit(api::problem(grammar.error()));
  nlohmann::json sequence = nlohmann::json::array();
  std::istringstream words(args.sequence);
  for (std::string w; words >> w;) sequence.push_back(w);
  api::Request request;
  request.body =
      nlohmann::json{{"sequence", sequence}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return emit(api::handle_parse(**grammar, request));
}

}  // namespace

void add_parse(CLI::App& app, int& status) {
  auto args = std::make_shared<ParseArgs>();
  auto* cmd =
      app.add_subcommand("parse", "parse a sequence of terminals: its probability and most probable tree");
  cmd->add_option("--grammar", args->grammar, "grammar file (text notation, NLTK or JSON)")->required();
  cmd->add_option("--sequence", args->sequence, "terminals separated by spaces, e.g. \"pick_far close\"")
      ->required();
  cmd->callback([args, &status] { status = run_parse(*args); });
}

}  // namespace mpseq::cli
