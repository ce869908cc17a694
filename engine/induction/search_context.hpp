#pragma once
// What the two searches (beam_search.cpp, mcmc_search.cpp) share: the demonstrations, the bounds,
// the admissibility test every candidate passes before it is scored, and the running report.
#include <set>
#include <string>
#include <vector>

#include "engine/induction/induce.hpp"
#include "engine/induction/inside_outside.hpp"
#include "engine/induction/score.hpp"

namespace mpseq::induction {

class SearchContext {
 public:
  SearchContext(const std::vector<WeightedSentence>& sentences, std::size_t max_sentence,
                const InductionOptions& options, const std::vector<bool>* connectible,
                const InductionControl& control, InductionReport& report);

  // No unit cycle, and with a connectibility table no unconnectible pair next to each other.
  bool admissible(const CandidateGrammar& grammar);
  // Scores with EM; counts a proposal and publishes progress.
  ScoredGrammar score(CandidateGrammar grammar);
  // Cancelled, past the deadline or out of proposals; `stopped()` then says which.
  bool exhausted();
  bool cancelled() const;
  const std::string& stopped() const { return stopped_; }
  // Records a best score for progress.
  void offer_best(double score);

  const InductionOptions& options() const { return options_; }
  std::set<std::uint64_t>& seen() { return seen_; }
  InductionReport& report() { return report_; }

 private:
  const std::vector<WeightedSentence>& sentences_;
  std::size_t max_sentence_;
  const InductionOptions& options_;
  const std::vector<bool>* connectible_;
  const InductionControl& control_;
  InductionReport& report_;
  ChartScratch scratch_;
  std::set<std::uint64_t> seen_;
  std::string stopped_;
  double best_ = -INFINITY;
};

// Level by level: every chunk and merge of each kept grammar, ranked by the cheap score; the best
// `expansions` of each scored with EM; the best `beam_width` of all kept. Stops after `patience`
// levels without a better grammar. Returns the best grammar met.
ScoredGrammar beam_search(SearchContext& context, const ScoredGrammar& start);

// Metropolis–Hastings over the mixture of chunk, inline, merge and split (each proposing one of its
// candidates uniformly, split a uniform partition of the uses), with the proposal correction
// log q(back) − log q(forth). Returns the best grammar met.
ScoredGrammar mcmc_search(SearchContext& context, const ScoredGrammar& start);

}  // namespace mpseq::induction
