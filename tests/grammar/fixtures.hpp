#pragma once
// Shared fixtures of the grammar tests: the paper's grammars, random grammars, and an independent
// brute-force enumeration of derivations to check the parser and the sampler against.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/random.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/grammar/notation.hpp"

namespace mpseq::grammar::testing {

// The paper's grammar (2): a^n b^n.
inline const char* kPaperGrammar2 =
    "START -> A (1.00)\n"
    "A -> a b (0.70)\n"
    "A -> a A b (0.30)\n";

// The paper's grammar (4), the tic-tac-toe move, exactly as printed there.
inline const char* kPaperGrammar4 =
    "START -> MOVE (1.00)\n"
    "MOVE -> pick_near TO (0.40) | pick_far TO (0.60)\n"
    "TO -> LEFT home (0.47) | RIGHT home (0.53)\n"
    "LEFT -> close place_left open (1.00)\n"
    "RIGHT -> close place_right open (1.00)\n";

// The paper's equation (3) in the text notation, with a comment inside a statement.
inline const char* kEq3 =
    "@attribute A inherited int max_depth = 3\n"
    "@attribute A synthesized int depth\n"
    "START -> A (1.00)\n"
    "A -> a b (0.70)\n"
    "  A.depth = 1\n"
    "A -> a A b (0.30)\n"
    "  A1.depth = A2.depth + 1   # the paper's occurrences\n"
    "  A2.max_depth = A1.max_depth - 1\n"
    "  cond(A1.max_depth > 0)\n";

// The text of examples/<path>.
inline std::string read_example(const std::string& path) {
  std::ifstream in(std::string(MPSEQ_SOURCE_DIR) + "/examples/" + path);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_FALSE(s.str().empty()) << path;
  return s.str();
}

inline Grammar make_grammar(const std::string& text) {
  auto spec = parse_notation(text);
  EXPECT_TRUE(spec.has_value()) << (spec ? "" : spec.error().message);
  auto g = Grammar::build(std::move(*spec));
  EXPECT_TRUE(g.has_value()) << (g ? "" : g.error().message);
  return std::move(*g);
}

inline std::vector<SymbolId> symbols(const Grammar& g, const std::vector<std::string>& names) {
  std::vector<SymbolId> out;
  for (const auto& n : names) out.push_back(*g.find(n));
  return out;
}

struct RandomGrammarShape {
  int nonterminals = 3;
  int terminals = 2;
  int max_rules = 3;  // per nonterminal
  int max_rhs = 3;
  bool unary = true;  // allow A -> B (chains and cycles)
  bool left_recursion = true;
};

// A random spec, always productive: every nonterminal's first rule uses only terminals and
// nonterminals of a higher index... except that rules after the first may use any symbol, so
// cycles, left recursion and ambiguity appear. Unary rules to nonterminals get at most p = 0.45 in
// total so truncated enumeration converges fast.
inline GrammarSpec random_spec(std::uint64_t seed, const RandomGrammarShape& shape = {}) {
  Random r(seed);
  GrammarSpec spec;
  auto nt = [](int i) { return i == 0 ? std::string("START") : "N" + std::to_string(i); };
  auto t = [](int i) { return std::string(1, static_cast<char>('a' + i)); };
  for (int a = 0; a < shape.nonterminals; ++a) {
    const int count = 1 + static_cast<int>(r.below(static_cast<std::uint64_t>(shape.max_rules)));
    std::vector<RuleSpec> rules;
    for (int k = 0; k < count; ++k) {
      RuleSpec rule;
      rule.lhs = nt(a);
      const int len = 1 + static_cast<int>(r.below(static_cast<std::uint64_t>(shape.max_rhs)));
      for (int i = 0; i < len; ++i) {
        const bool use_nt = k > 0 && r.uniform() < 0.5;
        if (use_nt) {
          int b = static_cast<int>(r.below(static_cast<std::uint64_t>(shape.nonterminals)));
          if (!shape.left_recursion && i == 0 && b <= a) b = a + 1 < shape.nonterminals ? a + 1 : -1;
          if (b >= 0)
            rule.rhs.push_back(nt(b));
          else
            rule.rhs.push_back(t(static_cast<int>(r.below(static_cast<std::uint64_t>(shape.terminals)))));
        } else if (k == 0 && a + 1 < shape.nonterminals && i == 0 && r.uniform() < 0.5) {
          rule.rhs.push_back(
              nt(a + 1 + static_cast<int>(r.below(static_cast<std::uint64_t>(shape.nonterminals - a - 1)))));
        } else {
          rule.rhs.push_back(t(static_cast<int>(r.below(static_cast<std::uint64_t>(shape.terminals)))));
        }
      }
      if (shape.unary && k > 0 && r.uniform() < 0.4) {
        rule.rhs = {nt(static_cast<int>(r.below(static_cast<std::uint64_t>(shape.nonterminals))))};
      }
      rules.push_back(rule);
    }
    // Weights, then unary-to-nonterminal mass capped at 0.45 (a rule to terminals is kept first).
    auto is_unary = [](const RuleSpec& rule) {
      return rule.rhs.size() == 1 && rule.rhs[0][0] >= 'A' && rule.rhs[0][0] <= 'Z';
    };
    if (std::all_of(rules.begin(), rules.end(), is_unary)) rules[0].rhs = {t(0)};
    std::vector<double> w;
    for (std::size_t k = 0; k < rules.size(); ++k) w.push_back(0.2 + r.uniform());
    double total = 0;
    for (double x : w) total += x;
    double unary_mass = 0;
    for (std::size_t k = 0; k < rules.size(); ++k) {
      rules[k].p = w[k] / total;
      if (is_unary(rules[k])) unary_mass += rules[k].p;
    }
    if (unary_mass > 0.45) {
      const double scale_u = 0.45 / unary_mass, scale_o = 0.55 / (1 - unary_mass);
      for (auto& rule : rules) {
        rule.p *= is_unary(rule) ? scale_u : scale_o;
      }
    }
    double sum = 0;
    for (auto& rule : rules) sum += rule.p;
    for (auto& rule : rules) rule.p /= sum;
    for (auto& rule : rules) spec.rules.push_back(rule);
  }
  spec.start = {"START"};
  return spec;
}

// Every derivation of depth <= max_depth whose sentence has at most max_length terminals, grouped
// by sentence: the sum and the maximum of the derivation probabilities. Independent of the chart
// parser: it expands symbols top-down and multiplies rule probabilities explicitly.
struct Enumeration {
  std::map<std::vector<SymbolId>, double> total;
  std::map<std::vector<SymbolId>, double> best;
};

class BruteForce {
 public:
  BruteForce(const Grammar& g, std::size_t max_length, int max_depth) : g_(g), max_length_(max_length) {
    memo_.resize(static_cast<std::size_t>(max_depth) + 1);
    max_depth_ = max_depth;
  }

  Enumeration sentences() {
    Enumeration out;
    for (SymbolId s : g_.start()) {
      const auto& e = expand(s, max_depth_);
      for (const auto& [w, p] : e.total) out.total[w] += p / static_cast<double>(g_.start().size());
      for (const auto& [w, p] : e.best)
        out.best[w] = std::max(out.best[w], p / static_cast<double>(g_.start().size()));
    }
    return out;
  }

 private:
  const Enumeration& expand(SymbolId s, int depth) {
    auto& slot = memo_[static_cast<std::size_t>(depth)];
    if (auto it = slot.find(s); it != slot.end()) return it->second;
    Enumeration e;
    if (g_.is_terminal(s)) {
      e.total[{s}] = 1.0;
      e.best[{s}] = 1.0;
    } else if (depth > 0) {
      for (RuleId r : g_.rules_of(s)) {
        const Rule& rule = g_.rule(r);
        // Partial sentences of the first k symbols: (words) -> (sum, max).
        std::map<std::vector<SymbolId>, std::pair<double, double>> partial{{{}, {rule.p, rule.p}}};
        for (std::size_t k = 0; k < rule.rhs.size(); ++k) {
          const auto& child = expand(rule.rhs[k], depth - 1);
          const std::size_t remaining = rule.rhs.size() - k - 1;
          std::map<std::vector<SymbolId>, std::pair<double, double>> next;
          for (const auto& [w, pm] : partial)
            for (const auto& [cw, cp] : child.total) {
              if (w.size() + cw.size() + remaining > max_length_) continue;
              auto joined = w;
              joined.insert(joined.end(), cw.begin(), cw.end());
              auto& slot2 = next[joined];
              slot2.first += pm.first * cp;
              slot2.second = std::max(slot2.second, pm.second * child.best.at(cw));
            }
          partial = std::move(next);
        }
        for (const auto& [w, pm] : partial) {
          e.total[w] += pm.first;
          e.best[w] = std::max(e.best[w], pm.second);
        }
      }
    }
    return slot.emplace(s, std::move(e)).first->second;
  }

  const Grammar& g_;
  std::size_t max_length_;
  int max_depth_;
  std::vector<std::map<SymbolId, Enumeration>> memo_;
};

}  // namespace mpseq::grammar::testing
