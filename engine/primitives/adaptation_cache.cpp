#include "engine/primitives/adaptation_cache.hpp"

#include <bit>
#include <vector>

#include "engine/primitives/promp.hpp"

namespace mpseq::primitives {

struct AdaptationCache::Entry {
  std::vector<std::uint64_t> key;  // what was asked, word by word (below)
  Reach reach;
  PrimitivePtr conditioned;
  std::shared_ptr<const Trajectory> trajectory;
};

namespace {

enum class Kind : std::uint64_t { reach = 1, condition = 2, trajectory = 3 };

// What an entry is charged beyond its key and value (map node, order slot, allocations).
constexpr std::size_t kEntryOverhead = 160;

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

// The key below spells out every field of these; a new field must join it, or two different
// questions would share an answer.
static_assert(sizeof(ReachOptions) == 16, "ReachOptions changed: update the reach key");

// [kind, the primitive key's length, its words, the point (when asked about one), ...]: the
// length keeps where the primitive ends and the question starts unambiguous.
std::vector<std::uint64_t> key_of(Kind kind, const PrimitiveKey& a, const Point* p, std::size_t extra) {
  std::vector<std::uint64_t> key;
  key.reserve(2 + a.words().size() + extra + (p ? 4 + 2 * p->dims.size() : 0));
  key.push_back(static_cast<std::uint64_t>(kind));
  key.push_back(a.words().size());
  key.insert(key.end(), a.words().begin(), a.words().end());
  if (p) append_point(key, *p);
  return key;
}

std::uint64_t hash_of(const std::vector<std::uint64_t>& key) {
  WordHash h(key.size());
  for (std::uint64_t w : key) h.add(w);
  return h.value();
}

constexpr auto same_key = [](const auto& kept, const auto& made) { return kept.key == made.key; };

std::size_t primitive_bytes(const Primitive& p) {
  // A conditioned ProMP owns its mean and noise and (unless shared) its covariance: counted whole.
  if (const auto* promp = dynamic_cast<const ProMP*>(&p))
    return static_cast<std::size_t>(promp->mean().size() + promp->noise().size() + promp->cov().size()) *
               sizeof(double) +
           sizeof(ProMP);
  return 1024;
}

std::size_t trajectory_bytes(const Trajectory& t) {
  return static_cast<std::size_t>(t.phase.size() + t.mean.size() + t.std.size()) * sizeof(double) +
         sizeof(Trajectory);
}

}  // namespace

AdaptationCache::AdaptationCache(std::size_t capacity_bytes)
    : memo_(std::make_unique<BoundedMemo<Entry>>(capacity_bytes)) {}

AdaptationCache::~AdaptationCache() = default;

namespace {

// The memo's side of every question: `read` takes the answer from a kept entry (a hit); on a miss
// `compute` fills a fresh entry with it and says what the answer costs beyond the key (nothing is
// kept for an empty optional). Entry is AdaptationCache's private type, deduced here.
template <class Entry, class Read, class Compute>
void ask(BoundedMemo<Entry>& memo, std::vector<std::uint64_t> key, Read&& read, Compute&& compute) {
  const std::uint64_t h = hash_of(key);
  const auto same = [&key](const Entry& e) { return e.key == key; };
  if (memo.find(h, same, read)) return;
  Entry entry;
  const std::optional<std::size_t> answer_bytes = compute(entry);
  if (!answer_bytes) return;
  const std::size_t bytes = key.size() * sizeof(std::uint64_t) + kEntryOverhead + *answer_bytes;
  entry.key = std::move(key);
  memo.insert(h, std::move(entry), bytes, same_key);
}

}  // namespace

Reach AdaptationCache::reach(const PrimitiveKey& id, const PrimitivePtr& a, const Point& p,
                             std::optional<double> phase, const ReachOptions& options) {
  auto key = key_of(Kind::reach, id, &p, 4);
  key.push_back(phase.has_value());
  key.push_back(phase ? bits(*phase) : 0);
  key.push_back(bits(options.k_sigma));
  key.push_back(static_cast<std::uint64_t>(options.metric));
  Reach r;
  ask(
      *memo_, std::move(key), [&r](const Entry& e) { r = e.reach; },
      [&](Entry& e) -> std::optional<std::size_t> {
        r = e.reach = a->reach(p, phase, options);
        return 0;
      });
  return r;
}

Expected<PrimitivePtr> AdaptationCache::condition(const PrimitiveKey& id, const PrimitivePtr& a,
                                                  const Point& p, double phase) {
  auto key = key_of(Kind::condition, id, &p, 1);
  key.push_back(bits(phase));
  Expected<PrimitivePtr> out = PrimitivePtr{};
  ask(
      *memo_, std::move(key), [&out](const Entry& e) { out = e.conditioned; },
      [&](Entry& e) -> std::optional<std::size_t> {
        out = a->condition(p, phase);
        if (!out) return std::nullopt;  // a failed conditioning is reported, not kept
        e.conditioned = *out;
        return primitive_bytes(*e.conditioned);
      });
  return out;
}

Trajectory AdaptationCache::trajectory(const PrimitiveKey& id, const PrimitivePtr& a, int samples) {
  auto key = key_of(Kind::trajectory, id, nullptr, 1);
  key.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(samples)));
  std::shared_ptr<const Trajectory> t;
  ask(
      *memo_, std::move(key), [&t](const Entry& e) { t = e.trajectory; },
      [&](Entry& e) -> std::optional<std::size_t> {
        t = e.trajectory = std::make_shared<const Trajectory>(a->trajectory(samples));
        return trajectory_bytes(*t);
      });
  return *t;
}

MemoStats AdaptationCache::stats() const {
  return memo_->stats();
}

std::size_t AdaptationCache::capacity_bytes() const {
  return memo_->capacity_bytes();
}

}  // namespace mpseq::primitives
