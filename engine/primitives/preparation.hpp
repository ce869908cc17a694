#pragma once
// Preparing a library: its primitives rebuilt with the derived data an evaluation reads request
// after request, once, when the library is loaded, so nothing is computed behind a const later.
// A prepared ProMP carries basis tables at the reach search's grid and at the trajectory sample
// counts below, its covariance's variances there, and the update every evaluation step starts with
// (promp.hpp, ProMP::prepared). Any other sample count is computed per call into scratch of its
// own. DMPs have no derived data. A prepared primitive answers every question with the bits of the
// unprepared one.
#include <memory>
#include <string>
#include <vector>

#include "engine/primitives/library.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::primitives {

// The phases an evaluation samples each step's trajectory at unless asked otherwise.
inline constexpr int kDefaultTrajectorySamples = 50;

struct Preparation {
  // The trajectory sample counts tabulated besides the grid (kPhaseGridPoints, always).
  std::vector<int> trajectory_samples{kDefaultTrajectorySamples};
};

// The primitive with its derived data (a ProMP), or the primitive itself (a DMP).
PrimitivePtr prepare(const PrimitivePtr& primitive, const Preparation& preparation = {});

// The library `model` with every primitive prepared, under `content_id` (library.hpp).
std::shared_ptr<const Library> prepare(Library model, std::string content_id,
                                       const Preparation& preparation = {});

}  // namespace mpseq::primitives
