#include "server/http/static_files.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "server/limits.hpp"

namespace mpseq::server {
namespace {

using limits::kMaxStaticFileBytes;

}  // namespace

StaticFiles::StaticFiles(std::string root) {
  std::error_code ec;
  auto canonical = std::filesystem::canonical(root, ec);
  if (!ec && std::filesystem::is_directory(canonical, ec)) root_ = canonical.string();
}

std::optional<std::string> StaticFiles::content_type_for(const std::string& file) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"},       {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},  {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},               {".svg", "image/svg+xml"},
      {".png", "image/png"},                       {".jpg", "image/jpeg"},
      {".ico", "image/x-icon"},                    {".txt", "text/plain; charset=utf-8"},
      {".woff2", "font/woff2"},                    {".map", "application/json"},
      {".webp", "image/webp"}};
  const auto ext = std::filesystem::path(file).extension().string();
  auto it = types.find(ext);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

std::optional<HttpResponse> StaticFiles::serve(const std::string& path) const {
  if (root_.empty() || path.empty() || path.front() != '/' || path.size() > 512) return std::nullopt;
  std::string relative;
  if (path == "/") relative = "index.html";
  else if (path == "/tictactoe") relative = "tictactoe.html";
  else relative = path.substr(1);
  // Each segment must be a plain name: no "..", no hidden files, no empty segments.
  std::size_t start = 0;
  while (start <= relative.size()) {
    const auto slash = relative.find('/', start);
    const auto segment = relative.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (segment.empty() || segment.front() == '.') return std::nullopt;
    for (unsigned char c : segment)
      if (c < 0x20 || c == '\\' || c == 0x7f || c == ':') return std::nullopt;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  const auto type = content_type_for(relative);
  if (!type) return std::nullopt;
  std::error_code ec;
  const auto resolved = std::filesystem::canonical(std::filesystem::path(root_) / relative, ec);
  if (ec) return std::nullopt;
  const auto resolved_text = resolved.string();
  if (resolved_text.size() <= root_.size() || resolved_text.compare(0, root_.size(), root_) != 0 ||
      resolved_text[root_.size()] != '/')
    return std::nullopt;
  if (!std::filesystem::is_regular_file(resolved, ec) ||
      std::filesystem::file_size(resolved, ec) > kMaxStaticFileBytes)
    return std::nullopt;
  std::ifstream in(resolved, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream data;
  data << in.rdbuf();
  HttpResponse r;
  r.status = 200;
  r.content_type = *type;
  r.body = data.str();
  r.headers.emplace_back("Cache-Control", "no-cache");
  return r;
}

}  // namespace mpseq::server
