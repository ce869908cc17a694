#include <algorithm>
#include <array>
#include <cmath>

#include "engine/core/random.hpp"
#include "engine/induction/operators.hpp"
#include "engine/induction/search_context.hpp"

namespace mpseq::induction {

namespace {

enum Move { kChunk, kInline, kMerge, kSplit, kMoves };
constexpr double kMoveWeight[kMoves] = {0.25, 0.15, 0.35, 0.25};
constexpr Move kInverse[kMoves] = {kInline, kChunk, kSplit, kMerge};

// How many candidates each move has in a grammar (merge: unordered pairs of nonterminals).
std::array<std::size_t, kMoves> candidate_counts(const CandidateGrammar& g, std::size_t max_chunk) {
  const auto n = g.nonterminal_count();
  return {chunk_candidates(g, max_chunk).size(), inline_candidates(g).size(), n * (n - 1) / 2,
          split_candidates(g).size()};
}

// log P(move | grammar): the mixture renormalised over the moves that have candidates.
double log_move_probability(const std::array<std::size_t, kMoves>& counts, Move move) {
  double total = 0.0;
  for (int m = 0; m < kMoves; ++m)
    if (counts[static_cast<std::size_t>(m)]) total += kMoveWeight[m];
  return counts[move] ? std::log(kMoveWeight[move] / total) : -INFINITY;
}

Move draw_move(const std::array<std::size_t, kMoves>& counts, Random& random) {
  double total = 0.0;
  for (int m = 0; m < kMoves; ++m)
    if (counts[static_cast<std::size_t>(m)]) total += kMoveWeight[m];
  double u = random.uniform() * total;
  for (int m = 0; m < kMoves; ++m) {
    if (!counts[static_cast<std::size_t>(m)]) continue;
    if (u < kMoveWeight[m]) return static_cast<Move>(m);
    u -= kMoveWeight[m];
  }
  for (int m = kMoves - 1; m >= 0; --m)
    if (counts[static_cast<std::size_t>(m)]) return static_cast<Move>(m);
  return kMerge;  // not reached: the caller stops when no move has a candidate
}

// log of the number of ways a split divides u uses into two non-empty groups (2^u − 2).
double log_partitions(std::size_t u) {
  if (u < 2) return 0.0;
  return static_cast<double>(u) * std::log(2.0) +
         std::log1p(-std::ldexp(1.0, 1 - static_cast<int>(std::min<std::size_t>(u, 60))));
}

}  // namespace

ScoredGrammar mcmc_search(SearchContext& context, const ScoredGrammar& start) {
  const auto& options = context.options();
  Random random = Random::stream(options.seed, 0x4d434d43);  // "MCMC"
  ScoredGrammar current = start, best = start;
  std::size_t stale = 0;
  for (std::size_t step = 0;
       step < options.mcmc_steps && stale < options.mcmc_patience && !context.exhausted(); ++step) {
    ++context.report().mcmc_steps;
    ++stale;
    const auto& g = current.grammar;
    const auto counts = candidate_counts(g, options.max_chunk_length);
    if (std::all_of(counts.begin(), counts.end(), [](std::size_t c) { return c == 0; }))
      break;  // nowhere to go
    const Move move = draw_move(counts, random);
    double log_forth = log_move_probability(counts, move) - std::log(static_cast<double>(counts[move]));
    CandidateGrammar proposed;
    std::size_t merged_uses = 0;  // for the correction of a merge: the uses its inverse split divides
    switch (move) {
      case kChunk: {
        const auto candidates = chunk_candidates(g, options.max_chunk_length);
        proposed = chunk(g, candidates[random.below(candidates.size())].symbols);
        break;
      }
      case kInline: {
        const auto candidates = inline_candidates(g);
        proposed = inline_nonterminal(g, candidates[random.below(candidates.size())]);
        break;
      }
      case kMerge: {
        const auto n = g.nonterminal_count();
        std::size_t pair = random.below(counts[kMerge]), a = 0;
        while (pair >= n - 1 - a) pair -= n - 1 - a++;
        const std::size_t b = a + 1 + pair;
        const auto used = uses(g);
        merged_uses = used[a] + used[b];
        proposed = merge(g, a, b);
        break;
      }
      case kSplit: {
        const auto candidates = split_candidates(g);
        const auto x = candidates[random.below(candidates.size())];
        const auto u = uses(g)[x];
        std::vector<bool> selected(u);
        // A uniform partition into two non-empty groups: redraw the (at most half) of draws that
        // put every use on one side.
        for (;;) {
          std::size_t taken = 0;
          for (std::size_t k = 0; k < u; ++k) taken += (selected[k] = random.uniform() < 0.5);
          if (taken > 0 && taken < u) break;
        }
        log_forth -= log_partitions(u);
        proposed = split(g, x, selected);
        break;
      }
      default:
        break;
    }
    if (!context.admissible(proposed)) continue;
    auto scored = context.score(std::move(proposed));
    if (!std::isfinite(scored.score.total)) continue;
    const auto back_counts = candidate_counts(scored.grammar, options.max_chunk_length);
    const Move inverse = kInverse[move];
    double log_back = back_counts[inverse] ? log_move_probability(back_counts, inverse) -
                                                 std::log(static_cast<double>(back_counts[inverse]))
                                           : -INFINITY;
    if (move == kMerge) log_back -= log_partitions(merged_uses);
    // Without a way back (the inverse has no candidate) the chain could not be reversed: the move
    // is still taken on its score alone, as the best-so-far search it also is.
    const double correction = std::isfinite(log_back) ? log_back - log_forth : 0.0;
    const double log_accept = (scored.score.total - current.score.total) / options.temperature + correction;
    if (log_accept >= 0.0 || std::log(random.uniform()) < log_accept) {
      current = std::move(scored);
      ++context.report().accepted;
      if (current.score.total > best.score.total + 1e-9) {
        best = current;
        stale = 0;
      }
    }
  }
  return best;
}

}  // namespace mpseq::induction
