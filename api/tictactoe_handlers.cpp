#include "api/tictactoe_handlers.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/json_writer.hpp"
#include "api/library_json.hpp"
#include "api/problem.hpp"
#include "api/sequence_handler.hpp"
#include "api/sequence_json.hpp"
#include "engine/tasks/tictactoe/game.hpp"
#include "engine/tasks/tictactoe/layout.hpp"

namespace mpseq::api {

namespace tictactoe_example {  // generated from examples/tictactoe by embed.cmake
std::string_view grammar_text();
std::string_view library_json();
}  // namespace tictactoe_example

namespace {

using nlohmann::json;
namespace ttt = tasks::tictactoe;

constexpr const char* kExampleName = "tictactoe";

json point_json(const ttt::Location& l) {
  return {{"x", l.x}, {"y", l.y}, {"z", l.z}};
}

json layout_json(const ttt::Layout& layout) {
  json fields = json::array();
  for (int f = 0; f < 9; ++f)
    fields.push_back({{"label", layout.fields[f].label},
                      {"point", point_json(layout.fields[f].at)},
                      {"row", ttt::field_row(f)},
                      {"column", ttt::field_column(f)}});
  json stones = json::array();
  for (const auto& s : layout.stones)
    stones.push_back({{"label", s.label},
                      {"point", point_json(s.at)},
                      {"part", s.part == ttt::PilePart::near ? "near" : "far"}});
  json home = point_json(layout.home.at);
  home["gripper"] = layout.home.gripper;
  return {{"dims", {"x", "y", "z", "gripper"}},
          {"fields", std::move(fields)},
          {"stones", std::move(stones)},
          {"home", std::move(home)},
          {"travel_height", layout.travel_height},
          {"regions",
           {{"pick_near", {{"stones", {"0", "1"}}}},
            {"pick_far", {{"stones", {"2", "3", "4"}}}},
            {"place_left", {{"columns", ttt::kLeftColumns}}},
            {"place_right", {{"columns", ttt::kRightColumns}}}}}};
}

// The sentence of an error without its location prefix (the location is in errors[].pointer).
std::string reason(const Error& e) {
  return e.problems.empty() ? e.message : e.problems.front().message;
}

Response invalid(const std::string& detail, const std::string& pointer, const std::string& request_id) {
  return problem(422, "Unprocessable Content", detail, {Problem{pointer, detail}}, request_id);
}

// The move body: board (required), seed (default 0), stones (default: the labels not yet used,
// assuming the robot took its stones in label order), options (passed on to the evaluation),
// include (what the sequence's answer holds, as in a sequence request).
struct MoveRequest {
  ttt::Board board;
  std::uint64_t seed = 0;
  std::vector<std::string> stones;
  json options;
  AnswerParts parts = AnswerParts::defaults();
};

Expected<MoveRequest> read_move(const json& body, const ttt::Layout& layout) {
  if (!body.is_object()) return Error::at("", "the body must be a JSON object {\"board\": \"X.O......\"}");
  for (const auto& [key, value] : body.items())
    if (key != "board" && key != "seed" && key != "stones" && key != "options" && key != "include")
      return Error::at(pointer_append("", key),
                       "unknown member; expected board, seed, stones, options or include");
  if (!body.contains("board") || !body["board"].is_string())
    return Error::at("/board", "required: the board as 9 characters 'X', 'O' or '.', row-major");
  auto board = ttt::Board::parse(body["board"].get<std::string>());
  if (!board) return board.error();
  MoveRequest move{*board, 0, {}, json::object()};
  if (body.contains("seed")) {
    const json& s = body["seed"];
    if (!s.is_number_unsigned()) return Error::at("/seed", "must be an integer from 0 to 2^64 - 1");
    move.seed = s.get<std::uint64_t>();
  }
  const int used = board->count(ttt::Cell::robot);
  if (body.contains("stones")) {
    const json& list = body["stones"];
    if (!list.is_array()) return Error::at("/stones", "must be an array of the labels of the stones left");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = pointer_append("/stones", i);
      if (!list[i].is_string() || !layout.stone(list[i].get<std::string>()))
        return Error::at(
            where, "not a stone of the layout (labels \"0\" to \"" + layout.stones.back().label + "\")");
      if (!seen.insert(list[i].get<std::string>()).second) return Error::at(where, "listed twice");
      move.stones.push_back(list[i].get<std::string>());
    }
    if (static_cast<int>(move.stones.size()) + used > static_cast<int>(layout.stones.size()))
      return Error::at("/stones", "more stones left than the robot has not yet placed (" +
                                      std::to_string(layout.stones.size() - used) + ")");
  } else {
    for (std::size_t i =
             static_cast<std::size_t>(std::min<int>(used, static_cast<int>(layout.stones.size())));
         i < layout.stones.size(); ++i)
      move.stones.push_back(layout.stones[i].label);
  }
  if (body.contains("options")) {
    if (!body["options"].is_object())
      return Error::at("/options", "must be an object (sequence request options)");
    move.options = body["options"];
  }
  if (body.contains("include")) {
    auto parts = answer_parts_from_json(body["include"], "/include");
    if (!parts) return parts.error();
    move.parts = *parts;
  }
  return move;
}

struct Resources {
  std::shared_ptr<const grammar::Grammar> grammar;
  std::shared_ptr<const primitives::Library> library;
};

// The grammar and library: by name from the catalog, else the example compiled in (loaded once).
// A catalog that cannot say now whether it holds them is not answered with the compiled-in example.
Expected<Resources> resources(const Context& ctx) {
  if (ctx.catalog) {
    auto g = ctx.catalog->grammar(kExampleName);
    if (!g) return g.take_error();
    auto l = ctx.catalog->library(kExampleName);
    if (!l) return l.take_error();
    if (*g && *l) return Resources{std::move(*g), std::move(*l)};
  }
  static const Expected<Resources> compiled_in = []() -> Expected<Resources> {
    const Error broken{ErrorCode::internal, "the compiled-in tic-tac-toe example does not load", {}};
    auto g = load_grammar(tictactoe_example::grammar_text());
    const json library = json::parse(tictactoe_example::library_json(), nullptr, false);
    if (!g || library.is_discarded()) return broken;
    auto l = library_from_json(library);
    if (!l) return broken;
    return Resources{std::move(g).value(), std::move(l).value()};
  }();
  return compiled_in;
}

// A point of the layout as point_from_json reads the same members ({"x", "y", "z"} and, for home,
// "gripper") against the library's dimensions: the given ones in the library's order, a problem
// at each name the library lacks (in name order, as a JSON object lists them).
void layout_point(std::vector<std::pair<std::string_view, double>> members,
                  const std::vector<std::string>& dims, const std::string& where, primitives::Point& out,
                  std::vector<Problem>& problems) {
  std::sort(members.begin(), members.end());
  std::vector<std::pair<int, double>> given;
  bool unknown = false;
  for (const auto& [name, value] : members) {
    const auto at = std::find(dims.rbegin(), dims.rend(), name);  // the last of a repeated name
    if (at == dims.rend()) {
      problems.push_back(
          {pointer_append(where, std::string(name)), "unknown dimension \"" + std::string(name) + "\""});
      unknown = true;
      continue;
    }
    given.emplace_back(static_cast<int>(dims.rend() - at) - 1, value);
  }
  if (unknown) return;
  out = primitives::point_from(std::move(given));
}

std::vector<std::pair<std::string_view, double>> members(const ttt::Location& l) {
  return {{"x", l.x}, {"y", l.y}, {"z", l.z}};
}

// The sequence request of a move, as POST /v1/sequences would read it from {"grammar": "tictactoe",
// "library": "tictactoe", "transition": home, "targets": {"field": [field], "stone": [stone]},
// "mode": "sample", "n": 1, "seed": seed, "options": options, "include": include} (targets in that order, a
// JSON object's), built without that JSON. tests/api/tictactoe_handlers_test.cpp holds the two equal.
Expected<SequenceRequest> move_sequence(Resources resources, const ttt::Layout& layout,
                                        const ttt::Stone& stone, const ttt::LabelledLocation& field,
                                        const MoveRequest& m) {
  SequenceRequest resolved;
  resolved.grammar = std::move(resources.grammar);
  resolved.library = std::move(resources.library);
  resolved.library_recurs = true;  // stored, or the compiled-in example: both live as long as the server
  const auto& dims = resolved.library->dims;
  std::vector<Problem> problems;
  evaluation::Request& r = resolved.request;
  auto home = members(layout.home.at);
  home.emplace_back("gripper", layout.home.gripper);
  layout_point(std::move(home), dims, "/transition", r.transition, problems);
  evaluation::Target field_target{{}, field.label}, stone_target{{}, stone.label};
  layout_point(members(field.at), dims, "/targets/field/0/point", field_target.point, problems);
  layout_point(members(stone.at), dims, "/targets/stone/0/point", stone_target.point, problems);
  r.targets.push_back({"field", {std::move(field_target)}});
  r.targets.push_back({"stone", {std::move(stone_target)}});
  r.mode = evaluation::Mode::sample;
  r.n = 1;
  r.seed = m.seed;
  if (!problems.empty()) return Error::invalid("the sequence request is invalid", std::move(problems));
  if (!m.options.empty())
    if (auto read = read_sequence_options(m.options, resolved); !read) return read.error();
  resolved.parts = m.parts;
  return checked_sequence_request(std::move(resolved));
}

}  // namespace

// The move's answer: its members in name order, as a json object has them, the sequence written in
// its place by the sequence handler (no copy of its text).
std::optional<Response> answer_tictactoe_move(const TicTacToeMove& move, const Context& ctx,
                                              const std::string& request_id,
                                              const std::optional<TrialLimits>& trial) {
  JsonWriter out(512);
  out.begin_object();
  out.key("board");
  out.value(move.board);
  out.key("field");
  out.value(move.field);
  out.key("outcome");
  out.value(move.outcome);
  out.key("sequence");
  auto sequence = answer_sequence(move.sequence, ctx, request_id, {&out, trial});
  if (!sequence) return std::nullopt;
  if (sequence->status != 200) return sequence;
  out.key("stone");
  out.value(move.stone);
  out.key("stones");
  out.begin_array();
  for (const auto& s : move.stones_left) out.value(s);
  out.end_array();
  out.end_object();
  auto response = json_response(200, out.take());
  response.outcome = std::move(sequence->outcome);
  return response;
}

Response handle_tictactoe_layout(const Request& /*request*/) {
  return json_response(200, layout_json(ttt::standard_layout()).dump());
}

TicTacToeMoveReading read_tictactoe_move(const nlohmann::json& body, const Context& ctx,
                                         const std::string& request_id) {
  TicTacToeMoveReading reading;
  const ttt::Layout layout = ttt::standard_layout();
  auto move_request = read_move(body, layout);
  if (!move_request) {
    const auto& e = move_request.error();
    reading.problem = invalid(e.problems.empty() ? e.message : e.problems.front().message,
                              e.problems.empty() ? "" : e.problems.front().where, request_id);
    return reading;
  }
  const MoveRequest& m = *move_request;
  // A finished game is a conflict with the game's state; a malformed or impossible board is invalid.
  if (auto turn = ttt::check_robot_turn(m.board); !turn) {
    const bool over = turn.error().message.find("game is over") != std::string::npos;
    reading.problem = problem(over ? 409 : 422, over ? "Conflict" : "Unprocessable Content",
                              reason(turn.error()), turn.error().problems, request_id);
    return reading;
  }
  auto chosen = ttt::choose_robot_move(m.board, m.stones, m.seed);
  if (!chosen) {
    const auto& e = chosen.error();
    reading.problem = problem(409, "Conflict", reason(e), e.problems, request_id);
    return reading;
  }
  auto named = resources(ctx);
  if (!named) {
    reading.problem = named.error().code == ErrorCode::unavailable
                          ? problem(named.error(), request_id)
                          : problem(503, "Service Unavailable", named.error().message, {}, request_id);
    return reading;
  }
  const ttt::Stone& stone = *layout.stone(chosen->stone);
  const ttt::LabelledLocation& field = layout.fields[chosen->field];
  auto resolved = move_sequence(*named, layout, stone, field, m);
  if (!resolved) {
    reading.problem = problem(resolved.error(), request_id);
    return reading;
  }
  TicTacToeMove move{
      chosen->after.str(),        chosen->field, ttt::to_string(chosen->after.outcome()), chosen->stone, {},
      std::move(resolved).value()};
  for (const auto& s : m.stones)
    if (s != chosen->stone) move.stones_left.push_back(s);
  reading.move = std::move(move);
  return reading;
}

Response handle_tictactoe_move(const Request& request, const Context& ctx) {
  auto body = parse_json_body(request.body);
  if (!body) return problem(body.error(), request.request_id);
  auto reading = read_tictactoe_move(*body, ctx, request.request_id);
  if (!reading.move) return std::move(reading.problem);
  return *answer_tictactoe_move(*reading.move, ctx, request.request_id);
}

}  // namespace mpseq::api
