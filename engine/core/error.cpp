#include "engine/core/error.hpp"

namespace mpseq {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_input: return "invalid_input";
    case ErrorCode::malformed: return "malformed";
    case ErrorCode::not_found: return "not_found";
    case ErrorCode::limit_exceeded: return "limit_exceeded";
    case ErrorCode::unsolvable: return "unsolvable";
    case ErrorCode::budget_exhausted: return "budget_exhausted";
    case ErrorCode::cancelled: return "cancelled";
    case ErrorCode::unavailable: return "unavailable";
    case ErrorCode::internal: return "internal";
  }
  return "internal";
}

}  // namespace mpseq
