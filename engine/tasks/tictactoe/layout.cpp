#include "engine/tasks/tictactoe/layout.hpp"

namespace mpseq::tasks::tictactoe {

int field_row(int field) {
  return field / 3;
}
int field_column(int field) {
  return field % 3;
}

const Stone* Layout::stone(const std::string& label) const {
  for (const auto& s : stones)
    if (s.label == label) return &s;
  return nullptr;
}

Layout standard_layout() {
  Layout layout;
  for (int f = 0; f < 9; ++f) {
    // Row 0 is the far row (largest y), column 0 the robot's left (smallest x).
    const double x = kBoardCentreX + kFieldPitch * (field_column(f) - 1);
    const double y = kBoardCentreY - kFieldPitch * (field_row(f) - 1);
    layout.fields[f] = LabelledLocation{std::to_string(f), Location{x, y, kTableZ}};
  }
  // The pile lies right of the board; the gap between its parts (0.19 m) keeps pick_near's and
  // pick_far's end regions apart by several standard deviations.
  const double pile_x = 0.28;
  const std::array<double, 5> pile_y = {0.22, 0.29, 0.48, 0.55, 0.62};
  for (int s = 0; s < 5; ++s)
    layout.stones.push_back(Stone{std::to_string(s), Location{pile_x, pile_y[s], kTableZ},
                                  s < 2 ? PilePart::near : PilePart::far});
  layout.home = Pose{Location{0.0, 0.15, 0.25}, kGripperOpen};
  return layout;
}

}  // namespace mpseq::tasks::tictactoe
