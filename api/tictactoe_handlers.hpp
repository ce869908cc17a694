#pragma once
// The paper's experiment over HTTP (docs/api.md § Tic-tac-toe):
//   GET  /v1/tictactoe/layout  the fields, the robot's stones and the home pose, each labelled
//   POST /v1/tictactoe/move    {"board": "X.O......", "seed": 1, "stones": ["2", "3", "4"]}
//                              -> {"field", "stone", "board", "outcome", "stones", "sequence"}
// A move picks a remaining stone at random and the field by stochastic backward induction
// (engine/tasks/tictactoe/game.hpp), then asks the sequence handler for the primitives with
// targets stone and field, using the grammar and library named "tictactoe" from the catalog, or
// the example compiled into the binary when the catalog has none.
#include "api/handler.hpp"

namespace mpseq::api {

Response handle_tictactoe_layout(const Request& request);
Response handle_tictactoe_move(const Request& request, const Context& ctx);

}  // namespace mpseq::api
