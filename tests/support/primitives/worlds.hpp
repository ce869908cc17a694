#pragma once
// Small libraries of real ProMPs whose reachability is easy to reason about in tests.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/primitives/library.hpp"

namespace mpseq::testing {

// Star world over x, y: every primitive starts anywhere (sd 100) and ends at its own point
// (sd 0.05). Once conditioned on its start it runs straight from there to its end, so a target is
// reachable exactly when it lies on that segment; with ends on the unit circle, a primitive
// reaches its own end and nothing else another primitive ends at.
std::shared_ptr<const primitives::Library> star_library(
    const std::vector<std::pair<std::string, std::array<double, 2>>>& ends, int basis_n = 5);

// The end of primitive i of a star library made with star_ends(k): k points evenly on the unit circle.
std::array<double, 2> star_end(int i, int k);

// Line world over x: `forth` runs from 0 to 1 and `back` from 1 to 0 (spread 0.3 at the start, 0.1
// at the end), so chains forth back forth back … of any length stay on [0, 1] and pass x = 0.5.
std::shared_ptr<const primitives::Library> line_library(int basis_n = 5);

}  // namespace mpseq::testing
