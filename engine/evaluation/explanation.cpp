#include "engine/evaluation/explanation.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace mpseq::evaluation {

namespace {

std::string number(double v, int decimals) {
  if (!std::isfinite(v)) return v > 0 ? "infinitely many" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

}  // namespace

std::string format_point(const primitives::Point& point, const std::vector<std::string>& dims) {
  std::string out = "{";
  for (std::size_t i = 0; i < point.dims.size(); ++i) {
    const auto d = static_cast<std::size_t>(point.dims[i]);
    out += (i ? ", " : "") + (d < dims.size() ? dims[d] : std::to_string(d)) + ": " +
           number(point.values[static_cast<Eigen::Index>(i)], 3);
  }
  return out + "}";
}

Explanation::Explanation(const grammar::Grammar& grammar, const primitives::Library& library,
                         const Request& request)
    : grammar_(grammar), library_(library), request_(request) {}

Failure& Explanation::entry(const Key& key, Failure::Assertion assertion, std::uint32_t progress,
                            const SymbolPath& path) {
  auto [it, created] = entries_.try_emplace(key);
  Failure& f = it->second;
  if (created) {
    order_[key] = order_.size();
    f.assertion = assertion;
    f.progress = progress;
    paths_[key] = path;
  } else if (progress > f.progress) {
    // The deepest occurrence is the most telling place to point at.
    f.progress = progress;
    paths_[key] = path;
  }
  ++f.count;
  return f;
}

void Explanation::terminal_failed(grammar::SymbolId terminal, const TerminalFailure& failure,
                                  std::uint32_t progress, std::optional<grammar::SymbolId> after,
                                  const SymbolPath& path) {
  const int t = static_cast<int>(terminal);
  const std::string& primitive = grammar_.terminal(terminal).primitive;
  Key key;
  switch (failure.assertion) {
    case Failure::Assertion::reachable_target:
      key = {0, -1, failure.key, failure.index, 0};
      break;
    case Failure::Assertion::target_present:
      key = {1, -1, failure.key, 0, 0};
      break;
    case Failure::Assertion::condition:
      key = {2, t, failure.key, failure.index, 0};
      break;
    default:
      key = {3, t, after ? static_cast<int>(*after) : -1, 0, 0};
      break;
  }
  Failure& f = entry(key, failure.assertion, progress, path);
  // Listed in the grammar's order of symbols, not in the (random) order they were tried.
  auto& tried = tried_[key];
  if (auto at = std::lower_bound(tried.begin(), tried.end(), terminal);
      at == tried.end() || *at != terminal) {
    tried.insert(at, terminal);
    f.primitives.clear();
    for (auto s : tried) {
      const auto& name = grammar_.terminal(s).primitive;
      if (std::find(f.primitives.begin(), f.primitives.end(), name) == f.primitives.end())
        f.primitives.push_back(name);
    }
  }
  const bool closer = f.count == 1 || failure.reach.distance < f.distance;
  if (f.count == 1) {
    f.keyword =
        failure.key >= 0 ? request_.targets[static_cast<std::size_t>(failure.key)].key : std::string();
    if (failure.key >= 0 && failure.index >= 0)
      f.label = request_.targets[static_cast<std::size_t>(failure.key)]
                    .points[static_cast<std::size_t>(failure.index)]
                    .label;
    f.index = failure.index;
    f.after = after ? grammar_.symbol_name(*after) : std::string();
    if (failure.assertion == Failure::Assertion::condition)
      f.message = failure.detail;  // kept until describe()
    if (failure.assertion == Failure::Assertion::target_present && failure.key < 0) {
      // The keyword itself is missing from the request: name it from the terminal.
      for (std::size_t i = 0; i < grammar_.terminal(terminal).keywords.size(); ++i) {
        const auto& kw = grammar_.terminal(terminal).keywords[i];
        bool known = false;
        for (const auto& list : request_.targets) known = known || list.key == kw;
        if (!known) {
          f.keyword = kw;
          break;
        }
      }
    }
  }
  if (closer) {
    f.terminal = grammar_.symbol_name(terminal);
    f.primitive = primitive;
    f.point = failure.point;
    f.phase = failure.reach.phase;
    f.distance = failure.reach.distance;
    f.dimension = failure.reach.worst_dim;
  }
}

void Explanation::viapoint_missed(grammar::SymbolId terminal, const ViapointMiss& miss) {
  auto [it, created] = closest_viapoint_miss_.try_emplace(miss.index);
  Failure& f = it->second;
  if (created || miss.reach.distance < f.distance) {
    f.terminal = grammar_.symbol_name(terminal);
    f.primitive = grammar_.terminal(terminal).primitive;
    f.phase = miss.reach.phase;
    f.distance = miss.reach.distance;
    f.dimension = miss.reach.worst_dim;
  }
}

void Explanation::viapoints_left(std::uint32_t index, std::uint32_t progress, const SymbolPath& path) {
  Failure& f =
      entry({4, -1, -1, static_cast<int>(index), 0}, Failure::Assertion::viapoints_empty, progress, path);
  f.index = static_cast<int>(index);
  f.label = request_.viapoints[index].label;
  f.point = request_.viapoints[index].point;
  if (auto it = closest_viapoint_miss_.find(index); it != closest_viapoint_miss_.end()) {
    f.terminal = it->second.terminal;
    f.primitive = it->second.primitive;
    f.phase = it->second.phase;
    f.distance = it->second.distance;
    f.dimension = it->second.dimension;
  }
}

void Explanation::attribute_failed(grammar::SymbolId nonterminal, const std::string& reason,
                                   std::uint32_t progress, const SymbolPath& path) {
  auto [it, fresh] = attribute_reasons_.try_emplace(reason, static_cast<int>(attribute_reasons_.size()));
  (void)fresh;
  Failure& f = entry({6, static_cast<int>(nonterminal), it->second, 0, 0},
                     Failure::Assertion::attribute_condition, progress, path);
  f.terminal = grammar_.symbol_name(nonterminal);
  f.label = reason;
}

void Explanation::depth_cut(grammar::SymbolId symbol, std::uint32_t progress, const SymbolPath& path) {
  Failure& f = entry({5, static_cast<int>(symbol), 0, 0, 0}, Failure::Assertion::max_depth, progress, path);
  f.terminal = grammar_.symbol_name(symbol);
}

std::string Explanation::target_name(const std::string& keyword, const std::string& label, int index) const {
  if (!label.empty()) return keyword + " " + label;
  return keyword + "[" + std::to_string(index) + "]";
}

std::string Explanation::viapoint_name(int index) const {
  const auto& label = request_.viapoints[static_cast<std::size_t>(index)].label;
  return label.empty() ? "via-point viapoints[" + std::to_string(index) + "]" : "via-point " + label;
}

std::string Explanation::miss_text(double distance, int dimension) const {
  std::string out = "misses by " + number(distance, 1) + " σ";
  if (request_.options.metric == primitives::Metric::mahalanobis) return out + " (Mahalanobis)";
  if (dimension >= 0 && static_cast<std::size_t>(dimension) < library_.dims.size())
    out += " in " + library_.dims[static_cast<std::size_t>(dimension)];
  return out;
}

std::string Explanation::describe(const Failure& f) const {
  const std::string limit = " (reachable means within " + number(request_.options.k_sigma, 1) + " σ)";
  switch (f.assertion) {
    case Failure::Assertion::reachable_target: {
      const std::string name = target_name(f.keyword, f.label, f.index);
      if (f.primitives.size() == 1)
        return f.primitive + ", the only primitive that uses " + name + ", does not reach it: it " +
               miss_text(f.distance, f.dimension) + limit;
      return "no primitive that uses " + name + " (" + join(f.primitives) + ") reaches it: " + f.primitive +
             " " + miss_text(f.distance, f.dimension) + limit;
    }
    case Failure::Assertion::target_present: {
      bool given = false;
      std::size_t count = 0;
      for (const auto& list : request_.targets)
        if (list.key == f.keyword) given = true, count = list.points.size();
      if (!given)
        return join(f.primitives) + " need" + (f.primitives.size() == 1 ? "s" : "") + " a " + f.keyword +
               " target, but the request gives none";
      return join(f.primitives) + " need" + (f.primitives.size() == 1 ? "s" : "") + " another " + f.keyword +
             " target, but all " + std::to_string(count) + " given were already used";
    }
    case Failure::Assertion::condition:
      return "adapting " + f.primitive + " to " +
             (f.keyword.empty() ? std::string("its points") : target_name(f.keyword, f.label, f.index)) +
             " failed: " + f.message;
    case Failure::Assertion::reachable_transition:
      return f.primitive + " cannot start " +
             (f.after.empty() ? std::string("from the start position") : "where " + f.after + " ended") +
             ": it " + miss_text(f.distance, f.dimension) + " at its start" + limit;
    case Failure::Assertion::viapoints_empty: {
      std::string out = "every complete sequence leaves " + viapoint_name(f.index) + " " +
                        format_point(f.point, library_.dims) + " unvisited";
      if (!f.primitive.empty())
        out += ": the closest primitive, " + f.primitive + ", " + miss_text(f.distance, f.dimension);
      else
        out += ": no primitive got to try it";
      return out;
    }
    case Failure::Assertion::max_depth:
      return "derivations of " + f.terminal + " were cut at the recursion bound of " +
             std::to_string(request_.options.max_depth) + " levels (max_depth)";
    case Failure::Assertion::attribute_condition:
      return "a rule of " + f.terminal + " cannot be used: " + f.label;
  }
  return "an assert failed";
}

std::vector<Failure> Explanation::failures() const {
  std::vector<std::pair<Key, Failure>> all(entries_.begin(), entries_.end());
  std::stable_sort(all.begin(), all.end(), [&](const auto& a, const auto& b) {
    if (a.second.progress != b.second.progress) return a.second.progress > b.second.progress;
    if (a.second.assertion != b.second.assertion) return a.second.assertion < b.second.assertion;
    return order_.at(a.first) < order_.at(b.first);
  });
  std::vector<Failure> out;
  out.reserve(all.size());
  for (auto& [key, f] : all) {
    Failure copy = f;
    copy.message = describe(f);
    if (auto p = paths_.find(key); p != paths_.end() && p->second) copy.symbol_path = p->second();
    out.push_back(std::move(copy));
  }
  return out;
}

std::string Explanation::summarise(const std::vector<Failure>& failures, std::size_t at_most) {
  std::string out;
  for (std::size_t i = 0; i < failures.size() && i < at_most; ++i) {
    std::string sentence = failures[i].message;
    if (!sentence.empty())
      sentence[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(sentence[0])));
    out += (i ? " " : "") + sentence + ".";
  }
  if (failures.size() > at_most)
    out += " (" + std::to_string(failures.size() - at_most) + " more failed checks in the details.)";
  return out;
}

std::string Explanation::reason(const Result& result, const Request& request) {
  const std::string progress = std::to_string(result.stats.evaluations) + " symbol evaluations, " +
                               std::to_string(result.stats.derivations) + " complete derivations checked, " +
                               "the deepest reaching level " + std::to_string(result.stats.deepest);
  const std::string found =
      request.mode == Mode::sample
          ? std::to_string(result.draws_completed) + " of " + std::to_string(request.n) + " draws done"
          : std::to_string(result.sequences.size()) + " sequence(s) found";
  const std::string most_specific = result.failures.empty() ? std::string()
                                                            : " Most specific failure so far: " +
                                                                  Explanation::summarise(result.failures, 1);
  switch (result.status) {
    case Status::solved:
      return {};
    case Status::unsolvable:
      return "No sequence satisfies the request. " + Explanation::summarise(result.failures);
    case Status::budget_exhausted:
      switch (result.bound) {
        case Bound::max_evaluations:
          return "Stopped at the bound of " + std::to_string(request.options.max_evaluations) +
                 " symbol evaluations (max_evaluations) after " + progress + "; " + found + "." +
                 most_specific;
        case Bound::deadline:
          return "Stopped at the deadline of " +
                 std::to_string(static_cast<long long>(request.options.deadline_ms)) +
                 " ms (deadline_ms) after " + progress + "; " + found + "." + most_specific;
        case Bound::cancelled:
          return "Cancelled by the caller after " + progress + "; " + found + "." + most_specific;
        default:
          return "No sequence within the recursion bound of " + std::to_string(request.options.max_depth) +
                 " levels (max_depth) satisfies the request; a deeper search might (" + progress + ")." +
                 most_specific;
      }
  }
  return {};
}

}  // namespace mpseq::evaluation
