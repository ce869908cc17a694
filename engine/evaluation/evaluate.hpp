#pragma once
// The paper's general evaluation scheme (§II, schemes (9) and (10), §II-C) over a grammar and a
// primitive library: a pure function of its inputs and the seed, safe to call from many threads.
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::evaluation {

// Every problem of the search's and the answer's options (k_sigma, max_depth, max_evaluations,
// deadline_ms, the trajectory's phases), at "/options/...": the only place their ranges are
// checked. check_request includes them; a reader of a request checks what it read with it, so it
// refuses the options before it resolves the grammar.
std::vector<Problem> check_options(const Options& options);

// Every problem of the request against this grammar and library, located by JSON pointer into the
// request ("/targets/stone/0/point", "/options/k_sigma", "/start"): points with dimensions the
// library lacks, keywords no target key could fill, bad options. Empty when it can be evaluated.
std::vector<Problem> check_request(const grammar::Grammar& grammar, const primitives::Library& library,
                                   const Request& request);

// Evaluates the request. Fails only for malformed input (check_compatibility, check_request);
// unsolvable requests and exhausted budgets are results with their reasons.
Expected<Result> evaluate(const grammar::Grammar& grammar, const primitives::Library& library,
                          const Request& request, const Control& control = {});

// The same for a request already found to fit (check_compatibility and check_request answered
// nothing, as api/ establishes for every request it builds), so the checks do not run twice.
Result evaluate_checked(const grammar::Grammar& grammar, const primitives::Library& library,
                        const Request& request, const Control& control = {});

}  // namespace mpseq::evaluation
