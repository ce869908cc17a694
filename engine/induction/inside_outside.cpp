#include "engine/induction/inside_outside.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mpseq::induction {

namespace {

bool has_bit(const std::vector<std::uint64_t>& bits, std::size_t k) {
  return (bits[k >> 6] >> (k & 63)) & 1u;
}
void set_bit(std::vector<std::uint64_t>& bits, std::size_t k) {
  bits[k >> 6] |= std::uint64_t{1} << (k & 63);
}

// Where a symbol's spans of length `length` starting at `start` live in a sentence of n terminals:
// spans are stored by length, then by start, for the lengths the symbol can derive.
struct Layout {
  const ChartGrammar& chart;
  const std::vector<std::size_t>& offset;
  std::size_t n;

  std::uint32_t lo(std::uint32_t s) const { return std::max<std::uint32_t>(1, chart.min_length[s]); }
  std::uint32_t hi(std::uint32_t s) const {
    return std::min<std::uint32_t>(chart.max_length[s], static_cast<std::uint32_t>(n));
  }
  bool stored(std::uint32_t s, std::size_t length) const {
    return s >= chart.terminal_count && length >= lo(s) && length <= hi(s);
  }
  std::size_t index(std::uint32_t s, std::size_t start, std::size_t length) const {
    const std::size_t l0 = lo(s);
    // Σ_{l = l0}^{length - 1} (n + 1 - l)
    const std::size_t before = (length - l0) * (n + 1) - ((length - 1) * length / 2 - (l0 - 1) * l0 / 2);
    return offset[s] + before + start;
  }
};

}  // namespace

std::vector<std::size_t> rule_offsets(const CandidateGrammar& grammar) {
  std::vector<std::size_t> out(grammar.rules.size() + 1, 0);
  for (std::size_t a = 0; a < grammar.rules.size(); ++a) out[a + 1] = out[a] + grammar.rules[a].size();
  return out;
}

ChartGrammar compile_chart(const CandidateGrammar& grammar, const std::vector<double>& probability,
                           std::size_t max_sentence) {
  ChartGrammar c;
  const std::size_t t = grammar.terminal_count, n = grammar.rules.size();
  c.terminal_count = t;
  c.nonterminal_count = n;
  c.probability = probability;
  c.max_sentence = max_sentence;
  const auto id = [t](Symbol s) {
    return static_cast<std::uint32_t>(is_nonterminal(s) ? t + nonterminal_index(s)
                                                        : static_cast<std::size_t>(s));
  };
  const auto cap = static_cast<std::uint32_t>(max_sentence + 1);

  // Yield-length bounds and FIRST sets of the nonterminals, by fixpoint over the rules.
  c.min_length.assign(t + n, cap);
  c.max_length.assign(t + n, 0);
  const std::size_t words = (t + 63) / 64 + 1;
  c.first.assign(t + n, std::vector<std::uint64_t>(words, 0));
  for (std::size_t k = 0; k < t; ++k) {
    c.min_length[k] = c.max_length[k] = 1;
    set_bit(c.first[k], k);
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < n; ++a)
      for (const auto& rule : grammar.rules[a]) {
        std::uint32_t lo = 0, hi = 0;
        for (Symbol s : rule.rhs) {
          lo = std::min(cap, lo + c.min_length[id(s)]);
          hi = std::min(cap, hi + c.max_length[id(s)]);
        }
        auto& mn = c.min_length[t + a];
        auto& mx = c.max_length[t + a];
        if (lo < mn) mn = lo, changed = true;
        if (hi > mx) mx = hi, changed = true;
        const auto& from = c.first[id(rule.rhs.front())];
        auto& into = c.first[t + a];
        for (std::size_t w = 0; w < words; ++w)
          if ((from[w] | into[w]) != into[w]) into[w] |= from[w], changed = true;
      }
  }

  // Rules as units and binaries, long right-hand sides through shared prefix symbols.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> prefixes;
  std::uint32_t next = static_cast<std::uint32_t>(t + n);
  const auto prefix = [&](std::uint32_t left, std::uint32_t right) {
    auto [it, fresh] = prefixes.emplace(std::make_pair(left, right), next);
    if (fresh) {
      c.binaries.push_back({next, left, right, -1});
      c.min_length.push_back(std::min(cap, c.min_length[left] + c.min_length[right]));
      c.max_length.push_back(std::min(cap, c.max_length[left] + c.max_length[right]));
      c.first.push_back(c.first[left]);
      ++next;
    }
    return it->second;
  };
  const auto offsets = rule_offsets(grammar);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t k = 0; k < grammar.rules[a].size(); ++k) {
      const auto& rhs = grammar.rules[a][k].rhs;
      const auto r = static_cast<std::int32_t>(offsets[a] + k);
      const auto parent = static_cast<std::uint32_t>(t + a);
      if (rhs.size() == 1) {
        c.units.push_back({parent, id(rhs[0]), r});
        continue;
      }
      std::uint32_t left = id(rhs[0]);
      for (std::size_t m = 1; m + 1 < rhs.size(); ++m) left = prefix(left, id(rhs[m]));
      c.binaries.push_back({parent, left, id(rhs.back()), r});
    }
  c.symbol_count = next;

  // Units children first: a depth-first order of the (acyclic) unit graph.
  std::vector<std::vector<std::uint32_t>> unit_children(t + n);
  for (const auto& u : c.units)
    if (u.child >= t) unit_children[u.parent].push_back(u.child);
  std::vector<std::uint32_t> rank(t + n, 0);
  std::vector<int> state(t + n, 0);
  std::uint32_t counter = 0;
  for (std::uint32_t root = static_cast<std::uint32_t>(t); root < t + n; ++root) {
    if (state[root]) continue;
    std::vector<std::pair<std::uint32_t, std::size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [s, k] = stack.back();
      if (k < unit_children[s].size()) {
        const auto child = unit_children[s][k++];
        if (!state[child]) {
          state[child] = 1;
          stack.emplace_back(child, 0);
        }
        continue;
      }
      rank[s] = counter++;
      stack.pop_back();
    }
  }
  std::stable_sort(c.units.begin(), c.units.end(),
                   [&rank](const ChartGrammar::Unit& x, const ChartGrammar::Unit& y) {
                     return rank[x.parent] < rank[y.parent];
                   });

  c.binaries_by_length.assign(max_sentence + 1, {});
  for (std::uint32_t b = 0; b < c.binaries.size(); ++b) {
    const auto& node = c.binaries[b];
    const std::uint32_t lo = c.min_length[node.left] + c.min_length[node.right];
    const std::uint32_t hi = std::min(cap, c.max_length[node.left] + c.max_length[node.right]);
    for (std::uint32_t len = std::max<std::uint32_t>(lo, 2);
         len <= std::min<std::uint32_t>(hi, static_cast<std::uint32_t>(max_sentence)); ++len)
      c.binaries_by_length[len].push_back(b);
  }
  return c;
}

ExpectedCounts expected_counts(const ChartGrammar& chart, const std::vector<WeightedSentence>& sentences,
                               ChartScratch& scratch, bool want_counts) {
  ExpectedCounts out;
  out.rule.assign(chart.probability.size(), 0.0);
  const std::uint32_t start = static_cast<std::uint32_t>(chart.terminal_count);  // nonterminal 0
  for (const auto& sentence : sentences) {
    const auto& w = sentence.terminals;
    const std::size_t n = w.size();
    if (n == 0 || n > chart.max_sentence) {
      ++out.unparsed;
      continue;
    }
    // The layout of this sentence length.
    scratch.offset.assign(chart.symbol_count, 0);
    Layout layout{chart, scratch.offset, n};
    std::size_t total = 0;
    for (std::uint32_t s = static_cast<std::uint32_t>(chart.terminal_count); s < chart.symbol_count; ++s) {
      scratch.offset[s] = total;
      const auto lo = layout.lo(s), hi = layout.hi(s);
      if (lo <= hi) total += (hi - lo + 1) * (n + 1) - ((hi * (hi + 1)) / 2 - ((lo - 1) * lo) / 2);
    }
    scratch.inside.assign(total, 0.0L);
    Real* in = scratch.inside.data();
    const auto inside = [&](std::uint32_t s, std::size_t i, std::size_t len) -> Real {
      if (s < chart.terminal_count) return len == 1 && static_cast<std::uint32_t>(w[i]) == s ? 1.0L : 0.0L;
      return layout.stored(s, len) ? in[layout.index(s, i, len)] : 0.0L;
    };
    const auto split_range = [&](const ChartGrammar::Binary& node, std::size_t len, std::size_t& a0,
                                 std::size_t& a1) {
      const std::size_t min_l = std::max<std::size_t>(1, chart.min_length[node.left]);
      const std::size_t max_l = chart.max_length[node.left];
      const std::size_t min_r = std::max<std::size_t>(1, chart.min_length[node.right]);
      const std::size_t max_r = chart.max_length[node.right];
      a0 = std::max(min_l, len > max_r ? len - max_r : std::size_t{1});
      a1 = std::min(max_l, len - std::min(len - 1, min_r));
    };

    for (std::size_t len = 1; len <= n; ++len)
      for (std::size_t i = 0; i + len <= n; ++i) {
        const auto t0 = static_cast<std::size_t>(w[i]);
        for (auto b : chart.binaries_by_length[len]) {
          const auto& node = chart.binaries[b];
          if (!has_bit(chart.first[node.parent], t0) || !layout.stored(node.parent, len)) continue;
          std::size_t a0, a1;
          split_range(node, len, a0, a1);
          Real sum = 0.0L;
          for (std::size_t a = a0; a <= a1; ++a) {
            ++out.work;
            const Real l = inside(node.left, i, a);
            if (l == 0.0L) continue;
            sum += l * inside(node.right, i + a, len - a);
          }
          if (sum != 0.0L)
            in[layout.index(node.parent, i, len)] +=
                (node.rule >= 0 ? static_cast<Real>(chart.probability[static_cast<std::size_t>(node.rule)])
                                : 1.0L) *
                sum;
        }
        for (const auto& u : chart.units) {
          if (!layout.stored(u.parent, len)) continue;
          const Real c = inside(u.child, i, len);
          if (c != 0.0L)
            in[layout.index(u.parent, i, len)] +=
                static_cast<Real>(chart.probability[static_cast<std::size_t>(u.rule)]) * c;
        }
      }
    const Real p = inside(start, 0, n);
    if (!(p > 0.0L)) {
      ++out.unparsed;
      out.log_likelihood = -INFINITY;
      continue;
    }
    out.log_likelihood += sentence.weight * static_cast<double>(std::log(p));
    if (!want_counts) continue;

    scratch.outside.assign(total, 0.0L);
    Real* ou = scratch.outside.data();
    ou[layout.index(start, 0, n)] = 1.0L;
    const Real scale = static_cast<Real>(sentence.weight) / p;
    for (std::size_t len = n; len >= 1; --len)
      for (std::size_t i = 0; i + len <= n; ++i) {
        for (auto u = chart.units.rbegin(); u != chart.units.rend(); ++u) {
          if (!layout.stored(u->parent, len)) continue;
          const Real o = ou[layout.index(u->parent, i, len)];
          if (o == 0.0L) continue;
          const Real c = inside(u->child, i, len);
          if (c == 0.0L) continue;
          const Real q = static_cast<Real>(chart.probability[static_cast<std::size_t>(u->rule)]);
          out.rule[static_cast<std::size_t>(u->rule)] += static_cast<double>(o * q * c * scale);
          if (layout.stored(u->child, len)) ou[layout.index(u->child, i, len)] += o * q;
        }
        for (auto b : chart.binaries_by_length[len]) {
          const auto& node = chart.binaries[b];
          if (!layout.stored(node.parent, len)) continue;
          const std::size_t at = layout.index(node.parent, i, len);
          const Real o = ou[at];
          if (o == 0.0L || in[at] == 0.0L) continue;
          const Real q = node.rule >= 0
                             ? static_cast<Real>(chart.probability[static_cast<std::size_t>(node.rule)])
                             : 1.0L;
          std::size_t a0, a1;
          split_range(node, len, a0, a1);
          Real used = 0.0L;
          for (std::size_t a = a0; a <= a1; ++a) {
            const Real l = inside(node.left, i, a);
            if (l == 0.0L) continue;
            const Real r = inside(node.right, i + a, len - a);
            if (r == 0.0L) continue;
            if (layout.stored(node.left, a)) ou[layout.index(node.left, i, a)] += o * q * r;
            if (layout.stored(node.right, len - a)) ou[layout.index(node.right, i + a, len - a)] += o * q * l;
            used += l * r;
          }
          if (node.rule >= 0)
            out.rule[static_cast<std::size_t>(node.rule)] += static_cast<double>(o * q * used * scale);
        }
      }
  }
  return out;
}

}  // namespace mpseq::induction
