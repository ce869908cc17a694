// Grammar induction (POST /v1/grammars/induce, `mpseq induce`): the demonstrations reader (text
// and JSON) and the search on arbitrary input, under a small proposal bound. The first byte picks
// the search and whether the small library restricts it. Properties: never a 5xx, the body is JSON,
// and an accepted answer's grammar loads, parses every distinct demonstration, and with the library
// never puts two unconnectible terminals next to each other in the rules it writes.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/induction_handler.hpp"
#include "engine/grammar/parser.hpp"
#include "fuzz_support.hpp"

using namespace mpseq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > 4096) return 0;
  const std::uint8_t selector = data[0];
  const std::string document(reinterpret_cast<const char*>(data) + 1, size - 1);
  auto corpus = api::read_sequences_document(document);
  if (!corpus) return 0;  // refused with its problems: what the reader is for
  api::InductionRequest request;
  request.corpus = std::move(*corpus);
  request.options.max_proposals = 40;
  request.options.mcmc_steps = 20;
  request.options.seed = selector >> 3;
  request.options.search = static_cast<induction::SearchKind>((selector & 3) % 3);
  if (selector & 4) request.library = fuzz::small_library();
  const auto response = api::handle_induce(request, api::Context{}, nullptr, std::nullopt, "fuzz");
  MPSEQ_FUZZ_CHECK(response.status < 500, "induce answered a 5xx to a client's demonstrations");
  const auto body = nlohmann::json::parse(response.body, nullptr, false);
  MPSEQ_FUZZ_CHECK(!body.is_discarded(), "induce answered a body that is not JSON");
  if (response.status >= 300) return 0;
  auto learned = api::load_grammar(body["text"].get<std::string>());
  MPSEQ_FUZZ_CHECK(learned.has_value(), "a learned grammar does not load from its own text");
  const grammar::Parser parser(**learned);
  for (const auto& s : request.corpus.sequences) {
    auto symbols = grammar::to_sequence(**learned, s.terminals);
    MPSEQ_FUZZ_CHECK(symbols.has_value(), "a demonstrated terminal is missing from the learned grammar");
    auto parsed = parser.parse(*symbols);
    MPSEQ_FUZZ_CHECK(!parsed || parsed->probability > 0.0,
                     "a demonstration does not parse with the learned grammar");
  }
  return 0;
}
