// mpseq sequence --grammar G --library L --request R: the sequence handler over files. The grammar
// (notation or JSON) and library are put into the request, which may then leave them out.
#include <memory>
#include <string>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_handler.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct SequenceArgs {
  std::string grammar, library, request;
};

// Problems of a file, located in it ("tictactoe.grammar:3:5").
Error in_file(const std::string& path, Error error) {
  for (auto& p : error.problems)
    p.where = path + (p.where.empty() ? "" : (p.where[0] == '/' ? "#" : ":") + p.where);
  error.message = path + ": " + error.message;
  return error;
}

int run_sequence(const SequenceArgs& args) {
  auto request_text = read_input_file(args.request);
  if (!request_text) return emit_error(request_text.error());
  auto body = api::parse_json_body(*request_text);
  if (!body) return emit_error(in_file(args.request, body.take_error()));
  if (!body->is_object()) return emit_error(Error::at(args.request, "a sequence request is a JSON object"));

  if (!args.grammar.empty()) {
    auto text = read_input_file(args.grammar);
    if (!text) return emit_error(text.error());
    // Checked here so its problems point into the grammar file rather than into the request.
    if (auto grammar = api::load_grammar(*text); !grammar)
      return emit_error(in_file(args.grammar, grammar.take_error()));
    if (api::detect_grammar_format(*text) == api::GrammarFormat::json) {
      auto json = api::parse_json_body(*text);
      if (!json) return emit_error(in_file(args.grammar, json.take_error()));
      (*body)["grammar"] = std::move(json).value();
    } else {
      (*body)["grammar"] = std::move(text).value();
    }
  }
  if (!args.library.empty()) {
    auto text = read_input_file(args.library);
    if (!text) return emit_error(text.error());
    auto json = api::parse_json_body(*text);
    if (!json) return emit_error(in_file(args.library, json.take_error()));
    (*body)["library"] = std::move(json).value();
  }
  api::Request request;
  request.body = body->dump();
  return emit(api::handle_sequence(request, api::Context{}));
}

}  // namespace

void add_sequence(CLI::App& app, int& status) {
  auto args = std::make_shared<SequenceArgs>();
  auto* cmd = app.add_subcommand(
      "sequence", "sequence primitives for a task with an attribute grammar; print the result");
  cmd->add_option("--grammar", args->grammar, "grammar file (the text notation or JSON); else the request's");
  cmd->add_option("--library", args->library, "primitive library JSON file; else the request's");
  cmd->add_option("--request", args->request, "sequence request JSON file (docs/api.md § POST /v1/sequences)")
      ->required();
  cmd->callback([args, &status] { status = run_sequence(*args); });
}

}  // namespace mpseq::cli
