#pragma once
// Adaptations kept between evaluations. Reach, conditioning and trajectories are pure functions of
// a primitive and the bits of what they are asked, and a robot in a fixed scene asks the same ones
// request after request: every tic-tac-toe move conditions the same few library primitives on the
// same 9 fields and 5 stones, and those three are half of an uncached move's instructions. A cached answer
// is the very value computed the first time, so an evaluation with the cache gives the bits it
// gives without; a scene whose points never recur pays a hash and a bounded insertion per step.
//
// Entries are keyed by what the primitive is (primitive_key.hpp: the library's content id, the
// primitive's name and the conditionings applied to it) and the exact bits of the point, phase,
// options or sample count, so a library reloaded at a new address, or the same content uploaded
// twice, meets the answers already kept; an unknown key is never cached.
// Thread-safe; bounded by bytes (core/bounded_memo.hpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "engine/core/bounded_memo.hpp"
#include "engine/core/expected.hpp"
#include "engine/primitives/point.hpp"
#include "engine/primitives/primitive.hpp"
#include "engine/primitives/primitive_key.hpp"

namespace mpseq::primitives {

class AdaptationCache {
 public:
  explicit AdaptationCache(std::size_t capacity_bytes);
  ~AdaptationCache();
  AdaptationCache(const AdaptationCache&) = delete;
  AdaptationCache& operator=(const AdaptationCache&) = delete;

  // What a->reach(p, phase, options), a->condition(p, phase) and a->trajectory(samples) answer,
  // `key` being what `a` is (known). A failed conditioning is not kept.
  Reach reach(const PrimitiveKey& key, const PrimitivePtr& a, const Point& p, std::optional<double> phase,
              const ReachOptions& options);
  Expected<PrimitivePtr> condition(const PrimitiveKey& key, const PrimitivePtr& a, const Point& p,
                                   double phase);
  Trajectory trajectory(const PrimitiveKey& key, const PrimitivePtr& a, int samples);

  MemoStats stats() const;
  std::size_t capacity_bytes() const;

 private:
  struct Entry;
  std::unique_ptr<BoundedMemo<Entry>> memo_;
};

// Through the cache when there is one and the key is known, else straight to the primitive.
inline Reach reach(AdaptationCache* cache, const PrimitiveKey& key, const PrimitivePtr& a, const Point& p,
                   std::optional<double> phase, const ReachOptions& options) {
  return cache && key.known() ? cache->reach(key, a, p, phase, options) : a->reach(p, phase, options);
}
inline Expected<PrimitivePtr> condition(AdaptationCache* cache, const PrimitiveKey& key,
                                        const PrimitivePtr& a, const Point& p, double phase) {
  return cache && key.known() ? cache->condition(key, a, p, phase) : a->condition(p, phase);
}
inline Trajectory trajectory(AdaptationCache* cache, const PrimitiveKey& key, const PrimitivePtr& a,
                             int samples) {
  return cache && key.known() ? cache->trajectory(key, a, samples) : a->trajectory(samples);
}

}  // namespace mpseq::primitives
