#include "engine/primitives/adaptation_cache.hpp"

#include <bit>
#include <vector>

#include "engine/primitives/promp.hpp"

namespace mpseq::primitives {

struct AdaptationCache::Entry {
  std::vector<std::uint64_t> key;  // what was asked, word by word (below)
  // The primitive asked, watched rather than kept: an inline library's primitives die with their
  // request, and an entry must neither keep them nor answer for a new one at their address.
  std::weak_ptr<const Primitive> primitive;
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

// The keys below spell out every field of these; a new field must join its key, or two different
// questions would share an answer.
static_assert(sizeof(ReachOptions) == 16, "ReachOptions changed: update the reach key");
static_assert(sizeof(Point) ==
                  sizeof(std::vector<int>) + sizeof(Eigen::VectorXd) + sizeof(std::optional<double>),
              "Point changed: update key_of");

// [kind, primitive address, ...]: the point is its dimension count, dimensions, values' bits and
// noise; a number's bits, not its value, so -0.0 and 0.0 are different keys (a miss, never wrong).
std::vector<std::uint64_t> key_of(Kind kind, const PrimitivePtr& a, const Point* p, std::size_t extra) {
  std::vector<std::uint64_t> key;
  key.reserve(2 + extra + (p ? 3 + 2 * p->dims.size() : 0));
  key.push_back(static_cast<std::uint64_t>(kind));
  key.push_back(static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(a.get())));
  if (p) {
    key.push_back(p->dims.size());
    for (int d : p->dims) key.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(d)));
    for (Eigen::Index i = 0; i < p->values.size(); ++i) key.push_back(bits(p->values[i]));
    key.push_back(p->noise.has_value());
    key.push_back(p->noise ? bits(*p->noise) : 0);
  }
  return key;
}

std::uint64_t hash_of(const std::vector<std::uint64_t>& key) {
  WordHash h(key.size());
  for (std::uint64_t w : key) h.add(w);
  return h.value();
}

// The same control block: the same object, since a watched block is never reused (no lock, so no
// contended reference count on a library primitive every thread asks).
template <class A, class B>
bool same_owner(const A& a, const B& b) {
  return !a.owner_before(b) && !b.owner_before(a);
}

constexpr auto same_key = [](const auto& kept, const auto& made) {
  return kept.key == made.key && same_owner(kept.primitive, made.primitive);
};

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
void ask(BoundedMemo<Entry>& memo, std::vector<std::uint64_t> key, const PrimitivePtr& a, Read&& read,
         Compute&& compute) {
  const std::uint64_t h = hash_of(key);
  const auto same = [&key, &a](const Entry& e) { return e.key == key && same_owner(e.primitive, a); };
  if (memo.find(h, same, read)) return;
  Entry entry;
  const std::optional<std::size_t> answer_bytes = compute(entry);
  if (!answer_bytes) return;
  const std::size_t bytes = key.size() * sizeof(std::uint64_t) + kEntryOverhead + *answer_bytes;
  entry.key = std::move(key);
  entry.primitive = a;
  memo.insert(h, std::move(entry), bytes, same_key);
}

}  // namespace

Reach AdaptationCache::reach(const PrimitivePtr& a, const Point& p, std::optional<double> phase,
                             const ReachOptions& options) {
  auto key = key_of(Kind::reach, a, &p, 4);
  key.push_back(phase.has_value());
  key.push_back(phase ? bits(*phase) : 0);
  key.push_back(bits(options.k_sigma));
  key.push_back(static_cast<std::uint64_t>(options.metric));
  Reach r;
  ask(
      *memo_, std::move(key), a, [&r](const Entry& e) { r = e.reach; },
      [&](Entry& e) -> std::optional<std::size_t> {
        r = e.reach = a->reach(p, phase, options);
        return 0;
      });
  return r;
}

Expected<PrimitivePtr> AdaptationCache::condition(const PrimitivePtr& a, const Point& p, double phase) {
  auto key = key_of(Kind::condition, a, &p, 1);
  key.push_back(bits(phase));
  Expected<PrimitivePtr> out = PrimitivePtr{};
  ask(
      *memo_, std::move(key), a, [&out](const Entry& e) { out = e.conditioned; },
      [&](Entry& e) -> std::optional<std::size_t> {
        out = a->condition(p, phase);
        if (!out) return std::nullopt;  // a failed conditioning is reported, not kept
        e.conditioned = *out;
        return primitive_bytes(*e.conditioned);
      });
  return out;
}

Trajectory AdaptationCache::trajectory(const PrimitivePtr& a, int samples) {
  auto key = key_of(Kind::trajectory, a, nullptr, 1);
  key.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(samples)));
  std::shared_ptr<const Trajectory> t;
  ask(
      *memo_, std::move(key), a, [&t](const Entry& e) { t = e.trajectory; },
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
