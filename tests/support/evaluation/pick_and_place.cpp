#include "pick_and_place.hpp"

#include <stdexcept>

#include "engine/primitives/preparation.hpp"
#include "tests/support/primitives/promp_builder.hpp"

namespace mpseq::testing {

std::shared_ptr<const primitives::Library> pick_and_place_library() {
  primitives::Library library;
  library.name = "pick_and_place";
  library.dims = {"x", "y", "z", "gripper"};
  const double hx = Scene::home_x, hy = Scene::home_y, hz = Scene::home_z, tz = Scene::table_z;
  const DimensionSpec open_hand{1.0, 1.0, 0.05, 0.05, true};
  const DimensionSpec closed_hand{0.0, 0.0, 0.05, 0.05, true};
  auto pick = [&](double to_x) {
    return make_promp(
        {{hx, to_x, 0.05, 0.05}, {hy, 0.30, 0.05, 0.05}, {hz, tz, 0.05, 0.01, false, 0.0, 0.1}, open_hand});
  };
  // A hand movement in place: the arm stays wherever it is (rigid, wide) while the gripper moves.
  auto hand = [&](double from, double to) {
    return make_promp({{0.55, 0.55, 0.5, 0.5, true},
                       {0.0, 0.0, 0.5, 0.5, true},
                       {0.1, 0.1, 0.5, 0.5, true},
                       {from, to, 0.05, 0.02}});
  };
  auto place = [&](double to_y) {
    return make_promp({{0.55, 0.50, 0.15, 0.08},
                       {0.30, to_y, 0.10, 0.03},
                       {tz, tz, 0.05, 0.01, false, 0.0, 0.2},
                       closed_hand});
  };
  library.primitives["pick_near"] = pick(0.45);
  library.primitives["pick_far"] = pick(0.70);
  library.primitives["close"] = hand(1.0, 0.0);
  library.primitives["open"] = hand(0.0, 1.0);
  library.primitives["place_left"] = place(-0.15);
  library.primitives["place_right"] = place(-0.30);
  library.primitives["home"] =
      make_promp({{0.5, hx, 0.5, 0.01}, {0.0, hy, 0.5, 0.01}, {tz, hz, 0.5, 0.01}, open_hand});
  return primitives::prepare(std::move(library), "tests/support pick_and_place_library");  // fixed content
}

primitives::Point make_point(const primitives::Library& library,
                             std::initializer_list<std::pair<const char*, double>> values) {
  std::vector<std::pair<int, double>> given;
  for (const auto& [name, v] : values) {
    auto d = library.dim_index(name);
    if (!d) throw std::runtime_error(std::string("make_point: no dimension ") + name);
    given.emplace_back(*d, v);
  }
  return primitives::point_from(std::move(given));
}

evaluation::Request pick_and_place_request(const primitives::Library& library, double stone_x, double stone_y,
                                           double field_x, double field_y, std::string stone_label,
                                           std::string field_label) {
  evaluation::Request r;
  r.transition = make_point(
      library, {{"x", Scene::home_x}, {"y", Scene::home_y}, {"z", Scene::home_z}, {"gripper", 1.0}});
  r.targets.push_back({"field",
                       {{make_point(library, {{"x", field_x}, {"y", field_y}, {"z", Scene::table_z}}),
                         std::move(field_label)}}});
  r.targets.push_back({"stone",
                       {{make_point(library, {{"x", stone_x}, {"y", stone_y}, {"z", Scene::table_z}}),
                         std::move(stone_label)}}});
  return r;
}

}  // namespace mpseq::testing
