#pragma once
// The documented limits of grammar induction, the only place these numbers are written. Induction
// costs grow with the cube of a demonstration's length (the inside–outside chart) and with the
// square of the number of nonterminals (merge candidates), so the bounds keep every accepted input
// to a bounded run; a robot task's demonstrations are a few dozen primitives long.
#include <cstddef>
#include <cstdint>

namespace mpseq::induction::limits {

inline constexpr std::size_t kMaxSequences = 100'000;        // demonstrations (lines or entries)
inline constexpr std::size_t kMaxSequenceSymbols = 200;      // terminals in one demonstration
inline constexpr std::size_t kMaxTotalSymbols = 1'000'000;   // terminals in all demonstrations
inline constexpr std::size_t kMaxDistinctSequences = 1'000;  // distinct demonstrations
inline constexpr std::size_t kMaxTerminals = 256;            // distinct terminals
inline constexpr std::uint64_t kMaxCount = 1'000'000'000;    // the count of one demonstration
inline constexpr std::size_t kMaxProposals = 1'000'000;      // the largest max_proposals accepted
inline constexpr std::size_t kMaxBeamWidth = 64;
inline constexpr std::size_t kMaxExpansions = 1000;  // beam expansions, and the beam's patience
inline constexpr std::size_t kMinChunkLength = 2;    // max_chunk_length: the shortest chunk is a pair
inline constexpr std::size_t kMaxChunkLength = 16;
inline constexpr std::size_t kMaxEmIterations = 100;
// The score's weights, the temperature, dirichlet_alpha and k_sigma lie in [0 or kMinPositive, kMaxWeight];
// poisson_mean, a chunk's expected length, at most kMaxPoissonMean.
inline constexpr double kMinPositive = 1e-6;
inline constexpr double kMaxWeight = 1e6;
inline constexpr double kMaxPoissonMean = 1e3;

}  // namespace mpseq::induction::limits
