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

}  // namespace mpseq::induction::limits
