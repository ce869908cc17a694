#pragma once
// Request ids: a client's X-Request-Id is kept when it is short and plain (so it is safe to echo
// and to log), else a fresh random one is made.
#include <optional>
#include <string>
#include <string_view>

namespace mpseq::server {

bool is_valid_request_id(std::string_view id);
std::string request_id_for(const std::optional<std::string>& client_value);
// `bytes` random bytes (OpenSSL's CSPRNG) as lower-case hex.
std::string random_hex(std::size_t bytes);

}  // namespace mpseq::server
