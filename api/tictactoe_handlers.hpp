#pragma once
// The paper's experiment over HTTP (docs/api.md § Tic-tac-toe):
//   GET  /v1/tictactoe/layout  the fields, the robot's stones and the home pose, each labelled
//   POST /v1/tictactoe/move    {"board": "X.O......", "seed": 1, "stones": ["2", "3", "4"]}
//                              -> {"field", "stone", "board", "outcome", "stones", "sequence"}
// A move picks a remaining stone at random and the field by stochastic backward induction
// (engine/tasks/tictactoe/game.hpp), then asks the sequence handler for the primitives with
// targets stone and field, using the grammar and library named "tictactoe" from the catalog, or
// the example compiled into the binary when the catalog has none.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "api/sequence_handler.hpp"
#include "api/sequence_json.hpp"

namespace mpseq::api {

Response handle_tictactoe_layout(const Request& request);
// The move whole: the body read, the move decided and its sequence evaluated.
Response handle_tictactoe_move(const Request& request, const Context& ctx);

// The same in two halves, for a transport that decides where the evaluation runs: the move decided
// (cheap: the board, the stone, the field by backward induction, the sequence request resolved), then its
// answer written around the evaluated sequence.
struct TicTacToeMove {
  std::string board;  // after the move
  int field = -1;
  std::string outcome;
  std::string stone;
  std::vector<std::string> stones_left;
  SequenceRequest sequence;  // home to the stone, the stone to the field
};
struct TicTacToeMoveReading {
  std::optional<TicTacToeMove> move;
  Response problem;  // when there is no move: the 4xx (or 503) answer
};
// `body` already parsed (and, by the HTTP service, validated against its schema).
TicTacToeMoveReading read_tictactoe_move(const nlohmann::json& body, const Context& ctx,
                                         const std::string& request_id);
// The move's answer around its sequence's (answer_sequence, with the same trial): nothing only
// when a trial is given and the evaluation needs more.
std::optional<Response> answer_tictactoe_move(const TicTacToeMove& move, const Context& ctx,
                                              const std::string& request_id,
                                              const std::optional<TrialLimits>& trial = std::nullopt);

}  // namespace mpseq::api
