// mpseq learn --demos D [--type promp|dmp] [--n N]: the learn handler over a file.
#include <memory>
#include <string>

#include "api/primitive_handlers.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct LearnArgs {
  std::string demos, type;
  std::string n;
};

int run_learn(const LearnArgs& args) {
  auto body = read_input_file(args.demos);
  if (!body) return emit_error(body.error());
  api::Request request;
  request.body = std::move(body).value();
  // The same overrides the HTTP route takes as query parameters.
  if (!args.type.empty()) request.query["type"] = args.type;
  if (!args.n.empty()) request.query["n"] = args.n;
  return emit(api::handle_learn(request));
}

}  // namespace

void add_learn(CLI::App& app, int& status) {
  auto args = std::make_shared<LearnArgs>();
  auto* cmd = app.add_subcommand("learn", "learn a primitive from demonstrations; print it in library form");
  cmd->add_option("--demos", args->demos, "demonstrations JSON file")->required();
  cmd->add_option("--type", args->type, "promp (default) or dmp");
  cmd->add_option("--n", args->n, "basis functions per dimension (overrides the file's basis.n)");
  cmd->callback([args, &status] { status = run_learn(*args); });
}

}  // namespace mpseq::cli
