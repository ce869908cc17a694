#pragma once
// The limits the api/ layer adds to the engine's own (engine/*/limits.hpp), the only place these
// numbers are written: what a JSON body may be, and the bounds of a sequencing request that exist
// because of its JSON answer or a server's time, not the search.
#include <cstddef>
#include <cstdint>

#include "engine/grammar/limits.hpp"

namespace mpseq::api::limits {

// A body holds at most one grammar or library document, so it is as large as a document may be.
inline constexpr std::size_t kMaxBodyBytes = grammar::limits::kMaxDocumentBytes;
inline constexpr int kMaxJsonDepth = 64;           // nesting of containers in a body
inline constexpr std::size_t kMaxPageSize = 1000;  // resources in one page of a listing (?limit)
// n of a sequencing request in sample mode: every draw of an answer carries its trajectories.
inline constexpr std::uint32_t kMaxSequenceDraws = 1000;
// options.max_depth of a sequencing request: its parse tree is written as JSON nested that deep.
inline constexpr std::uint32_t kMaxSequenceDepth = 10000;
inline constexpr std::uint64_t kMaxEvaluations = 1'000'000'000;  // options.max_evaluations
inline constexpr double kMaxDeadlineMs = 3'600'000;              // options.deadline_ms: an hour

}  // namespace mpseq::api::limits
