#pragma once
// Shared fixtures of the induction tests: corpora written inline, sentences sampled from a known
// grammar, and precision and recall of a learned grammar against the true one, measured with the
// project's parser and sampler (independent of the induction's own chart).
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/derivation/sampler.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/grammar/validation.hpp"
#include "engine/induction/candidate_grammar.hpp"
#include "engine/induction/induce.hpp"

namespace mpseq::induction::testing {

using Sentence = std::vector<std::string>;

inline Sentence words(const std::string& line) {
  std::istringstream in(line);
  Sentence out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

inline SequenceCorpus corpus_of(const std::vector<std::string>& lines, std::uint64_t count = 1) {
  SequenceCorpus c;
  for (std::size_t k = 0; k < lines.size(); ++k)
    c.sequences.push_back({words(lines[k]), count, std::to_string(k + 1)});
  return c;
}

// A grammar in the text notation, validated and built; nullptr (failing the test) when invalid.
inline std::shared_ptr<const grammar::Grammar> load(const std::string& text) {
  auto spec = grammar::parse_notation(text);
  EXPECT_TRUE(spec) << (spec ? "" : spec.error().message);
  if (!spec) return nullptr;
  const auto problems = grammar::validate(*spec);
  for (const auto& p : problems) ADD_FAILURE() << p.where << ": " << p.message;
  if (!problems.empty()) return nullptr;
  auto g = grammar::Grammar::build(std::move(*spec));
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return g ? std::make_shared<const grammar::Grammar>(std::move(*g)) : nullptr;
}

inline std::shared_ptr<const grammar::Grammar> build(const grammar::GrammarSpec& spec) {
  auto g = grammar::Grammar::build(spec);
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return g ? std::make_shared<const grammar::Grammar>(std::move(*g)) : nullptr;
}

inline std::vector<Sentence> sample_sentences(const grammar::Grammar& g, std::size_t n, std::uint64_t seed) {
  auto samples = derivation::sample(g, n, seed);
  EXPECT_TRUE(samples) << (samples ? "" : samples.error().message);
  std::vector<Sentence> out;
  if (!samples) return out;
  for (const auto& s : *samples) {
    Sentence words;
    for (auto t : s.terminals) words.push_back(g.symbol_name(t));
    out.push_back(std::move(words));
  }
  return out;
}

inline SequenceCorpus corpus_of(const std::vector<Sentence>& sentences) {
  SequenceCorpus c;
  for (std::size_t k = 0; k < sentences.size(); ++k)
    c.sequences.push_back({sentences[k], 1, std::to_string(k + 1)});
  return c;
}

// Forty tic-tac-toe moves of four kinds, one of them two moves long: the determinism tests' input.
inline SequenceCorpus four_moves_corpus() {
  std::vector<std::string> lines;
  const char* moves[] = {"pick_far close place_left open home", "pick_near close place_right open home",
                         "pick_far close place_right open home",
                         "pick_near close place_left open pick_far close place_right open home"};
  for (int k = 0; k < 40; ++k) lines.push_back(moves[(k * 7) % 4]);
  return corpus_of(lines);
}

// The probability the grammar gives the sentence (0 outside its language or with unknown terminals).
inline double probability(const grammar::Grammar& g, const Sentence& s) {
  auto symbols = grammar::to_sequence(g, s);
  if (!symbols) return 0.0;
  auto parsed = grammar::parse(g, *symbols);
  return parsed ? parsed->probability : 0.0;
}

inline bool accepts(const grammar::Grammar& g, const Sentence& s) {
  return probability(g, s) > 0.0;
}

// Share of `n` sentences sampled from `learned` that `truth` accepts.
inline double precision(const grammar::Grammar& learned, const grammar::Grammar& truth,
                        std::size_t n = 2000) {
  const auto samples = sample_sentences(learned, n, 777);
  std::size_t ok = 0;
  for (const auto& s : samples) ok += accepts(truth, s);
  return samples.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(samples.size());
}

// Share of `sentences` that `learned` parses.
inline double recall(const grammar::Grammar& learned, const std::vector<Sentence>& sentences) {
  std::size_t ok = 0;
  for (const auto& s : sentences) ok += accepts(learned, s);
  return sentences.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(sentences.size());
}

inline InductionResult learn(const SequenceCorpus& corpus, const InductionOptions& options = {},
                             const Connectibility* connectibility = nullptr) {
  auto result = induce(corpus, options, connectibility);
  EXPECT_TRUE(result) << (result ? "" : result.error().message);
  return result ? std::move(*result) : InductionResult{};
}

inline std::string text(const grammar::GrammarSpec& spec) {
  return grammar::print_notation(spec);
}

// The candidate grammar as a GrammarSpec with exactly the given probabilities (N0 is the start).
inline grammar::GrammarSpec exact_spec(const CandidateGrammar& g, const std::vector<double>& p,
                                       const std::vector<std::string>& terminals) {
  grammar::GrammarSpec spec;
  spec.name = "chart";
  spec.start = {"N0"};
  std::size_t r = 0;
  for (std::size_t a = 0; a < g.rules.size(); ++a)
    for (const auto& rule : g.rules[a]) {
      grammar::RuleSpec out;
      out.lhs = "N" + std::to_string(a);
      for (Symbol s : rule.rhs)
        out.rhs.push_back(is_nonterminal(s) ? "N" + std::to_string(nonterminal_index(s))
                                            : terminals[static_cast<std::size_t>(s)]);
      out.p = p[r++];
      spec.rules.push_back(out);
    }
  return spec;
}

}  // namespace mpseq::induction::testing
