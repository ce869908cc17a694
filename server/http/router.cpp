#include "server/http/router.hpp"

#include <algorithm>
#include <string_view>

namespace mpseq::server {
namespace {

std::vector<std::string_view> split(std::string_view path) {
  std::vector<std::string_view> parts;
  if (path.empty() || path.front() != '/') return parts;
  path.remove_prefix(1);
  while (true) {
    const auto slash = path.find('/');
    parts.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return parts;
}

// A template segment is a literal or "{name}" with an optional literal suffix ("{name}.json").
bool match_segment(std::string_view pattern, std::string_view segment, std::map<std::string, std::string>& params) {
  if (pattern.empty() || pattern.front() != '{') return pattern == segment;
  const auto close = pattern.find('}');
  const auto name = pattern.substr(1, close - 1);
  const auto suffix = pattern.substr(close + 1);
  if (segment.size() <= suffix.size() || !segment.ends_with(suffix)) return false;
  params[std::string(name)] = std::string(segment.substr(0, segment.size() - suffix.size()));
  return true;
}

bool match_path(const std::string& pattern, const std::string& path, std::map<std::string, std::string>& params) {
  const auto want = split(pattern);
  const auto have = split(path);
  if (want.size() != have.size() || want.empty()) return false;
  for (std::size_t i = 0; i < want.size(); ++i)
    if (!match_segment(want[i], have[i], params)) return false;
  return true;
}

}  // namespace

void Router::add(Route route) { routes_.push_back(std::move(route)); }

std::optional<RouteMatch> Router::match(const std::string& method, const std::string& path,
                                        std::vector<std::string>* allowed) const {
  const std::string& effective = method == "HEAD" ? std::string("GET") : method;
  // Literal routes win over templates ("/v1/libraries/learn" before "/v1/libraries/{id}").
  std::optional<RouteMatch> best;
  int best_literals = -1;
  for (const auto& route : routes_) {
    std::map<std::string, std::string> params;
    if (!match_path(route.pattern, path, params)) continue;
    if (route.method != effective) {
      if (allowed && std::find(allowed->begin(), allowed->end(), route.method) == allowed->end())
        allowed->push_back(route.method);
      continue;
    }
    const int literals = static_cast<int>(split(route.pattern).size() - params.size());
    if (literals > best_literals) {
      best = RouteMatch{&route, std::move(params), {}};
      best_literals = literals;
    }
  }
  return best;
}

}  // namespace mpseq::server
