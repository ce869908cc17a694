#include "server/http/request_id.hpp"

#include <openssl/rand.h>

#include <random>
#include <vector>

namespace mpseq::server {

bool is_valid_request_id(std::string_view id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.' || c == ':';
    if (!ok) return false;
  }
  return true;
}

std::string random_hex(std::size_t bytes) {
  std::vector<unsigned char> buffer(bytes);
  if (RAND_bytes(buffer.data(), static_cast<int>(buffer.size())) != 1) {
    // Not for secrets: ids only need to be unique.
    thread_local std::mt19937_64 fallback{std::random_device{}()};
    for (auto& b : buffer) b = static_cast<unsigned char>(fallback());
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes * 2);
  for (unsigned char b : buffer) {
    out += kHex[b >> 4];
    out += kHex[b & 15];
  }
  return out;
}

std::string request_id_for(const std::optional<std::string>& client_value) {
  if (client_value && is_valid_request_id(*client_value)) return *client_value;
  return random_hex(16);
}

}  // namespace mpseq::server
