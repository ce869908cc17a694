// mpseq condition --library L --primitive P --request R: the condition handler over files.
#include <memory>
#include <string>

#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "api/primitive_handlers.hpp"
#include "api/problem.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/commands.hpp"

namespace mpseq::cli {

namespace {

struct ConditionArgs {
  std::string library, primitive, request;
};

int run_condition(const ConditionArgs& args) {
  auto library_text = read_input_file(args.library);
  if (!library_text) return emit_error(library_text.error());
  auto library_json = api::parse_json_body(*library_text);
  if (!library_json) return emit(api::problem(library_json.error()));
  auto library = api::library_from_json(*library_json);
  if (!library) return emit(api::problem(library.error()));
  auto body = read_input_file(args.request);
  if (!body) return emit_error(body.error());
  api::Request request;
  request.body = std::move(body).value();
  request.params["name"] = args.primitive;
  return emit(api::handle_condition(**library, request));
}

}  // namespace

void add_condition(CLI::App& app, int& status) {
  auto args = std::make_shared<ConditionArgs>();
  auto* cmd =
      app.add_subcommand("condition", "condition a primitive of a library on points; print the result");
  cmd->add_option("--library", args->library, "library JSON file")->required();
  cmd->add_option("--primitive", args->primitive, "name of the primitive in the library")->required();
  cmd->add_option("--request", args->request, "condition request JSON file {\"points\": [..]}")->required();
  cmd->callback([args, &status] { status = run_condition(*args); });
}

}  // namespace mpseq::cli
