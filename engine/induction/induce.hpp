#pragma once
// Grammar induction (the paper's first step, §II): demonstrated sequences of primitives in, a
// probabilistic context-free grammar out — readable, more general than the demonstrations, and able
// to be sequenced at once, since it keeps the user's terminal declarations. The search maximises the
// posterior score of score.hpp over the grammars the operators of operators.hpp connect, starting
// from the least general grammar; docs/induction.md describes the method and its choices.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/clock.hpp"
#include "engine/core/expected.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/induction/connectibility.hpp"
#include "engine/induction/score.hpp"
#include "engine/induction/sequence_corpus.hpp"

namespace mpseq::induction {

enum class SearchKind { beam, mcmc, beam_then_mcmc };
const char* to_string(SearchKind kind);

struct InductionOptions {
  ScoreOptions score{};
  SearchKind search = SearchKind::beam_then_mcmc;
  std::size_t beam_width = 3;    // grammars kept per level
  std::size_t expansions = 3;    // chunks, and as many merges, of each kept grammar scored with EM per level
  std::size_t patience = 4;      // beam levels without a better grammar before it stops
  std::size_t mcmc_steps = 200;  // Metropolis–Hastings proposals after (or instead of) the beam
  std::size_t mcmc_patience = 100;     // proposals without a better grammar before MCMC stops
  double temperature = 1.0;            // the MH acceptance divides score differences by it
  std::size_t max_proposals = 20'000;  // grammars scored with EM, in all: the hard bound
  std::size_t max_chunk_length = 5;    // longest substring a chunk replaces
  std::uint64_t seed = 0;
  std::string name = "induced";  // the learned grammar's @name
};

// What the caller gives the run besides its inputs: cancellation, progress, a deadline.
struct InductionControl {
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<std::uint64_t>* proposals = nullptr;                // proposals scored so far
  std::atomic<double>* best_score = nullptr;                      // the best score so far
  std::optional<std::chrono::steady_clock::time_point> deadline;  // on `clock`
  const Clock* clock = &steady_clock();  // the engine reads no other clock (null: steady_clock())
};

struct InductionReport {
  std::size_t demonstrations = 0;  // counts included
  std::size_t distinct = 0;
  std::size_t rules = 0;  // of the learned grammar
  std::size_t nonterminals = 0;
  double description_length = 0.0;  // DL(G) of the search's grammar, nats
  double log_likelihood = 0.0;      // of the demonstrations under the learned grammar
  double score = 0.0;
  double initial_score = 0.0;  // of the least general grammar
  std::size_t proposals = 0;   // grammars scored with EM
  std::size_t accepted = 0;    // beam improvements and accepted MH moves
  std::size_t beam_levels = 0;
  std::size_t mcmc_steps = 0;
  std::size_t unconnectible = 0;  // candidates refused because they put unconnectible primitives together
  std::uint64_t chart_work = 0;
  std::string stopped;  // "converged", "max_proposals" or "deadline"
};

struct InductionResult {
  grammar::GrammarSpec grammar;
  InductionReport report;
};

// The options' problems, located at /options/NAME: each option within engine/induction/limits.hpp.
// induce() asks it first; a reader asks it too, to answer before a run starts.
Expected<void> check_options(const InductionOptions& options);

// Checks the corpus and options, searches, and returns the learned grammar (already validated and
// buildable). With `connectibility`, no learned grammar puts two terminals next to each other that
// it says cannot follow each other (demonstrated pairs always can). Fails with invalid_input for a
// bad corpus or option, cancelled when control.cancel is set.
Expected<InductionResult> induce(const SequenceCorpus& corpus, const InductionOptions& options = {},
                                 const Connectibility* connectibility = nullptr,
                                 const InductionControl& control = {});

}  // namespace mpseq::induction
