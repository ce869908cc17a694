#pragma once
// The attribute values threaded through a derivation (docs/evaluation.md § The attribute state): the
// transition point and how much of the via-point and target lists has been consumed. Lists are only ever
// consumed from the front, so counts stand in for the remaining lists and copying a state is cheap.
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/primitives/point.hpp"

namespace mpseq::evaluation {

// The search copies a state into every event it records, so the parts that change only at a
// terminal are shared, immutable values: a copy costs two reference counts, not three allocations.
struct AttributeState {
  // Never null after initial(); no dimensions: the robot may start anywhere.
  std::shared_ptr<const primitives::Point> transition;
  std::uint32_t viapoints_used = 0;
  std::shared_ptr<const std::vector<std::uint32_t>> targets_used;  // per Request::targets entry
  // User attributes (grammar::AttributeProgram): the frames of the open nonterminals, root first.
  // Empty for a plain grammar.
  std::vector<grammar::AttributeProgram::Frame> frames;

  static AttributeState initial(const Request& request);
  std::uint32_t targets_consumed(std::size_t key) const { return (*targets_used)[key]; }
  // One more target of `key` consumed (a new count list; the old one may be shared).
  void consume_target(std::size_t key);
  AttributeSummary summary(const Request& request) const;
};

// A full state as a point over every dimension.
primitives::Point full_point(const Eigen::VectorXd& state);

}  // namespace mpseq::evaluation
