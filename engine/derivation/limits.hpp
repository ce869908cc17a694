#pragma once
// The documented limits of sampling sentences from a grammar, the only place these numbers are written.
#include <cstddef>

namespace mpseq::derivation::limits {

inline constexpr std::size_t kMaxSamples = 10'000;      // per call
inline constexpr std::size_t kMaxSampleDepth = 10'000;  // the largest max_depth accepted

}  // namespace mpseq::derivation::limits
