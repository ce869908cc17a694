// The adaptation cache answers what the primitive itself answers, bit for bit; it tells apart every
// input (point, dimensions, noise, phase, options, sample count, primitive, library content); it
// keys by what a primitive is, not where it lives (equal content shares, a reload hits, an address
// reused by another primitive does not); it stays within its capacity; and threads share it safely.
#include "engine/primitives/adaptation_cache.hpp"

#include <gtest/gtest.h>

#include <new>
#include <thread>
#include <vector>

#include "engine/primitives/preparation.hpp"
#include "primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

using testing::make_point;
using testing::random_promp;

void expect_same_reach(const Reach& a, const Reach& b) {
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.reachable, b.reachable);
  EXPECT_EQ(a.worst_dim, b.worst_dim);
}

void expect_same_trajectory(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.std, b.std);
}

// Two primitives alike when their means and covariances are the same bits.
void expect_same_promp(const PrimitivePtr& a, const PrimitivePtr& b) {
  const auto* x = dynamic_cast<const ProMP*>(a.get());
  const auto* y = dynamic_cast<const ProMP*>(b.get());
  ASSERT_TRUE(x && y);
  EXPECT_EQ(x->mean(), y->mean());
  EXPECT_EQ(x->cov(), y->cov());
}

PrimitiveKey conditioned(PrimitiveKey key, const Point& p, double phase) {
  key.condition(p, phase);
  return key;
}

class AdaptationCacheTest : public ::testing::Test {
 protected:
  Random rng{7};
  std::shared_ptr<const ProMP> source = random_promp(rng, 3, 6);
  PrimitivePtr promp = source;
  PrimitiveKey key{"library-a", "reach"};
  Point target = make_point({0, 2}, {0.3, -0.2});
  ReachOptions options{2.0, Metric::per_dimension};
};

TEST_F(AdaptationCacheTest, AnswersWhatThePrimitiveAnswers) {
  AdaptationCache cache(64 << 20);
  for (int round = 0; round < 2; ++round) {
    expect_same_reach(cache.reach(key, promp, target, std::nullopt, options),
                      promp->reach(target, std::nullopt, options));
    expect_same_reach(cache.reach(key, promp, target, 0.4, options), promp->reach(target, 0.4, options));
    auto cached = cache.condition(key, promp, target, 0.4);
    auto direct = promp->condition(target, 0.4);
    ASSERT_TRUE(cached && direct);
    expect_same_promp(*cached, *direct);
    expect_same_trajectory(cache.trajectory(conditioned(key, target, 0.4), *cached, 20),
                           (*direct)->trajectory(20));
  }
  const auto s = cache.stats();
  EXPECT_EQ(s.misses, 4u);  // reach twice, condition, trajectory: computed in the first round only
  EXPECT_EQ(s.hits, 4u);
  EXPECT_EQ(s.entries, 4u);
  EXPECT_GT(s.bytes, 0u);
}

TEST_F(AdaptationCacheTest, AHitIsTheVeryPrimitiveConditionedBefore) {
  AdaptationCache cache(64 << 20);
  auto first = cache.condition(key, promp, target, 0.4);
  auto second = cache.condition(key, promp, target, 0.4);
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->get(), second->get());
  // ... so a chain of conditionings hits at every link.
  const PrimitiveKey link = conditioned(key, target, 0.4);
  auto a = cache.condition(link, *first, make_point({1}, {0.1}), 0.9);
  auto b = cache.condition(link, *second, make_point({1}, {0.1}), 0.9);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->get(), b->get());
}

TEST_F(AdaptationCacheTest, EveryInputIsPartOfTheKey) {
  AdaptationCache cache(64 << 20);
  const PrimitivePtr other = random_promp(rng, 3, 6);
  Point noisy = target;
  noisy.noise = 1e-3;
  const std::vector<Point> points = {target,
                                     make_point({0, 2}, {0.3, -0.2000001}),
                                     make_point({0, 1}, {0.3, -0.2}),
                                     make_point({0, 1, 2}, {0.3, 0.0, -0.2}),
                                     noisy,
                                     make_point({0, 2}, {-0.0, -0.2}),
                                     make_point({0, 2}, {0.0, -0.2})};
  const std::vector<ReachOptions> all_options = {
      options, {2.5, Metric::per_dimension}, {2.0, Metric::mahalanobis}};
  // The same primitive under another name, the other one in another library, and a primitive
  // conditioned once (its key one conditioning longer).
  const PrimitivePtr once = *promp->condition(target, 0.25);
  const std::vector<std::pair<PrimitiveKey, PrimitivePtr>> asked_about = {
      {key, promp},
      {PrimitiveKey("library-a", "reach2"), promp},
      {PrimitiveKey("library-b", "reach"), other},
      {conditioned(key, target, 0.25), once}};
  std::size_t asked = 0;
  for (const auto& [k, a] : asked_about)
    for (const auto& p : points) {
      for (const auto& o : all_options)
        for (std::optional<double> phase :
             {std::optional<double>{}, std::optional<double>{0.0}, std::optional<double>{0.5}}) {
          expect_same_reach(cache.reach(k, a, p, phase, o), a->reach(p, phase, o));
          ++asked;
        }
      for (double phase : {0.25, 0.75}) {
        auto cached = cache.condition(k, a, p, phase);
        auto direct = a->condition(p, phase);
        ASSERT_TRUE(cached && direct);
        expect_same_promp(*cached, *direct);
        ++asked;
      }
    }
  for (int samples : {10, 11}) {
    expect_same_trajectory(cache.trajectory(key, promp, samples), promp->trajectory(samples));
    ++asked;
  }
  const auto s = cache.stats();
  EXPECT_EQ(s.hits, 0u) << "two different questions shared an entry";
  EXPECT_EQ(s.misses, asked);
  EXPECT_EQ(s.entries, asked);
}

TEST_F(AdaptationCacheTest, AFailedConditioningIsReportedAndNotKept) {
  AdaptationCache cache(64 << 20);
  const Point outside = make_point({5}, {0.0});  // the primitive has 3 dimensions
  auto direct = promp->condition(outside, 0.5);
  ASSERT_FALSE(direct);
  for (int round = 0; round < 2; ++round) {
    auto cached = cache.condition(key, promp, outside, 0.5);
    ASSERT_FALSE(cached);
    EXPECT_EQ(cached.error().message, direct.error().message);
  }
  EXPECT_EQ(cache.stats().entries, 0u);
  EXPECT_EQ(cache.stats().misses, 2u);
}

// Two libraries loaded from the same content (their own objects, their own addresses) are one
// library to the cache: the second meets the first one's answers, and they are its own answers.
TEST_F(AdaptationCacheTest, TwoLibrariesWithTheSameContentShareEntries) {
  const auto load = [&] {
    Library model;
    model.name = "same";
    model.dims = {"x", "y", "z"};
    model.primitives["reach"] = promp;
    return prepare(std::move(model), "content-1");
  };
  const auto first = load(), second = load();
  ASSERT_NE(first->find("reach").get(), second->find("reach").get());
  AdaptationCache cache(64 << 20);
  auto a = cache.condition(first->key("reach"), first->find("reach"), target, 0.4);
  const auto before = cache.stats();
  auto b = cache.condition(second->key("reach"), second->find("reach"), target, 0.4);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(cache.stats().hits, before.hits + 1);
  EXPECT_EQ(a->get(), b->get());
  expect_same_promp(*b, *second->find("reach")->condition(target, 0.4));
}

// The same primitive name in libraries of different content never shares an answer, even when
// the libraries are built one after the other in the same memory.
TEST_F(AdaptationCacheTest, DifferentContentNeverCollides) {
  AdaptationCache cache(64 << 20);
  for (int i = 0; i < 20; ++i) {
    Random r(100 + static_cast<std::uint64_t>(i));
    Library model;
    model.dims = {"x", "y", "z"};
    model.primitives["reach"] = random_promp(r, 3, 6);
    const auto library = prepare(std::move(model), "content-" + std::to_string(i));
    const PrimitivePtr p = library->find("reach");
    expect_same_reach(cache.reach(library->key("reach"), p, target, std::nullopt, options),
                      p->reach(target, std::nullopt, options));
    auto cached = cache.condition(library->key("reach"), p, target, 0.4);
    ASSERT_TRUE(cached);
    expect_same_promp(*cached, *p->condition(target, 0.4));
  }
  EXPECT_EQ(cache.stats().hits, 0u);
}

// A library dropped and loaded again (a new object, wherever the allocator puts it) meets the
// answers its first load left, and they are the reloaded primitive's own.
TEST_F(AdaptationCacheTest, AReloadedLibraryAtANewAddressStillHits) {
  AdaptationCache cache(64 << 20);
  const auto load = [&] {
    Library model;
    model.dims = {"x", "y", "z"};
    model.primitives["reach"] =
        ProMP::create(source->basis(), 3, source->mean(), source->cov(), source->noise()).value();
    return prepare(std::move(model), "content-reloaded");
  };
  auto library = load();
  const Reach first =
      cache.reach(library->key("reach"), library->find("reach"), target, std::nullopt, options);
  const std::weak_ptr<const Library> gone = library;
  library.reset();
  ASSERT_TRUE(gone.expired());
  const auto reloaded = load();
  const auto before = cache.stats();
  const Reach again =
      cache.reach(reloaded->key("reach"), reloaded->find("reach"), target, std::nullopt, options);
  EXPECT_EQ(cache.stats().hits, before.hits + 1);
  expect_same_reach(again, first);
  expect_same_reach(again, reloaded->find("reach")->reach(target, std::nullopt, options));
}

// A library without a content id has no key: the cache is never asked about it.
TEST_F(AdaptationCacheTest, AnUnknownKeyGoesStraightToThePrimitive) {
  AdaptationCache cache(64 << 20);
  Library model;
  model.primitives["reach"] = promp;
  EXPECT_FALSE(model.key("reach").known());
  for (int round = 0; round < 2; ++round) {
    expect_same_reach(reach(&cache, model.key("reach"), promp, target, std::nullopt, options),
                      promp->reach(target, std::nullopt, options));
    auto c = condition(&cache, model.key("reach"), promp, target, 0.4);
    ASSERT_TRUE(c);
    expect_same_trajectory(trajectory(&cache, model.key("reach"), *c, 20), (*c)->trajectory(20));
  }
  EXPECT_EQ(cache.stats().hits + cache.stats().misses, 0u);
}

// A primitive whose reach answers the distance it was made with.
class FixedReach final : public Primitive {
 public:
  explicit FixedReach(double distance) : distance_(distance) {}
  std::string_view type() const override { return "fixed"; }
  int dims() const override { return 1; }
  Gaussian state(double) const override {
    return {Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1)};
  }
  Reach reach(const Point&, std::optional<double> phase, const ReachOptions&) const override {
    return Reach{phase.value_or(0.5), distance_, distance_ <= 2.0, 0};
  }
  Expected<PrimitivePtr> condition(const Point&, double) const override {
    return Error{ErrorCode::invalid_input, "fixed", {}};
  }
  Eigen::VectorXd endpoint() const override { return Eigen::VectorXd::Zero(1); }
  Trajectory trajectory(int) const override { return {}; }
  Trajectory trajectory_at(const std::vector<double>&) const override { return {}; }

 private:
  double distance_;
};

// The address decides nothing: a primitive of other content made where a dead one lived gets its
// own answer, and a reach answer does not keep its primitive alive. Both are built in the same
// storage (with a deleter that only destroys), so the address is reused whatever the allocator
// does: glibc would hand a freed block straight back, but ASan quarantines it.
TEST_F(AdaptationCacheTest, ANewPrimitiveAtADeadOnesAddressGetsItsOwnAnswer) {
  AdaptationCache cache(64 << 20);
  const Point p = make_point({0}, {0.0});
  alignas(FixedReach) unsigned char storage[sizeof(FixedReach)];
  const auto destroy = [](const Primitive* q) { q->~Primitive(); };
  for (int i = 0; i < 20; ++i) {
    PrimitivePtr first(new (storage) FixedReach(1.0 + i), destroy);
    const std::weak_ptr<const Primitive> watch = first;
    EXPECT_EQ(
        cache.reach(PrimitiveKey("first-" + std::to_string(i), "fixed"), first, p, 0.5, options).distance,
        1.0 + i);
    first.reset();
    EXPECT_TRUE(watch.expired()) << "the cache kept a primitive alive";
    const PrimitivePtr second(new (storage) FixedReach(100.0 + i), destroy);
    ASSERT_EQ(static_cast<const void*>(second.get()), static_cast<const void*>(storage));
    EXPECT_EQ(
        cache.reach(PrimitiveKey("second-" + std::to_string(i), "fixed"), second, p, 0.5, options).distance,
        100.0 + i)
        << "answered for the dead primitive";
  }
  EXPECT_EQ(cache.stats().hits, 0u);
}

TEST_F(AdaptationCacheTest, StaysWithinItsCapacity) {
  constexpr std::size_t kCapacity = 16 << 10;  // 1 KiB a shard: a few reach answers each
  AdaptationCache cache(kCapacity);
  for (int i = 0; i < 500; ++i) {
    const Point p = make_point({0}, {0.001 * i});
    expect_same_reach(cache.reach(key, promp, p, 0.5, options), promp->reach(p, 0.5, options));
  }
  const auto s = cache.stats();
  EXPECT_LE(s.bytes, kCapacity);
  EXPECT_GT(s.evictions, 0u);
  EXPECT_LT(s.entries, 500u);
  EXPECT_EQ(s.entries + s.evictions, 500u);
  // A conditioned primitive larger than a shard is answered and not kept.
  auto conditioned = cache.condition(key, promp, target, 0.5);
  ASSERT_TRUE(conditioned);
  expect_same_promp(*conditioned, *promp->condition(target, 0.5));
  EXPECT_EQ(cache.stats().entries, s.entries);
}

TEST_F(AdaptationCacheTest, FourThreadsShareOneCache) {
  AdaptationCache cache(64 << 20);
  std::vector<Point> points;
  for (int i = 0; i < 8; ++i) points.push_back(make_point({0, 1}, {0.05 * i, -0.05 * i}));
  std::vector<PrimitivePtr> direct;
  for (const auto& p : points) direct.push_back(*promp->condition(p, 0.6));
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 50; ++round)
        for (std::size_t i = 0; i < points.size(); ++i) {
          const auto& p = points[(i + static_cast<std::size_t>(t)) % points.size()];
          const auto& d = direct[(i + static_cast<std::size_t>(t)) % points.size()];
          auto c = cache.condition(key, promp, p, 0.6);
          const auto* x = c ? dynamic_cast<const ProMP*>(c->get()) : nullptr;
          const auto* y = dynamic_cast<const ProMP*>(d.get());
          if (!x || x->mean() != y->mean() || x->cov() != y->cov()) ++wrong[static_cast<std::size_t>(t)];
          const Reach a = cache.reach(conditioned(key, p, 0.6), *c, p, std::nullopt, options);
          const Reach b = (*c)->reach(p, std::nullopt, options);
          if (a.phase != b.phase || a.distance != b.distance) ++wrong[static_cast<std::size_t>(t)];
        }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong, std::vector<int>(4, 0));
  const auto s = cache.stats();
  EXPECT_EQ(s.hits + s.misses, 4u * 50u * 8u * 2u);
  EXPECT_GE(s.hits, 4u * 50u * 8u * 2u - 4u * 16u);  // at most every thread computes each answer once
}

}  // namespace
}  // namespace mpseq::primitives
