// mpseq sample --grammar G [--n N] [--seed S] [--max-depth D]: sentences of the grammar (no library:
// the PCFG with its user-defined attribute conditions, docs/attributes.md).
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/grammar_handlers.hpp"
#include "api/grammar_json.hpp"
#include "api/problem.hpp"
#include "engine/derivation/limits.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct SampleArgs {
  std::string grammar;
  std::uint64_t n = 1;
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> max_depth;
};

int run_sample(const SampleArgs& args) {
  auto document = read_input_file(args.grammar);
  if (!document) return emit_error(document.error());
  auto grammar = api::load_grammar(*document);
  if (!grammar) return emit(api::problem(grammar.error()));
  nlohmann::json body = {{"n", args.n}, {"seed", args.seed}};
  if (args.max_depth) body["max_depth"] = *args.max_depth;
  api::Request request;
  request.body = body.dump();
  return emit(api::handle_sample(**grammar, request));
}

}  // namespace

void add_sample(CLI::App& app, int& status) {
  auto args = std::make_shared<SampleArgs>();
  auto* cmd =
      app.add_subcommand("sample", "print sentences of the grammar (its attribute conditions respected) with trees and probabilities");
  cmd->add_option("--grammar", args->grammar, "grammar file (text notation, NLTK or JSON)")->required();
  cmd->add_option("--n", args->n,
                  "number of sentences (1 to " + std::to_string(derivation::limits::kMaxSamples) + ")")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed; the same seed gives the same sentences everywhere")
      ->capture_default_str();
  cmd->add_option("--max-depth", args->max_depth, "depth bound of a derivation (default 64)");
  cmd->callback([args, &status] { status = run_sample(*args); });
}

}  // namespace mpseq::cli
