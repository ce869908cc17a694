#include "worlds.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/primitives/preparation.hpp"
#include "promp_builder.hpp"

namespace mpseq::testing {

namespace {
// A number's exact bits as text, for a content id that names exactly what the library holds.
std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%a", v);
  return text;
}
}  // namespace

std::shared_ptr<const primitives::Library> star_library(
    const std::vector<std::pair<std::string, std::array<double, 2>>>& ends, int basis_n) {
  primitives::Library library;
  library.name = "star";
  library.dims = {"x", "y"};
  // The library is a function of its ends and basis: they are its content id.
  std::string id = "tests/support star_library n=" + std::to_string(basis_n);
  for (const auto& [name, end] : ends) {
    library.primitives[name] = make_promp({{0.0, end[0], 100.0, 0.05}, {0.0, end[1], 100.0, 0.05}}, basis_n);
    id += " " + name + "=" + exact(end[0]) + "," + exact(end[1]);
  }
  return primitives::prepare(std::move(library), id);
}

std::array<double, 2> star_end(int i, int k) {
  const double angle = 2.0 * std::numbers::pi * i / k;
  return {std::cos(angle), std::sin(angle)};
}

std::shared_ptr<const primitives::Library> line_library(int basis_n) {
  primitives::Library library;
  library.name = "line";
  library.dims = {"x"};
  library.primitives["forth"] = make_promp({{0.0, 1.0, 0.3, 0.1}}, basis_n);
  library.primitives["back"] = make_promp({{1.0, 0.0, 0.3, 0.1}}, basis_n);
  return primitives::prepare(std::move(library), "tests/support line_library n=" + std::to_string(basis_n));
}

}  // namespace mpseq::testing
