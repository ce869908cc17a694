// The grammar JSON decoder behind POST /v1/grammars (schema, then api/grammar_json): no crash, a
// message for every refusal, and the canonical form of an accepted grammar is a fixed point.
#include "resource_roundtrip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mpseq::fuzz::check_upload(mpseq::api::ResourceKind::grammar, data, size, "application/json");
  return 0;
}
