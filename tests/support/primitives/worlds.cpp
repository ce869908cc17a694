#include "worlds.hpp"

#include <cmath>
#include <numbers>

#include "promp_builder.hpp"

namespace mpseq::testing {

std::shared_ptr<const primitives::Library> star_library(
    const std::vector<std::pair<std::string, std::array<double, 2>>>& ends, int basis_n) {
  auto library = std::make_shared<primitives::Library>();
  library->name = "star";
  library->dims = {"x", "y"};
  for (const auto& [name, end] : ends)
    library->primitives[name] = make_promp({{0.0, end[0], 100.0, 0.05}, {0.0, end[1], 100.0, 0.05}}, basis_n);
  return library;
}

std::array<double, 2> star_end(int i, int k) {
  const double angle = 2.0 * std::numbers::pi * i / k;
  return {std::cos(angle), std::sin(angle)};
}

std::shared_ptr<const primitives::Library> line_library(int basis_n) {
  auto library = std::make_shared<primitives::Library>();
  library->name = "line";
  library->dims = {"x"};
  library->primitives["forth"] = make_promp({{0.0, 1.0, 0.3, 0.1}}, basis_n);
  library->primitives["back"] = make_promp({{1.0, 0.0, 0.3, 0.1}}, basis_n);
  return library;
}

}  // namespace mpseq::testing
