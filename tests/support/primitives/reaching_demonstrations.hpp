#pragma once
// Demonstrations of a two-dimensional reach and the DMP learned from them, for the DMP's own tests
// and for its JSON form.
#include <memory>
#include <vector>

#include "engine/core/random.hpp"
#include "engine/primitives/dmp.hpp"
#include "engine/primitives/learning.hpp"

namespace mpseq::testing {

// A minimum-jerk reach from a to b with a lateral bump in y; demonstrations vary start and goal.
std::vector<primitives::MovementRecording> reaching_demonstrations(Random& rng, int count);

// The DMP learned from eight of them (seed 51, 20 basis functions).
std::shared_ptr<const primitives::DMP> learned_dmp();

}  // namespace mpseq::testing
