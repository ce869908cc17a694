#pragma once
// Synthetic, seeded demonstrations of the seven tic-tac-toe primitives over the standard layout —
// what a person guiding the robot by hand would record, with the spread that gives each primitive
// exactly the region its name says (examples/tictactoe/README.md explains the numbers):
//   pick_near   home -> one of the near stones       (gripper open)
//   pick_far    home -> one of the far stones        (gripper open)
//   close       at any stone, gripper open -> closed
//   place_left  any stone -> a field in columns 0-1  (gripper closed)
//   place_right any stone -> a field in columns 1-2  (gripper closed)
//   open        at any field, gripper closed -> open
//   home        any field -> the home pose           (gripper open)
// Transfers hold still for the first tenth, lift to the travel height, move across, descend and
// hold still for the last tenth (flat ends are what a ProMP basis fits well), so
// a target on the table is only near the mean where the primitive is meant to put the gripper.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/tasks/tictactoe/layout.hpp"

namespace mpseq::tasks::tictactoe {

// One synthetic demonstration, in the task's own fixed dimensions (tools/tictactoe_demos turns it
// into a primitives::MovementRecording to learn from).
struct SyntheticDemonstration {
  std::vector<double> time;                       // seconds, increasing from 0
  std::vector<std::array<double, kDims>> points;  // x, y, z, gripper at each time
};

struct DemonstrationSpread {
  double position = 0.006;      // m, standard deviation of where the hand actually went in x and y
  double height = 0.01;         // m, the same in z: grasp heights vary more (and the steep lift and
                                // descent fit a 10-function basis only to about 1 cm)
  double travel_height = 0.01;  // m
  double gripper = 0.02;        // of the opening
  double timing = 0.02;         // of the phase breakpoints (uniform ±)
};

// Primitive name -> its demonstrations. Same seed, same demonstrations on every machine.
std::map<std::string, std::vector<SyntheticDemonstration>> make_demonstrations(
    const Layout& layout, std::uint64_t seed, const DemonstrationSpread& spread = {});

// The minimum-jerk blend 10s^3 - 15s^4 + 6s^5 of s clamped to [0, 1].
double minimum_jerk(double s);

}  // namespace mpseq::tasks::tictactoe
