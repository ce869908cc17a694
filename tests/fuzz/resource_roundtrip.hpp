#pragma once
// The property every upload decoder shares (api/resource_handlers.hpp): a body the decoder accepts
// has a canonical JSON that is a fixed point — reloading it (as the store does at start) and
// uploading it again both give the same content id. A refused body carries a message.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/resource_handlers.hpp"
#include "fuzz_support.hpp"

namespace mpseq::fuzz {

inline void check_upload(api::ResourceKind kind, const std::uint8_t* data, std::size_t size,
                         const std::string& content_type) {
  api::Request request;
  request.body.assign(reinterpret_cast<const char*>(data), size);
  request.content_type = content_type;
  auto record = api::prepare_resource(kind, request);
  if (!record) {
    MPSEQ_FUZZ_CHECK(!record.error().message.empty(), "a refused upload without a message");
    MPSEQ_FUZZ_CHECK(record.error().code != ErrorCode::internal, "a client's upload is an internal error");
    return;
  }
  MPSEQ_FUZZ_CHECK(api::is_content_id(record->id), "the id is not a SHA-256 hex digest");
  auto reloaded = api::load_resource(kind, record->id, record->canonical);
  MPSEQ_FUZZ_CHECK(reloaded.has_value(), "the canonical JSON of an accepted upload does not reload to its id");
  api::Request again;
  again.body = record->canonical;
  again.content_type = "application/json";
  auto reuploaded = api::prepare_resource(kind, again);
  MPSEQ_FUZZ_CHECK(reuploaded.has_value(), "uploading the canonical JSON again is refused");
  MPSEQ_FUZZ_CHECK(reuploaded->id == record->id, "uploading the canonical JSON again gives another id");
}

}  // namespace mpseq::fuzz
