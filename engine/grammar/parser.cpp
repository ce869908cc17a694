#include "engine/grammar/parser.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>

namespace mpseq::grammar {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double log_add(double a, double b) {
  if (a == kNegInf) return b;
  if (b == kNegInf) return a;
  const double hi = std::max(a, b);
  return hi + std::log1p(std::exp(std::min(a, b) - hi));
}

}  // namespace

struct Parser::Tables {
  std::vector<std::int32_t> nt_index;  // symbol -> dense nonterminal index, or -1
  std::size_t nonterminal_count = 0;
  std::vector<double> log_p;                       // per rule
  std::vector<std::vector<RuleId>> starts_with;    // symbol -> usable rules of length >= 2 beginning with it
  std::vector<std::vector<RuleId>> unary_parents;  // symbol -> usable unary rules A -> symbol
  std::vector<std::vector<SymbolId>>
      left_corner;                        // nonterminal (dense) -> first symbols that are nonterminals
  std::vector<std::uint64_t> dot_offset;  // per rule, for item keys

  // Strongly connected components of the unary graph A -> B (B a nonterminal), numbered so that
  // a component comes after every component it reaches: process them in increasing order.
  std::vector<std::uint32_t> scc_of;  // dense nonterminal -> component
  std::vector<std::vector<SymbolId>> scc_members;
  std::vector<std::uint32_t> local_index;           // dense nonterminal -> index within its component
  std::vector<Eigen::MatrixXd> closure;             // (I − U)⁻¹ of cyclic components, else empty
  std::vector<std::vector<RuleId>> internal_rules;  // unary rules inside a cyclic component
  std::string defect;                               // non-empty: parsing is impossible, and why
};

namespace {

std::shared_ptr<Parser::Tables> build_tables(const Grammar& g) {
  auto t = std::make_shared<Parser::Tables>();
  const std::size_t symbols = g.symbol_count();
  t->nt_index.assign(symbols, -1);
  for (SymbolId s = 0; s < symbols; ++s)
    if (g.is_nonterminal(s)) t->nt_index[s] = static_cast<std::int32_t>(t->nonterminal_count++);
  t->starts_with.assign(symbols, {});
  t->unary_parents.assign(symbols, {});
  t->left_corner.assign(t->nonterminal_count, {});
  std::uint64_t offset = 0;
  for (const Rule& r : g.rules()) {
    t->log_p.push_back(r.p > 0.0 ? std::log(r.p) : kNegInf);
    t->dot_offset.push_back(offset);
    offset += r.rhs.size() + 1;
    if (!(r.p > 0.0)) continue;
    if (r.rhs.size() == 1)
      t->unary_parents[r.rhs[0]].push_back(r.id);
    else
      t->starts_with[r.rhs[0]].push_back(r.id);
    if (g.is_nonterminal(r.rhs[0])) {
      auto& lc = t->left_corner[t->nt_index[r.lhs]];
      if (std::find(lc.begin(), lc.end(), r.rhs[0]) == lc.end()) lc.push_back(r.rhs[0]);
    }
  }

  // Tarjan's algorithm, iterative, over edges A -> B of usable unary rules.
  const std::size_t n = t->nonterminal_count;
  std::vector<SymbolId> dense_to_symbol(n);
  for (SymbolId s = 0; s < symbols; ++s)
    if (t->nt_index[s] >= 0) dense_to_symbol[t->nt_index[s]] = s;
  std::vector<std::vector<std::uint32_t>> edges(n);
  for (const Rule& r : g.rules())
    if (r.p > 0.0 && r.rhs.size() == 1 && g.is_nonterminal(r.rhs[0]))
      edges[t->nt_index[r.lhs]].push_back(static_cast<std::uint32_t>(t->nt_index[r.rhs[0]]));
  std::vector<std::int64_t> index(n, -1), low(n, 0);
  std::vector<bool> on_stack(n, false);
  std::vector<std::uint32_t> stack;
  t->scc_of.assign(n, kNone);
  t->local_index.assign(n, 0);
  std::int64_t counter = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    std::vector<std::pair<std::uint32_t, std::size_t>> work{{root, 0}};
    while (!work.empty()) {
      auto& [v, next] = work.back();
      if (next == 0) {
        index[v] = low[v] = counter++;
        stack.push_back(v);
        on_stack[v] = true;
      }
      if (next < edges[v].size()) {
        const std::uint32_t w = edges[v][next++];
        if (index[w] < 0) {
          work.emplace_back(w, 0);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      if (low[v] == index[v]) {
        std::vector<SymbolId> members;
        std::uint32_t w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = false;
          t->scc_of[w] = static_cast<std::uint32_t>(t->scc_members.size());
          t->local_index[w] = static_cast<std::uint32_t>(members.size());
          members.push_back(dense_to_symbol[w]);
        } while (w != v);
        t->scc_members.push_back(std::move(members));
      }
      const std::uint32_t finished = v;
      work.pop_back();
      if (!work.empty()) low[work.back().first] = std::min(low[work.back().first], low[finished]);
    }
  }

  // Per cyclic component, the closure (I − U)⁻¹: the total weight of unary chains between members.
  const std::size_t components = t->scc_members.size();
  t->closure.assign(components, {});
  t->internal_rules.assign(components, {});
  for (const Rule& r : g.rules()) {
    if (!(r.p > 0.0) || r.rhs.size() != 1 || !g.is_nonterminal(r.rhs[0])) continue;
    const auto a = t->scc_of[t->nt_index[r.lhs]], b = t->scc_of[t->nt_index[r.rhs[0]]];
    if (a == b) t->internal_rules[a].push_back(r.id);
  }
  for (std::size_t c = 0; c < components; ++c) {
    if (t->internal_rules[c].empty()) continue;
    const auto k = static_cast<Eigen::Index>(t->scc_members[c].size());
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(k, k);
    for (RuleId r : t->internal_rules[c]) {
      const Rule& rule = g.rule(r);
      u(t->local_index[t->nt_index[rule.lhs]], t->local_index[t->nt_index[rule.rhs[0]]]) += rule.p;
    }
    Eigen::MatrixXd m = (Eigen::MatrixXd::Identity(k, k) - u).fullPivLu().inverse();
    bool ok = m.allFinite() && (Eigen::MatrixXd::Identity(k, k) - u).fullPivLu().isInvertible();
    for (Eigen::Index i = 0; ok && i < k; ++i)
      for (Eigen::Index j = 0; j < k; ++j) ok = ok && m(i, j) >= -1e-9;
    if (!ok) {
      t->defect = "the unary rules among '" + g.symbol_name(t->scc_members[c].front()) +
                  "' and its cycle are taken with probability 1, so inside probabilities are infinite";
    }
    t->closure[c] = m.cwiseMax(0.0);
  }
  return t;
}

struct Item {
  RuleId rule;
  std::uint32_t dot;  // symbols of the rule matched so far (1 <= dot < length)
  std::uint32_t start;
  double log_in;
  double log_vit;
  std::uint32_t prev;   // item before the last child, or kNone
  std::uint32_t child;  // constituent of the last matched symbol
};

struct Constituent {
  SymbolId symbol;
  std::uint32_t start;
  double log_in = kNegInf;
  double log_vit = kNegInf;
  std::uint32_t rule = kNone;  // kNone: a terminal leaf
  std::uint32_t prev = kNone;  // for rules of length >= 2: the item before the last child
  std::uint32_t child = kNone;
};

class Chart {
 public:
  Chart(const Grammar& g, const Parser::Tables& t, std::span<const SymbolId> w, const ParseOptions& o)
      : g_(g), t_(t), w_(w), options_(o), n_(w.size()), words_((t.nonterminal_count + 63) / 64) {}

  Expected<ParseResult> run() {
    ParseResult result;
    if (n_ == 0) return result;
    if (static_cast<double>(n_ + 1) * static_cast<double>(words_) * 8.0 > 512.0 * 1024 * 1024)
      return Error{ErrorCode::limit_exceeded,
                   "the sequence is too long for a grammar this large",
                   {Problem{"/sequence", "too long for this grammar"}}};
    predicted_.assign((n_ + 1) * words_, 0);
    active_.resize(n_ + 1);
    buckets_.resize(n_);
    std::vector<SymbolId> seeds(g_.start().begin(), g_.start().end());
    predict(0, seeds);

    for (std::size_t j = 1; j <= n_; ++j) {
      constituent_at_.clear();
      item_at_.clear();
      created_.clear();
      const auto leaf = new_constituent(w_[j - 1], static_cast<std::uint32_t>(j - 1));
      constituents_[leaf].log_in = constituents_[leaf].log_vit = 0.0;
      for (std::size_t m = j; m-- > 0;) {
        if (buckets_[m].empty()) continue;
        close_unary(static_cast<std::uint32_t>(m));
        for (std::size_t k = 0; k < buckets_[m].size(); ++k)
          advance(buckets_[m][k], static_cast<std::uint32_t>(m));
        if (!within_budget()) return over_budget();
        buckets_[m].clear();
      }
      if (j == n_) break;
      seeds.clear();
      for (std::uint32_t id : created_) {
        const Item& it = items_[id];
        const SymbolId next = g_.rule(it.rule).rhs[it.dot];
        auto& list = active_[j][next];
        if (list.empty() && g_.is_nonterminal(next)) seeds.push_back(next);
        list.push_back(id);
      }
      if (created_.empty()) return result;  // nothing can continue: outside the language
      predict(j, seeds);
    }

    const double log_starts = std::log(static_cast<double>(g_.start().size()));
    std::uint32_t best = kNone;
    double best_vit = kNegInf, total = kNegInf;
    for (SymbolId s : g_.start()) {
      auto it = constituent_at_.find(key(0, s));
      if (it == constituent_at_.end()) continue;
      const Constituent& c = constituents_[it->second];
      total = log_add(total, c.log_in);
      if (c.log_vit > best_vit) best_vit = c.log_vit, best = it->second;
    }
    result.chart_items = items_.size() + constituents_.size();
    if (best == kNone || total == kNegInf) return result;
    result.log_probability = total - log_starts;
    result.probability = std::exp(result.log_probability);
    BestParse bp;
    bp.log_probability = best_vit - log_starts;
    bp.probability = std::exp(bp.log_probability);
    auto tree = build_tree(best);
    if (!tree) return tree.take_error();
    bp.tree = std::move(*tree);
    result.best = std::move(bp);
    return result;
  }

 private:
  static std::uint64_t key(std::uint32_t start, SymbolId s) { return (std::uint64_t{start} << 32) | s; }

  bool is_predicted(std::size_t position, SymbolId nonterminal) const {
    const auto d = static_cast<std::size_t>(t_.nt_index[nonterminal]);
    return (predicted_[position * words_ + d / 64] >> (d % 64)) & 1u;
  }

  // Marks every nonterminal reachable from the seeds through first symbols.
  void predict(std::size_t position, std::vector<SymbolId>& todo) {
    std::uint64_t* bits = &predicted_[position * words_];
    auto mark = [&](SymbolId s) {
      const auto d = static_cast<std::size_t>(t_.nt_index[s]);
      const std::uint64_t bit = std::uint64_t{1} << (d % 64);
      if (bits[d / 64] & bit) return false;
      bits[d / 64] |= bit;
      return true;
    };
    std::vector<SymbolId> stack;
    for (SymbolId s : todo)
      if (g_.is_nonterminal(s) && mark(s)) stack.push_back(s);
    while (!stack.empty()) {
      const SymbolId a = stack.back();
      stack.pop_back();
      for (SymbolId b : t_.left_corner[t_.nt_index[a]])
        if (mark(b)) stack.push_back(b);
    }
  }

  std::uint32_t new_constituent(SymbolId s, std::uint32_t start) {
    const auto id = static_cast<std::uint32_t>(constituents_.size());
    constituents_.push_back(Constituent{s, start});
    constituent_at_.emplace(key(start, s), id);
    buckets_[start].push_back(id);
    return id;
  }

  std::uint32_t constituent(SymbolId s, std::uint32_t start) {
    auto it = constituent_at_.find(key(start, s));
    return it != constituent_at_.end() ? it->second : new_constituent(s, start);
  }

  // Adds one derivation (by `rule`, its last child `child`, the item before it `prev`) to (lhs, start).
  void contribute(SymbolId lhs, std::uint32_t start, double log_in, double log_vit, RuleId rule,
                  std::uint32_t prev, std::uint32_t child) {
    Constituent& c = constituents_[constituent(lhs, start)];
    c.log_in = log_add(c.log_in, log_in);
    if (log_vit > c.log_vit) {
      c.log_vit = log_vit;
      c.rule = rule;
      c.prev = prev;
      c.child = child;
    }
  }

  // Finishes the span (m, j): unary rules over the constituents found so far, component by
  // component, lower components (those reached through unary rules) first.
  void close_unary(std::uint32_t m) {
    std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> pending;
    queued_.resize(t_.scc_members.size(), 0);
    ++stamp_;
    auto enqueue = [&](SymbolId a) {
      const auto c = t_.scc_of[t_.nt_index[a]];
      if (queued_[c] != stamp_) queued_[c] = stamp_, pending.push(c);
    };
    // Terminal leaves first: A -> t.
    const std::size_t count = buckets_[m].size();
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t id = buckets_[m][k];
      const SymbolId s = constituents_[id].symbol;
      if (g_.is_nonterminal(s)) {
        enqueue(s);
        continue;
      }
      for (RuleId r : t_.unary_parents[s]) {
        const SymbolId a = g_.rule(r).lhs;
        if (!is_predicted(m, a)) continue;
        contribute(a, m, t_.log_p[r], t_.log_p[r], r, kNone, id);
        enqueue(a);
      }
    }
    while (!pending.empty()) {
      const std::uint32_t c = pending.top();
      pending.pop();
      const auto& members = t_.scc_members[c];
      if (!t_.internal_rules[c].empty()) solve_cycle(c, m);
      for (SymbolId b : members) {
        auto found = constituent_at_.find(key(m, b));
        if (found == constituent_at_.end()) continue;
        const std::uint32_t id = found->second;
        for (RuleId r : t_.unary_parents[b]) {
          const SymbolId a = g_.rule(r).lhs;
          if (t_.scc_of[t_.nt_index[a]] == c || !is_predicted(m, a)) continue;
          const Constituent& child = constituents_[id];
          contribute(a, m, child.log_in + t_.log_p[r], child.log_vit + t_.log_p[r], r, kNone, id);
          enqueue(a);
        }
      }
    }
  }

  // A cyclic component: inside β = (I − U)⁻¹ β₀ (scaled, as logs); Viterbi by relaxation, which
  // needs at most |component| rounds because every cycle has probability below 1.
  void solve_cycle(std::uint32_t c, std::uint32_t m) {
    const auto& members = t_.scc_members[c];
    const auto k = static_cast<Eigen::Index>(members.size());
    std::vector<std::uint32_t> ids(members.size(), kNone);
    double hi = kNegInf;
    for (std::size_t i = 0; i < members.size(); ++i) {
      if (!is_predicted(m, members[i])) return;  // a component is predicted as a whole
      auto found = constituent_at_.find(key(m, members[i]));
      if (found != constituent_at_.end())
        ids[i] = found->second, hi = std::max(hi, constituents_[ids[i]].log_in);
    }
    if (hi == kNegInf) return;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < k; ++i)
      if (ids[i] != kNone) x(i) = std::exp(constituents_[ids[i]].log_in - hi);
    const Eigen::VectorXd y = t_.closure[c] * x;
    for (Eigen::Index i = 0; i < k; ++i) {
      if (!(y(i) > 0.0)) continue;
      if (ids[i] == kNone) ids[i] = constituent(members[i], m);
      constituents_[ids[i]].log_in = hi + std::log(y(i));
    }
    for (Eigen::Index round = 0; round < k; ++round) {
      bool changed = false;
      for (RuleId r : t_.internal_rules[c]) {
        const Rule& rule = g_.rule(r);
        const auto a = t_.local_index[t_.nt_index[rule.lhs]], b = t_.local_index[t_.nt_index[rule.rhs[0]]];
        if (ids[b] == kNone || ids[a] == kNone) continue;
        const double v = constituents_[ids[b]].log_vit + t_.log_p[r];
        Constituent& target = constituents_[ids[a]];
        if (v > target.log_vit) {
          target.log_vit = v;
          target.rule = r;
          target.prev = kNone;
          target.child = ids[b];
          changed = true;
        }
      }
      if (!changed) break;
    }
  }

  // The finished constituent `id` (a span ending at the current position) moves items along.
  void advance(std::uint32_t id, std::uint32_t m) {
    const Constituent c = constituents_[id];
    if (c.log_in == kNegInf) return;
    if (auto waiting = active_[m].find(c.symbol); waiting != active_[m].end()) {
      steps_ += waiting->second.size();
      for (std::uint32_t item_id : waiting->second) {
        const Item it = items_[item_id];
        const Rule& rule = g_.rule(it.rule);
        const double log_in = it.log_in + c.log_in, log_vit = it.log_vit + c.log_vit;
        if (it.dot + 1 == rule.rhs.size())
          contribute(rule.lhs, it.start, log_in, log_vit, it.rule, item_id, id);
        else
          add_item(it.rule, it.dot + 1, it.start, log_in, log_vit, item_id, id);
      }
    }
    for (RuleId r : t_.starts_with[c.symbol]) {
      if (!is_predicted(m, g_.rule(r).lhs)) continue;
      add_item(r, 1, m, t_.log_p[r] + c.log_in, t_.log_p[r] + c.log_vit, kNone, id);
    }
  }

  void add_item(RuleId r, std::uint32_t dot, std::uint32_t start, double log_in, double log_vit,
                std::uint32_t prev, std::uint32_t child) {
    const std::uint64_t k = ((t_.dot_offset[r] + dot) << 24) | start;
    auto [it, fresh] = item_at_.try_emplace(k, static_cast<std::uint32_t>(items_.size()));
    if (fresh) {
      items_.push_back(Item{r, dot, start, log_in, log_vit, prev, child});
      created_.push_back(it->second);
      return;
    }
    Item& item = items_[it->second];
    item.log_in = log_add(item.log_in, log_in);
    if (log_vit > item.log_vit) item.log_vit = log_vit, item.prev = prev, item.child = child;
  }

  bool within_budget() const {
    return items_.size() + constituents_.size() <= options_.max_items && steps_ <= options_.max_steps;
  }
  Error over_budget() const {
    const bool items = items_.size() + constituents_.size() > options_.max_items;
    return Error{ErrorCode::limit_exceeded,
                 "parsing needs more than " +
                     (items ? std::to_string(options_.max_items) + " chart items"
                            : std::to_string(options_.max_steps) + " steps") +
                     ": the grammar is too ambiguous for a sequence this long",
                 {Problem{"/sequence", "chart too large"}}};
  }

  Expected<Derivation> build_tree(std::uint32_t root) const {
    Derivation d;
    d.nodes.push_back(DerivationNode{constituents_[root].symbol, std::nullopt, 1.0, {}});
    std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0, root}};  // node, constituent
    while (!stack.empty()) {
      auto [node, cid] = stack.back();
      stack.pop_back();
      const Constituent& c = constituents_[cid];
      if (c.rule == kNone) continue;  // a terminal leaf
      if (d.nodes.size() > constituents_.size() + n_ + 1)
        return Error{ErrorCode::internal, "the Viterbi back-pointers form a cycle", {}};
      std::vector<std::uint32_t> children{c.child};
      for (std::uint32_t it = c.prev; it != kNone; it = items_[it].prev) children.push_back(items_[it].child);
      std::reverse(children.begin(), children.end());
      d.nodes[node].rule = c.rule;
      d.nodes[node].p = g_.rule(c.rule).p;
      for (std::uint32_t child : children) {
        const auto index = static_cast<std::uint32_t>(d.nodes.size());
        d.nodes.push_back(DerivationNode{constituents_[child].symbol, std::nullopt, 1.0, {}});
        d.nodes[node].children.push_back(index);
        stack.emplace_back(index, child);
      }
    }
    return d;
  }

  const Grammar& g_;
  const Parser::Tables& t_;
  std::span<const SymbolId> w_;
  const ParseOptions& options_;
  std::size_t n_;
  std::size_t words_;
  std::vector<std::uint64_t> predicted_;
  std::vector<std::unordered_map<SymbolId, std::vector<std::uint32_t>>> active_;
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::vector<Item> items_;
  std::vector<Constituent> constituents_;
  std::unordered_map<std::uint64_t, std::uint32_t> constituent_at_;  // at the current end position
  std::unordered_map<std::uint64_t, std::uint32_t> item_at_;
  std::vector<std::uint32_t> created_;
  std::vector<std::uint32_t> queued_;
  std::uint32_t stamp_ = 0;
  std::size_t steps_ = 0;
};

}  // namespace

Expected<void> check_sequence_length(std::size_t length) {
  if (length <= limits::kMaxSequenceLength) return {};
  return Error{ErrorCode::limit_exceeded,
               "the sequence has " + std::to_string(length) + " symbols; the limit is " +
                   std::to_string(limits::kMaxSequenceLength),
               {Problem{"/sequence", "too long"}}};
}

Expected<std::vector<SymbolId>> to_sequence(const Grammar& grammar, std::span<const std::string> names) {
  if (auto length = check_sequence_length(names.size()); !length) return length.error();
  std::vector<SymbolId> out;
  std::vector<Problem> problems;
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto id = grammar.find(names[i]);
    const std::string where = "/sequence/" + std::to_string(i);
    if (!id) {
      if (problems.size() < 100)
        problems.push_back(
            {where, "'" + names[i] + "' is not a terminal of grammar '" + grammar.name() + "'"});
    } else if (grammar.is_nonterminal(*id)) {
      if (problems.size() < 100)
        problems.push_back({where, "'" + names[i] + "' is a nonterminal; a sequence consists of terminals"});
    } else {
      out.push_back(*id);
    }
  }
  if (!problems.empty()) {
    std::string message =
        problems.size() == 1
            ? problems.front().message
            : std::to_string(problems.size()) + " symbols of the sequence are not terminals of the grammar";
    return Error::invalid(std::move(message), std::move(problems));
  }
  return out;
}

Parser::Parser(const Grammar& grammar) : grammar_(&grammar), tables_(build_tables(grammar)) {}

Expected<ParseResult> Parser::parse(std::span<const SymbolId> sequence, const ParseOptions& options) const {
  if (!tables_->defect.empty()) return Error{ErrorCode::unsolvable, tables_->defect, {}};
  if (auto length = check_sequence_length(sequence.size()); !length) return length.error();
  for (std::size_t i = 0; i < sequence.size(); ++i)
    if (sequence[i] >= grammar_->symbol_count() || grammar_->is_nonterminal(sequence[i]))
      return Error::at("/sequence/" + std::to_string(i), "not a terminal of the grammar");
  return Chart(*grammar_, *tables_, sequence, options).run();
}

Expected<ParseResult> parse(const Grammar& grammar, std::span<const SymbolId> sequence,
                            const ParseOptions& options) {
  return Parser(grammar).parse(sequence, options);
}

}  // namespace mpseq::grammar
