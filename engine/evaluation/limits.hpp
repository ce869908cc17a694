#pragma once
// The documented limits of a sequencing request that the engine enforces (check_request), the only
// place these numbers are written; the defaults of the search's bounds are in request.hpp (Options).
// Every draw and step of an answer carries its trajectories, so these bound an answer's size.
#include <cstddef>
#include <cstdint>

namespace mpseq::evaluation::limits {

// n of sample mode; a request over HTTP or the CLI asks at most api::limits::kMaxSequenceDraws, as
// every draw carries its trajectories, while a statistical test draws thousands.
inline constexpr std::uint32_t kMaxDraws = 10000;
inline constexpr std::uint32_t kMaxK = 1000;  // k of top_k: distinct sequences, each a search of its own
inline constexpr std::size_t kMaxViapoints = 10000;
inline constexpr std::size_t kMaxTargetKeys = 1024;      // keywords the targets name
inline constexpr std::size_t kMaxTargetsPerKey = 10000;  // targets under one key
// Phases of a step's trajectory: trajectory_samples, trajectory.samples or .phases, duration x rate + 1.
inline constexpr std::size_t kMaxTrajectoryPhases = 10000;

}  // namespace mpseq::evaluation::limits
