#pragma once
// The web UI: files of one directory, "/" -> index.html, "/tictactoe" -> tictactoe.html. Only
// regular files under the root with a known extension are served; "..", hidden names, backslashes
// and NUL bytes are refused, and the resolved path must stay inside the root (no symlink escape).
#include <optional>
#include <string>

#include "server/http/http_message.hpp"

namespace mpseq::server {

class StaticFiles {
 public:
  explicit StaticFiles(std::string root);
  // The file for a request path, or nothing (not a servable file: the caller answers 404).
  std::optional<HttpResponse> serve(const std::string& path) const;
  static std::optional<std::string> content_type_for(const std::string& file);

 private:
  std::string root_;  // canonical, empty when the directory does not exist
};

}  // namespace mpseq::server
