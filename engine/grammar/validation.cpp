#include "engine/grammar/validation.hpp"

#include "engine/grammar/attribute_program.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace mpseq::grammar {
namespace {

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string join_quoted(const std::vector<std::string>& names, std::size_t max_shown = 5) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max_shown; ++i) {
    if (i) out += ", ";
    out += quoted(names[i]);
  }
  if (names.size() > max_shown) out += " and " + std::to_string(names.size() - max_shown) + " more";
  return out;
}

// The rules by left-hand side, with the nonterminals numbered (in order of their first rule) so
// the fixed points below run over vectors, not over names.
struct Index {
  std::vector<std::string> lhs_order;  // nonterminals by first rule
  std::unordered_set<std::string> used_in_rhs;
  std::unordered_map<std::string, std::size_t> id_of;      // nonterminal -> its place in lhs_order
  std::vector<std::vector<std::size_t>> rules_of_id;       // by id, rules as written
  std::vector<std::size_t> lhs_id;                         // by rule
  std::vector<std::vector<std::size_t>> rhs_nonterminals;  // by rule: the ids on its right, in order

  explicit Index(const GrammarSpec& spec) {
    for (std::size_t r = 0; r < spec.rules.size(); ++r) {
      auto [it, fresh] = id_of.try_emplace(spec.rules[r].lhs, lhs_order.size());
      if (fresh) {
        lhs_order.push_back(spec.rules[r].lhs);
        rules_of_id.emplace_back();
      }
      lhs_id.push_back(it->second);
      rules_of_id[it->second].push_back(r);
      for (const auto& s : spec.rules[r].rhs) used_in_rhs.insert(s);
    }
    rhs_nonterminals.resize(spec.rules.size());
    for (std::size_t r = 0; r < spec.rules.size(); ++r)
      for (const auto& s : spec.rules[r].rhs)
        if (auto found = id_of.find(s); found != id_of.end()) rhs_nonterminals[r].push_back(found->second);
  }
  bool has_rules(const std::string& s) const { return id_of.count(s) != 0; }
};

bool usable_probability(double p) {
  return std::isfinite(p) && p > 0.0;
}

// Termination probabilities q_A = Σ_r p_r Π_{B ∈ rhs(r)} q_B: the least fixed point, reached by
// iterating from 0 (by nonterminal id; terminals count 1). Below 1 means a derivation from A runs
// forever with probability 1 − q_A. Nothing when the iteration has not settled (near-critical
// grammars converge slowly, and those end with probability 1).
std::optional<std::vector<double>> termination_probabilities(const GrammarSpec& spec, const Index& index) {
  std::vector<double> q(index.lhs_order.size(), 0.0);
  std::size_t size = 1;
  for (const auto& rule : spec.rules) size += rule.rhs.size() + 1;
  const std::size_t iterations = std::clamp<std::size_t>(20'000'000 / size, 50, 5000);
  for (std::size_t it = 0; it < iterations; ++it) {
    double change = 0.0;
    for (std::size_t a = 0; a < q.size(); ++a) {
      double total = 0.0;
      for (std::size_t r : index.rules_of_id[a]) {
        const auto& rule = spec.rules[r];
        if (!usable_probability(rule.p)) continue;
        double prod = rule.p;
        for (std::size_t b : index.rhs_nonterminals[r]) prod *= q[b];
        total += prod;
      }
      total = std::min(total, 1.0);
      change = std::max(change, std::abs(total - q[a]));
      q[a] = total;
    }
    if (change < 1e-12) return q;
  }
  return std::nullopt;
}

// Productive nonterminals: those with a rule (of probability above 0) whose right side holds only
// terminals and productive nonterminals. Each rule counts its nonterminals not yet known to be
// productive; a nonterminal found productive lowers the count of every rule using it, once.
std::vector<char> productive_nonterminals(const GrammarSpec& spec, const Index& index) {
  std::vector<char> productive(index.lhs_order.size(), 0);
  std::vector<std::size_t> missing(spec.rules.size(), 0);
  std::vector<std::vector<std::size_t>> used_by(index.lhs_order.size());
  std::vector<std::size_t> found;
  auto mark = [&](std::size_t a) {
    if (!productive[a]) {
      productive[a] = 1;
      found.push_back(a);
    }
  };
  for (std::size_t r = 0; r < spec.rules.size(); ++r) {
    const auto& rule = spec.rules[r];
    // Rules of probability 0 never apply; invalid probabilities are reported already.
    if (rule.p == 0.0 || rule.rhs.empty()) continue;
    missing[r] = index.rhs_nonterminals[r].size();
    for (std::size_t b : index.rhs_nonterminals[r]) used_by[b].push_back(r);
    if (missing[r] == 0) mark(index.lhs_id[r]);
  }
  while (!found.empty()) {
    const std::size_t b = found.back();
    found.pop_back();
    for (std::size_t r : used_by[b])
      if (--missing[r] == 0) mark(index.lhs_id[r]);
  }
  return productive;
}

}  // namespace

std::vector<std::string> effective_start(const GrammarSpec& spec) {
  if (!spec.start.empty()) return spec.start;
  if (spec.rules.empty()) return {};
  for (const auto& rule : spec.rules)
    if (rule.lhs == "START") return {"START"};
  return {spec.rules.front().lhs};
}

namespace {

// The findings of one validation, in the order they are found.
struct Findings {
  std::vector<Finding>& out;
  void blocking(const Location& where, std::string message) {
    out.push_back(Finding{Problem{where, std::move(message)}, Severity::blocking});
  }
  void advisory(const Location& where, std::string message) {
    out.push_back(Finding{Problem{where, std::move(message)}, Severity::advisory});
  }
  bool any_blocking() const {
    return std::any_of(out.begin(), out.end(),
                       [](const Finding& f) { return f.severity == Severity::blocking; });
  }
};

// Each rule on its own.
void check_rules(const GrammarSpec& spec, Findings& found) {
  std::map<std::pair<std::string, std::vector<std::string>>, std::size_t> seen;
  for (std::size_t r = 0; r < spec.rules.size(); ++r) {
    const auto& rule = spec.rules[r];
    const Location& where_p = rule.where_p.empty() ? rule.where : rule.where_p;
    if (rule.lhs.empty()) found.blocking(rule.where, "rule has an empty left-hand side");
    if (rule.rhs.empty())
      found.blocking(rule.where, "rule of " + quoted(rule.lhs) +
                                     " has an empty right-hand side; every rule needs at least one symbol");
    for (const auto& s : rule.rhs)
      if (s.empty()) found.blocking(rule.where, "rule of " + quoted(rule.lhs) + " has an empty symbol name");
    if (std::isnan(rule.p))
      found.blocking(where_p, "probability of a rule of " + quoted(rule.lhs) + " is not a number (NaN)");
    else if (std::isinf(rule.p))
      found.blocking(where_p, "probability of a rule of " + quoted(rule.lhs) + " is infinite");
    else if (rule.p < 0.0)
      found.blocking(where_p, "probability " + number(rule.p) + " of a rule of " + quoted(rule.lhs) +
                                  " is negative; probabilities lie between 0 and 1");
    auto [it, fresh] = seen.try_emplace({rule.lhs, rule.rhs}, r);
    // Rules alike but for their attribute statements are meant (A -> a A with different conditions).
    if (!fresh && spec.rules[it->second].assignments == rule.assignments &&
        spec.rules[it->second].conditions == rule.conditions) {
      std::string body;
      for (const auto& s : rule.rhs) body += " " + s;
      const auto& first = spec.rules[it->second].where;
      found.advisory(rule.where, "rule " + rule.lhs + " ->" + body + " appears twice" +
                                     (first.empty() ? std::string() : " (first at " + first + ")"));
    }
  }
}

// Each nonterminal's rules together.
void check_sums(const GrammarSpec& spec, const Index& index, Findings& found) {
  for (std::size_t id = 0; id < index.lhs_order.size(); ++id) {
    const std::string& a = index.lhs_order[id];
    const auto& rules = index.rules_of_id[id];
    double sum = 0.0;
    bool all_finite = true;
    for (std::size_t r : rules) {
      all_finite = all_finite && std::isfinite(spec.rules[r].p) && spec.rules[r].p >= 0.0;
      sum += spec.rules[r].p;
    }
    if (all_finite && std::abs(sum - 1.0) > kProbabilityTolerance)
      found.blocking(spec.rules[rules.front()].where,
                     "the probabilities of the " + std::to_string(rules.size()) + " rule" +
                         (rules.size() == 1 ? "" : "s") + " of " + quoted(a) + " sum to " + number(sum) +
                         ", not 1; correct them or normalise explicitly (each divided by " + number(sum) +
                         ")");
  }
}

// Start symbols: defined, nonterminals, listed once.
void check_start(const GrammarSpec& spec, const Index& index, const std::vector<std::string>& start,
                 Findings& found) {
  std::set<std::string> listed;
  for (const auto& s : start) {
    if (!listed.insert(s).second)
      found.advisory(spec.where_start, "start symbol " + quoted(s) + " is listed twice");
    if (index.has_rules(s)) continue;
    if (index.used_in_rhs.count(s))
      found.blocking(spec.where_start,
                     "start symbol " + quoted(s) + " is a terminal; a start symbol needs rules");
    else
      found.blocking(spec.where_start,
                     "start symbol " + quoted(s) + " is not defined: no rule has it on the left");
  }
}

// Terminal attributes.
void check_terminals(const GrammarSpec& spec, const Index& index, Findings& found) {
  for (const auto& [name, attributes] : spec.terminals) {
    auto where_it = spec.terminal_where.find(name);
    const Location where = where_it == spec.terminal_where.end() ? Location() : where_it->second;
    if (index.has_rules(name))
      found.advisory(where, quoted(name) + " has terminal attributes but is a nonterminal (it has rules)");
    else if (!index.used_in_rhs.count(name))
      found.advisory(where, "terminal " + quoted(name) + " has attributes but no rule uses it");
    if (attributes.primitive.empty())
      found.blocking(where, "terminal " + quoted(name) + " names an empty primitive");
    for (const auto& k : attributes.keywords)
      if (k.empty()) found.blocking(where, "terminal " + quoted(name) + " has an empty keyword");
  }
}

// Reachability from the start symbols, over every rule.
void check_reachability(const GrammarSpec& spec, const Index& index, const std::vector<std::string>& start,
                        Findings& found) {
  std::vector<char> reached(index.lhs_order.size(), 0);
  std::vector<std::size_t> todo;
  for (const auto& s : start)
    if (auto id = index.id_of.find(s); id != index.id_of.end() && !reached[id->second]) {
      reached[id->second] = 1;
      todo.push_back(id->second);
    }
  while (!todo.empty()) {
    const std::size_t a = todo.back();
    todo.pop_back();
    for (std::size_t r : index.rules_of_id[a])
      for (std::size_t b : index.rhs_nonterminals[r])
        if (!reached[b]) {
          reached[b] = 1;
          todo.push_back(b);
        }
  }
  bool start_defined = std::any_of(start.begin(), start.end(), [&](auto& s) { return index.has_rules(s); });
  if (start_defined)
    for (std::size_t a = 0; a < index.lhs_order.size(); ++a)
      if (!reached[a])
        found.advisory(spec.rules[index.rules_of_id[a].front()].where,
                       "nonterminal " + quoted(index.lhs_order[a]) + " is unreachable from the start symbol" +
                           (start.size() == 1 ? " " : "s ") + join_quoted(start));
}

// Productivity: a nonterminal is productive when one of its rules (with probability > 0) has only
// terminals and productive nonterminals on its right. The rest derive no finite sentence.
void check_productivity(const GrammarSpec& spec, const Index& index, Findings& found) {
  const std::vector<char> productive = productive_nonterminals(spec, index);
  for (std::size_t a = 0; a < index.lhs_order.size(); ++a) {
    if (productive[a]) continue;
    std::vector<std::string> culprits;
    std::unordered_set<std::size_t> listed;
    for (std::size_t r : index.rules_of_id[a])
      for (std::size_t b : index.rhs_nonterminals[r])
        if (!productive[b] && listed.insert(b).second) culprits.push_back(index.lhs_order[b]);
    found.blocking(
        spec.rules[index.rules_of_id[a].front()].where,
        "nonterminal " + quoted(index.lhs_order[a]) +
            " derives no finite sentence: every rule with probability above 0 uses " +
            (culprits.empty() ? std::string("no terminal-only path")
                              : "a nonterminal that never finishes (" + join_quoted(culprits) + ")"));
  }
}

// Consistency: a productive grammar can still be improper (S -> S S (0.9) | a (0.1) ends with
// probability 1/9), and then sampling mostly runs into its depth bound.
void check_consistency(const GrammarSpec& spec, const Index& index, const std::vector<std::string>& start,
                       Findings& found) {
  if (found.any_blocking()) return;
  const auto q = termination_probabilities(spec, index);
  for (const auto& s : q ? start : std::vector<std::string>{}) {
    auto id = index.id_of.find(s);
    if (id != index.id_of.end() && (*q)[id->second] < 0.99)
      found.advisory(spec.where_start.empty() ? spec.rules[index.rules_of_id[id->second].front()].where
                                              : spec.where_start,
                     "a derivation from start symbol " + quoted(s) + " ends only with probability " +
                         number((*q)[id->second]) +
                         ": recursive rules are too likely, so most samples never finish");
  }
}

}  // namespace

std::vector<Finding> find_problems(const GrammarSpec& spec) {
  std::vector<Finding> out;
  Findings found{out};
  if (spec.rules.empty()) {
    found.blocking("", "the grammar has no rules; it needs at least one, such as 'START -> a (1.0)'");
    return out;
  }
  const Index index(spec);
  check_rules(spec, found);
  check_sums(spec, index, found);
  // User attributes (attribute_program.hpp): every problem is blocking.
  for (auto& p : AttributeProgram::check(spec)) found.blocking(p.where, std::move(p.message));
  const auto start = effective_start(spec);
  check_start(spec, index, start, found);
  check_terminals(spec, index, found);
  check_reachability(spec, index, start, found);
  check_productivity(spec, index, found);
  check_consistency(spec, index, start, found);
  return out;
}

std::vector<Problem> validate(const GrammarSpec& spec) {
  std::vector<Problem> out;
  for (auto& f : find_problems(spec)) out.push_back(std::move(f.problem));
  return out;
}

std::string problems_summary(const std::vector<Problem>& problems) {
  return problems.size() == 1 ? "the grammar has a problem: " + problems.front().message
                              : "the grammar has " + std::to_string(problems.size()) + " problems";
}

std::vector<Problem> blocking_problems(const GrammarSpec& spec) {
  std::vector<Problem> out;
  for (auto& f : find_problems(spec))
    if (f.severity == Severity::blocking) out.push_back(std::move(f.problem));
  return out;
}

}  // namespace mpseq::grammar
