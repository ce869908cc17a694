#pragma once
// The tic-tac-toe scene of the paper's experiment in the state space (x, y, z, gripper), top-down:
// x to the right, y away from the robot, z up, gripper 1 = open and 0 = closed. The robot sits at
// the origin facing +y, so its left is -x. Documented with a drawing in examples/tictactoe/README.md.
//
//        y
//        ^   row 0   0 | 1 | 2          far part:  stones 2, 3, 4   (x = 0.28, y = 0.48 … 0.62)
//        |   row 1   3 | 4 | 5
//        |   row 2   6 | 7 | 8          near part: stones 0, 1      (x = 0.28, y = 0.22, 0.29)
//        |        col 0  1  2
//        |  home (0, 0.15, 0.25)
//   robot o-------------------------> x
//
// Fields are labelled row-major like the board string ("X.O......" is field 0 = X, field 2 = O).
// place_left covers columns 0 and 1, place_right columns 1 and 2, pick_near the near stones and
// pick_far the far ones; close and open work where the arm is, home returns to the home pose.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace mpseq::tasks::tictactoe {

inline constexpr int kDims = 4;  // x, y, z, gripper
inline constexpr std::array<const char*, kDims> kDimNames = {"x", "y", "z", "gripper"};
inline constexpr double kGripperOpen = 1.0;
inline constexpr double kGripperClosed = 0.0;

struct Location {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct LabelledLocation {
  std::string label;
  Location at;
};

enum class PilePart { near, far };

struct Stone {
  std::string label;
  Location at;
  PilePart part = PilePart::near;
};

struct Pose {
  Location at;
  double gripper = kGripperOpen;
};

struct Layout {
  std::array<LabelledLocation, 9> fields;  // index = row * 3 + column = label
  std::vector<Stone> stones;               // the robot's pile, labels "0" … "4"
  Pose home;
  double travel_height = 0.20;  // z of the arm when it carries between pile and board

  const Stone* stone(const std::string& label) const;
};

// The documented layout. A function, not a global: the engine keeps no state.
Layout standard_layout();

// Geometry behind the layout, used by the demonstration generator and the tests.
inline constexpr double kBoardCentreX = 0.0;
inline constexpr double kBoardCentreY = 0.45;
inline constexpr double kFieldPitch = 0.10;
inline constexpr double kTableZ = 0.02;  // a stone's grasp height on the table

int field_row(int field);
int field_column(int field);

// Which columns each placing primitive covers: the names say it.
inline constexpr std::array<int, 2> kLeftColumns = {0, 1};
inline constexpr std::array<int, 2> kRightColumns = {1, 2};

}  // namespace mpseq::tasks::tictactoe
