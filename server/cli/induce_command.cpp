// mpseq induce --sequences FILE [--library FILE] [--seed N] [--name NAME] [--format json|text]: learn
// a grammar from demonstrated sequences with the handler POST /v1/grammars/induce calls.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/induction_handler.hpp"
#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "api/problem.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"
#include "server/limits.hpp"

namespace mpseq::cli {

namespace {

struct InduceArgs {
  std::string sequences, library, name, format = "json", search;
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> max_proposals;
  double time_limit = server::limits::kInduceTimeLimitSeconds;
};

int run_induce(const InduceArgs& args) {
  auto document = read_input_file(args.sequences);
  if (!document) return emit_error(document.error());
  auto corpus = api::read_sequences_document(*document);
  if (!corpus) {
    auto error = corpus.take_error();
    error.message = args.sequences + ": " + error.message;
    return emit(api::problem(error));
  }
  api::InductionRequest request;
  request.corpus = std::move(*corpus);
  request.options.seed = args.seed;
  if (!args.name.empty()) request.options.name = args.name;
  if (args.max_proposals) request.options.max_proposals = *args.max_proposals;
  if (!args.search.empty()) {
    if (args.search == "beam")
      request.options.search = induction::SearchKind::beam;
    else if (args.search == "mcmc")
      request.options.search = induction::SearchKind::mcmc;
    else if (args.search == "beam_then_mcmc")
      request.options.search = induction::SearchKind::beam_then_mcmc;
    else
      return emit_error(Error::at("--search", "must be beam, mcmc or beam_then_mcmc"));
  }
  if (!args.library.empty()) {
    auto text = read_input_file(args.library);
    if (!text) return emit_error(text.error());
    auto json = api::parse_json_body(*text);
    if (!json) return emit(api::problem(json.error()));
    auto library = api::library_from_json(*json);
    if (!library) return emit(api::problem(library.error()));
    request.library = std::move(*library);
  }
  if (!(args.time_limit > 0.0 && args.time_limit <= server::limits::kMaxInduceTimeLimitSeconds))
    return emit_error(Error::at(
        "--time-limit", "must be between 0 and " +
                            std::to_string(static_cast<long>(server::limits::kMaxInduceTimeLimitSeconds)) +
                            " seconds"));
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(args.time_limit));
  const auto response = api::handle_induce(request, api::Context{}, nullptr, deadline, "");
  if (args.format != "text" || response.status >= 300) return emit(response);
  std::cout << nlohmann::json::parse(response.body)["text"].get<std::string>();
  return 0;
}

}  // namespace

void add_induce(CLI::App& app, int& status) {
  auto args = std::make_shared<InduceArgs>();
  auto* cmd = app.add_subcommand("induce", "learn a grammar from demonstrated sequences (docs/induction.md)");
  cmd->add_option(
         "--sequences", args->sequences,
         "demonstrations: one per line, terminals separated by spaces (# comments, @terminal lines), "
         "or JSON {\"sequences\": [[...], ...]}")
      ->required();
  cmd->add_option("--library", args->library,
                  "primitive library JSON: only grammars whose neighbouring primitives connect are learned");
  cmd->add_option("--seed", args->seed, "seed of the search; the same seed gives the same grammar everywhere")
      ->capture_default_str();
  cmd->add_option("--name", args->name, "the learned grammar's name (default induced)");
  cmd->add_option("--search", args->search, "beam, mcmc or beam_then_mcmc (default)");
  cmd->add_option("--max-proposals", args->max_proposals, "grammars scored at most (default 20000)");
  cmd->add_option("--time-limit", args->time_limit,
                  "seconds after which the search stops and prints its best grammar so far")
      ->capture_default_str();
  cmd->add_option("--format", args->format, "json (grammar and report) or text (the grammar's notation)")
      ->check(CLI::IsMember({"json", "text"}))
      ->capture_default_str();
  cmd->callback([args, &status] { status = run_induce(*args); });
}

}  // namespace mpseq::cli
