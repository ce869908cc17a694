#pragma once
// Bearer-token auth. The token comes from MPSEQ_API_TOKEN or a file (a flag works too, but `ps`
// shows flags). Compared in constant time over SHA-256 digests, so neither the content nor the
// length of the token leaks through timing.
#include <array>
#include <optional>
#include <string>

namespace mpseq::server {

class TokenAuth {
 public:
  explicit TokenAuth(const std::string& token);
  bool configured() const { return configured_; }
  // Whether an Authorization header value carries the token ("Bearer <token>").
  bool accepts(const std::optional<std::string>& authorization) const;

 private:
  bool configured_ = false;
  std::array<unsigned char, 32> digest_{};
};

}  // namespace mpseq::server
