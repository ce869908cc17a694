#pragma once
// JSON <-> grammar induction (POST /v1/grammars/induce, `mpseq induce`): the request read into
// an InductionRequest with a JSON pointer per problem, and the report written out.
//
//   {"sequences": [["pick_far", "close", …], {"sequence": […], "count": 3}, …],
//    "terminals"?: {"pick_far": {"primitive"?: "pick", "keywords"?: ["stone"]}, …},
//    "library"?: <id or name of a stored library, or a library's JSON form>,
//    "seed"?: 0, "name"?: "induced", "store"?: false, "wait"?: true,
//    "options"?: {"search", "beam_width", "expansions", "patience", "mcmc_steps", "mcmc_patience",
//                 "temperature", "max_proposals", "max_chunk_length", "likelihood_weight",
//                 "prior_weight", "dirichlet_weight", "dirichlet_alpha", "poisson_mean",
//                 "em_iterations", "k_sigma"}}
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "engine/core/expected.hpp"
#include "engine/induction/induce.hpp"

namespace mpseq::api {

struct InductionRequest {
  induction::SequenceCorpus corpus;
  induction::InductionOptions options;
  std::shared_ptr<const primitives::Library> library;  // with it, connectibility restricts the search
  primitives::ReachOptions reach;
  bool store = false;
  bool wait = true;
};

// Reads the body; a stored library is resolved through the context's catalog.
Expected<InductionRequest> induction_request_from_json(const nlohmann::json& body, const Context& context);

// The demonstrations file of `mpseq induce`: the text form (engine/induction/sequence_corpus.hpp)
// or the request's JSON form (only "sequences" and "terminals" are read), told apart by a leading '{'.
Expected<induction::SequenceCorpus> read_sequences_document(std::string_view document);

nlohmann::json induction_report_json(const induction::InductionReport& report,
                                     const InductionRequest& request, double seconds);

}  // namespace mpseq::api
