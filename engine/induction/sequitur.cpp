#include "engine/induction/sequitur.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>

#include "engine/induction/baselines.hpp"
#include "engine/induction/rounding.hpp"

namespace mpseq::induction {

namespace {

// The grammar as SEQUITUR keeps it: each rule a circular doubly linked list through its guard node,
// every digram (two adjacent non-guard symbols) in an index from its two values to the nodes it
// starts at. Values: terminals >= 0, separators from kSeparator on, rule k is -(k + 1). Rule 0 is the
// top-level sequence. Nodes are never reused, so an index held across a change either still names
// the same symbol or a dead one.
//
// Unlike the original's recursion, every new digram goes on a stack of digrams to check and every
// rule that lost a use on a list to reconsider; `drain` works both off until neither has anything
// left, so both properties hold after each symbol whatever order the changes came in. A digram is
// checked against all its occurrences (not one remembered one), which takes care of overlapping
// runs (a a a) without the original's special cases.
class Builder {
 public:
  static constexpr std::int64_t kSeparator = std::int64_t{1} << 40;

  Builder() { new_rule(); }

  void append(std::int64_t value) {
    insert_after(nodes_[rules_[0].guard].prev, new_node(value));
    drain();
  }

  // The live rules' bodies as values, rule 0 first; `number[k]` is rule k's place among them.
  std::vector<std::vector<std::int64_t>> bodies(std::vector<std::size_t>& number) const {
    std::vector<std::vector<std::int64_t>> out;
    number.assign(rules_.size(), 0);
    for (std::size_t k = 0; k < rules_.size(); ++k) {
      if (!rules_[k].alive) continue;
      number[k] = out.size();
      auto& body = out.emplace_back();
      for (int n = nodes_[rules_[k].guard].next; n != rules_[k].guard; n = nodes_[n].next)
        body.push_back(nodes_[n].value);
    }
    return out;
  }

  static bool is_rule(std::int64_t value) { return value < 0; }
  static std::size_t rule_of(std::int64_t value) { return static_cast<std::size_t>(-(value + 1)); }

 private:
  struct Node {
    std::int64_t value = 0;
    int prev = -1, next = -1;
    int rule = -1;  // for a guard: its rule
    bool guard = false;
    bool alive = true;
  };
  struct Rule {
    int guard = -1;
    std::set<int> uses;  // the nodes that refer to this rule
    bool alive = true;
  };
  using Digram = std::pair<std::int64_t, std::int64_t>;
  struct DigramHash {
    std::size_t operator()(const Digram& d) const {
      return std::hash<std::int64_t>()(d.first) * 0x9e3779b97f4a7c15ull ^ std::hash<std::int64_t>()(d.second);
    }
  };

  static std::int64_t rule_value(std::size_t k) { return -static_cast<std::int64_t>(k) - 1; }

  bool real(int n) const { return n >= 0 && !nodes_[n].guard; }
  int next(int n) const { return nodes_[n].next; }
  int prev(int n) const { return nodes_[n].prev; }
  Digram digram(int a) const { return {nodes_[a].value, nodes_[next(a)].value}; }
  bool starts_digram(int a) const { return real(a) && real(next(a)); }

  int new_node(std::int64_t value) {
    const int id = static_cast<int>(nodes_.size());
    Node node;
    node.value = value;
    nodes_.push_back(node);
    if (is_rule(value)) rules_[rule_of(value)].uses.insert(id);
    return id;
  }

  std::size_t new_rule() {
    const int g = static_cast<int>(nodes_.size());
    Node guard;
    guard.guard = true;
    guard.rule = static_cast<int>(rules_.size());
    guard.prev = guard.next = g;
    nodes_.push_back(guard);
    Rule rule;
    rule.guard = g;
    rules_.push_back(std::move(rule));
    return rules_.size() - 1;
  }

  void unindex(int a) {
    if (!starts_digram(a)) return;
    auto it = digrams_.find(digram(a));
    if (it == digrams_.end()) return;
    auto& at = it->second;
    at.erase(std::remove(at.begin(), at.end(), a), at.end());
    if (at.empty()) digrams_.erase(it);
  }

  void index(int a) {
    if (!starts_digram(a)) return;
    digrams_[digram(a)].push_back(a);
    pending_.push_back(a);
  }

  // a's successor becomes b; a's old digram leaves the index and the new one enters it.
  void link(int a, int b) {
    unindex(a);
    nodes_[a].next = b;
    nodes_[b].prev = a;
    index(a);
  }

  void insert_after(int a, int x) {
    link(x, next(a));
    link(a, x);
  }

  void remove(int x) {
    const int p = prev(x), n = next(x);
    unindex(x);
    link(p, n);  // unindexes (p, x) first
    nodes_[x].alive = false;
    if (is_rule(nodes_[x].value)) {
      const auto k = rule_of(nodes_[x].value);
      rules_[k].uses.erase(x);
      underused_.push_back(k);
    }
  }

  // The digram at a becomes one symbol of rule k.
  void substitute(int a, std::size_t k) {
    const int p = prev(a), b = next(a);
    remove(a);
    remove(b);
    insert_after(p, new_node(rule_value(k)));
  }

  // The rule (other than the top level) whose whole body is the digram at a, or -1.
  long whole_rule(int a) const {
    if (!nodes_[prev(a)].guard || !nodes_[next(next(a))].guard) return -1;
    const int k = nodes_[prev(a)].rule;
    return k == 0 ? -1 : k;
  }

  // Digram uniqueness: the digram at a occurs again, at x, without overlapping.
  void match(int a, int x) {
    const long ra = whole_rule(a), rx = whole_rule(x);
    if (ra >= 0 && rx >= 0) {
      merge(static_cast<std::size_t>(rx), static_cast<std::size_t>(ra));
    } else if (rx >= 0) {
      substitute(a, static_cast<std::size_t>(rx));
    } else if (ra >= 0) {
      substitute(x, static_cast<std::size_t>(ra));
    } else {
      const std::int64_t first = nodes_[a].value, second = nodes_[next(a)].value;
      const auto k = new_rule();
      substitute(x, k);
      substitute(a, k);
      const int g = rules_[k].guard;
      const int f = new_node(first);
      insert_after(g, f);
      insert_after(f, new_node(second));
    }
  }

  // Two rules with the same two-symbol body: the uses of `drop` become uses of `keep`. Not met in
  // 20 000 random inputs (the invariants test's generator, longer); it keeps any rule from being
  // left with a one-symbol body should the case arise.
  void merge(std::size_t keep, std::size_t drop) {
    const std::vector<int> uses(rules_[drop].uses.begin(), rules_[drop].uses.end());
    for (int u : uses) {
      const int p = prev(u);
      remove(u);
      insert_after(p, new_node(rule_value(keep)));
    }
    const int g = rules_[drop].guard;
    while (next(g) != g) remove(next(g));
    rules_[drop].alive = false;
    nodes_[g].alive = false;
  }

  // Rule utility: rule k, used once, is written out in its place.
  void expand(std::size_t k) {
    const int u = *rules_[k].uses.begin();
    const int p = prev(u), n = next(u), g = rules_[k].guard;
    const int f = next(g), l = prev(g);
    unindex(p);
    unindex(u);
    nodes_[p].next = f;
    nodes_[f].prev = p;
    nodes_[l].next = n;
    nodes_[n].prev = l;
    index(p);
    index(l);
    nodes_[u].alive = false;
    rules_[k].uses.clear();
    rules_[k].alive = false;
    nodes_[g].alive = false;
  }

  void check(int a) {
    auto it = digrams_.find(digram(a));
    if (it == digrams_.end()) return;
    for (int x : it->second)
      if (x != a && next(x) != a && next(a) != x) {
        match(a, x);
        return;
      }
  }

  void drain() {
    for (;;) {
      if (!pending_.empty()) {
        const int a = pending_.back();
        pending_.pop_back();
        if (nodes_[a].alive && starts_digram(a)) check(a);
      } else if (!underused_.empty()) {
        const auto k = underused_.back();
        underused_.pop_back();
        if (k != 0 && rules_[k].alive && rules_[k].uses.size() == 1) expand(k);
      } else {
        return;
      }
    }
  }

  std::vector<Node> nodes_;
  std::vector<Rule> rules_;
  std::unordered_map<Digram, std::vector<int>, DigramHash> digrams_;
  std::vector<int> pending_;
  std::vector<std::size_t> underused_;
};

}  // namespace

SequiturGrammar sequitur_grammar(const std::vector<std::vector<Symbol>>& sequences) {
  Builder builder;
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    for (Symbol s : sequences[i]) builder.append(s);
    builder.append(Builder::kSeparator + static_cast<std::int64_t>(i));
  }
  std::vector<std::size_t> number;
  const auto bodies = builder.bodies(number);

  // Renumber the rules breadth-first from the sequences, and cut the top level at the separators.
  SequiturGrammar out;
  std::vector<long> renumbered(bodies.size(), -1);
  std::vector<std::size_t> order;  // places in `bodies`, in the new numbering
  const auto symbol = [&](std::int64_t v) -> Symbol {
    if (!Builder::is_rule(v)) return static_cast<Symbol>(v);
    const auto place = number[Builder::rule_of(v)];
    if (renumbered[place] < 0) {
      renumbered[place] = static_cast<long>(order.size());
      order.push_back(place);
    }
    return nonterminal_symbol(static_cast<std::size_t>(renumbered[place]));
  };
  out.sequences.emplace_back();
  for (std::int64_t v : bodies[0]) {
    if (v >= Builder::kSeparator) {
      out.sequences.emplace_back();
      continue;
    }
    out.sequences.back().push_back(symbol(v));
  }
  out.sequences.pop_back();  // after the last separator
  for (std::size_t k = 0; k < order.size(); ++k) {
    std::vector<Symbol> body;
    for (std::int64_t v : bodies[order[k]]) body.push_back(symbol(v));
    out.rules.push_back(std::move(body));
  }
  return out;
}

grammar::GrammarSpec sequitur(const SequenceCorpus& corpus, const std::string& name) {
  std::map<std::string, Symbol> index;
  std::vector<std::string> terminals;
  std::map<std::vector<std::string>, std::size_t> seen;
  std::vector<std::vector<Symbol>> distinct;
  std::vector<double> count;
  for (const auto& s : corpus.sequences) {
    auto [it, fresh] = seen.emplace(s.terminals, distinct.size());
    if (fresh) {
      std::vector<Symbol> symbols;
      for (const auto& t : s.terminals) {
        auto [at, added] = index.emplace(t, static_cast<Symbol>(terminals.size()));
        if (added) terminals.push_back(t);
        symbols.push_back(at->second);
      }
      distinct.push_back(std::move(symbols));
      count.push_back(0.0);
    }
    count[it->second] += static_cast<double>(s.count);
  }
  const auto g = sequitur_grammar(distinct);

  std::set<std::string> taken(terminals.begin(), terminals.end());
  grammar::GrammarSpec spec;
  spec.name = name;
  spec.start = {fresh_name("START", taken)};
  std::vector<std::string> rule_names;
  for (std::size_t k = 0; k < g.rules.size(); ++k)
    rule_names.push_back(fresh_name("R" + std::to_string(k + 1), taken));
  const auto names = [&](const std::vector<Symbol>& body) {
    std::vector<std::string> out;
    for (Symbol s : body)
      out.push_back(is_nonterminal(s) ? rule_names[nonterminal_index(s)]
                                      : terminals[static_cast<std::size_t>(s)]);
    return out;
  };
  double total = 0.0;
  for (double c : count) total += c;
  std::vector<double> p;
  for (double c : count) p.push_back(c / total);
  const auto written = rounded(p);
  for (std::size_t i = 0; i < g.sequences.size(); ++i) {
    grammar::RuleSpec rule;
    rule.lhs = spec.start.front();
    rule.rhs = names(g.sequences[i]);
    rule.p = written[i];
    spec.rules.push_back(std::move(rule));
  }
  for (std::size_t k = 0; k < g.rules.size(); ++k) {
    grammar::RuleSpec rule;
    rule.lhs = rule_names[k];
    rule.rhs = names(g.rules[k]);
    rule.p = 1.0;
    spec.rules.push_back(std::move(rule));
  }
  for (const auto& [t, attributes] : corpus.terminals)
    if (index.count(t)) {
      spec.terminals[t] = attributes;
      if (auto where = corpus.terminal_where.find(t); where != corpus.terminal_where.end())
        spec.terminal_where[t] = where->second;
    }
  return spec;
}

}  // namespace mpseq::induction
