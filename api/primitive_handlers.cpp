#include "api/primitive_handlers.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "api/problem.hpp"
#include "engine/primitives/dmp.hpp"
#include "engine/primitives/learning.hpp"
#include "engine/primitives/limits.hpp"
#include "engine/primitives/preparation.hpp"
#include "engine/primitives/promp.hpp"

namespace mpseq::api {

namespace {

using nlohmann::json;

Response invalid(const Request& request, const std::string& detail, std::vector<Problem> problems) {
  return problem(Error{ErrorCode::invalid_input, detail, std::move(problems)}, request.request_id);
}

Response invalid_at(const Request& request, const std::string& where, const std::string& message) {
  return problem(Error::at(where, message), request.request_id);
}

struct ConditionPoint {
  primitives::Point point;
  std::optional<double> phase;
};

// What POST .../condition asks of a primitive, as read from its body.
struct ConditionRequest {
  primitives::ReachOptions options;
  int samples = primitives::kDefaultTrajectorySamples;
  std::vector<ConditionPoint> points;
};

void read_reach_options(const json& body, primitives::ReachOptions& options, std::vector<Problem>& problems) {
  if (!body.contains("options")) return;
  const auto& o = body["options"];
  if (!o.is_object()) {
    problems.push_back({"/options", "must be an object"});
    return;
  }
  if (o.contains("k_sigma")) {
    double k = 0;
    if (read_number(o["k_sigma"], "/options/k_sigma", k, problems)) {
      if (k > 0)
        options.k_sigma = k;
      else
        problems.push_back({"/options/k_sigma", "must be > 0"});
    }
  }
  if (o.contains("metric")) {
    const auto& m = o["metric"];
    if (m == "per_dimension")
      options.metric = primitives::Metric::per_dimension;
    else if (m == "mahalanobis")
      options.metric = primitives::Metric::mahalanobis;
    else
      problems.push_back({"/options/metric", "must be \"per_dimension\" or \"mahalanobis\""});
  }
}

void read_trajectory_samples(const json& body, int& samples, std::vector<Problem>& problems) {
  if (!body.contains("trajectory_samples")) return;
  const auto& t = body["trajectory_samples"];
  if (!t.is_number_integer() || t.get<long long>() < 1 ||
      t.get<long long>() > primitives::limits::kMaxTrajectorySamples)
    problems.push_back(
        {"/trajectory_samples",
         "must be an integer between 1 and " + std::to_string(primitives::limits::kMaxTrajectorySamples)});
  else
    samples = t.get<int>();
}

// One entry of "points": the point in the library's dimensions, its phase and its noise.
void read_condition_point(const json& entry, const std::vector<std::string>& dims, const std::string& at,
                          std::vector<ConditionPoint>& points, std::vector<Problem>& problems) {
  if (!entry.is_object() || !entry.contains("point")) {
    problems.push_back({at, "must be an object with a \"point\""});
    return;
  }
  ConditionPoint cp;
  auto point = point_from_json(entry["point"], dims, pointer_append(at, "point"));
  if (!point) {
    for (const auto& p : point.error().problems) problems.push_back(p);
    return;
  }
  cp.point = std::move(point).value();
  if (entry.contains("phase")) {
    double z = 0;
    if (read_number(entry["phase"], pointer_append(at, "phase"), z, problems)) {
      if (z < 0.0 || z > 1.0)
        problems.push_back({pointer_append(at, "phase"), "must be in [0, 1]"});
      else
        cp.phase = z;
    }
  }
  if (entry.contains("noise")) {
    double v = 0;
    if (read_number(entry["noise"], pointer_append(at, "noise"), v, problems)) {
      if (v < 0.0)
        problems.push_back({pointer_append(at, "noise"), "must be >= 0 (a variance)"});
      else
        cp.point.noise = v;
    }
  }
  points.push_back(std::move(cp));
}

void read_condition_points(const json& body, const std::vector<std::string>& dims,
                           std::vector<ConditionPoint>& points, std::vector<Problem>& problems) {
  const auto points_it = body.find("points");
  if (points_it == body.end()) {
    problems.push_back({"/points", "is required: an array of {\"point\", \"phase\"?, \"noise\"?}"});
  } else if (!points_it->is_array()) {
    problems.push_back({"/points", "must be an array"});
  } else if (points_it->size() > static_cast<std::size_t>(primitives::limits::kMaxConditionPoints)) {
    problems.push_back({"/points", "more than " + std::to_string(primitives::limits::kMaxConditionPoints) +
                                       " points (limit)"});
  } else {
    for (std::size_t i = 0; i < points_it->size(); ++i)
      read_condition_point((*points_it)[i], dims, pointer_append("/points", i), points, problems);
  }
}

// The primitive tested and conditioned on each point in turn: what each test found, and the
// primitive conditioned on them all.
struct Conditioned {
  std::vector<primitives::Reach> reaches;
  primitives::PrimitivePtr primitive;
};

Expected<Conditioned> condition_in_turn(primitives::PrimitivePtr primitive, const ConditionRequest& asked) {
  Conditioned out{{}, std::move(primitive)};
  for (std::size_t i = 0; i < asked.points.size(); ++i) {
    const auto& point = asked.points[i];
    out.reaches.push_back(out.primitive->reach(point.point, point.phase, asked.options));
    auto next = out.primitive->condition(point.point, out.reaches.back().phase);
    if (!next) {
      Error e = next.take_error();
      const std::string where = pointer_append(pointer_append("/points", i), point.phase ? "phase" : "point");
      return Error{ErrorCode::invalid_input,
                   "cannot condition on point " + std::to_string(i) + ": " + e.message,
                   {Problem{where, e.message}}};
    }
    out.primitive = std::move(next).value();
  }
  return out;
}

json condition_answer(const Conditioned& conditioned, const std::vector<std::string>& dims, int samples) {
  json answers = json::array();
  for (const auto& reach : conditioned.reaches) {
    json answer{{"phase", reach.phase}, {"reachable", reach.reachable}};
    answer["distance"] = std::isfinite(reach.distance) ? json(reach.distance) : json(nullptr);
    if (reach.worst_dim >= 0 && reach.worst_dim < static_cast<int>(dims.size()))
      answer["worst_dim"] = dims[static_cast<std::size_t>(reach.worst_dim)];
    answers.push_back(std::move(answer));
  }
  const primitives::Primitive& current = *conditioned.primitive;
  json out{{"points", std::move(answers)}};
  if (const auto* promp = dynamic_cast<const primitives::ProMP*>(&current)) {
    const json form = primitive_to_json(*promp);
    out["weights"] = json{{"mean", form["mean"]}, {"cov", form["cov"]}};
  } else {
    out["primitive"] = primitive_to_json(current);
  }
  out["trajectory"] = trajectory_to_json(current.trajectory(samples), dims);
  return out;
}

// What POST /v1/libraries/learn asks, as read from its body and query.
struct LearnRequest {
  std::vector<std::string> dims;
  std::string type = "promp";
  primitives::LearnOptions options;
  std::vector<primitives::MovementRecording> recordings;
};

// dims: unique non-empty names.
void read_dims(const json& body, std::vector<std::string>& dims, std::vector<Problem>& problems) {
  const auto dims_it = body.find("dims");
  if (dims_it == body.end() || !dims_it->is_array() || dims_it->empty()) {
    problems.push_back({"/dims", "is required: a non-empty array of dimension names"});
  } else if (dims_it->size() > primitives::limits::kMaxDims) {
    problems.push_back(
        {"/dims", "more than " + std::to_string(primitives::limits::kMaxDims) + " dimensions (limit)"});
  } else {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < dims_it->size(); ++i) {
      const auto& d = (*dims_it)[i];
      if (!d.is_string() || d.get<std::string>().empty())
        problems.push_back({pointer_append("/dims", i), "must be a non-empty string"});
      else if (!seen.insert(d.get<std::string>()).second)
        problems.push_back(
            {pointer_append("/dims", i), "duplicate dimension name \"" + d.get<std::string>() + "\""});
      else
        dims.push_back(d.get<std::string>());
    }
  }
}

// type: body, overridden by the query (the CLI's --type).
void read_type(const json& body, const Request& request, std::string& type, std::vector<Problem>& problems) {
  std::string type_where = "/type";
  if (body.contains("type")) {
    if (body["type"].is_string())
      type = body["type"].get<std::string>();
    else
      problems.push_back({"/type", "must be \"promp\" or \"dmp\""});
  }
  if (auto q = request.query.find("type"); q != request.query.end()) {
    type = q->second;
    type_where = "?type";
  }
  if (type != "promp" && type != "dmp")
    problems.push_back({type_where, "must be \"promp\" or \"dmp\", not \"" + type + "\""});
}

// basis: body, its "n" overridden by the query; then judged against the dimensions.
void read_basis(const json& body, const Request& request, std::size_t dims, primitives::GaussianBasis& basis,
                std::vector<Problem>& problems) {
  if (body.contains("basis")) {
    const auto& b = body["basis"];
    if (!b.is_object()) {
      problems.push_back({"/basis", "must be an object {\"n\", \"overlap\"?}"});
    } else {
      if (b.contains("n")) {
        const auto& n = b["n"];
        if (!n.is_number_integer() || n.get<long long>() < std::numeric_limits<int>::min() ||
            n.get<long long>() > std::numeric_limits<int>::max())
          problems.push_back({"/basis/n", "must be an integer"});
        else
          basis.n = n.get<int>();
      }
      if (b.contains("overlap")) read_number(b["overlap"], "/basis/overlap", basis.overlap, problems);
    }
  }
  bool n_in_query = false;
  if (auto q = request.query.find("n"); q != request.query.end()) {
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(q->second.c_str(), &end, 10);
    if (q->second.empty() || *end != '\0' || errno == ERANGE || n < std::numeric_limits<int>::min() ||
        n > std::numeric_limits<int>::max())
      problems.push_back({"?n", "must be an integer"});
    else
      basis.n = static_cast<int>(n);
    n_in_query = true;
  }
  // The basis itself is primitives::basis_problems' to judge (n * dims needs the dimensions).
  for (const auto& p :
       primitives::basis_problems(basis, std::max<long long>(1, static_cast<long long>(dims))))
    problems.push_back({n_in_query && p.where == "/n" ? "?n" : "/basis" + p.where, p.message});
}

// One entry of "demonstrations": its samples in `dims` dimensions and, if given, its time.
void read_recording(const json& entry, Eigen::Index dims, const std::string& at,
                    std::vector<primitives::MovementRecording>& recordings, std::vector<Problem>& problems) {
  if (!entry.is_object() || !entry.contains("points") || !entry["points"].is_array()) {
    problems.push_back({at, "must be an object with \"points\": [[..], ..]"});
    return;
  }
  const auto& pts = entry["points"];
  primitives::MovementRecording demo;
  if (!read_matrix(pts, pointer_append(at, "points"), static_cast<Eigen::Index>(pts.size()), dims,
                   demo.points, problems))
    return;
  // What the numbers must be to learn from is the engine's to say, at this demonstration's pointer:
  // the samples first, then, once they are right, their time.
  auto wrong = primitives::recording_problem(demo, static_cast<int>(dims), at);
  if (!wrong && entry.contains("time")) {
    if (!read_vector(entry["time"], pointer_append(at, "time"), static_cast<Eigen::Index>(pts.size()),
                     demo.time, problems))
      return;
    wrong = primitives::recording_problem(demo, static_cast<int>(dims), at);
  }
  if (wrong)
    problems.push_back(std::move(*wrong));
  else
    recordings.push_back(std::move(demo));
}

void read_recordings(const json& body, std::size_t dims,
                     std::vector<primitives::MovementRecording>& recordings, std::vector<Problem>& problems) {
  const auto demos_it = body.find("demonstrations");
  if (demos_it == body.end() || !demos_it->is_array() || demos_it->empty()) {
    problems.push_back({"/demonstrations", "is required: a non-empty array of {\"time\"?, \"points\"}"});
  } else if (auto count = primitives::check_demonstration_count(demos_it->size()); !count) {
    problems.insert(problems.end(), count.error().problems.begin(), count.error().problems.end());
  } else if (dims > 0) {
    for (std::size_t i = 0; i < demos_it->size(); ++i)
      read_recording((*demos_it)[i], static_cast<Eigen::Index>(dims), pointer_append("/demonstrations", i),
                     recordings, problems);
  }
}

Expected<primitives::PrimitivePtr> learn(const LearnRequest& asked) {
  const int d = static_cast<int>(asked.dims.size());
  if (asked.type == "dmp") {
    auto dmp = primitives::learn_dmp(asked.recordings, d, asked.options);
    if (!dmp) return dmp.take_error();
    return primitives::PrimitivePtr(std::move(dmp).value());
  }
  auto promp = primitives::learn_promp(asked.recordings, d, asked.options);
  if (!promp) return promp.take_error();
  return primitives::PrimitivePtr(std::move(promp).value());
}

}  // namespace

Response handle_condition(const primitives::Library& library, const Request& request) {
  const auto name_it = request.params.find("name");
  const std::string name = name_it == request.params.end() ? "" : name_it->second;
  const auto primitive = library.find(name);
  if (!primitive)
    return problem(Error{ErrorCode::not_found,
                         "no primitive \"" + name + "\" in library \"" + library.name + "\"",
                         {Problem{"", "unknown primitive"}}},
                   request.request_id);
  auto parsed = parse_json_body(request.body);
  if (!parsed) return problem(parsed.error(), request.request_id);
  const json& body = *parsed;
  if (!body.is_object()) return invalid_at(request, "", "the body must be an object {\"points\": [..]}");

  std::vector<Problem> problems;
  ConditionRequest asked;
  read_reach_options(body, asked.options, problems);
  read_trajectory_samples(body, asked.samples, problems);
  read_condition_points(body, library.dims, asked.points, problems);
  if (!problems.empty()) return invalid(request, "invalid condition request", std::move(problems));

  auto conditioned = condition_in_turn(primitive, asked);
  if (!conditioned) return problem(conditioned.error(), request.request_id);
  return json_response(200, condition_answer(*conditioned, library.dims, asked.samples).dump());
}

Response handle_learn(const Request& request) {
  auto parsed = parse_json_body(request.body);
  if (!parsed) return problem(parsed.error(), request.request_id);
  const json& body = *parsed;
  if (!body.is_object())
    return invalid_at(request, "", "the body must be an object {\"dims\", \"demonstrations\"}");

  std::vector<Problem> problems;
  LearnRequest asked;
  read_dims(body, asked.dims, problems);
  read_type(body, request, asked.type, problems);
  read_basis(body, request, asked.dims.size(), asked.options.basis, problems);
  read_recordings(body, asked.dims.size(), asked.recordings, problems);
  if (!problems.empty()) return invalid(request, "invalid demonstrations", std::move(problems));

  auto learned = learn(asked);
  if (!learned) return problem(learned.error(), request.request_id);
  return json_response(200, primitive_to_json(**learned).dump());
}

}  // namespace mpseq::api
