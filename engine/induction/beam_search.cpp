#include <algorithm>

#include "engine/induction/operators.hpp"
#include "engine/induction/search_context.hpp"

namespace mpseq::induction {

namespace {

struct Ranked {
  double cheap;
  std::size_t order;  // generation order: ties keep it, so the search is the same everywhere
  bool merge;         // a merge, else a chunk
  CandidateGrammar grammar;
};

// Every chunk and merge of `grammar` that is new and admissible, best cheap score first.
std::vector<Ranked> neighbours(SearchContext& context, const CandidateGrammar& grammar) {
  std::vector<Ranked> out;
  std::size_t considered = 0;
  const auto consider = [&](CandidateGrammar candidate, bool is_merge) {
    // A level of a large grammar has many thousand candidates: the deadline is checked among them.
    if ((++considered & 31) == 0 && context.exhausted()) return;
    if (!context.seen().insert(fingerprint(candidate)).second) return;
    if (!context.admissible(candidate)) return;
    const double cheap = count_score(candidate, context.options().score);
    out.push_back(Ranked{cheap, out.size(), is_merge, std::move(candidate)});
  };
  for (const auto& c : chunk_candidates(grammar, context.options().max_chunk_length)) {
    if (context.exhausted()) break;
    consider(chunk(grammar, c.symbols), false);
  }
  for (std::size_t a = 0; a < grammar.nonterminal_count() && !context.exhausted(); ++a)
    for (std::size_t b = a + 1; b < grammar.nonterminal_count(); ++b) consider(merge(grammar, a, b), true);
  std::sort(out.begin(), out.end(), [](const Ranked& x, const Ranked& y) {
    return x.cheap != y.cheap ? x.cheap > y.cheap : x.order < y.order;
  });
  return out;
}

bool better(const ScoredGrammar& x, const ScoredGrammar& y) {
  return x.score.total > y.score.total;
}

}  // namespace

ScoredGrammar beam_search(SearchContext& context, const ScoredGrammar& start) {
  const auto& options = context.options();
  ScoredGrammar best = start;
  std::vector<ScoredGrammar> beam{start};
  context.seen().insert(fingerprint(start.grammar));
  std::size_t stale = 0;
  while (stale < options.patience && !context.exhausted()) {
    std::vector<ScoredGrammar> level;
    for (const auto& kept : beam) {
      // The best `expansions` chunks and the best `expansions` merges: on long demonstrations a
      // chunk's cheap gain outranks every merge, and a beam of chunks alone never generalises.
      std::size_t taken[2] = {0, 0};
      for (auto& candidate : neighbours(context, kept.grammar)) {
        if (context.exhausted()) break;
        if (taken[candidate.merge]++ >= options.expansions) continue;
        level.push_back(context.score(std::move(candidate.grammar)));
      }
    }
    if (level.empty()) break;
    ++context.report().beam_levels;
    std::stable_sort(level.begin(), level.end(), better);
    if (level.size() > options.beam_width) level.resize(options.beam_width);
    beam = std::move(level);
    if (beam.front().score.total > best.score.total + 1e-9) {
      best = beam.front();
      ++context.report().accepted;
      stale = 0;
    } else {
      ++stale;
    }
  }
  return best;
}

}  // namespace mpseq::induction
