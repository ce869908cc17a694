// Grammar benchmarks: parsing 10-, 100- and 1000-symbol sequences with a 100-rule grammar (right
// and left recursive task loops, ambiguous steps), sampling throughput, and naming places of
// 64 KiB lines (the readers' line:column).
//   build/mpseq_bench --benchmark_filter='Grammar'
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>

#include "engine/core/random.hpp"
#include "engine/derivation/sampler.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/grammar/text_source.hpp"

namespace {

using namespace mpseq::grammar;
using mpseq::derivation::sample;
using mpseq::derivation::sample_one;
using mpseq::derivation::SampleOptions;

// START -> TASK; TASK -> STEP TASK | STEP (or TASK STEP | STEP); STEP -> M0 | … | M19; each Mi has
// four rules over 30 terminals and higher-numbered M's: 103 rules, ambiguous, with unary chains.
Grammar task_grammar(bool left_recursive) {
  mpseq::Random r(2024);
  std::string text = "START -> TASK (1.0)\n";
  text += left_recursive ? "TASK -> TASK STEP (0.98) | STEP (0.02)\n"
                         : "TASK -> STEP TASK (0.98) | STEP (0.02)\n";
  text += "STEP ->";
  for (int i = 0; i < 20; ++i) text += (i ? " | M" : " M") + std::to_string(i) + " (0.05)";
  text += "\n";
  for (int i = 0; i < 20; ++i) {
    text += "M" + std::to_string(i) + " ->";
    for (int k = 0; k < 4; ++k) {
      const int len = 1 + static_cast<int>(r.below(3));
      text += k ? " |" : "";
      for (int s = 0; s < len; ++s) {
        if (i < 19 && k > 0 && r.uniform() < 0.3)
          text +=
              " M" + std::to_string(i + 1 + static_cast<int>(r.below(static_cast<std::uint64_t>(19 - i))));
        else
          text += " t" + std::to_string(r.below(30));
      }
      text += " (0.25)";
    }
    text += "\n";
  }
  auto spec = parse_notation(text);
  auto g = Grammar::build(std::move(*spec));
  return std::move(*g);
}

// A sentence of about `length` terminals: steps sampled from the grammar until there are enough.
std::vector<SymbolId> sentence(const Grammar& g, std::size_t length, std::uint64_t seed) {
  std::vector<SymbolId> out;
  const SymbolId step = *g.find("STEP");
  for (std::uint64_t i = 0; out.size() < length; ++i) {
    // Sample STEP alone: a grammar whose start is STEP shares the rules.
    GrammarSpec spec = g.spec();
    spec.start = {"STEP"};
    static thread_local std::optional<Grammar> steps;
    if (!steps) steps.emplace(std::move(*Grammar::build(spec)));
    mpseq::Random random = mpseq::Random::stream(seed, i);
    auto s = sample_one(*steps, random);
    for (SymbolId t : s->terminals) out.push_back(*g.find(steps->symbol_name(t)));
  }
  (void)step;
  return out;
}

void parse_task(benchmark::State& state, bool left_recursive) {
  const Grammar g = task_grammar(left_recursive);
  const Parser parser(g);
  const auto w = sentence(g, static_cast<std::size_t>(state.range(0)), 1);
  double p = 0;
  std::size_t items = 0;
  for (auto _ : state) {
    auto r = parser.parse(w);
    if (!r || !r->best) state.SkipWithError("sentence not parsed");
    p = r ? r->log_probability : 0;
    items = r ? r->chart_items : 0;
    benchmark::DoNotOptimize(p);
  }
  state.counters["symbols"] = static_cast<double>(w.size());
  state.counters["rules"] = static_cast<double>(g.rules().size());
  state.counters["chart_items"] = static_cast<double>(items);
  state.counters["log_p"] = p;
}

void BM_GrammarParseRightRecursive(benchmark::State& state) {
  parse_task(state, false);
}
void BM_GrammarParseLeftRecursive(benchmark::State& state) {
  parse_task(state, true);
}
BENCHMARK(BM_GrammarParseRightRecursive)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrammarParseLeftRecursive)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_GrammarSamplePaperGrammar4(benchmark::State& state) {
  auto spec = parse_notation(
      "START -> MOVE (1.00)\nMOVE -> pick_near TO (0.40) | pick_far TO (0.60)\n"
      "TO -> LEFT home (0.47) | RIGHT home (0.53)\nLEFT -> close place_left open (1.00)\n"
      "RIGHT -> close place_right open (1.00)\n");
  const Grammar g = std::move(*Grammar::build(std::move(*spec)));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto s = sample(g, 1000, seed++);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
}
BENCHMARK(BM_GrammarSamplePaperGrammar4)->Unit(benchmark::kMillisecond);

void BM_GrammarSampleTaskGrammar(benchmark::State& state) {
  const Grammar g = task_grammar(false);
  SampleOptions options;
  options.max_depth = 2000;
  std::uint64_t seed = 0;
  std::size_t terminals = 0;
  for (auto _ : state) {
    auto s = sample(g, 100, seed++, options);
    if (!s)
      state.SkipWithError("sampling failed");
    else
      for (const auto& x : *s) terminals += x.terminals.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 100);
  state.counters["terminals_per_sample"] =
      static_cast<double>(terminals) / static_cast<double>(state.iterations() * 100);
}
BENCHMARK(BM_GrammarSampleTaskGrammar)->Unit(benchmark::kMillisecond);

// Sampling with user attributes (the search with chronological backtracking): aⁿbⁿcⁿ, whose B and C
// prune every rule but the one matching the count.
void BM_GrammarSampleAnbncn(benchmark::State& state) {
  std::ifstream in(std::string(MPSEQ_SOURCE_DIR) + "/examples/anbncn/anbncn.txt");
  std::stringstream text;
  text << in.rdbuf();
  const Grammar g = std::move(*Grammar::build(std::move(*parse_notation(text.str()))));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto s = sample(g, 1000, seed++);
    if (!s) state.SkipWithError("sampling failed");
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
}
BENCHMARK(BM_GrammarSampleAnbncn)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// The worst case of a chart parser: S -> S S | a, every bracketing a parse (Catalan many), cubic work.
void BM_GrammarParseFullyAmbiguous(benchmark::State& state) {
  auto spec = parse_notation("S -> S S (0.4) | a (0.6)\n");
  const Grammar g = std::move(*Grammar::build(std::move(*spec)));
  const std::vector<SymbolId> w(static_cast<std::size_t>(state.range(0)), *g.find("a"));
  const Parser parser(g);
  for (auto _ : state) {
    auto r = parser.parse(w);
    if (!r) state.SkipWithError("parse failed");
    benchmark::DoNotOptimize(r);
  }
  state.counters["symbols"] = static_cast<double>(w.size());
}
BENCHMARK(BM_GrammarParseFullyAmbiguous)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// 16 lines of limits::kMaxLineBytes, a third of their characters two bytes long, and a place every
// 256 bytes of each (256 places a line): what a reader pays to name every symbol of the longest lines.
struct LongLines {
  std::string document;
  std::vector<std::size_t> offsets;
  LongLines() {
    std::string line;
    for (std::size_t k = 0; line.size() + 2 <= limits::kMaxLineBytes; ++k) line += k % 3 ? "a" : "\xC3\xA9";
    for (int i = 0; i < 16; ++i) document += line + "\n";
    for (std::size_t at = 0; at < line.size(); at += 256) offsets.push_back(at);
  }
};

// From the text's table: at most two blocks counted per place, wherever it lies on the line.
void BM_GrammarSourceTextLocation64KiBLines(benchmark::State& state) {
  const LongLines text;
  const auto source = split_source(text.document);
  if (!source) return state.SkipWithError("the document does not split");
  for (auto _ : state)
    for (const SourceLine& line : source->lines())
      for (std::size_t at : text.offsets) benchmark::DoNotOptimize(source->location(line, at));
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * source->lines().size() * text.offsets.size()));
}
BENCHMARK(BM_GrammarSourceTextLocation64KiBLines)->Unit(benchmark::kMillisecond);

// The same places counted from each line's start (the free location()): the cost grows with the
// place's column, so a line's places cost its length times their number.
void BM_GrammarLineStartLocation64KiBLines(benchmark::State& state) {
  const LongLines text;
  const auto source = split_source(text.document);
  if (!source) return state.SkipWithError("the document does not split");
  for (auto _ : state)
    for (const SourceLine& line : source->lines())
      for (std::size_t at : text.offsets) benchmark::DoNotOptimize(location(line, at));
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * source->lines().size() * text.offsets.size()));
}
BENCHMARK(BM_GrammarLineStartLocation64KiBLines)->Unit(benchmark::kMillisecond);

}  // namespace
