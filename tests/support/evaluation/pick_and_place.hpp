#pragma once
// A pick-and-place scene in the spirit of the paper's tic-tac-toe task, with a fixture library of
// real ProMPs over x, y, z, gripper (10 basis functions each): stones lie near (x ≈ 0.45) or far
// (x ≈ 0.70) from the robot, fields on the left (y ≈ -0.15) or the right (y ≈ -0.30).
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "engine/evaluation/request.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"
#include "tests/support/grammar/grammar_from_text.hpp"

namespace mpseq::testing {

// The variants of the paper's grammar (4) with the keywords of its experiment: a name, the
// attributes a variant declares and the rules above MOVE (with the statements that use them), then
// the moves and terminals every variant shares. Inline, as the texts are all the benchmarks take
// of this fixture (they do not link its library).
inline std::string pick_and_place_grammar(std::string_view name, std::string_view declarations,
                                          std::string_view rules_above_move) {
  std::string text = "@name " + std::string(name) + "\n";
  text += declarations;
  text += rules_above_move;
  text += R"(MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
@terminal pick_near keywords=stone
@terminal pick_far keywords=stone
@terminal place_left keywords=field
@terminal place_right keywords=field
)";
  return text;
}

// Grammar (4) inside a loop: MOVES repeats MOVE while its inherited `left` allows; `done` counts the
// moves made. More attributes of START come as their declarations and the assignments under START.
inline std::string pick_and_place_loop_grammar(std::string_view start_declarations = {},
                                               std::string_view start_assignments = {}) {
  const std::string declarations = "@attribute START inherited int max_repetitions = 2\n" +
                                   std::string(start_declarations) +
                                   "@attribute MOVES inherited int left\n"
                                   "@attribute MOVES synthesized int done\n\n";
  const std::string rules =
      "START -> MOVES (1.00)\n"
      "  MOVES.left = START.max_repetitions\n" +
      std::string(start_assignments) +
      "MOVES -> MOVE (0.50)\n"
      "  MOVES.done = 1\n"
      "MOVES -> MOVE MOVES (0.50)\n"
      "  MOVES2.left = MOVES1.left - 1\n"
      "  MOVES1.done = MOVES2.done + 1\n"
      "  cond(MOVES1.left > 1)\n";
  return pick_and_place_grammar("pick_and_place_loop", declarations, rules);
}

// Grammar (4) itself.
inline const std::string kPickAndPlaceGrammar =
    pick_and_place_grammar("pick_and_place", "", "START -> MOVE (1.00)\n");
inline const std::string kPickAndPlaceLoopGrammar = pick_and_place_loop_grammar();

std::shared_ptr<const primitives::Library> pick_and_place_library();

// A point of `library` from dimension names to values.
primitives::Point make_point(const primitives::Library& library,
                             std::initializer_list<std::pair<const char*, double>> values);

struct Scene {
  static constexpr double home_x = 0.30, home_y = 0.0, home_z = 0.30;
  static constexpr double table_z = 0.02;
};

// The robot at home, one stone and one field target.
evaluation::Request pick_and_place_request(const primitives::Library& library, double stone_x, double stone_y,
                                           double field_x, double field_y, std::string stone_label = "4",
                                           std::string field_label = "7");

}  // namespace mpseq::testing
