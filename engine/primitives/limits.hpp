#pragma once
// The documented limits of movement primitives, the only place these numbers are written. The
// weights' covariance is (n * dims)^2 numbers and conditioning factorises it, so the bounds keep a
// primitive to tens of megabytes and a conditioning to milliseconds; a robot primitive has a few
// dozen basis functions over a handful of dimensions.
#include <cstddef>

namespace mpseq::primitives::limits {

inline constexpr int kMaxBasisFunctions = 200;  // per dimension: Activations live on the stack
inline constexpr int kMaxWeights = 2000;        // n * dims: the covariance is at most 2000 x 2000 (32 MB)
inline constexpr std::size_t kMaxDims = 64;     // dimensions of a library or of demonstrations
inline constexpr std::size_t kMaxPrimitives = 1000;  // primitives of one library
inline constexpr int kMaxDemonstrations = 10000;     // demonstrations one primitive is learned from
inline constexpr int kMaxConditionPoints = 1000;     // points one conditioning asks at once
inline constexpr int kMaxTrajectorySamples = 10000;  // samples of one conditioned trajectory

}  // namespace mpseq::primitives::limits
