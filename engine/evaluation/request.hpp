#pragma once
// What a sequencing request asks (docs/api.md § POST /v1/sequences), in engine terms: the attribute values
// the start symbol begins with, the mode, the seed and the bounds.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/clock.hpp"
#include "engine/primitives/point.hpp"
#include "engine/primitives/preparation.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::primitives {
class AdaptationCache;
}

namespace mpseq::evaluation {

// A point a primitive should pass, with an optional human label ("4" for stone 4).
struct Target {
  primitives::Point point;
  std::string label;
};

// targets[key]: the ordered points a terminal with `key` in its keywords consumes from the front.
struct TargetList {
  std::string key;
  std::vector<Target> points;
};

enum class Mode { sample, most_probable, top_k };

struct Options {
  double k_sigma = 2.0;
  primitives::Metric metric = primitives::Metric::per_dimension;
  std::uint32_t max_depth = 64;            // of the parse tree (the start symbol is depth 1)
  std::uint64_t max_evaluations = 100000;  // symbol evaluations: terminals run plus rules tried
  double deadline_ms = 2000.0;             // wall time for the whole request
  int trajectory_samples = primitives::kDefaultTrajectorySamples;  // 0: no trajectories in the result
  std::vector<double> trajectory_phases;   // not empty: trajectories at these phases instead
  bool condition_on_transition = true;     // condition each primitive to start at the transition
};

struct Request {
  primitives::Point transition;     // where the robot is; no dimensions: anywhere
  std::vector<Target> viapoints;    // the paper's via-point list, passed in order
  std::vector<TargetList> targets;  // keys unique
  std::string start;                // a start symbol; empty: the grammar's start symbols in order
  Mode mode = Mode::sample;
  std::uint32_t n = 1;  // sample: independent draws
  std::uint32_t k = 1;  // top_k: distinct sequences
  std::uint64_t seed = 0;
  Options options;
};

// How the caller can watch and stop an evaluation, what it keeps between evaluations, and the clock
// it runs on. All may be null (a null clock is steady_clock()).
struct Control {
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<std::uint64_t>* progress = nullptr;  // symbol evaluations so far
  // Reach, conditioning and trajectories answered before (same bits as computing them again).
  primitives::AdaptationCache* adaptations = nullptr;
  // The time deadline_ms and elapsed_ms are measured on; the engine reads no other clock.
  const Clock* clock = &steady_clock();
};

}  // namespace mpseq::evaluation
