#pragma once
// What a sequence answer holds (docs/api.md § What an answer holds): a request's "include" names
// the parts it wants back, so a controller that executes the sequence gets its adapted primitives in
// a few hundred bytes instead of the trees and trajectories a person reads. Without "include" an
// answer holds every part but the weights.
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"

namespace mpseq::api {

enum class AnswerPart : std::uint8_t {
  terminals = 1 << 0,   // each sequence's terminal symbols
  steps = 1 << 1,       // each step's start, end and consumed targets
  trajectory = 1 << 2,  // each step's trajectory (options.trajectory says at which phases)
  weights = 1 << 3,  // each step's conditioned primitive: a ProMP's weight mean, a DMP's start, goal, weights
  covariance = 1 << 4,  // with weights: a ProMP's weight covariance, a DMP's start and goal covariances
  tree = 1 << 5,        // each sequence's parse tree
};

class AnswerParts {
 public:
  // Today's answer: everything but the weights.
  static AnswerParts defaults();
  static AnswerParts none() { return AnswerParts(0); }

  bool has(AnswerPart part) const { return (bits_ & static_cast<std::uint8_t>(part)) != 0; }
  void add(AnswerPart part) { bits_ |= static_cast<std::uint8_t>(part); }
  // A step is written when any part of it is asked for.
  bool any_step_part() const {
    return has(AnswerPart::steps) || has(AnswerPart::trajectory) || has(AnswerPart::weights) ||
           has(AnswerPart::covariance);
  }

 private:
  explicit AnswerParts(std::uint8_t bits) : bits_(bits) {}
  std::uint8_t bits_;
};

// The names, in the order docs and errors list them.
inline constexpr std::string_view kAnswerPartNames[] = {"terminals", "steps",      "trajectory",
                                                        "weights",   "covariance", "tree"};

// Reads "include" (an array of part names) found at `pointer`; an unknown or repeated name is a
// problem at its element's pointer.
Expected<AnswerParts> answer_parts_from_json(const nlohmann::json& include, const std::string& pointer);

}  // namespace mpseq::api
