// mpseq sequence --grammar G --library L --request R: the sequence handler over files. The grammar
// (notation, NLTK or JSON) and library are read into the command's catalog and named in the request,
// which may then leave them out; --include and the trajectory flags become the request's "include"
// and options.trajectory, which the handler reads and checks as it reads a request's own.
#include "server/cli/sequence_command.hpp"

#include <memory>
#include <utility>

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_handler.hpp"
#include "api/sequence_json.hpp"
#include "engine/evaluation/request.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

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

int run_sequence(const SequenceArgs& args) {
  auto files = read_sequence_files(args);
  if (!files) return emit_error(files.error());
  return emit(answer_sequence_files(files->body, files->catalog));
}

}  // namespace

Expected<SequenceFiles> read_sequence_files(const SequenceArgs& args) {
  auto request_text = read_input_file(args.request);
  if (!request_text) return request_text.take_error();
  auto body = api::parse_json_body(*request_text);
  if (!body) return in_file(args.request, body.take_error());
  if (!body->is_object()) return Error::at(args.request, "a sequence request is a JSON object");
  SequenceFiles files{{}, std::move(body).value()};
  // The grammar first, so its problems are the ones reported when both files have some.
  if (!args.grammar.empty()) {
    if (auto added = files.catalog.add_grammar(args.grammar); !added) return added.error();
    files.body["grammar"] = args.grammar;
  }
  if (!args.library.empty()) {
    if (auto added = files.catalog.add_library(args.library); !added) return added.error();
    files.body["library"] = args.library;
  }
  put_answer_flags(args, files.body);
  return files;
}

api::Response answer_sequence_files(const nlohmann::json& body, const api::Catalog& catalog) {
  return api::answer_sequence_body(body, api::Context{&catalog}, "");
}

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
