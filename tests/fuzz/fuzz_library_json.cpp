// The library JSON decoder behind POST /v1/libraries (schema, then api/library_json: sizes, finite
// numbers, PSD covariances): no crash, a message for every refusal, and the canonical form of an
// accepted library is a fixed point.
#include "resource_roundtrip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mpseq::fuzz::check_upload(mpseq::api::ResourceKind::library, data, size, "application/json");
  return 0;
}
