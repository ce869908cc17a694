#include "server/http/router.hpp"

#include <algorithm>
#include <string_view>

namespace mpseq::server {
namespace {

// The segments of "/a/b/c"; an empty list for a path that does not start with '/'.
template <class Segment>
std::vector<Segment> split(std::string_view path) {
  std::vector<Segment> parts;
  if (path.empty() || path.front() != '/') return parts;
  path.remove_prefix(1);
  while (true) {
    const auto slash = path.find('/');
    parts.emplace_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return parts;
}

bool is_parameter(std::string_view pattern) { return !pattern.empty() && pattern.front() == '{'; }

// A template segment is a literal or "{name}" with an optional literal suffix ("{name}.json").
bool segment_matches(std::string_view pattern, std::string_view segment) {
  if (!is_parameter(pattern)) return pattern == segment;
  const auto suffix = pattern.substr(pattern.find('}') + 1);
  return segment.size() > suffix.size() && segment.ends_with(suffix);
}

void add_parameter(std::string_view pattern, std::string_view segment, std::map<std::string, std::string>& params) {
  const auto close = pattern.find('}');
  const auto suffix_size = pattern.size() - close - 1;
  params[std::string(pattern.substr(1, close - 1))] = std::string(segment.substr(0, segment.size() - suffix_size));
}

}  // namespace

void Router::add(Route route) {
  Template t;
  t.segments = split<std::string>(route.pattern);
  t.literals = static_cast<int>(std::count_if(t.segments.begin(), t.segments.end(),
                                              [](const std::string& s) { return !is_parameter(s); }));
  routes_.push_back(std::move(route));
  templates_.push_back(std::move(t));
}

std::optional<RouteMatch> Router::match(const std::string& method, const std::string& path,
                                        std::vector<std::string>* allowed) const {
  const std::string_view effective = method == "HEAD" ? std::string_view("GET") : std::string_view(method);
  const auto have = split<std::string_view>(path);
  // Literal routes win over templates ("/v1/libraries/learn" before "/v1/libraries/{id}").
  std::size_t best = routes_.size();
  for (std::size_t r = 0; r < routes_.size(); ++r) {
    const auto& want = templates_[r].segments;
    if (want.size() != have.size() || want.empty()) continue;
    bool matches = true;
    for (std::size_t i = 0; i < want.size() && matches; ++i) matches = segment_matches(want[i], have[i]);
    if (!matches) continue;
    const Route& route = routes_[r];
    if (route.method != effective) {
      if (allowed && std::find(allowed->begin(), allowed->end(), route.method) == allowed->end())
        allowed->push_back(route.method);
      continue;
    }
    if (best == routes_.size() || templates_[r].literals > templates_[best].literals) best = r;
  }
  if (best == routes_.size()) return std::nullopt;
  RouteMatch found;
  found.route = &routes_[best];
  const auto& want = templates_[best].segments;
  for (std::size_t i = 0; i < want.size(); ++i)
    if (is_parameter(want[i])) add_parameter(want[i], have[i], found.params);
  return found;
}

}  // namespace mpseq::server
