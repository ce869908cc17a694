#pragma once
// Adaptations kept between evaluations. Reach, conditioning and trajectories are pure functions of
// a primitive and the bits of what they are asked, and a robot in a fixed scene asks the same ones
// request after request: every tic-tac-toe move conditions the same few library primitives on the
// same 9 fields and 5 stones, and those three are half of an uncached move's instructions. A cached answer
// is the very value computed the first time, so an evaluation with the cache gives the bits it
// gives without; a scene whose points never recur pays a hash and a bounded insertion per step.
//
// Entries are keyed by the primitive's identity and the exact bits of the point, phase, options or
// sample count. An entry watches its primitive without keeping it alive, and answers only while
// that very primitive lives (a new one at the same address is a miss).
// Thread-safe; bounded by bytes (core/bounded_memo.hpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "engine/core/bounded_memo.hpp"
#include "engine/core/expected.hpp"
#include "engine/primitives/point.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::primitives {

class AdaptationCache {
 public:
  explicit AdaptationCache(std::size_t capacity_bytes);
  ~AdaptationCache();
  AdaptationCache(const AdaptationCache&) = delete;
  AdaptationCache& operator=(const AdaptationCache&) = delete;

  // What a->reach(p, phase, options), a->condition(p, phase) and a->trajectory(samples) answer.
  // A failed conditioning is not kept.
  Reach reach(const PrimitivePtr& a, const Point& p, std::optional<double> phase,
              const ReachOptions& options);
  Expected<PrimitivePtr> condition(const PrimitivePtr& a, const Point& p, double phase);
  Trajectory trajectory(const PrimitivePtr& a, int samples);

  MemoStats stats() const;
  std::size_t capacity_bytes() const;

 private:
  struct Entry;
  std::unique_ptr<BoundedMemo<Entry>> memo_;
};

// Through the cache when there is one, else straight to the primitive.
inline Reach reach(AdaptationCache* cache, const PrimitivePtr& a, const Point& p, std::optional<double> phase,
                   const ReachOptions& options) {
  return cache ? cache->reach(a, p, phase, options) : a->reach(p, phase, options);
}
inline Expected<PrimitivePtr> condition(AdaptationCache* cache, const PrimitivePtr& a, const Point& p,
                                        double phase) {
  return cache ? cache->condition(a, p, phase) : a->condition(p, phase);
}
inline Trajectory trajectory(AdaptationCache* cache, const PrimitivePtr& a, int samples) {
  return cache ? cache->trajectory(a, samples) : a->trajectory(samples);
}

}  // namespace mpseq::primitives
