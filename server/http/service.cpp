#include "server/http/service.hpp"

#include <cmath>
#include <future>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/resource_handlers.hpp"
#include "api/schema_registry.hpp"
#include "api/schema_validation.hpp"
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
using nlohmann::json;

const std::vector<std::string> kJson = {"application/json"};

// What a connection thread may spend on an evaluation before it goes to the pool instead (and is
// run there from the start): a cached tic-tac-toe move takes 11 to 17 evaluations and ~20 µs.
constexpr api::TrialLimits kConnectionThreadTrial{64, 2.0};

// A sequence request's work on a pool thread: the body read (its resources resolved through the
// store), then answered by the sequence handler.
api::Response answer_sequence_body(const json& body, const api::Context& context, const std::string& rid) {
  auto resolved = api::sequence_request_from_json(body, context);
  if (!resolved) return api::problem(resolved.error(), rid);
  return *api::answer_sequence(*resolved, context, rid);
}

HttpResponse unavailable(const std::string& detail, const std::string& request_id, int retry_after = 1) {
  auto r = api::problem(503, "Service Unavailable", detail, {}, request_id);
  r.headers.emplace_back("Retry-After", std::to_string(retry_after));
  return r;
}

HttpResponse plain_json(int status, const json& body) {
  return api::json_response(status, body.dump());
}

bool is_write(const std::string& method) {
  return method != "GET" && method != "HEAD" && method != "OPTIONS";
}

std::string outcome_of(const HttpResponse& r) {
  if (r.status == 503) return "rejected";
  if (r.status == 499) return "cancelled";
  if (r.status >= 500) return "error";
  if (r.status >= 400) return "invalid";
  return r.outcome.empty() ? "ok" : r.outcome;  // the handler says; never a parse of the body
}

// A handler's JSON object with "id" added in front, as text: the body can be large (trajectories)
// and parsing it again only to add one member would cost more than the evaluation.
std::string with_id(const std::string& object, const std::string& id) {
  const std::string member = "\"id\":" + json(id).dump();
  if (object.size() < 2 || object.front() != '{') return "{" + member + "}";
  const bool empty = object.find_first_not_of(" \t\r\n", 1) == object.size() - 1;
  return "{" + member + (empty ? "" : ",") + object.substr(1);
}

// A sequence request as the handler should see it: no "wait" (an HTTP matter), and a deadline no
// longer than the server's. Changed in place: the request stays a JSON value up to the handler.
void prepare_sequence_body(json& body, int deadline_ms) {
  body.erase("wait");
  auto& options = body["options"];
  if (!options.is_object()) options = json::object();
  if (!options.contains("deadline_ms") || !options["deadline_ms"].is_number() ||
      options["deadline_ms"].get<double>() > deadline_ms)
    options["deadline_ms"] = deadline_ms;
}

// The body dispatch parsed and validated against the route's schema, taken, not copied. Without it
// (a caller that skipped dispatch) it is parsed here, with the same limits and problems.
Expected<std::shared_ptr<json>> parsed_body(const HttpRequest& req, const RouteMatch& m) {
  if (m.body) return m.body;
  auto parsed = api::parse_json_body(req.body.empty() ? std::string_view("{}") : std::string_view(req.body));
  if (!parsed) return parsed.take_error();
  return std::make_shared<json>(std::move(*parsed));
}

// A finished sequence as stored: the handler's answer with our id (or, for a failure, the problem).
std::string sequence_result_body(const std::string& id, const api::Response& r, bool cancelled,
                                 std::uint64_t progress) {
  if (r.status >= 200 && r.status < 300 && !r.body.empty() && r.body.front() == '{') return with_id(r.body, id);
  if (cancelled) return json{{"id", id}, {"status", "cancelled"}, {"progress", {{"evaluations", progress}}}}.dump();
  return json{{"id", id}, {"status", "failed"}, {"error", json::parse(r.body, nullptr, false)}}.dump();
}

std::string job_noun(const Job& job) {
  return job.kind == Job::Kind::induction ? "induction" : "sequence";
}

// What a running job has done so far.
json progress_json(const Job& job) {
  if (job.kind == Job::Kind::sequence) return {{"evaluations", job.progress.load()}};
  const double best = job.best_score.load();
  return {{"proposals", job.progress.load()},
          {"best_score", std::isfinite(best) ? json(best) : json(nullptr)}};
}

// Finished results share the store's result table; an induction's key is prefixed so that an
// induction id never answers as a sequence, nor the other way round.
std::string result_key(const std::string& noun, const std::string& id) {
  return noun == "induction" ? "induce-" + id : id;
}

}  // namespace

Service::Service(const ServerConfig& config, Metrics& metrics, EvaluationPool& pool, JobRegistry& jobs)
    : config_(config),
      metrics_(metrics),
      pool_(pool),
      jobs_(jobs),
      auth_(config.api_token),
      cors_(config.cors_origins),
      static_files_(config.web_dir),
      text_cache_(config.text_cache_mb > 0 ? std::make_unique<api::ArrayTextCache>(config.text_cache_mb << 20)
                                           : nullptr),
      adaptations_(config.adaptation_cache_mb > 0
                       ? std::make_unique<primitives::AdaptationCache>(config.adaptation_cache_mb << 20)
                       : nullptr) {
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
  using api::ResourceKind;
  auto& r = router_;
  const auto get = [](std::string pattern, RouteHandler h, bool public_read = false) {
    return Route{"GET", std::move(pattern), std::move(h), {}, "", public_read};
  };

  r.add(get(
      "/healthz",
      [](const HttpRequest&, const RouteMatch&) {
        return plain_json(200, {{"status", "ok"}});
      },
      true));
  r.add(get(
      "/readyz",
      [this](const HttpRequest&, const RouteMatch& m) {
        switch (readiness_.load()) {
          case Readiness::ready:
            if (auto* store = attached_store(); store && !store->check())
              return unavailable("the database is unavailable", m.request_id);
            return plain_json(200, {{"status", "ready"}});
          case Readiness::starting:
            return unavailable("starting", m.request_id);
          case Readiness::draining:
            break;
        }
        return unavailable("draining", m.request_id, 5);
      },
      true));
  r.add(get("/metrics", [this](const HttpRequest&, const RouteMatch&) {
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
  }));
  r.add(get(
      "/openapi.json",
      [](const HttpRequest&, const RouteMatch&) {
        const auto doc = api::embedded_schema("openapi.json");
        HttpResponse res;
        res.status = doc ? 200 : 404;
        res.body = doc ? std::string(*doc) : "{}";
        return res;
      },
      true));
  r.add(get(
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

  for (const auto kind : {ResourceKind::grammar, ResourceKind::library}) {
    const std::string base = api::collection_path(kind);
    std::vector<std::string> types = kJson;
    if (kind == ResourceKind::grammar) types.push_back("text/plain");
    r.add(Route{"POST", base,
                [this, kind](const HttpRequest& req, const RouteMatch& m) {
                  const auto rid = m.request_id;
                  return api::handle_upload(*attached_store(), kind, to_api(req, m, rid));
                },
                types});
    r.add(get(base, [this, kind](const HttpRequest& req, const RouteMatch& m) {
      return api::handle_list(*attached_store(), kind, to_api(req, m, m.request_id));
    }));
    r.add(get(base + "/{id}", [this, kind](const HttpRequest& req, const RouteMatch& m) {
      return api::handle_get(*attached_store(), kind, to_api(req, m, m.request_id));
    }));
    r.add(Route{"DELETE", base + "/{id}", [this, kind](const HttpRequest& req, const RouteMatch& m) {
                  return api::handle_delete(*attached_store(), kind, to_api(req, m, m.request_id));
                }});
  }

  // Operations on a stored grammar or library run on the evaluation pool.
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
  r.add(Route{"POST", "/v1/grammars/{id}/parse", grammar_operation("parse"), kJson, "parse_request.json"});
  r.add(Route{"POST", "/v1/grammars/{id}/sample", grammar_operation("sample"), kJson, "sample_request.json"});

  r.add(Route{"POST", "/v1/libraries/learn",
              [this](const HttpRequest& req, const RouteMatch& m) -> HttpResponse {
                const auto rid = m.request_id;
                auto request = to_api(req, m, rid);
                return evaluate(req, "learn", rid,
                                [request](const api::Context&) { return api::handle_learn(request); });
              },
              kJson, "demonstrations.json"});
  r.add(Route{"POST", "/v1/libraries/{id}/primitives/{name}/condition",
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

  r.add(Route{
      "POST", "/v1/sequences",
      [this](const HttpRequest& req, const RouteMatch& m) { return post_sequence(req, m, m.request_id); },
      kJson, "sequence_request.json"});
  r.add(get("/v1/sequences/{id}", [this](const HttpRequest&, const RouteMatch& m) {
    return get_result(m, m.request_id, "sequence");
  }));
  r.add(Route{"DELETE", "/v1/sequences/{id}", [this](const HttpRequest&, const RouteMatch& m) {
                return delete_result(m, m.request_id, "sequence");
              }});

  r.add(Route{
      "POST", "/v1/grammars/induce",
      [this](const HttpRequest& req, const RouteMatch& m) { return post_induction(req, m, m.request_id); },
      kJson, "induction_request.json"});
  r.add(get("/v1/grammars/induce/{id}", [this](const HttpRequest&, const RouteMatch& m) {
    return get_result(m, m.request_id, "induction");
  }));
  r.add(Route{"DELETE", "/v1/grammars/induce/{id}", [this](const HttpRequest&, const RouteMatch& m) {
                return delete_result(m, m.request_id, "induction");
              }});

  r.add(get("/v1/tictactoe/layout", [](const HttpRequest&, const RouteMatch& m) -> HttpResponse {
    const auto rid = m.request_id;
    api::Request request;
    request.request_id = rid;
    request.params = m.params;
    return api::handle_tictactoe_layout(request);
  }));
  r.add(Route{"POST", "/v1/tictactoe/move",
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
  metrics_.observe_evaluation(kind, outcome_of(response), seconds);
  return response;
}

HttpResponse Service::post_move(const HttpRequest& req, const RouteMatch& m, const std::string& rid) {
  auto parsed = parsed_body(req, m);
  if (!parsed) return api::problem(parsed.error(), rid);
  const auto start = Clock::now();
  api::Context context{attached_store(), &cancel_all_, nullptr, text_cache_.get(), adaptations_.get()};
  auto reading = api::read_tictactoe_move(**parsed, context, rid);
  const auto observe = [&](const HttpResponse& answer) {
    metrics_.observe_evaluation("tictactoe", outcome_of(answer),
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
  const bool wait = !(body->contains("wait") && (*body)["wait"].is_boolean() && !(*body)["wait"].get<bool>());
  if (body->is_object()) prepare_sequence_body(*body, config_.deadline_ms);  // else the handler says why
  std::shared_ptr<const json> request = std::move(body);
  const auto id = random_hex(16);
  const std::string location = "/v1/sequences/" + id;

  if (wait) {
    auto response = evaluate(req, "sequence", rid, [request, rid](const api::Context& context) {
      return answer_sequence_body(*request, context, rid);
    });
    if (response.status < 200 || response.status >= 300) return response;
    response.body = sequence_result_body(id, response, false, 0);
    if (auto stored = attached_store()->put_sequence(id, response.body); !stored)
      log_event(spdlog::level::err, "cannot store a sequence",
                {{"request_id", rid}, {"error", stored.error().message}});
    response.status = 201;
    response.headers.emplace_back("Location", location);
    return response;
  }

  if (runner_) {
    if (auto queued = runner_->queue().enqueue(id, "sequence", request->dump()); !queued)
      return api::problem(queued.error(), rid);
    runner_->wake();
  } else {
    auto job = jobs_.create(id);
    if (!submit_job(job, sequence_job(job, request, rid), rid))
      return unavailable("the evaluation queue is full; retry shortly", rid);
  }
  auto response = plain_json(202, {{"id", id}, {"status", "queued"}, {"progress", {{"evaluations", 0}}}});
  response.headers.emplace_back("Location", location);
  return response;
}

Service::JobPlan Service::sequence_job(const std::shared_ptr<Job>& job, std::shared_ptr<const json> request,
                                       const std::string& rid) {
  JobPlan plan;
  plan.key = job->id;
  plan.work = [request, rid](const api::Context& context) {
    return answer_sequence_body(*request, context, rid);
  };
  plan.result = [job](const api::Response& r, bool cancelled) {
    return sequence_result_body(job->id, r, cancelled, job->progress.load());
  };
  return plan;
}

Expected<Service::JobPlan> Service::induction_job(const std::shared_ptr<Job>& job, const json& body,
                                                  const std::string& rid) {
  api::ResourceStore* store = attached_store();
  api::Context resolving{store};
  auto read = api::induction_request_from_json(body, resolving);
  if (!read) return read.take_error();
  auto request = std::make_shared<const api::InductionRequest>(std::move(*read));
  const auto budget = std::chrono::milliseconds(config_.deadline_ms);
  JobPlan plan;
  plan.key = result_key("induction", job->id);
  plan.work = [request, store, budget, rid](const api::Context& context) {
    return api::handle_induce(*request, context, store, Clock::now() + budget, rid);
  };
  plan.result = [job](const api::Response& r, bool cancelled) {
    if (r.status >= 200 && r.status < 300)
      return with_id("{\"status\":\"finished\"," + r.body.substr(1), job->id);
    if (cancelled)
      return json{{"id", job->id}, {"status", "cancelled"}, {"progress", progress_json(*job)}}.dump();
    return json{{"id", job->id}, {"status", "failed"}, {"error", json::parse(r.body, nullptr, false)}}.dump();
  };
  return plan;
}

bool Service::submit_job(const std::shared_ptr<Job>& job, JobPlan plan, const std::string& rid) {
  const std::string kind = job_noun(*job);
  api::ResourceStore* store = attached_store();
  const auto submitted = pool_.try_submit([this, job, plan = std::move(plan), store, kind, rid] {
    job->state = Job::State::running;
    const auto start = Clock::now();
    api::Context context{
        store, &job->cancel, &job->progress, text_cache_.get(), adaptations_.get(), &job->best_score};
    api::Response r;
    try {
      r = plan.work(context);
    } catch (...) {
      r = api::problem(500, "Internal Server Error", "the " + kind + " failed unexpectedly", {}, rid);
    }
    const bool cancelled = job->cancel && (r.status < 200 || r.status >= 300);
    // A shared job stopped by this replica's shutdown is not cancelled: another replica runs it.
    const bool give_back = job->shared && cancelled && cancel_all_;
    const auto body = plan.result(r, cancelled);
    if (job->shared) {
      runner_->finish(*job, plan.key, body, give_back);
    } else if (auto stored = store->put_sequence(plan.key, body); !stored) {
      log_event(spdlog::level::err, "cannot store a result",
                {{"request_id", rid}, {"kind", kind}, {"error", stored.error().message}});
    }
    metrics_.observe_evaluation(kind, cancelled ? "cancelled" : outcome_of(r),
                                std::chrono::duration<double>(Clock::now() - start).count());
    job->state = Job::State::finished;
    jobs_.remove(job->id);
  });
  if (!submitted) {
    jobs_.remove(job->id);
    metrics_.observe_evaluation(kind, "rejected", 0.0);
  }
  return submitted;
}

std::shared_ptr<Job> Service::start_claimed(const ClaimedJob& claimed) {
  const bool induction = claimed.kind == "induction";
  auto job = jobs_.create(claimed.id, induction ? Job::Kind::induction : Job::Kind::sequence, true);
  job->cancel = claimed.cancel;
  const std::string rid = "job-" + claimed.id;
  auto body = std::make_shared<json>(json::parse(claimed.request, nullptr, false));
  auto plan = induction ? induction_job(job, *body, rid) : Expected<JobPlan>(sequence_job(job, body, rid));
  if (!plan) {
    // What was valid when queued is not any more (a library deleted meanwhile): the job fails.
    runner_->finish(*job, result_key(job_noun(*job), job->id),
                    json{{"id", job->id}, {"status", "failed"}, {"error", json::parse(api::problem(plan.error(), rid).body)}}
                        .dump(),
                    false);
    jobs_.remove(job->id);
    return job;
  }
  if (!submit_job(job, std::move(*plan), rid)) return nullptr;
  return job;
}

HttpResponse Service::post_induction(const HttpRequest& req, const RouteMatch& m, const std::string& rid) {
  auto parsed = parsed_body(req, m);
  if (!parsed) return api::problem(parsed.error(), rid);
  const auto body = std::move(*parsed);
  // Read at once, so that a bad request is a 4xx now rather than a failed job later.
  api::Context resolving{attached_store()};
  auto read = api::induction_request_from_json(*body, resolving);
  if (!read) return api::problem(read.error(), rid);
  auto request = std::make_shared<const api::InductionRequest>(std::move(*read));
  api::ResourceStore* store = attached_store();
  const auto budget = std::chrono::milliseconds(config_.deadline_ms);

  if (request->wait) {
    // The handler stops itself before the server's deadline and answers its best grammar so far.
    const auto deadline = Clock::now() + budget - std::min(budget / 10, std::chrono::milliseconds(500));
    return evaluate(req, "induction", rid, [request, store, deadline, rid](const api::Context& context) {
      return api::handle_induce(*request, context, store, deadline, rid);
    });
  }

  const auto id = random_hex(16);
  const std::string location = "/v1/grammars/induce/" + id;
  const char* state = "queued";
  json progress = {{"proposals", 0}, {"best_score", nullptr}};
  if (runner_) {
    if (auto queued = runner_->queue().enqueue(id, "induction", body->dump()); !queued)
      return api::problem(queued.error(), rid);
    runner_->wake();
  } else {
    auto job = jobs_.create(id, Job::Kind::induction);
    auto plan = induction_job(job, *body, rid);
    if (!plan) return api::problem(plan.error(), rid);
    if (!submit_job(job, std::move(*plan), rid)) return unavailable("the evaluation queue is full; retry shortly", rid);
    // The job may already run (and have progress) by the time this answer is written: say which.
    if (job->state != Job::State::queued) state = "running";
    progress = progress_json(*job);
  }
  auto response = plain_json(202, {{"id", id}, {"status", state}, {"progress", progress}});
  response.headers.emplace_back("Location", location);
  return response;
}

HttpResponse Service::get_result(const RouteMatch& m, const std::string& rid, const std::string& noun) {
  const auto& id = m.params.at("id");
  const auto unfinished = [&](const char* state, bool cancel, json progress) {
    auto r = plain_json(200, {{"id", id}, {"status", cancel ? "cancelling" : state}, {"progress", std::move(progress)}});
    r.headers.emplace_back("Retry-After", "1");
    r.headers.emplace_back("Cache-Control", "no-store");
    return r;
  };
  if (auto job = jobs_.find(id); job && job->state != Job::State::finished && job_noun(*job) == noun)
    return unfinished(job->state == Job::State::queued ? "queued" : "running", job->cancel, progress_json(*job));
  if (runner_) {  // queued, or running on another replica
    auto shared = runner_->queue().status(id, noun);
    if (!shared) return api::problem(shared.error(), rid);
    if (*shared) {
      const auto& s = **shared;
      json progress = noun == "induction"
                          ? json{{"proposals", s.progress}, {"best_score", s.best_score ? json(*s.best_score) : json(nullptr)}}
                          : json{{"evaluations", s.progress}};
      return unfinished(s.running ? "running" : "queued", s.cancel, std::move(progress));
    }
  }
  auto body = attached_store()->sequence(result_key(noun, id));
  if (!body) return api::problem(body.error(), rid);
  if (*body) return api::json_response(200, **body);
  return api::problem(404, "Not Found", "no " + noun + " with id '" + id + "'",
                      {Problem{"", "unknown " + noun}}, rid);
}

HttpResponse Service::delete_result(const RouteMatch& m, const std::string& rid, const std::string& noun) {
  const auto& id = m.params.at("id");
  const auto cancelling = [&] { return plain_json(202, {{"id", id}, {"status", "cancelling"}}); };
  auto job = jobs_.find(id);
  const bool local = job && job->state != Job::State::finished && job_noun(*job) == noun;
  if (local) job->cancel = true;
  if (runner_ && (!local || job->shared)) {  // also in the database, so that whoever runs it stops
    auto asked = runner_->queue().cancel(id, noun);
    if (!asked) return api::problem(asked.error(), rid);
    if (*asked) return cancelling();
  }
  if (local) return cancelling();
  auto removed = attached_store()->remove_sequence(result_key(noun, id));
  if (!removed) return api::problem(removed.error(), rid);
  if (!*removed)
    return api::problem(404, "Not Found", "no " + noun + " with id '" + id + "'",
                        {Problem{"", "unknown " + noun}}, rid);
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
    match->body = std::make_shared<json>(std::move(*body));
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
