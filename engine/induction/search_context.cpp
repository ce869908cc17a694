#include "engine/induction/search_context.hpp"

namespace mpseq::induction {

SearchContext::SearchContext(const std::vector<WeightedSentence>& sentences, std::size_t max_sentence,
                             const InductionOptions& options, const std::vector<bool>* connectible,
                             const InductionControl& control, InductionReport& report)
    : sentences_(sentences),
      max_sentence_(max_sentence),
      options_(options),
      connectible_(connectible),
      control_(control),
      report_(report) {}

bool SearchContext::admissible(const CandidateGrammar& grammar) {
  if (grammar.rules.empty() || grammar.rules[0].empty() || has_unit_cycle(grammar)) return false;
  if (!connectible_) return true;
  const auto adjacent = adjacent_terminals(grammar);
  for (std::size_t k = 0; k < adjacent.size(); ++k)
    if (adjacent[k] && !(*connectible_)[k]) {
      ++report_.unconnectible;
      return false;
    }
  return true;
}

ScoredGrammar SearchContext::score(CandidateGrammar grammar) {
  auto scored = score_with_em(std::move(grammar), sentences_, max_sentence_, options_.score, scratch_,
                              &report_.chart_work);
  ++report_.proposals;
  if (control_.proposals) control_.proposals->store(report_.proposals);
  offer_best(scored.score.total);
  return scored;
}

void SearchContext::offer_best(double score) {
  if (score > best_) {
    best_ = score;
    if (control_.best_score) control_.best_score->store(score);
  }
}

bool SearchContext::cancelled() const {
  return control_.cancel && control_.cancel->load();
}

bool SearchContext::exhausted() {
  if (!stopped_.empty()) return true;
  if (cancelled())
    stopped_ = "cancelled";
  else if (report_.proposals >= options_.max_proposals)
    stopped_ = "max_proposals";
  else if (control_.deadline &&
           (control_.clock ? *control_.clock : steady_clock()).now() > *control_.deadline)
    stopped_ = "deadline";
  return !stopped_.empty();
}

}  // namespace mpseq::induction
