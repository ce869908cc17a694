#include "api/sequence_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "api/limits.hpp"
#include "engine/evaluation/compatibility.hpp"
#include "engine/evaluation/evaluate.hpp"
#include "engine/evaluation/limits.hpp"

namespace mpseq::api {

using nlohmann::json;

namespace {

class Reader {
 public:
  std::vector<Problem> problems;
  // A stored resource the catalog could not look up now: the request is answered 503 unless it has
  // problems of its own.
  std::optional<Error> unavailable;

  void add(std::string where, std::string message) {
    problems.push_back({std::move(where), std::move(message)});
  }

  // Problems of a nested document, re-rooted under `base` (text locations kept in the message).
  void nest(const std::string& base, const Error& error) {
    if (error.problems.empty()) add(base, error.message);
    for (const auto& p : error.problems) {
      if (p.where.empty() || p.where[0] == '/')
        add(base + p.where, p.message);
      else
        add(base, p.where + ": " + p.message);
    }
  }

  bool number(const json& j, const std::string& where, double& out) {
    if (!j.is_number()) return fail(where, "must be a number");
    out = j.get<double>();
    if (!std::isfinite(out)) return fail(where, "must be a finite number");
    return true;
  }

  bool integer(const json& j, const std::string& where, std::uint64_t min, std::uint64_t max,
               std::uint64_t& out) {
    if (j.is_number_unsigned()) {
      out = j.get<std::uint64_t>();
    } else if (j.is_number_integer()) {
      if (j.get<std::int64_t>() < 0) return fail(where, "must be at least " + std::to_string(min));
      out = static_cast<std::uint64_t>(j.get<std::int64_t>());
    } else {
      return fail(where, "must be an integer");
    }
    if (out < min || out > max)
      return fail(where, "must be between " + std::to_string(min) + " and " + std::to_string(max));
    return true;
  }

  // A count whose least value is the engine's to check (evaluation::check_options): only its type
  // and the API's own ceiling are read here.
  bool count(const json& j, const std::string& where, std::uint64_t max, std::uint64_t& out) {
    if (j.is_number_unsigned()) {
      out = j.get<std::uint64_t>();
    } else if (j.is_number_integer()) {
      if (j.get<std::int64_t>() < 0) return fail(where, "must not be negative");
      out = static_cast<std::uint64_t>(j.get<std::int64_t>());
    } else {
      return fail(where, "must be an integer");
    }
    if (out > max) return fail(where, "must be at most " + std::to_string(max));
    return true;
  }

  bool fail(const std::string& where, std::string message) {
    add(where, std::move(message));
    return false;
  }
};

std::shared_ptr<const grammar::Grammar> resolve_grammar(const json& j, const Context& context,
                                                        Reader& reader) {
  if (j.is_string()) {
    const std::string text = j.get<std::string>();
    Expected<std::shared_ptr<const grammar::Grammar>> stored = std::shared_ptr<const grammar::Grammar>();
    if (context.catalog) stored = context.catalog->grammar(text);
    if (stored && *stored) return *stored;
    // Not a stored grammar: a grammar written inline in the notation has rules ("->").
    if (text.find("->") != std::string::npos || text.find("\xE2\x86\x92") != std::string::npos) {
      auto loaded = load_grammar(text);
      if (!loaded) {
        reader.nest("/grammar", loaded.error());
        return nullptr;
      }
      return std::move(loaded).value();
    }
    if (!stored)
      reader.unavailable = stored.take_error();
    else
      reader.add("/grammar", "no stored grammar has the id or name '" + text + "'");
    return nullptr;
  }
  if (j.is_object()) {
    auto loaded = grammar_from_json(j);
    if (!loaded) {
      reader.nest("/grammar", loaded.error());
      return nullptr;
    }
    return std::move(loaded).value();
  }
  reader.add("/grammar", "must be a grammar's id or name, the grammar in the notation, or its JSON form");
  return nullptr;
}

std::shared_ptr<const primitives::Library> resolve_library(const json& j, const Context& context,
                                                           Reader& reader) {
  if (j.is_string()) {
    const std::string name = j.get<std::string>();
    if (context.catalog) {
      auto stored = context.catalog->library(name);
      if (!stored) {
        reader.unavailable = stored.take_error();
        return nullptr;
      }
      if (*stored) return *stored;
    }
    reader.add("/library", "no stored library has the id or name '" + name + "'");
    return nullptr;
  }
  if (j.is_object()) {
    auto loaded = library_from_json(j);
    if (!loaded) {
      reader.nest("/library", loaded.error());
      return nullptr;
    }
    return std::move(loaded).value();
  }
  reader.add("/library", "must be a library's id or name, or the library's JSON form");
  return nullptr;
}

bool read_point(const json& j, const primitives::Library& library, const std::string& where,
                primitives::Point& out, Reader& reader) {
  auto point = point_from_json(j, library.dims, where);
  if (!point) {
    for (const auto& p : point.error().problems) reader.add(p.where, p.message);
    if (point.error().problems.empty()) reader.add(where, point.error().message);
    return false;
  }
  out = std::move(point).value();
  return true;
}

// {"point": {...}, "label": "4", "noise": 1e-6}, or (via-points) a bare point.
bool read_target(const json& j, const primitives::Library& library, const std::string& where,
                 bool bare_allowed, evaluation::Target& out, Reader& reader) {
  if (!j.is_object()) return reader.fail(where, "must be an object {\"point\": {…}, \"label\": …}");
  const bool labelled = j.contains("point") && j["point"].is_object();
  if (!labelled) {
    if (!bare_allowed) return reader.fail(where, "must be an object {\"point\": {…}, \"label\": …}");
    return read_point(j, library, where, out.point, reader);
  }
  bool ok = true;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "point" && it.key() != "label" && it.key() != "noise")
      ok = reader.fail(pointer_append(where, it.key()), "unknown member (expected point, label, noise)");
  ok = read_point(j["point"], library, where + "/point", out.point, reader) && ok;
  if (j.contains("label")) {
    if (!j["label"].is_string())
      ok = reader.fail(where + "/label", "must be a string");
    else
      out.label = j["label"].get<std::string>();
  }
  if (j.contains("noise")) {
    double noise = 0;
    if (reader.number(j["noise"], where + "/noise", noise)) {
      if (noise <= 0)
        ok = reader.fail(where + "/noise", "must be a variance > 0");
      else
        out.point.noise = noise;
    } else {
      ok = false;
    }
  }
  return ok;
}

// options.trajectory: {"samples": n} | {"phases": [z, ...]} | {"duration": s, "rate": hz}, and "std".
void read_trajectory(const json& j, SequenceRequest& resolved, Reader& reader) {
  const std::string base = "/options/trajectory";
  if (!j.is_object()) {
    reader.add(base,
               "must be an object: {\"samples\": n}, {\"phases\": [..]} or {\"duration\": s, \"rate\": hz}");
    return;
  }
  evaluation::Options& o = resolved.request.options;
  const std::size_t problems_before = reader.problems.size();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "samples" && it.key() != "phases" && it.key() != "duration" && it.key() != "rate" &&
        it.key() != "std")
      reader.add(pointer_append(base, it.key()),
                 "unknown member (expected samples, phases, duration, rate, std)");
  const int ways = static_cast<int>(j.contains("samples")) + static_cast<int>(j.contains("phases")) +
                   static_cast<int>(j.contains("duration") || j.contains("rate"));
  if (ways != 1) reader.add(base, "give exactly one of samples, phases, or duration and rate");
  if (j.contains("std")) {
    if (!j["std"].is_boolean())
      reader.add(base + "/std", "must be true (mean and standard deviation) or false (mean only)");
    else
      resolved.trajectory_std = j["std"].get<bool>();
  }
  if (reader.problems.size() != problems_before) return;

  std::uint64_t u = 0;
  if (j.contains("samples")) {
    if (reader.integer(j["samples"], base + "/samples", 0, evaluation::limits::kMaxTrajectoryPhases, u))
      o.trajectory_samples = static_cast<int>(u);
  } else if (j.contains("phases")) {
    const json& list = j["phases"];
    if (!list.is_array() || list.empty() || list.size() > evaluation::limits::kMaxTrajectoryPhases) {
      reader.add(base + "/phases", "must be an array of 1 to " +
                                       std::to_string(evaluation::limits::kMaxTrajectoryPhases) +
                                       " phases in [0, 1]");
      return;
    }
    std::vector<double> phases(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = pointer_append(base + "/phases", i);
      if (!reader.number(list[i], where, phases[i])) return;  // the first bad phase is enough
    }
    o.trajectory_phases = std::move(phases);
  } else {
    double duration = 0, rate = 0;
    if (!j.contains("duration") || !j.contains("rate"))
      return reader.add(base,
                        "duration and rate go together: the movement's seconds and the controller's Hz");
    const bool read = reader.number(j["duration"], base + "/duration", duration) &&
                      reader.number(j["rate"], base + "/rate", rate);
    if (!read) return;
    if (duration <= 0) return reader.add(base + "/duration", "must be a number of seconds > 0");
    if (rate <= 0) return reader.add(base + "/rate", "must be a number of samples a second (Hz) > 0");
    // Ticks k / rate up to the duration, and the duration itself when it falls between two ticks.
    const double ticks = std::floor(duration * rate);
    std::vector<double> time;
    if (ticks < evaluation::limits::kMaxTrajectoryPhases) {
      for (int k = 0; k <= static_cast<int>(ticks); ++k) time.push_back(std::min(k / rate, duration));
      if (time.back() < duration) time.push_back(duration);
    }
    if (time.empty() || time.size() > evaluation::limits::kMaxTrajectoryPhases)
      return reader.add(base, "duration × rate asks for more than " +
                                  std::to_string(evaluation::limits::kMaxTrajectoryPhases) +
                                  " samples (limit)");
    resolved.trajectory_time = std::move(time);
    const auto& t = resolved.trajectory_time;
    o.trajectory_phases.resize(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) o.trajectory_phases[k] = std::min(t[k] / duration, 1.0);
  }
}

void read_options(const json& j, SequenceRequest& resolved, Reader& reader) {
  if (!j.is_object()) {
    reader.add("/options", "must be an object");
    return;
  }
  evaluation::Options& o = resolved.request.options;
  bool& report_elapsed = resolved.report_elapsed;
  if (j.contains("trajectory_samples") && j.contains("trajectory"))
    reader.add("/options/trajectory_samples", "give trajectory_samples or trajectory, not both");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const std::string where = "/options/" + key;
    const json& v = it.value();
    std::uint64_t u = 0;
    double d = 0;
    if (key == "k_sigma") {
      if (reader.number(v, where, d)) o.k_sigma = d;
    } else if (key == "metric") {
      if (v == "per_dimension")
        o.metric = primitives::Metric::per_dimension;
      else if (v == "mahalanobis")
        o.metric = primitives::Metric::mahalanobis;
      else
        reader.add(where, "must be \"per_dimension\" or \"mahalanobis\"");
    } else if (key == "max_depth") {
      if (reader.count(v, where, limits::kMaxSequenceDepth, u)) o.max_depth = static_cast<std::uint32_t>(u);
    } else if (key == "max_evaluations") {
      if (reader.count(v, where, limits::kMaxEvaluations, u)) o.max_evaluations = u;
    } else if (key == "deadline_ms") {
      if (reader.number(v, where, d)) {
        if (d > limits::kMaxDeadlineMs)
          reader.add(where, "must be a number of milliseconds of at most " +
                                std::to_string(static_cast<long long>(limits::kMaxDeadlineMs)));
        else
          o.deadline_ms = d;
      }
    } else if (key == "trajectory_samples") {
      // Past the limit stays past it, for check_options to refuse.
      if (reader.count(v, where, std::numeric_limits<std::uint64_t>::max(), u))
        o.trajectory_samples =
            static_cast<int>(std::min<std::uint64_t>(u, evaluation::limits::kMaxTrajectoryPhases + 1));
    } else if (key == "trajectory") {
      read_trajectory(v, resolved, reader);
    } else if (key == "condition_on_transition") {
      if (!v.is_boolean())
        reader.add(where, "must be true or false");
      else
        o.condition_on_transition = v.get<bool>();
    } else if (key == "report_elapsed") {
      if (!v.is_boolean())
        reader.add(where, "must be true or false");
      else
        report_elapsed = v.get<bool>();
    } else {
      reader.add(where,
                 "unknown option (known: k_sigma, metric, max_depth, max_evaluations, deadline_ms, "
                 "trajectory_samples, trajectory, condition_on_transition, report_elapsed)");
    }
  }
  // Their ranges are the engine's; a value that did not read kept its valid default.
  for (auto& p : evaluation::check_options(o)) reader.add(p.where, std::move(p.message));
}

void check_members(const json& body, Reader& reader) {
  static const std::set<std::string> known = {"grammar", "library", "transition", "viapoints", "targets",
                                              "mode",    "n",       "k",          "seed",      "options",
                                              "start",   "wait",    "include"};
  for (auto it = body.begin(); it != body.end(); ++it)
    if (!known.count(it.key()))
      reader.add(pointer_append("", it.key()), "unknown member of a sequence request");
}

// "grammar" and "library": found through the catalog, or read inline.
void read_resources(const json& body, const Context& context, SequenceRequest& resolved, Reader& reader) {
  if (!body.contains("grammar"))
    reader.add("/grammar", "required: the grammar's id or name, or the grammar itself");
  else
    resolved.grammar = resolve_grammar(body["grammar"], context, reader);
  if (!body.contains("library")) {
    reader.add("/library", "required: the library's id or name, or the library itself");
    return;
  }
  resolved.library = resolve_library(body["library"], context, reader);
  resolved.library_recurs = resolved.library && body["library"].is_string();
}

// What the search does: "mode", "n", "k", "seed", "start".
void read_search(const json& body, evaluation::Request& r, Reader& reader) {
  if (body.contains("mode")) {
    const json& m = body["mode"];
    if (m == "sample")
      r.mode = evaluation::Mode::sample;
    else if (m == "most_probable")
      r.mode = evaluation::Mode::most_probable;
    else if (m == "top_k")
      r.mode = evaluation::Mode::top_k;
    else
      reader.add("/mode", "must be \"sample\", \"most_probable\" or \"top_k\"");
  }
  std::uint64_t u = 0;
  // n is bounded by the answer's size (api/limits.hpp); k is a count here, check_request holds it.
  if (body.contains("n") && reader.integer(body["n"], "/n", 1, limits::kMaxSequenceDraws, u))
    r.n = static_cast<std::uint32_t>(u);
  constexpr std::uint64_t kCount = std::numeric_limits<std::uint32_t>::max();
  if (body.contains("k") && reader.integer(body["k"], "/k", 0, kCount, u))
    r.k = static_cast<std::uint32_t>(u);
  if (body.contains("seed") &&
      reader.integer(body["seed"], "/seed", 0, std::numeric_limits<std::uint64_t>::max(), u))
    r.seed = u;
  if (body.contains("start")) {
    if (!body["start"].is_string() || body["start"].get<std::string>().empty())
      reader.add("/start", "must be the name of a start symbol");
    else
      r.start = body["start"].get<std::string>();
  }
}

// "transition", "viapoints" and "targets", in the library's dimensions.
void read_points(const json& body, const primitives::Library& lib, evaluation::Request& r, Reader& reader) {
  if (body.contains("transition")) read_point(body["transition"], lib, "/transition", r.transition, reader);
  if (body.contains("viapoints")) {
    const json& v = body["viapoints"];
    if (!v.is_array())
      reader.add("/viapoints", "must be an array of points");
    else
      for (std::size_t i = 0; i < v.size(); ++i) {
        evaluation::Target t;
        if (read_target(v[i], lib, pointer_append("/viapoints", i), true, t, reader))
          r.viapoints.push_back(std::move(t));
      }
  }
  if (!body.contains("targets")) return;
  const json& t = body["targets"];
  if (!t.is_object()) {
    reader.add("/targets", "must be an object from keyword to a list of {point, label}");
    return;
  }
  for (auto it = t.begin(); it != t.end(); ++it) {
    const std::string base = pointer_append("/targets", it.key());
    evaluation::TargetList list{it.key(), {}};
    if (!it.value().is_array()) {
      reader.add(base, "must be an array of {point, label}");
      continue;
    }
    for (std::size_t i = 0; i < it.value().size(); ++i) {
      evaluation::Target target;
      if (read_target(it.value()[i], lib, pointer_append(base, i), false, target, reader))
        list.points.push_back(std::move(target));
    }
    r.targets.push_back(std::move(list));
  }
}

}  // namespace

// Every member is read and every problem collected before any is reported, in the body's order of
// concerns: its members, its resources, the search, the answer's shape, its points.
Expected<SequenceRequest> sequence_request_from_json(const json& body, const Context& context) {
  if (!body.is_object()) return Error::at("", "a sequence request is a JSON object");
  Reader reader;
  SequenceRequest resolved;
  check_members(body, reader);
  read_resources(body, context, resolved, reader);
  read_search(body, resolved.request, reader);
  if (body.contains("wait") && !body["wait"].is_boolean()) reader.add("/wait", "must be true or false");
  if (body.contains("options")) read_options(body["options"], resolved, reader);
  if (body.contains("include")) {
    auto parts = answer_parts_from_json(body["include"], "/include");
    if (parts)
      resolved.parts = *parts;
    else
      reader.nest("", parts.error());
  }
  if (resolved.library) read_points(body, *resolved.library, resolved.request, reader);  // their dimensions
  if (!reader.problems.empty())
    return Error::invalid("the sequence request is invalid", std::move(reader.problems));
  if (reader.unavailable) return std::move(*reader.unavailable);
  return checked_sequence_request(std::move(resolved));
}

Expected<void> read_sequence_options(const json& options, SequenceRequest& resolved) {
  Reader reader;
  read_options(options, resolved, reader);
  if (!reader.problems.empty())
    return Error::invalid("the sequence request is invalid", std::move(reader.problems));
  return {};
}

Expected<SequenceRequest> checked_sequence_request(SequenceRequest resolved) {
  if (!resolved.parts.has(AnswerPart::trajectory)) {  // nothing would write them
    resolved.request.options.trajectory_samples = 0;
    resolved.request.options.trajectory_phases.clear();
  }
  const evaluation::Request& r = resolved.request;
  // Grammar and library against each other, and the request against both.
  std::vector<Problem> problems;
  for (const auto& p : evaluation::check_compatibility(*resolved.grammar, *resolved.library)) {
    if (p.where.empty() || p.where[0] == '/')
      problems.push_back({"/grammar" + p.where, p.message});
    else
      problems.push_back({"/grammar", p.where + ": " + p.message});
  }
  for (auto& p : evaluation::check_request(*resolved.grammar, *resolved.library, r))
    problems.push_back(std::move(p));
  if (!problems.empty())
    return Error::invalid("the request does not fit grammar '" + resolved.grammar->name() +
                              "' and library '" + resolved.library->name + "'",
                          std::move(problems));
  resolved.checked = true;
  return resolved;
}

}  // namespace mpseq::api
