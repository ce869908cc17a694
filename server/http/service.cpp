#include "server/http/service.hpp"

#include <future>
#include <thread>

#include "api/health_json.hpp"
#include "api/job_json.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/resource_handlers.hpp"
#include "api/schema_registry.hpp"
#include "api/schema_validation.hpp"
#include "api/sequence_submission.hpp"
#include "server/evaluation_outcome.hpp"
#include "server/http/request_id.hpp"
#include "server/http/request_screen.hpp"
#include "server/logging.hpp"

#include "api/grammar_handlers.hpp"
#include "api/induction_handler.hpp"
#include "api/primitive_handlers.hpp"
#include "api/sequence_handler.hpp"
#include "api/tictactoe_handlers.hpp"

namespace mpseq::server {
namespace {

using Clock = std::chrono::steady_clock;
using api::JsonBody;

const std::vector<std::string> kJson = {"application/json"};

// What a connection thread may spend on an evaluation before it goes to the pool instead (and is
// run there from the start): a cached tic-tac-toe move takes 11 to 17 evaluations and ~20 µs.
constexpr api::TrialLimits kConnectionThreadTrial{64, 2.0};

HttpResponse unavailable(const std::string& detail, const std::string& request_id, int retry_after = 1) {
  auto r = api::problem(503, "Service Unavailable", detail, {}, request_id);
  r.headers.emplace_back("Retry-After", std::to_string(retry_after));
  return r;
}

bool is_write(const std::string& method) {
  return method != "GET" && method != "HEAD" && method != "OPTIONS";
}

// The body dispatch parsed and validated against the route's schema, taken, not copied. Without it
// (a caller that skipped dispatch) it is parsed here, with the same limits and problems.
Expected<std::shared_ptr<JsonBody>> parsed_body(const HttpRequest& req, const RouteMatch& m) {
  if (m.body) return m.body;
  auto parsed = api::parse_json_body(req.body.empty() ? std::string_view("{}") : std::string_view(req.body));
  if (!parsed) return parsed.take_error();
  return std::make_shared<JsonBody>(std::move(*parsed));
}

// A GET route; `public_read`: answered without a token and before the service is ready.
Route get_route(std::string pattern, RouteHandler handler, bool public_read = false) {
  return Route{"GET", std::move(pattern), std::move(handler), {}, "", public_read};
}

// 202 with the job's first status and its Location under `collection`, or the problem that kept it.
HttpResponse accepted(const Expected<JobLifecycle::Submitted>& submitted, const std::string& collection,
                      const std::string& request_id) {
  if (!submitted) return api::problem(submitted.error(), request_id);
  auto response =
      api::json_response(202, api::job_status_text(submitted->id, submitted->status, submitted->progress));
  response.headers.emplace_back("Location", collection + submitted->id);
  return response;
}

}  // namespace

Service::Service(const ServerConfig& config, Metrics& metrics, EvaluationPool& pool, JobRegistry& jobs)
    : config_(config),
      metrics_(metrics),
      pool_(pool),
      auth_(config.api_token),
      cors_(config.cors_origins),
      static_files_(config.web_dir),
      text_cache_(config.text_cache_mb > 0 ? std::make_unique<api::ArrayTextCache>(config.text_cache_mb << 20)
                                           : nullptr),
      adaptations_(config.adaptation_cache_mb > 0
                       ? std::make_unique<primitives::AdaptationCache>(config.adaptation_cache_mb << 20)
                       : nullptr),
      jobs_(pool, jobs, metrics,
            [this](Job::Kind kind, std::shared_ptr<const JsonBody> request, const std::string& request_id) {
              return job_work(kind, std::move(request), request_id);
            },
            {text_cache_.get(), adaptations_.get()}) {
  add_routes();
}

api::Request Service::to_api(const HttpRequest& request, const RouteMatch& match,
                             const std::string& request_id) const {
  api::Request r;
  r.body = request.body.empty() && match.route && !match.route->schema.empty() ? "{}" : request.body;
  r.content_type = request.header("content-type").value_or("application/json");
  r.accept = request.header("accept").value_or("application/json");
  r.params = match.params;
  r.query = request.query;
  r.request_id = request_id;
  for (const auto& [name, value] : request.headers)
    if (name != "authorization" && !r.headers.count(name)) r.headers[name] = value;
  return r;
}

void Service::add_routes() {
  add_probe_routes();
  for (const auto kind : {api::ResourceKind::grammar, api::ResourceKind::library}) add_resource_routes(kind);
  add_operation_routes();
  add_job_routes();
  add_tictactoe_routes();
}

void Service::add_probe_routes() {
  router_.add(get_route(
      "/healthz", [](const HttpRequest&, const RouteMatch&) { return api::health_response("ok"); }, true));
  router_.add(get_route(
      "/readyz", [this](const HttpRequest&, const RouteMatch& m) { return readiness_answer(m.request_id); },
      true));
  router_.add(
      get_route("/metrics", [this](const HttpRequest&, const RouteMatch&) { return metrics_answer(); }));
  router_.add(get_route(
      "/openapi.json",
      [](const HttpRequest&, const RouteMatch&) {
        const auto doc = api::embedded_schema("openapi.json");
        HttpResponse res;
        res.status = doc ? 200 : 404;
        res.body = doc ? std::string(*doc) : "{}";
        return res;
      },
      true));
  router_.add(get_route(
      "/v1/schemas/{name}.json",
      [](const HttpRequest&, const RouteMatch& m) {
        const auto name = m.params.at("name");
        const auto doc = name == "openapi" ? std::nullopt : api::embedded_schema(name + ".json");
        if (!doc)
          return api::problem(404, "Not Found", "no schema named " + name, {Problem{"", "unknown schema"}},
                              m.request_id);
        HttpResponse res;
        res.status = 200;
        res.content_type = "application/schema+json";
        res.body = std::string(*doc);
        return res;
      },
      true));
}

HttpResponse Service::readiness_answer(const std::string& rid) const {
  switch (readiness_.load()) {
    case Readiness::ready:
      if (auto* store = attached_store(); store && !store->check())
        return unavailable("the database is unavailable", rid);
      return api::health_response("ready");
    case Readiness::starting:
      return unavailable("starting", rid);
    case Readiness::draining:
      break;
  }
  return unavailable("draining", rid, 5);
}

HttpResponse Service::metrics_answer() {
  using api::ResourceKind;
  if (attached_store()) {
    metrics_.set_resources("grammar", static_cast<double>(attached_store()->count(ResourceKind::grammar)));
    metrics_.set_resources("library", static_cast<double>(attached_store()->count(ResourceKind::library)));
  }
  metrics_.jobs_active().Set(static_cast<double>(jobs_.active()));
  if (on_scrape_ && attached_store()) on_scrape_();
  if (text_cache_) metrics_.set_text_cache(text_cache_->stats());
  if (adaptations_) metrics_.set_adaptation_cache(adaptations_->stats());
  HttpResponse res;
  res.status = 200;
  res.content_type = "text/plain; version=0.0.4; charset=utf-8";
  res.body = metrics_.serialize();
  return res;
}

void Service::add_resource_routes(api::ResourceKind kind) {
  const std::string base = api::collection_path(kind);
  std::vector<std::string> types = kJson;
  if (kind == api::ResourceKind::grammar) types.push_back("text/plain");
  router_.add(Route{"POST", base,
                    [this, kind](const HttpRequest& req, const RouteMatch& m) {
                      const auto rid = m.request_id;
                      return api::handle_upload(*attached_store(), kind, to_api(req, m, rid));
                    },
                    types});
  router_.add(get_route(base, [this, kind](const HttpRequest& req, const RouteMatch& m) {
    return api::handle_list(*attached_store(), kind, to_api(req, m, m.request_id));
  }));
  router_.add(get_route(base + "/{id}", [this, kind](const HttpRequest& req, const RouteMatch& m) {
    return api::handle_get(*attached_store(), kind, to_api(req, m, m.request_id));
  }));
  router_.add(Route{"DELETE", base + "/{id}", [this, kind](const HttpRequest& req, const RouteMatch& m) {
                      return api::handle_delete(*attached_store(), kind, to_api(req, m, m.request_id));
                    }});
}

// Operations on a stored grammar or library, and learning, run on the evaluation pool.
void Service::add_operation_routes() {
  using api::ResourceKind;
  const auto grammar_operation = [this](std::string kind) {
    return [this, kind](const HttpRequest& req, const RouteMatch& m) -> HttpResponse {
      const auto rid = m.request_id;
      const auto* store = attached_store();
      auto stored = store->find(ResourceKind::grammar, m.params.at("id"));
      if (!stored) return api::missing_resource(*store, ResourceKind::grammar, m.params.at("id"), rid);
      auto request = to_api(req, m, rid);
      auto grammar = stored->grammar;
      return evaluate(req, kind, rid, [kind, grammar, request](const api::Context&) {
        return kind == "parse" ? api::handle_parse(*grammar, request) : api::handle_sample(*grammar, request);
      });
    };
  };
  router_.add(
      Route{"POST", "/v1/grammars/{id}/parse", grammar_operation("parse"), kJson, "parse_request.json"});
  router_.add(
      Route{"POST", "/v1/grammars/{id}/sample", grammar_operation("sample"), kJson, "sample_request.json"});

  router_.add(Route{"POST", "/v1/libraries/learn",
                    [this](const HttpRequest& req, const RouteMatch& m) -> HttpResponse {
                      const auto rid = m.request_id;
                      auto request = to_api(req, m, rid);
                      return evaluate(req, "learn", rid,
                                      [request](const api::Context&) { return api::handle_learn(request); });
                    },
                    kJson, "demonstrations.json"});
  router_.add(Route{"POST", "/v1/libraries/{id}/primitives/{name}/condition",
                    [this](const HttpRequest& req, const RouteMatch& m) -> HttpResponse {
                      const auto rid = m.request_id;
                      const auto* store = attached_store();
                      auto stored = store->find(ResourceKind::library, m.params.at("id"));
                      if (!stored)
                        return api::missing_resource(*store, ResourceKind::library, m.params.at("id"), rid);
                      auto request = to_api(req, m, rid);
                      auto library = stored->library;
                      return evaluate(req, "condition", rid, [library, request](const api::Context&) {
                        return api::handle_condition(*library, request);
                      });
                    },
                    kJson, "condition_request.json"});
}

// Sequences and inductions: answered at once, or submitted as asynchronous jobs found, cancelled
// and deleted under their Location.
void Service::add_job_routes() {
  const auto job_routes = [this](Job::Kind kind, const std::string& collection, const std::string& schema,
                                 RouteHandler post) {
    router_.add(Route{"POST", collection, std::move(post), kJson, schema});
    router_.add(get_route(collection + "/{id}", [this, kind](const HttpRequest&, const RouteMatch& m) {
      return get_result(kind, m, m.request_id);
    }));
    router_.add(Route{"DELETE", collection + "/{id}", [this, kind](const HttpRequest&, const RouteMatch& m) {
                        return delete_result(kind, m, m.request_id);
                      }});
  };
  job_routes(
      Job::Kind::sequence, "/v1/sequences", "sequence_request.json",
      [this](const HttpRequest& req, const RouteMatch& m) { return post_sequence(req, m, m.request_id); });
  job_routes(
      Job::Kind::induction, "/v1/grammars/induce", "induction_request.json",
      [this](const HttpRequest& req, const RouteMatch& m) { return post_induction(req, m, m.request_id); });
}

void Service::add_tictactoe_routes() {
  router_.add(get_route("/v1/tictactoe/layout", [](const HttpRequest&, const RouteMatch& m) -> HttpResponse {
    api::Request request;
    request.request_id = m.request_id;
    request.params = m.params;
    return api::handle_tictactoe_layout(request);
  }));
  router_.add(
      Route{"POST", "/v1/tictactoe/move",
            [this](const HttpRequest& req, const RouteMatch& m) { return post_move(req, m, m.request_id); },
            kJson, "tictactoe_move_request.json"});
}

HttpResponse Service::evaluate(const HttpRequest& request, const std::string& kind,
                               const std::string& request_id,
                               std::function<api::Response(const api::Context&)> work) {
  struct Task {
    std::atomic<bool> cancel{false};
    std::atomic<std::uint64_t> progress{0};
    std::promise<api::Response> done;
  };
  auto task = std::make_shared<Task>();
  auto future = task->done.get_future();
  api::ResourceStore* store = attached_store();
  api::ArrayTextCache* cache = text_cache_.get();
  primitives::AdaptationCache* adaptations = adaptations_.get();
  const auto submitted =
      pool_.try_submit([task, work = std::move(work), store, cache, adaptations, request_id] {
        api::Context context{store, &task->cancel, &task->progress, cache, adaptations};
        try {
          task->done.set_value(work(context));
        } catch (const std::exception& e) {
          log_event(spdlog::level::err, "evaluation threw", {{"request_id", request_id}, {"what", e.what()}});
          task->done.set_value(api::problem(500, "Internal Server Error",
                                            "the evaluation failed unexpectedly", {}, request_id));
        } catch (...) {
          task->done.set_value(api::problem(500, "Internal Server Error",
                                            "the evaluation failed unexpectedly", {}, request_id));
        }
      });
  if (!submitted) {
    metrics_.observe_evaluation(kind, "rejected", 0.0);
    return unavailable("the evaluation queue is full; retry shortly", request_id);
  }
  const auto start = Clock::now();
  // The handler's own deadline (a sequence's deadline_ms, capped) normally ends it first; this
  // is the backstop, with a grace for the handler to notice and answer.
  const auto deadline =
      start + std::chrono::milliseconds(config_.deadline_ms) + std::chrono::milliseconds(1000);
  bool deadline_hit = false;
  bool client_gone = false;
  while (future.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
    if (task->cancel) continue;
    if (request.client_gone && request.client_gone())
      client_gone = true;
    else if (Clock::now() > deadline)
      deadline_hit = true;
    if (client_gone || deadline_hit || cancel_all_) task->cancel = true;
  }
  auto response = future.get();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (client_gone) {
    metrics_.observe_evaluation(kind, "cancelled", seconds);
    return api::problem(499, "Client Closed Request", "the client went away", {}, request_id);
  }
  if (deadline_hit && (response.status == 499 || response.status >= 500)) {
    metrics_.observe_evaluation(kind, "deadline", seconds);
    return api::problem(422, "Unprocessable Content",
                        "the evaluation did not finish within the server's deadline of " +
                            std::to_string(config_.deadline_ms) + " ms",
                        {Problem{"", "deadline exceeded"}}, request_id);
  }
  metrics_.observe_evaluation(kind, evaluation_outcome(response), seconds);
  return response;
}

HttpResponse Service::post_move(const HttpRequest& req, const RouteMatch& m, const std::string& rid) {
  auto parsed = parsed_body(req, m);
  if (!parsed) return api::problem(parsed.error(), rid);
  const auto start = Clock::now();
  api::Context context{attached_store(), &cancel_all_, nullptr, text_cache_.get(), adaptations_.get()};
  auto reading = api::read_tictactoe_move(**parsed, context, rid);
  const auto observe = [&](const HttpResponse& answer) {
    metrics_.observe_evaluation("tictactoe", evaluation_outcome(answer),
                                std::chrono::duration<double>(Clock::now() - start).count());
  };
  if (!reading.move) {
    observe(reading.problem);
    return std::move(reading.problem);
  }
  // A move whose evaluation is short (the adaptations it needs cached, a few evaluations) is
  // answered here: the hand-off to the pool and back would cost more than the evaluation.
  if (auto answer = api::answer_tictactoe_move(*reading.move, context, rid, kConnectionThreadTrial)) {
    observe(*answer);
    return std::move(*answer);
  }
  auto move = std::make_shared<const api::TicTacToeMove>(std::move(*reading.move));
  return evaluate(req, "tictactoe", rid, [move, rid](const api::Context& pool_context) {
    return *api::answer_tictactoe_move(*move, pool_context, rid);
  });
}

HttpResponse Service::post_sequence(const HttpRequest& req, const RouteMatch& m, const std::string& rid) {
  auto parsed = parsed_body(req, m);
  if (!parsed) return api::problem(parsed.error(), rid);
  auto body = std::move(*parsed);
  const bool wait = api::sequence_waits(*body);
  api::prepare_sequence_body(*body, config_.deadline_ms);
  std::shared_ptr<const JsonBody> request = std::move(body);
  if (!wait) return accepted(jobs_.submit(Job::Kind::sequence, request, rid), "/v1/sequences/", rid);

  const auto id = random_hex(16);
  auto response = evaluate(req, "sequence", rid, [request, rid](const api::Context& context) {
    return api::answer_sequence_body(*request, context, rid);
  });
  if (response.status < 200 || response.status >= 300) return response;
  response.body = api::stored_result_text(id, response, false, {});
  if (auto stored = attached_store()->put_sequence(id, response.body); !stored)
    log_event(spdlog::level::err, "cannot store a sequence",
              {{"request_id", rid}, {"error", stored.error().message}});
  response.status = 201;
  response.headers.emplace_back("Location", "/v1/sequences/" + id);
  return response;
}

Expected<JobLifecycle::Work> Service::job_work(Job::Kind kind, std::shared_ptr<const JsonBody> request,
                                               const std::string& rid) const {
  if (kind == Job::Kind::sequence)
    return JobLifecycle::Work([request, rid](const api::Context& context) {
      return api::answer_sequence_body(*request, context, rid);
    });
  api::ResourceStore* store = attached_store();
  api::Context resolving{store};
  auto read = api::induction_request_from_json(*request, resolving);
  if (!read) return read.take_error();
  auto induction = std::make_shared<const api::InductionRequest>(std::move(*read));
  const auto budget = std::chrono::milliseconds(config_.deadline_ms);
  return JobLifecycle::Work([induction, store, budget, rid](const api::Context& context) {
    return api::handle_induce(*induction, context, store, Clock::now() + budget, rid);
  });
}

HttpResponse Service::post_induction(const HttpRequest& req, const RouteMatch& m, const std::string& rid) {
  auto parsed = parsed_body(req, m);
  if (!parsed) return api::problem(parsed.error(), rid);
  const auto body = std::move(*parsed);
  // Read at once, so that a bad request is a 4xx now rather than a failed job later.
  api::Context resolving{attached_store()};
  auto read = api::induction_request_from_json(*body, resolving);
  if (!read) return api::problem(read.error(), rid);
  if (!read->wait)
    return accepted(jobs_.submit(Job::Kind::induction, body, rid), "/v1/grammars/induce/", rid);

  auto request = std::make_shared<const api::InductionRequest>(std::move(*read));
  api::ResourceStore* store = attached_store();
  const auto budget = std::chrono::milliseconds(config_.deadline_ms);
  // The handler stops itself before the server's deadline and answers its best grammar so far.
  const auto deadline = Clock::now() + budget - std::min(budget / 10, std::chrono::milliseconds(500));
  return evaluate(req, "induction", rid, [request, store, deadline, rid](const api::Context& context) {
    return api::handle_induce(*request, context, store, deadline, rid);
  });
}

HttpResponse Service::get_result(Job::Kind kind, const RouteMatch& m, const std::string& rid) const {
  const auto& id = m.params.at("id");
  auto found = jobs_.find(kind, id);
  if (!found) return api::problem(found.error(), rid);
  if (found->ended()) return api::json_response(200, std::move(found->result));
  auto r = api::json_response(200, api::job_status_text(id, found->status, found->progress));
  r.headers.emplace_back("Retry-After", "1");
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

HttpResponse Service::delete_result(Job::Kind kind, const RouteMatch& m, const std::string& rid) {
  const auto& id = m.params.at("id");
  auto removal = jobs_.cancel_or_delete(kind, id);
  if (!removal) return api::problem(removal.error(), rid);
  if (*removal == JobLifecycle::Removal::cancelling)
    return api::json_response(202, api::job_cancelling_text(id));
  HttpResponse r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

std::optional<HttpResponse> Service::check_head(const HttpRequest& head, const std::string& rid,
                                                std::string& route_label) const {
  if (auto rejection = screen_head(head, config_.max_body_bytes)) {
    auto r = api::problem(rejection->status, rejection->title, rejection->detail,
                          {Problem{rejection->where, rejection->detail}}, rid);
    r.headers.emplace_back("Connection", "close");
    return r;
  }
  if (head.method == "OPTIONS") return std::nullopt;
  std::vector<std::string> allowed;
  const auto match = router_.match(head.method, head.path, &allowed);
  if (!match) return std::nullopt;  // 404/405/static: answered by dispatch, nothing to read
  const Route& route = *match->route;
  route_label = route.pattern;
  if (readiness_ == Readiness::starting && !route.public_read)
    return unavailable("the service is starting", rid);
  if (readiness_ == Readiness::draining && is_write(head.method))
    return unavailable("the service is shutting down", rid, 5);
  if (auth_.configured() && !route.public_read && (is_write(head.method) || config_.auth_reads) &&
      !auth_.accepts(head.header("authorization"))) {
    auto r = api::problem(401, "Unauthorized", "this request needs Authorization: Bearer <token>", {}, rid);
    r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"mpseq\"");
    return r;
  }
  if (declared_length(head) > 0) {
    if (route.body_types.empty())
      return api::problem(400, "Bad Request", head.method + " " + route.pattern + " takes no body", {}, rid);
    const auto media = media_type(head.header("content-type").value_or(""));
    if (std::find(route.body_types.begin(), route.body_types.end(), media) == route.body_types.end()) {
      std::string accepted;
      for (const auto& t : route.body_types) accepted += (accepted.empty() ? "" : ", ") + t;
      auto r = api::problem(415, "Unsupported Media Type", route.pattern + " takes " + accepted,
                            {Problem{"/headers/content-type", "expected " + accepted}}, rid);
      r.headers.emplace_back("Accept-Post", accepted);
      return r;
    }
  }
  return std::nullopt;
}

std::optional<HttpResponse> Service::screen(const HttpRequest& head) {
  const auto start = Clock::now();
  const auto rid = request_id_for(head.header("x-request-id"));
  std::string label = "<unmatched>";
  auto refused = check_head(head, rid, label);
  if (refused) finish(head, *refused, rid, label, start);
  return refused;
}

HttpResponse Service::dispatch(const HttpRequest& req, const std::string& rid, std::string& label) {
  if (auto refused = check_head(req, rid, label)) return *refused;
  std::vector<std::string> allowed;
  auto match = router_.match(req.method, req.path, &allowed);
  if (match) match->request_id = rid;
  if (req.method == "OPTIONS") {
    label = "OPTIONS";
    if (!match && allowed.empty() && !static_files_.serve(req.path))
      return api::problem(404, "Not Found", "no route for " + req.path, {}, rid);
    return cors_.preflight(req, allowed.empty() ? std::vector<std::string>{"GET"} : allowed, rid);
  }
  if (!match) {
    if (!allowed.empty()) {
      std::string allow;
      for (const auto& a : allowed) allow += (allow.empty() ? "" : ", ") + a + (a == "GET" ? ", HEAD" : "");
      auto r =
          api::problem(405, "Method Not Allowed", req.method + " is not allowed on " + req.path, {}, rid);
      r.headers.emplace_back("Allow", allow);
      return r;
    }
    if ((req.method == "GET" || req.method == "HEAD") && !req.path.starts_with("/v1/")) {
      if (auto file = static_files_.serve(req.path)) {
        label = "<static>";
        return *file;
      }
    }
    return api::problem(404, "Not Found", "no route for " + req.method + " " + req.path, {}, rid);
  }
  const Route& route = *match->route;
  if (!attached_store() && !route.public_read) return unavailable("the service is starting", rid);
  if (!route.schema.empty()) {
    auto body = api::parse_json_body(req.body.empty() ? std::string_view("{}") : std::string_view(req.body));
    if (!body) {
      const auto& e = body.error();
      return api::problem(e.code == ErrorCode::limit_exceeded ? 413 : 400,
                          e.code == ErrorCode::limit_exceeded ? "Content Too Large" : "Bad Request",
                          e.message, e.problems, rid);
    }
    if (auto valid = api::validate_against_schema(route.schema, *body); !valid)
      return api::problem(valid.error(), rid);
    match->body = std::make_shared<JsonBody>(std::move(*body));
  }
  return route.handler(req, *match);
}

void Service::finish(const HttpRequest& req, HttpResponse& res, const std::string& rid,
                     const std::string& label, Clock::time_point start) {
  res.headers.emplace_back("X-Request-Id", rid);
  res.headers.emplace_back("X-Content-Type-Options", "nosniff");
  cors_.decorate(req, res);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  metrics_.observe_request(label, req.method, res.status, seconds);
  const auto level = res.status >= 500 ? spdlog::level::err : spdlog::level::info;
  if (!log_enabled(level)) return;
  log_event(level, "request",
            {{"request_id", rid},
             {"method", req.method},
             {"route", label},
             {"status", res.status},
             {"duration_ms", seconds * 1000.0},
             {"remote", req.remote_addr}});
}

HttpResponse Service::handle(const HttpRequest& request) {
  const auto start = Clock::now();
  ++in_flight_;
  metrics_.requests_in_flight().Increment();
  const auto rid = request_id_for(request.header("x-request-id"));
  std::string label = "<unmatched>";
  HttpResponse response;
  try {
    response = dispatch(request, rid, label);
  } catch (const std::exception& e) {
    log_event(spdlog::level::err, "handler threw",
              {{"request_id", rid}, {"route", label}, {"what", e.what()}});
    response = api::problem(500, "Internal Server Error", "the request failed unexpectedly", {}, rid);
  } catch (...) {
    response = api::problem(500, "Internal Server Error", "the request failed unexpectedly", {}, rid);
  }
  finish(request, response, rid, label, start);
  metrics_.requests_in_flight().Decrement();
  --in_flight_;
  return response;
}

}  // namespace mpseq::server
