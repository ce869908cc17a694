#include "engine/tasks/tictactoe/demonstrations.hpp"

#include <algorithm>

#include "engine/core/random.hpp"

namespace mpseq::tasks::tictactoe {

double minimum_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

namespace {

struct State {
  Location at;
  double gripper = kGripperOpen;
};

class Recorder {
 public:
  Recorder(std::uint64_t seed, const DemonstrationSpread& spread) : random_(seed), spread_(spread) {}

  Location jitter(const Location& l) {
    return Location{l.x + spread_.position * random_.normal(), l.y + spread_.position * random_.normal(),
                    l.z + spread_.height * random_.normal()};
  }
  double jitter_gripper(double g) { return g + spread_.gripper * random_.normal(); }
  double jitter_height(double h) { return h + spread_.travel_height * random_.normal(); }
  double jitter_time(double t) { return t + spread_.timing * (2.0 * random_.uniform() - 1.0); }
  // Recordings differ in length (80 to 120 samples at 100 Hz); learning normalises time to phase.
  int samples() { return 80 + static_cast<int>(random_.below(41)); }

  // Lift to the travel height, move across, descend, hold still.
  SyntheticDemonstration transfer(const State& from, const State& to, double height) {
    const double lift_start = jitter_time(0.12), lift_end = jitter_time(0.36);
    const double move_end = jitter_time(0.62), descend_end = jitter_time(0.84);
    SyntheticDemonstration d;
    const int n = samples();
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      const double across = minimum_jerk((t - lift_end) / (move_end - lift_end));
      double z;
      if (t < lift_end)
        z = from.at.z + (height - from.at.z) * minimum_jerk((t - lift_start) / (lift_end - lift_start));
      else if (t < move_end)
        z = height;
      else
        z = height + (to.at.z - height) * minimum_jerk((t - move_end) / (descend_end - move_end));
      const double x = from.at.x + (to.at.x - from.at.x) * across;
      const double y = from.at.y + (to.at.y - from.at.y) * across;
      const double g = from.gripper + (to.gripper - from.gripper) * across;
      d.time.push_back(t * (n - 1) / 100.0);
      d.points.push_back({x, y, z, g});
    }
    return d;
  }

  // The gripper opens or closes in place.
  SyntheticDemonstration grip(const Location& at, double from, double to) {
    const double start = jitter_time(0.25), end = jitter_time(0.75);
    SyntheticDemonstration d;
    const int n = samples();
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      const double g = from + (to - from) * minimum_jerk((t - start) / (end - start));
      d.time.push_back(t * (n - 1) / 100.0);
      d.points.push_back({at.x, at.y, at.z, g});
    }
    return d;
  }

 private:
  Random random_;
  DemonstrationSpread spread_;
};

}  // namespace

std::map<std::string, std::vector<SyntheticDemonstration>> make_demonstrations(
    const Layout& layout, std::uint64_t seed, const DemonstrationSpread& spread) {
  Recorder rec(seed, spread);
  std::map<std::string, std::vector<SyntheticDemonstration>> demos;
  const double h = layout.travel_height;
  auto home = [&] { return State{rec.jitter(layout.home.at), rec.jitter_gripper(layout.home.gripper)}; };
  auto open_at = [&](const Location& l) { return State{l, rec.jitter_gripper(kGripperOpen)}; };
  auto closed_at = [&](const Location& l) { return State{l, rec.jitter_gripper(kGripperClosed)}; };

  // Balanced designs (every stone as often, every stone with every field) so that the learned
  // spread is the layout's and start and end are uncorrelated where they should be. With 15 basis
  // functions a primitive has 60 weights: fewer than ~40 demonstrations leave chance correlations
  // between start and end large enough to shift a conditioned end by a standard deviation.
  for (int round = 0; round < 20; ++round)
    for (const auto& s : layout.stones) {
      if (s.part != PilePart::near) continue;
      const State from = home();
      demos["pick_near"].push_back(
          rec.transfer(from, State{rec.jitter(s.at), from.gripper}, rec.jitter_height(h)));
    }
  for (int round = 0; round < 14; ++round)
    for (const auto& s : layout.stones) {
      if (s.part != PilePart::far) continue;
      const State from = home();
      demos["pick_far"].push_back(
          rec.transfer(from, State{rec.jitter(s.at), from.gripper}, rec.jitter_height(h)));
    }
  for (int round = 0; round < 10; ++round)
    for (const auto& s : layout.stones)
      demos["close"].push_back(
          rec.grip(rec.jitter(s.at), rec.jitter_gripper(kGripperOpen), rec.jitter_gripper(kGripperClosed)));
  for (const auto& [name, columns] :
       {std::pair{"place_left", kLeftColumns}, std::pair{"place_right", kRightColumns}})
    for (const auto& s : layout.stones)
      for (int f = 0; f < 9; ++f) {
        if (std::find(columns.begin(), columns.end(), field_column(f)) == columns.end()) continue;
        const State from = closed_at(rec.jitter(s.at));
        demos[name].push_back(
            rec.transfer(from, State{rec.jitter(layout.fields[f].at), from.gripper}, rec.jitter_height(h)));
      }
  for (int round = 0; round < 6; ++round)
    for (const auto& f : layout.fields)
      demos["open"].push_back(
          rec.grip(rec.jitter(f.at), rec.jitter_gripper(kGripperClosed), rec.jitter_gripper(kGripperOpen)));
  for (int round = 0; round < 6; ++round)
    for (const auto& f : layout.fields) {
      const State from = open_at(rec.jitter(f.at));
      const State to = home();
      demos["home"].push_back(rec.transfer(from, State{to.at, from.gripper}, rec.jitter_height(h)));
    }
  return demos;
}

}  // namespace mpseq::tasks::tictactoe
