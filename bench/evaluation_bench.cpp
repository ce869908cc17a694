// The evaluation's speed: a tic-tac-toe-sized request (5 primitives over 4 dimensions with 10 basis
// functions each, trajectories of 50 samples) in-process, and the cost against derivation length
// of a recursive grammar with via-points (it must grow linearly when nothing is backtracked into).
#include <benchmark/benchmark.h>

#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "api/array_text_cache.hpp"
#include "api/grammar_json.hpp"
#include "api/handler.hpp"
#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "api/problem.hpp"
#include "api/resource_handlers.hpp"
#include "api/sequence_handler.hpp"
#include "api/tictactoe_handlers.hpp"
#include "engine/evaluation/evaluate.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "engine/primitives/preparation.hpp"
#include "engine/primitives/promp.hpp"
#include "tests/support/api/example_catalog.hpp"
#include "tests/support/evaluation/pick_and_place.hpp"  // the grammar (4) fixture the tests use

namespace {

using namespace mpseq;

// A ProMP whose mean runs smoothly from `from` to `to` per dimension; `sd_start`/`sd_end` set the
// spread at both ends (independently), or with `rigid` the whole path shifts as one plus `sd_end`.
struct Dim {
  double from, to, sd_start, sd_end;
  bool rigid = false;
  double arc = 0.0;
};

primitives::PrimitivePtr make_promp(const std::vector<Dim>& dims, int n = 10) {
  primitives::GaussianBasis basis;
  basis.n = n;
  const Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(201, 0.0, 1.0);
  const Eigen::MatrixXd phi = basis.matrix(z);
  Eigen::MatrixXd gram = phi.transpose() * phi;
  gram.diagonal().array() += 1e-9;
  const auto ldlt = gram.ldlt();
  auto fit = [&](const Eigen::VectorXd& f) -> Eigen::VectorXd { return ldlt.solve(phi.transpose() * f); };
  const Eigen::VectorXd s = z.array().square() * (3.0 - 2.0 * z.array());
  const Eigen::VectorXd up = fit(s), down = fit((1.0 - s.array()).matrix());
  const Eigen::VectorXd bump = fit((4.0 * z.array() * (1.0 - z.array())).matrix());
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const int d = static_cast<int>(dims.size());
  Eigen::VectorXd mean(n * d);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n * d, n * d);
  for (int i = 0; i < d; ++i) {
    const Dim& x = dims[static_cast<std::size_t>(i)];
    mean.segment(i * n, n) = x.from * down + x.to * up + x.arc * bump;
    auto block = cov.block(i * n, i * n, n, n);
    if (x.rigid) block = x.sd_start * x.sd_start * ones * ones.transpose() + x.sd_end * x.sd_end * up * up.transpose();
    else block = x.sd_start * x.sd_start * down * down.transpose() + x.sd_end * x.sd_end * up * up.transpose();
    block.diagonal().array() += 1e-8;
  }
  auto p = primitives::ProMP::create(basis, d, mean, cov, Eigen::VectorXd::Constant(d, 1e-6));
  if (!p) throw std::runtime_error(p.error().message);
  return std::move(p).value();
}

std::shared_ptr<const grammar::Grammar> grammar_of(const std::string& text) {
  auto g = api::load_grammar(text);
  if (!g) throw std::runtime_error(g.error().message);
  return std::move(g).value();
}

primitives::Point point(std::vector<int> dims, std::vector<double> values) {
  primitives::Point p;
  p.dims = std::move(dims);
  p.values = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  return p;
}

// The paper's pick-and-place task: stones near and far, fields left and right (as tests/support).
struct TicTacToe {
  std::shared_ptr<const grammar::Grammar> grammar = grammar_of(std::string(testing::kPickAndPlaceGrammar));
  std::shared_ptr<const primitives::Library> library = [] {
    primitives::Library model;
    model.name = "tictactoe";
    model.dims = {"x", "y", "z", "gripper"};
    const Dim open{1, 1, 0.05, 0, true}, closed{0, 0, 0.05, 0, true};
    auto pick = [&](double x) { return make_promp({{0.3, x, 0.05, 0.05}, {0, 0.3, 0.05, 0.05}, {0.3, 0.02, 0.05, 0.01, false, 0.1}, open}); };
    auto hand = [&](double a, double b) {
      return make_promp({{0.55, 0.55, 0.5, 0, true}, {0, 0, 0.5, 0, true}, {0.1, 0.1, 0.5, 0, true}, {a, b, 0.05, 0.02}});
    };
    auto place = [&](double y) {
      return make_promp({{0.55, 0.5, 0.15, 0.08}, {0.3, y, 0.1, 0.03}, {0.02, 0.02, 0.05, 0.01, false, 0.2}, closed});
    };
    model.primitives["pick_near"] = pick(0.45);
    model.primitives["pick_far"] = pick(0.70);
    model.primitives["close"] = hand(1, 0);
    model.primitives["open"] = hand(0, 1);
    model.primitives["place_left"] = place(-0.15);
    model.primitives["place_right"] = place(-0.30);
    model.primitives["home"] =
        make_promp({{0.5, 0.3, 0.5, 0.01}, {0, 0, 0.5, 0.01}, {0.02, 0.3, 0.5, 0.01}, open});
    return primitives::prepare(std::move(model), "bench tictactoe");  // as a library is loaded
  }();
  evaluation::Request request = [] {
    evaluation::Request r;
    r.transition = point({0, 1, 2, 3}, {0.3, 0.0, 0.3, 1.0});
    r.targets.push_back({"field", {{point({0, 1, 2}, {0.5, -0.3, 0.02}), "7"}}});
    r.targets.push_back({"stone", {{point({0, 1, 2}, {0.72, 0.3, 0.02}), "4"}}});
    r.seed = 7;
    return r;
  }();
};

void BM_SequenceTicTacToe(benchmark::State& state) {
  TicTacToe t;
  t.request.mode = static_cast<evaluation::Mode>(state.range(0));
  std::uint64_t evaluations = 0;
  for (auto _ : state) {
    auto result = evaluation::evaluate(*t.grammar, *t.library, t.request);
    if (!result || result->status != evaluation::Status::solved || result->sequences[0].steps.size() != 5)
      state.SkipWithError("not solved");
    evaluations = result->stats.evaluations;
    benchmark::DoNotOptimize(result);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
// 0: sample (n = 1), 1: most_probable.
BENCHMARK(BM_SequenceTicTacToe)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The same through the handler: request JSON in, response JSON (with 5 × 50-sample trajectories) out,
// grammar and library from a catalog as the server has them.
class OneCatalog : public api::Catalog {
 public:
  explicit OneCatalog(const TicTacToe& t) : grammar_(t.grammar), library_(t.library) {}
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view) const override {
    return grammar_;
  }
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view) const override {
    return library_;
  }

 private:
  std::shared_ptr<const grammar::Grammar> grammar_;
  std::shared_ptr<const primitives::Library> library_;
};

// As a transport answers a request: the body parsed, read (its resources resolved), then answered.
api::Response answer_sequence_text(const api::Request& request, const api::Context& context) {
  auto body = api::parse_json_body(request.body);
  if (!body) return api::problem(body.error(), request.request_id);
  return api::answer_sequence_body(*body, context, request.request_id);
}

void BM_SequenceHandlerTicTacToe(benchmark::State& state) {
  TicTacToe t;
  OneCatalog catalog(t);
  api::Request request;
  request.body = R"({"grammar": "tictactoe", "library": "tictactoe", "seed": 7,
    "transition": {"x": 0.3, "y": 0.0, "z": 0.3, "gripper": 1.0},
    "targets": {"stone": [{"point": {"x": 0.72, "y": 0.3, "z": 0.02}, "label": "4"}],
                "field": [{"point": {"x": 0.5, "y": -0.3, "z": 0.02}, "label": "7"}]}})";
  api::Context context{&catalog, nullptr, nullptr};
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto response = answer_sequence_text(request, context);
    if (response.status != 200) state.SkipWithError(response.body.c_str());
    bytes = response.body.size();
    benchmark::DoNotOptimize(response);
  }
  state.counters["response_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_SequenceHandlerTicTacToe)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Loading the example library: the parsed JSON in, the library an evaluation reads out (read,
// validated, and whatever is built for it once). Argument 0: library_from_json from the parsed
// document, as a request with an inline library or the CLI loads one; 1: the upload from its text
// as the store keeps it (parse, schema, model, canonical form and id: POST /v1/libraries).
void BM_LibraryLoadTicTacToe(benchmark::State& state) {
  const std::string text = testing::tictactoe_example_file("library.json");
  const nlohmann::json json = nlohmann::json::parse(text);
  api::Request upload;
  upload.body = text;
  upload.content_type = "application/json";
  for (auto _ : state) {
    if (state.range(0) == 0) {
      auto library = api::library_from_json(json);
      if (!library) state.SkipWithError(library.error().message.c_str());
      benchmark::DoNotOptimize(library);
    } else {
      auto record = api::prepare_resource(api::ResourceKind::library, upload);
      if (!record) state.SkipWithError(record.error().message.c_str());
      benchmark::DoNotOptimize(record);
    }
  }
}
BENCHMARK(BM_LibraryLoadTicTacToe)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The example library's content id alone (the library read once, outside the loop). Argument 0:
// canonical_library_text and its SHA-256, as library_from_json computes it; 1: the same text as
// dump() writes library_to_json's tree, the form the id is defined by (and how it was computed).
void BM_LibraryContentIdTicTacToe(benchmark::State& state) {
  const auto model =
      api::library_model_from_json(nlohmann::json::parse(testing::tictactoe_example_file("library.json")));
  if (!model) {
    state.SkipWithError(model.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    std::string id = state.range(0) == 0 ? api::library_content_id(*model)
                                         : api::sha256_hex(api::library_to_json(*model).dump(
                                               -1, ' ', false, nlohmann::json::error_handler_t::replace));
    benchmark::DoNotOptimize(id);
  }
}
BENCHMARK(BM_LibraryContentIdTicTacToe)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// POST /v1/tictactoe/move without the HTTP around it: the board in, the robot's move with its
// sequence (5 × 50-sample trajectories) out, the example from a catalog as the server preloads it.
// Boards and seeds rotate as in bench/wrk/tictactoe_move.lua (the boards of bench/load.sh's move
// runs): 192 different requests. Argument 1: with the server's shared text cache, warmed by one
// round of them first, as a server's is after its first seconds; 0: without.
// `include`: the requests' "include" member (JSON text), or empty for none.
void run_move_handler(benchmark::State& state, const std::string& include) {
  static constexpr const char* kBoards[] = {"X........", "....X....", "X...O...X", "X.O.X....", "..X.O.X..", "XO..X...."};
  const testing::ExampleCatalog catalog;
  // 0: no cache; 1: the text cache; 2: the text and adaptation caches, as `serve` runs by default.
  api::ArrayTextCache cache(16 << 20);
  primitives::AdaptationCache adaptations(64 << 20);
  api::Context context{&catalog, nullptr, nullptr, state.range(0) >= 1 ? &cache : nullptr,
                       state.range(0) >= 2 ? &adaptations : nullptr};
  api::Request request;
  std::uint64_t seed = 0;
  const std::string extra = include.empty() ? "" : R"(, "include": )" + include;
  const auto next = [&] {
    ++seed;
    request.body = std::string(R"({"board": ")") + kBoards[seed % 6] + R"(", "seed": )" +
                   std::to_string(seed % 64) + extra + "}";
    return api::handle_tictactoe_move(request, context);
  };
  if (context.text_cache)
    for (int i = 0; i < 192; ++i) next();
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto response = next();
    if (response.status != 200) state.SkipWithError(response.body.c_str());
    bytes = response.body.size();
    benchmark::DoNotOptimize(response);
  }
  state.counters["response_bytes"] = static_cast<double>(bytes);
}

void BM_TicTacToeMoveHandler(benchmark::State& state) {
  run_move_handler(state, "");
}
BENCHMARK(BM_TicTacToeMoveHandler)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_TicTacToeMoveHandler)->Arg(2)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond)->Repetitions(3)->ReportAggregatesOnly(true);

// The move a controller asks for (issue 18): the terminals and each step's conditioned weights.
void BM_TicTacToeMoveHandlerLean(benchmark::State& state) {
  run_move_handler(state, R"(["terminals", "weights"])");
}
BENCHMARK(BM_TicTacToeMoveHandlerLean)
    ->Arg(0)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// A line world: `step` moves +1 from wherever it starts (2 dimensions, 10 basis functions), `last`
// likewise. S -> step S | last, step consumes the waypoint target at its end and passes the
// via-point halfway; last reaches the goal only from the final position, and step finds no
// waypoint left there, so each level rejects at most one alternative on its first terminal and
// nothing is ever backtracked into. The mean stops 1% short of +1 (0.05 σ of the end spread): a
// target is consumed at its most likely phase, and a mean that overshot (the fitted smoothstep
// ends at 1.005) would meet waypoint i + 1 before phase 1, end 0.005 beyond it and drift one
// waypoint behind within ~200 steps; short of it, the most likely phase is the end and
// conditioning there puts the end on the waypoint.
void BM_SequenceLength(benchmark::State& state) {
  const int steps = static_cast<int>(state.range(0));
  const auto g = grammar_of("S -> step S (0.5) | last (0.5)\n@terminal step keywords=wp\n@terminal last keywords=end\n");
  primitives::Library model;
  model.name = "line";
  model.dims = {"x", "y"};
  const std::vector<Dim> move = {{0, 0.99, 1e4, 0.1, true}, {0, 0, 1.0, 0.0, true}};
  model.primitives["step"] = make_promp(move);
  model.primitives["last"] = make_promp(move);
  const auto lib = primitives::prepare(std::move(model), "bench line");
  evaluation::Request r;
  r.transition = point({0, 1}, {0.0, 0.0});
  std::vector<evaluation::Target> wp;
  for (int i = 1; i < steps; ++i) wp.push_back({point({0}, {static_cast<double>(i)}), ""});
  for (int i = 0; i < steps; ++i) r.viapoints.push_back({point({0}, {i + 0.5}), ""});
  r.targets.push_back({"end", {{point({0}, {static_cast<double>(steps)}), "goal"}}});
  r.targets.push_back({"wp", std::move(wp)});
  r.options.max_depth = static_cast<std::uint32_t>(steps + 10);
  r.options.max_evaluations = 100ull * static_cast<std::uint64_t>(steps) + 100;
  r.options.deadline_ms = 600'000;
  r.options.trajectory_samples = 0;
  r.seed = 1;
  evaluation::Stats stats;
  for (auto _ : state) {
    auto result = evaluation::evaluate(*g, *lib, r);
    if (!result || result->status != evaluation::Status::solved ||
        result->sequences[0].steps.size() != static_cast<std::size_t>(steps)) {
      state.SkipWithError(result ? result->reason.c_str() : result.error().message.c_str());
      break;
    }
    stats = result->stats;
    benchmark::DoNotOptimize(result);
  }
  state.counters["steps"] = steps;
  state.counters["evaluations"] = static_cast<double>(stats.evaluations);
  state.counters["rejections"] = static_cast<double>(stats.backtracks);
  state.counters["derivations"] = static_cast<double>(stats.derivations);
  state.counters["per_step_us"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SequenceLength)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
