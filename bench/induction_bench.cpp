// Grammar induction time (issue 17): induce() with its default options on demonstrations sampled
// from a pick-and-place task grammar (choices of pick and place, an inspection step, a repeated
// step), by the number of demonstrations (length <= 15) and by their length (100 of one length).
// Corpora are drawn once per argument; every iteration learns from the same one (induce() is
// deterministic for a seed, so each does the same work).
//   build/bench/mpseq_bench --benchmark_filter=Induce --benchmark_min_time=0.1
// The target: 200 demonstrations of length <= 15 learn in <= 2 s on one core.
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <utility>

#include "engine/core/random.hpp"
#include "engine/derivation/sampler.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/induction/induce.hpp"

namespace {

using namespace mpseq;

// A task: one or more steps, then home. A step picks (near or far), closes, places (left or right)
// and opens, or inspects. Its length is 1 + 4·picks + inspections. `repeat` is the probability of
// another step; the language does not depend on it.
grammar::Grammar task_grammar(double repeat) {
  const std::string text = "START -> TASK home (1.0)\nTASK -> STEP (" + std::to_string(1.0 - repeat) +
                           ") | STEP TASK (" + std::to_string(repeat) +
                           ")\n"
                           "STEP -> PICK close PLACE open (0.8) | inspect (0.2)\n"
                           "PICK -> pick_near (0.5) | pick_far (0.5)\n"
                           "PLACE -> place_left (0.4) | place_right (0.6)\n";
  auto spec = grammar::parse_notation(text);
  return std::move(*grammar::Grammar::build(std::move(*spec)));
}

// `n` demonstrations whose length passes `keep`, drawn from stream i of seed 17 in turn.
template <typename Keep>
induction::SequenceCorpus demonstrations(const grammar::Grammar& g, std::size_t n, Keep keep) {
  induction::SequenceCorpus corpus;
  for (std::uint64_t i = 0; corpus.sequences.size() < n && i < 10'000'000; ++i) {
    Random random = Random::stream(17, i);
    auto s = derivation::sample_one(g, random);
    if (!s || !keep(s->terminals.size())) continue;
    induction::DemonstratedSequence d;
    for (auto t : s->terminals) d.terminals.push_back(g.symbol_name(t));
    d.where = std::to_string(corpus.sequences.size() + 1);
    corpus.sequences.push_back(std::move(d));
  }
  return corpus;
}

void induce_corpus(benchmark::State& state, const induction::SequenceCorpus& corpus) {
  induction::InductionReport report;
  for (auto _ : state) {
    auto result = induction::induce(corpus);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      break;
    }
    report = result->report;
    benchmark::DoNotOptimize(result);
  }
  std::size_t symbols = 0;
  for (const auto& s : corpus.sequences) symbols += s.terminals.size();
  state.counters["demos"] = static_cast<double>(corpus.sequences.size());
  state.counters["mean_len"] = static_cast<double>(symbols) / static_cast<double>(corpus.sequences.size());
  state.counters["distinct"] = static_cast<double>(report.distinct);
  state.counters["proposals"] = static_cast<double>(report.proposals);
  state.counters["rules"] = static_cast<double>(report.rules);
}

// By number: demonstrations of length <= 15 (one to three picks and places, inspections between).
void BM_Induce(benchmark::State& state) {
  static std::map<std::size_t, induction::SequenceCorpus> corpora;
  const auto n = static_cast<std::size_t>(state.range(0));
  if (!corpora.count(n))
    corpora[n] = demonstrations(task_grammar(0.5), n, [](std::size_t len) { return len <= 15; });
  induce_corpus(state, corpora[n]);
}
BENCHMARK(BM_Induce)->ArgName("demos")->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(
    benchmark::kMillisecond);

// By length: 100 demonstrations of exactly `length` terminals, from the grammar with the repeat
// probability that makes `length` the mean (a step is 3.4 terminals on average); and 200 of length
// 15, the worst case of the target's bound.
void BM_InduceFixedLength(benchmark::State& state) {
  static std::map<std::pair<std::size_t, std::size_t>, induction::SequenceCorpus> corpora;
  const auto length = static_cast<std::size_t>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  if (!corpora.count({length, n})) {
    const double steps = static_cast<double>(length - 1) / 3.4;
    const double repeat = steps > 1.0 ? 1.0 - 1.0 / steps : 0.1;
    corpora[{length, n}] =
        demonstrations(task_grammar(repeat), n, [&](std::size_t len) { return len == length; });
  }
  induce_corpus(state, corpora[{length, n}]);
}
BENCHMARK(BM_InduceFixedLength)
    ->ArgNames({"length", "demos"})
    ->Args({5, 100})
    ->Args({10, 100})
    ->Args({15, 100})
    ->Args({20, 100})
    ->Args({30, 100})
    ->Args({15, 200})
    ->Unit(benchmark::kMillisecond);

}  // namespace
