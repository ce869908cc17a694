// mpseq sequence --grammar G --library L --request R: the sequence handler over files. The grammar
// (notation or JSON) and library are put into the request, which may then leave them out; so are
// --include and the trajectory flags (the request's "include" and options.trajectory), which the
// handler reads and checks as it reads a request's own.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_handler.hpp"
#include "engine/evaluation/request.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct SequenceArgs {
  std::string grammar, library, request;
  std::vector<std::string> include;
  std::optional<int> samples;
  std::vector<double> phases;
  std::optional<double> duration, rate;
  bool mean_only = false;
};

// The flags as the request's members, over what the request file says.
void put_answer_flags(const SequenceArgs& args, nlohmann::json& body) {
  if (!args.include.empty()) body["include"] = args.include;
  nlohmann::json trajectory = nlohmann::json::object();
  if (args.samples) trajectory["samples"] = *args.samples;
  if (!args.phases.empty()) trajectory["phases"] = args.phases;
  if (args.duration) trajectory["duration"] = *args.duration;
  if (args.rate) trajectory["rate"] = *args.rate;
  if (trajectory.empty() && !args.mean_only) return;
  if (!body.contains("options") || !body["options"].is_object()) body["options"] = nlohmann::json::object();
  nlohmann::json& options = body["options"];
  if (trajectory.empty()) {  // --mean-only alone: the request's phases, or the default count
    if (options.contains("trajectory") && options["trajectory"].is_object()) {
      trajectory = options["trajectory"];
    } else {
      trajectory["samples"] = options.contains("trajectory_samples")
                                  ? options["trajectory_samples"]
                                  : nlohmann::json(evaluation::Options{}.trajectory_samples);
      options.erase("trajectory_samples");
    }
  }
  if (args.mean_only) trajectory["std"] = false;
  options["trajectory"] = std::move(trajectory);
}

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
  put_answer_flags(args, *body);
  const api::Context context;
  auto resolved = api::sequence_request_from_json(*body, context);
  if (!resolved) return emit(api::problem(resolved.error(), ""));
  return emit(*api::answer_sequence(*resolved, context, ""));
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
  cmd->add_option(
         "--include", args->include,
         "the answer's parts: terminals, steps, trajectory, weights, covariance, tree (default: all but "
         "weights and covariance)")
      ->delimiter(',');
  cmd->add_option("--trajectory-samples", args->samples, "each step's trajectory at N evenly spaced phases");
  cmd->add_option("--trajectory-phases", args->phases, "... at these phases in [0, 1] (comma-separated)")
      ->delimiter(',');
  cmd->add_option("--duration", args->duration,
                  "... at a controller's ticks: the movement's seconds (with --rate)");
  cmd->add_option("--rate", args->rate, "... and the controller's rate in Hz (with --duration)");
  cmd->add_flag("--mean-only", args->mean_only, "trajectories without their standard deviation");
  cmd->callback([args, &status] { status = run_sequence(*args); });
}

}  // namespace mpseq::cli
