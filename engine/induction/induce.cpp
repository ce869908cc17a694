#include "engine/induction/induce.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

}  // namespace

Expected<void> check_options(const InductionOptions& o) {
  std::vector<Problem> problems;
  const auto within = [&](double v, double lo, double hi, const char* name) {
    if (!(std::isfinite(v) && v >= lo && v <= hi))
      problems.push_back({std::string("/options/") + name,
                          "must be between " + number_text(lo) + " and " + number_text(hi)});
  };
  within(o.score.likelihood_weight, 0, limits::kMaxWeight, "likelihood_weight");
  within(o.score.prior_weight, 0, limits::kMaxWeight, "prior_weight");
  within(o.score.dirichlet_weight, 0, limits::kMaxWeight, "dirichlet_weight");
  within(o.score.dirichlet_alpha, limits::kMinPositive, limits::kMaxWeight, "dirichlet_alpha");
  within(o.score.poisson_mean, limits::kMinPositive, limits::kMaxPoissonMean, "poisson_mean");
  within(o.temperature, limits::kMinPositive, limits::kMaxWeight, "temperature");
  const auto count = [&](std::size_t v, std::size_t lo, std::size_t hi, const char* name) {
    if (v < lo || v > hi)
      problems.push_back({std::string("/options/") + name,
                          "must be between " + std::to_string(lo) + " and " + std::to_string(hi)});
  };
  count(o.score.em_iterations, 0, limits::kMaxEmIterations, "em_iterations");
  count(o.beam_width, 1, limits::kMaxBeamWidth, "beam_width");
  count(o.expansions, 1, limits::kMaxExpansions, "expansions");
  count(o.patience, 0, limits::kMaxExpansions, "patience");
  count(o.mcmc_steps, 0, limits::kMaxProposals, "mcmc_steps");
  count(o.mcmc_patience, 1, limits::kMaxProposals, "mcmc_patience");
  count(o.max_proposals, 1, limits::kMaxProposals, "max_proposals");
  count(o.max_chunk_length, limits::kMinChunkLength, limits::kMaxChunkLength, "max_chunk_length");
  if (problems.empty()) return {};
  std::string message = problems.front().where + ": " + problems.front().message;
  return Error::invalid(std::move(message), std::move(problems));
}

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
