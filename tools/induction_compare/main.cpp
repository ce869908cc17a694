// induction_compare: grammar induction against the learners that bracket it (issue 17) on the four
// recovery cases of tests/induction/recovery_test.cpp, as the markdown table of bench/RESULTS.md.
//
//   build/tools/induction_compare/induction_compare [--samples N] [--seed S]
//
// Learners: induce() with its default options, memorise and bigram (engine/induction/baselines.hpp),
// and SEQUITUR (engine/induction/sequitur.hpp). Per case and learner:
//   precision  the share of N sentences (default 2000) sampled from the learned grammar with seed S
//              (default 777, the tests' seed) that the true grammar accepts
//   recall     the share of the case's held-out sentences the learned grammar parses
// The project's sampler and Earley parser are the judges, as in the tests. Everything is seeded:
// two runs print the same tables (bar the induction times).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/derivation/sampler.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/induction/baselines.hpp"
#include "engine/induction/induce.hpp"
#include "engine/induction/sequitur.hpp"

namespace {

using namespace mpseq;
using Sentence = std::vector<std::string>;

Sentence words(const std::string& line) {
  std::istringstream in(line);
  Sentence out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "induction_compare: " << what << "\n";
  std::exit(1);
}

grammar::Grammar load(const std::string& text) {
  auto spec = grammar::parse_notation(text);
  if (!spec) fail("a true grammar does not read: " + spec.error().message);
  auto g = grammar::Grammar::build(std::move(*spec));
  if (!g) fail("a true grammar does not build: " + g.error().message);
  return std::move(*g);
}

// Deep enough for the longest sentence a bigram chain or a recursion draws in 2000 samples.
derivation::SampleOptions deep() {
  derivation::SampleOptions o;
  o.max_depth = derivation::limits::kMaxSampleDepth;
  return o;
}

std::vector<Sentence> sample_sentences(const grammar::Grammar& g, std::size_t n, std::uint64_t seed) {
  auto samples = derivation::sample(g, n, seed, deep());
  if (!samples) fail("sampling " + g.name() + ": " + samples.error().message);
  std::vector<Sentence> out;
  for (const auto& s : *samples) {
    Sentence w;
    for (auto t : s.terminals) w.push_back(g.symbol_name(t));
    out.push_back(std::move(w));
  }
  return out;
}

bool accepts(const grammar::Parser& parser, const grammar::Grammar& g, const Sentence& s) {
  auto symbols = grammar::to_sequence(g, s);
  if (!symbols) return false;  // a terminal the grammar does not know
  auto parsed = parser.parse(*symbols);
  return parsed && parsed->probability > 0.0;
}

induction::SequenceCorpus corpus_of(const std::vector<Sentence>& sentences) {
  induction::SequenceCorpus c;
  for (std::size_t k = 0; k < sentences.size(); ++k)
    c.sequences.push_back({sentences[k], 1, std::to_string(k + 1)});
  return c;
}

struct Case {
  std::string name;
  std::string truth;  // the true grammar, in the notation
  std::vector<Sentence> demonstrations;
  std::vector<Sentence> held_out;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  {
    // The paper's grammar (4) from 60 of its samples; held out: its four sentences (all of them).
    Case c{"grammar (4), 60 samples",
           R"(
START -> MOVE (1.00)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
)",
           {},
           {}};
    const auto truth = load(c.truth);
    c.demonstrations = sample_sentences(truth, 60, 4);
    std::set<Sentence> all;
    for (const auto& s : sample_sentences(truth, 500, 9)) all.insert(s);
    c.held_out.assign(all.begin(), all.end());
    out.push_back(std::move(c));
  }
  {
    // 2 × 3 × 2 independent choices, 8 combinations demonstrated 5 times each, 4 held out.
    Case c{"2×3×2 choices, 4 left out",
           "START -> A close B C open home (1.00)\nA -> pick_a (0.5) | pick_b (0.5)\n"
           "B -> move_x (0.34) | move_y (0.33) | move_z (0.33)\nC -> place_l (0.5) | place_r (0.5)\n",
           {},
           {}};
    std::size_t k = 0;
    for (const auto& a : {"pick_a", "pick_b"})
      for (const auto& b : {"move_x", "move_y", "move_z"})
        for (const auto& p : {"place_l", "place_r"}) {
          const Sentence s{a, "close", b, p, "open", "home"};
          if (k++ % 3 == 1)
            c.held_out.push_back(s);
          else
            for (int rep = 0; rep < 5; ++rep) c.demonstrations.push_back(s);
        }
    out.push_back(std::move(c));
  }
  {
    // (pick place)^k home for k = 1..3, 10 times each; held out k = 4, 5.
    Case c{"repetition k≤3 → k=4,5",
           "START -> R home (1.00)\nR -> pick place (0.5) | pick place R (0.5)\n",
           {},
           {}};
    for (int k = 1; k <= 5; ++k) {
      std::string line;
      for (int i = 0; i < k; ++i) line += "pick place ";
      line += "home";
      if (k <= 3)
        for (int rep = 0; rep < 10; ++rep) c.demonstrations.push_back(words(line));
      else
        c.held_out.push_back(words(line));
    }
    out.push_back(std::move(c));
  }
  {
    // a^n b^n for n = 1..4, 10 times each; held out n = 5, 6.
    Case c{"aⁿbⁿ n≤4 → n=5,6", "START -> A (1.00)\nA -> a b (0.7) | a A b (0.3)\n", {}, {}};
    for (int n = 1; n <= 6; ++n) {
      std::string line;
      for (int i = 0; i < n; ++i) line += "a ";
      for (int i = 0; i < n; ++i) line += "b ";
      if (n <= 4)
        for (int rep = 0; rep < 10; ++rep) c.demonstrations.push_back(words(line));
      else
        c.held_out.push_back(words(line));
    }
    out.push_back(std::move(c));
  }
  return out;
}

struct Learner {
  std::string name;
  std::function<grammar::GrammarSpec(const induction::SequenceCorpus&)> learn;
};

struct Outcome {
  double precision = 0.0, recall = 0.0;
  std::size_t rules = 0;
  double seconds = 0.0;
};

std::string fixed(double v, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t samples = 2000;
  std::uint64_t seed = 777;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" && i + 1 < argc)
      samples = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--seed" && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::cerr << "usage: induction_compare [--samples N] [--seed S]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  if (auto problems = derivation::check_sample(samples, deep()); !problems.empty())
    fail("--samples " + problems.front().message);

  const std::vector<Learner> learners = {
      {"induce",
       [](const induction::SequenceCorpus& c) {
         auto r = induction::induce(c);
         if (!r) fail("induce: " + r.error().message);
         return r->grammar;
       }},
      {"memorise", [](const induction::SequenceCorpus& c) { return induction::memorise(c); }},
      {"bigram", [](const induction::SequenceCorpus& c) { return induction::bigram(c); }},
      {"sequitur", [](const induction::SequenceCorpus& c) { return induction::sequitur(c); }},
  };

  std::vector<std::string> names;
  std::vector<std::vector<Outcome>> table;
  for (const auto& c : cases()) {
    const auto truth = load(c.truth);
    const grammar::Parser truth_parser(truth);
    const auto corpus = corpus_of(c.demonstrations);
    names.push_back(c.name);
    auto& row = table.emplace_back();
    for (const auto& learner : learners) {
      Outcome o;
      const auto start = std::chrono::steady_clock::now();
      auto spec = learner.learn(corpus);
      o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      o.rules = spec.rules.size();
      auto built = grammar::Grammar::build(spec);
      if (!built) fail(learner.name + " on " + c.name + ": " + built.error().message);
      const auto& learned = *built;
      const grammar::Parser parser(learned);
      std::size_t ok = 0;
      for (const auto& s : sample_sentences(learned, samples, seed)) ok += accepts(truth_parser, truth, s);
      o.precision = static_cast<double>(ok) / static_cast<double>(samples);
      ok = 0;
      for (const auto& s : c.held_out) ok += accepts(parser, learned, s);
      o.recall = static_cast<double>(ok) / static_cast<double>(c.held_out.size());
      row.push_back(o);
      if (std::getenv("INDUCTION_COMPARE_GRAMMARS"))
        std::cerr << "## " << learner.name << " on " << c.name << "\n"
                  << grammar::print_notation(spec) << "\n";
    }
  }

  std::cout
      << "Precision (share of " << samples << " sentences sampled from the learned grammar, seed " << seed
      << ", that the true grammar accepts) / recall (share of the held-out sentences the learned grammar "
         "parses):\n\n| case |";
  for (const auto& l : learners) std::cout << " " << l.name << " |";
  std::cout << "\n|---|";
  for (std::size_t k = 0; k < learners.size(); ++k) std::cout << "---|";
  std::cout << "\n";
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::cout << "| " << names[i] << " |";
    for (const auto& o : table[i])
      std::cout << " " << fixed(o.precision, 3) << " / " << fixed(o.recall, 2) << " |";
    std::cout << "\n";
  }
  std::cout << "\nRules of the learned grammar (induce: and its time to learn):\n\n| case |";
  for (const auto& l : learners) std::cout << " " << l.name << " |";
  std::cout << "\n|---|";
  for (std::size_t k = 0; k < learners.size(); ++k) std::cout << "---|";
  std::cout << "\n";
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::cout << "| " << names[i] << " |";
    for (std::size_t k = 0; k < table[i].size(); ++k) {
      std::cout << " " << table[i][k].rules;
      if (k == 0) std::cout << " (" << fixed(table[i][k].seconds * 1000.0, 0) << " ms)";
      std::cout << " |";
    }
    std::cout << "\n";
  }
  return 0;
}
