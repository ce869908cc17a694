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

// The paper's grammar (4) with the keywords of its experiment.
inline constexpr std::string_view kPickAndPlaceGrammar = R"(@name pick_and_place
START -> MOVE (1.00)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
@terminal pick_near keywords=stone
@terminal pick_far keywords=stone
@terminal place_left keywords=field
@terminal place_right keywords=field
)";

// Grammar (4) inside a loop: MOVES repeats MOVE while its inherited `left` allows; `done` counts the
// moves made.
inline constexpr std::string_view kPickAndPlaceLoopGrammar = R"(@name pick_and_place_loop
@attribute START inherited int max_repetitions = 2
@attribute MOVES inherited int left
@attribute MOVES synthesized int done

START -> MOVES (1.00)
  MOVES.left = START.max_repetitions
MOVES -> MOVE (0.50)
  MOVES.done = 1
MOVES -> MOVE MOVES (0.50)
  MOVES2.left = MOVES1.left - 1
  MOVES1.done = MOVES2.done + 1
  cond(MOVES1.left > 1)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
@terminal pick_near keywords=stone
@terminal pick_far keywords=stone
@terminal place_left keywords=field
@terminal place_right keywords=field
)";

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
