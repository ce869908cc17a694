#include "engine/induction/induce.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "engine/grammar/names.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/induction/learned_grammar.hpp"
#include "engine/induction/limits.hpp"
#include "engine/induction/operators.hpp"
#include "engine/induction/search_context.hpp"

namespace mpseq::induction {

const char* to_string(SearchKind kind) {
  switch (kind) {
    case SearchKind::beam:
      return "beam";
    case SearchKind::mcmc:
      return "mcmc";
    case SearchKind::beam_then_mcmc:
      return "beam_then_mcmc";
  }
  return "beam_then_mcmc";
}

namespace {

Expected<void> check_options(const InductionOptions& o) {
  std::vector<Problem> problems;
  const auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0))
      problems.push_back({std::string("/options/") + name, "must be a finite number >= 0"});
  };
  positive(o.score.likelihood_weight, "likelihood_weight");
  positive(o.score.prior_weight, "prior_weight");
  positive(o.score.dirichlet_weight, "dirichlet_weight");
  if (!(std::isfinite(o.score.dirichlet_alpha) && o.score.dirichlet_alpha > 0.0))
    problems.push_back({"/options/dirichlet_alpha", "must be a finite number > 0"});
  if (!(std::isfinite(o.score.poisson_mean) && o.score.poisson_mean > 0.0))
    problems.push_back({"/options/poisson_mean", "must be a finite number > 0"});
  if (!(std::isfinite(o.temperature) && o.temperature > 0.0))
    problems.push_back({"/options/temperature", "must be a finite number > 0"});
  if (o.score.em_iterations > 100) problems.push_back({"/options/em_iterations", "at most 100"});
  if (o.beam_width < 1 || o.beam_width > limits::kMaxBeamWidth)
    problems.push_back({"/options/beam_width", "between 1 and " + std::to_string(limits::kMaxBeamWidth)});
  if (o.expansions < 1 || o.expansions > 1000)
    problems.push_back({"/options/expansions", "between 1 and 1000"});
  if (o.max_proposals > limits::kMaxProposals)
    problems.push_back({"/options/max_proposals", "at most " + std::to_string(limits::kMaxProposals)});
  if (o.mcmc_steps > limits::kMaxProposals)
    problems.push_back({"/options/mcmc_steps", "at most " + std::to_string(limits::kMaxProposals)});
  if (o.max_chunk_length < 2 || o.max_chunk_length > 16)
    problems.push_back({"/options/max_chunk_length", "between 2 and 16"});
  if (problems.empty()) return {};
  std::string message = problems.front().where + ": " + problems.front().message;
  return Error::invalid(std::move(message), std::move(problems));
}

}  // namespace

Expected<InductionResult> induce(const SequenceCorpus& corpus, const InductionOptions& options,
                                 const Connectibility* connectibility, const InductionControl& control) {
  if (auto ok = check_corpus(corpus); !ok) return ok.error();
  if (auto ok = check_options(options); !ok) return ok.error();
  if (auto defect = grammar::name_defect(options.name); !defect.empty())
    return Error::at("/name", "the grammar's name " + std::string(defect));

  InductionResult result;
  auto& report = result.report;
  std::vector<std::string> terminals;
  const CandidateGrammar initial = least_general_grammar(corpus, terminals);

  // The distinct demonstrations, weighted by how often each was demonstrated.
  std::map<std::vector<std::string>, double> weight;
  for (const auto& s : corpus.sequences) {
    weight[s.terminals] += static_cast<double>(s.count);
    report.demonstrations += s.count;
  }
  std::map<std::string, Symbol> index;
  for (std::size_t t = 0; t < terminals.size(); ++t) index[terminals[t]] = static_cast<Symbol>(t);
  std::vector<WeightedSentence> sentences;
  std::size_t max_sentence = 1;
  for (const auto& [names, w] : weight) {
    WeightedSentence sentence{{}, w};
    for (const auto& n : names) sentence.terminals.push_back(index[n]);
    max_sentence = std::max(max_sentence, names.size());
    sentences.push_back(std::move(sentence));
  }
  report.distinct = sentences.size();

  // Which terminal may follow which: the table's verdict, or demonstrated.
  std::vector<bool> connectible;
  if (connectibility) {
    const auto n = terminals.size();
    connectible.assign(n * n, false);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        connectible[a * n + b] = connectibility->allows(terminals[a], terminals[b]);
    for (const auto& s : sentences)
      for (std::size_t k = 0; k + 1 < s.terminals.size(); ++k)
        connectible[static_cast<std::size_t>(s.terminals[k]) * n +
                    static_cast<std::size_t>(s.terminals[k + 1])] = true;
  }

  SearchContext context(sentences, max_sentence, options, connectibility ? &connectible : nullptr, control,
                        report);
  ScoredGrammar best = context.score(initial);
  report.initial_score = best.score.total;
  if (options.search != SearchKind::mcmc) best = beam_search(context, best);
  if (options.search != SearchKind::beam) best = mcmc_search(context, best);
  if (context.cancelled()) return Error{ErrorCode::cancelled, "the induction was cancelled", {}};
  report.stopped = context.stopped().empty() ? "converged" : context.stopped();

  result.grammar = to_grammar_spec(best, terminals, corpus, options.name);
  auto built = grammar::Grammar::build(result.grammar);
  if (!built)
    return Error{ErrorCode::internal, "the learned grammar does not validate: " + built.error().message,
                 built.error().problems};
  report.rules = result.grammar.rules.size();
  std::set<std::string> lhs;
  for (const auto& r : result.grammar.rules) lhs.insert(r.lhs);
  report.nonterminals = lhs.size();
  report.description_length = best.score.description_length;
  // The learned grammar as written (rounded probabilities), by the parser every user's parse goes
  // through: an independent computation of what the search's own chart estimated.
  report.log_likelihood = 0.0;
  const grammar::Parser parser(*built);
  for (const auto& [names, w] : weight) {
    auto symbols = grammar::to_sequence(*built, names);
    auto parsed = symbols ? parser.parse(*symbols) : Expected<grammar::ParseResult>(symbols.error());
    report.log_likelihood += parsed ? w * parsed->log_probability : -INFINITY;
  }
  report.score = best.score.total;
  return result;
}

}  // namespace mpseq::induction
