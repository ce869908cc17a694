// Readers in time linear in their input (issue 21): the JSON reader over objects and arrays of
// 10^3 ... 10^6 members, the callback parser it replaced (quadratic: kept for comparison, up to
// 3 * 10^4), and every reader behind an upload or `mpseq validate` at the sizes the limits allow:
// grammar JSON (terminals, rules), text notation (many lines, long lines), NLTK, schema
// validation, the canonical form with its content id, libraries, demonstrations.
// per_member (time per member) stays flat when a reader is linear.
//   build/bench/mpseq_bench --benchmark_filter='Read' --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "api/grammar_handlers.hpp"
#include "api/induction_json.hpp"
#include "api/json_body.hpp"
#include "api/resource_handlers.hpp"
#include "api/schema_validation.hpp"

namespace {

using nlohmann::json;
namespace api = mpseq::api;

void per_member(benchmark::State& state, std::size_t members, std::size_t bytes) {
  state.counters["per_member"] =
      benchmark::Counter(static_cast<double>(members),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["bytes"] = static_cast<double>(bytes);
}

std::size_t arg(const benchmark::State& state) {
  return static_cast<std::size_t>(state.range(0));
}

// {"k0":{},"k1":{},...}: the shape of "terminals" and "primitives".
std::string object_of_objects(std::size_t n) {
  std::string s = "{";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":{}";
  return s + "}";
}

// [{},{},...]: the shape of "rules", "sequences", "targets".
std::string array_of_objects(std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += i ? ",{}" : "{}";
  return s + "]";
}

std::string array_of_numbers(std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? "," : "") + std::to_string(i);
  return s + "]";
}

// The deepest the reader allows, as wide as the body limit allows: an array of 64-deep nests.
std::string deepest_nests(std::size_t bytes) {
  const std::string nest =
      std::string(api::limits::kMaxJsonDepth - 1, '[') + std::string(api::limits::kMaxJsonDepth - 1, ']');
  std::string s = "[";
  while (s.size() + nest.size() + 2 < bytes) s += (s.size() > 1 ? "," : "") + nest;
  return s + "]";
}

// Members of an 8 MiB body, the widest shape: [{},{},...].
std::string widest_array(std::size_t bytes) {
  std::string s = "[{}";
  while (s.size() + 4 < bytes) s += ",{}";
  return s + "]";
}

// The reader before issue 21: json::parse with a depth-checking callback.
bool callback_parse(const std::string& text) {
  bool too_deep = false;
  auto guard = [&](int d, json::parse_event_t event, json&) {
    if (event == json::parse_event_t::object_start || event == json::parse_event_t::array_start)
      too_deep = too_deep || d >= api::limits::kMaxJsonDepth;
    return !too_deep;
  };
  const json j = json::parse(text, guard, /*allow_exceptions=*/false);
  return !too_deep && !j.is_discarded();
}

void read_json(benchmark::State& state, const std::string& text, std::size_t members) {
  for (auto _ : state) {
    auto j = api::parse_json_depth_limited(text);
    if (!j) state.SkipWithError(j.error().message.c_str());
    benchmark::DoNotOptimize(j);
  }
  per_member(state, members, text.size());
}

void BM_ReadJsonObjectOfObjects(benchmark::State& state) {
  read_json(state, object_of_objects(arg(state)), arg(state));
}
void BM_ReadJsonArrayOfObjects(benchmark::State& state) {
  read_json(state, array_of_objects(arg(state)), arg(state));
}
void BM_ReadJsonArrayOfNumbers(benchmark::State& state) {
  read_json(state, array_of_numbers(arg(state)), arg(state));
}
BENCHMARK(BM_ReadJsonObjectOfObjects)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadJsonArrayOfObjects)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadJsonArrayOfNumbers)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);

// The limits' extremes, through parse_json_body itself.
void BM_ReadJsonBodyLimits(benchmark::State& state) {
  const std::string text = state.range(0) == 0 ? widest_array(api::limits::kMaxBodyBytes)
                                               : deepest_nests(api::limits::kMaxBodyBytes);
  for (auto _ : state) {
    auto j = api::parse_json_body(text);
    if (!j) state.SkipWithError(j.error().message.c_str());
    benchmark::DoNotOptimize(j);
  }
  state.SetLabel(state.range(0) == 0 ? "8 MiB of [{},{},...]" : "8 MiB of 64-deep nests");
  per_member(state,
             state.range(0) == 0 ? text.size() / 3 : text.size() / (2 * api::limits::kMaxJsonDepth - 1),
             text.size());
}
BENCHMARK(BM_ReadJsonBodyLimits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void callback_json(benchmark::State& state, const std::string& text, std::size_t members) {
  for (auto _ : state) {
    if (!callback_parse(text)) state.SkipWithError("not parsed");
  }
  per_member(state, members, text.size());
}
void BM_ReadJsonCallbackObjectOfObjects(benchmark::State& state) {
  callback_json(state, object_of_objects(arg(state)), arg(state));
}
void BM_ReadJsonCallbackArrayOfObjects(benchmark::State& state) {
  callback_json(state, array_of_objects(arg(state)), arg(state));
}
BENCHMARK(BM_ReadJsonCallbackObjectOfObjects)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(30000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadJsonCallbackArrayOfObjects)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(30000)
    ->Unit(benchmark::kMillisecond);

// ---- Grammars: what `mpseq validate --grammar FILE` answers (read, validate, canonical forms).

std::string probability(std::size_t n) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", 1.0 / static_cast<double>(n));
  return buffer;
}

// START -> t0 | ... | t{n-1}, each terminal with attributes; `used` false: only t0 in a rule, so
// every other terminal is a problem (the issue's shape).
std::string grammar_json_terminals(std::size_t n, bool used) {
  const std::size_t rules = used ? n : 1;
  const std::string p = probability(rules);
  std::string s = "{\"rules\":[";
  for (std::size_t i = 0; i < rules; ++i)
    s += (i ? "," : "") + std::string("{\"lhs\":\"START\",\"rhs\":[\"t") + std::to_string(i) +
         "\"],\"p\":" + p + "}";
  s += "],\"terminals\":{";
  for (std::size_t i = 0; i < n; ++i)
    s += (i ? ",\"t" : "\"t") + std::to_string(i) + "\":{\"primitive\":\"p" + std::to_string(i) + "\"}";
  return s + "}}";
}

// START -> t0 (p) | t1 (p) ..., one alternative a line.
std::string grammar_text(std::size_t n) {
  const std::string p = probability(n);
  std::string s = "START -> t0 (" + p + ")\n";
  for (std::size_t i = 1; i < n; ++i) s += "  | t" + std::to_string(i) + " (" + p + ")\n";
  return s;
}

// The same rules, as many to a line as 64 KiB allows: a column is counted for every symbol.
std::string grammar_text_long_lines(std::size_t n) {
  const std::string p = probability(n);
  std::string s, line = "START -> t0 (" + p + ")";
  for (std::size_t i = 1; i < n; ++i) {
    const std::string alternative = " | t" + std::to_string(i) + " (" + p + ")";
    if (line.size() + alternative.size() > (64u << 10)) {
      s += line + "\n";
      line = "  ";
    }
    line += alternative;
  }
  return s + line + "\n";
}

std::string grammar_nltk(std::size_t n) {
  const std::string p = probability(n);
  std::string s = "START -> 't0' [" + p + "]\n";
  for (std::size_t i = 1; i < n; ++i) s += "START -> 't" + std::to_string(i) + "' [" + p + "]\n";
  return s;
}

// A0 -> A1, A1 -> A2, ..., the last -> a: each nonterminal productive only once the next one is.
std::string grammar_chain(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i + 1 < n; ++i)
    s += "A" + std::to_string(i) + " -> A" + std::to_string(i + 1) + " (1)\n";
  return s + "A" + std::to_string(n - 1) + " -> a (1)\n";
}

// START -> B0 | ... | B{n-1}, each Bi -> Bi: one unproductive nonterminal with n culprits.
std::string grammar_unproductive_fan(std::size_t n) {
  const std::string p = probability(n);
  std::string s = "START -> B0 (" + p + ")\n";
  for (std::size_t i = 1; i < n; ++i) s += "  | B" + std::to_string(i) + " (" + p + ")\n";
  for (std::size_t i = 0; i < n; ++i) s += "B" + std::to_string(i) + " -> B" + std::to_string(i) + " (1)\n";
  return s;
}

void validate(benchmark::State& state, const std::string& document, std::size_t members, int status) {
  for (auto _ : state) {
    const auto r = api::handle_validate(document, nullptr);
    if (r.status != status) state.SkipWithError(("status " + std::to_string(r.status)).c_str());
    benchmark::DoNotOptimize(r.body.data());
  }
  per_member(state, members, document.size());
}

void BM_ReadGrammarJsonTerminals(benchmark::State& state) {
  validate(state, grammar_json_terminals(arg(state), true), arg(state), 200);
}
void BM_ReadGrammarJsonUnusedTerminals(benchmark::State& state) {
  validate(state, grammar_json_terminals(arg(state), false), arg(state), 422);
}
void BM_ReadGrammarText(benchmark::State& state) {
  validate(state, grammar_text(arg(state)), arg(state), 200);
}
void BM_ReadGrammarTextLongLines(benchmark::State& state) {
  validate(state, grammar_text_long_lines(arg(state)), arg(state), 200);
}
void BM_ReadGrammarNltk(benchmark::State& state) {
  validate(state, grammar_nltk(arg(state)), arg(state), 200);
}
void BM_ReadGrammarChain(benchmark::State& state) {
  validate(state, grammar_chain(arg(state)), arg(state), 200);
}
void BM_ReadGrammarUnproductiveFan(benchmark::State& state) {
  validate(state, grammar_unproductive_fan(arg(state)), arg(state), 422);
}
// Symbols are at most 65 536, rules at most 100 000 (engine/grammar/limits.hpp).
BENCHMARK(BM_ReadGrammarJsonTerminals)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGrammarJsonUnusedTerminals)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGrammarText)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGrammarTextLongLines)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGrammarNltk)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGrammarChain)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGrammarUnproductiveFan)->Arg(1000)->Arg(8000)->Arg(32000)->Unit(benchmark::kMillisecond);

// ---- Uploads: POST /v1/grammars and /v1/libraries without the store (parse, schema, build,
// canonical JSON, SHA-256).

void upload(benchmark::State& state, api::ResourceKind kind, std::string body, std::size_t members) {
  api::Request request;
  request.body = std::move(body);
  for (auto _ : state) {
    auto r = api::prepare_resource(kind, request);
    if (!r) state.SkipWithError(r.error().message.c_str());
    benchmark::DoNotOptimize(r);
  }
  per_member(state, members, request.body.size());
}

void BM_ReadGrammarUpload(benchmark::State& state) {
  upload(state, api::ResourceKind::grammar, grammar_json_terminals(arg(state), true), arg(state));
}
BENCHMARK(BM_ReadGrammarUpload)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);

// The schema alone (valijson), on the grammar's rules and terminals.
void BM_ReadGrammarSchema(benchmark::State& state) {
  const json document = json::parse(grammar_json_terminals(arg(state), true));
  for (auto _ : state) {
    auto ok = api::validate_against_schema("grammar.json", document);
    if (!ok) state.SkipWithError(ok.error().message.c_str());
  }
  per_member(state, arg(state), 0);
}
BENCHMARK(BM_ReadGrammarSchema)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond);

// n small ProMPs (2 dims, 2 basis functions: a 4 x 4 covariance).
std::string library_json(std::size_t n) {
  std::string s = R"({"name":"many","dims":["x","y"],"primitives":{)";
  for (std::size_t i = 0; i < n; ++i)
    s += (i ? ",\"m" : "\"m") + std::to_string(i) +
         R"(":{"type":"promp","basis":{"n":2},"mean":[0,0,0,0],)"
         R"("cov":[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],"noise":0.001})";
  return s + "}}";
}

// One ProMP with the largest covariance (limits::kMaxWeights, 2000: 2000 x 2000 numbers, about 8 MB).
std::string library_largest_covariance(std::size_t weights) {
  std::string s = R"({"name":"big","dims":["x","y","z","a","b","c","d","e","f","g"],"primitives":{"m":)";
  s += R"({"type":"promp","basis":{"n":)" + std::to_string(weights / 10) + "},\"mean\":[";
  for (std::size_t i = 0; i < weights; ++i) s += i ? ",0" : "0";
  s += "],\"cov\":[";
  for (std::size_t r = 0; r < weights; ++r) {
    s += r ? ",[" : "[";
    for (std::size_t c = 0; c < weights; ++c) s += c == 0 ? (r == c ? "1" : "0") : (r == c ? ",1" : ",0");
    s += "]";
  }
  return s + "]}}}";
}

void BM_ReadLibraryUpload(benchmark::State& state) {
  upload(state, api::ResourceKind::library, library_json(arg(state)), arg(state));
}
BENCHMARK(BM_ReadLibraryUpload)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// Time against the covariance's side: its entries are the members.
void BM_ReadLibraryCovariance(benchmark::State& state) {
  upload(state, api::ResourceKind::library, library_largest_covariance(arg(state)), arg(state) * arg(state));
}
BENCHMARK(BM_ReadLibraryCovariance)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

// `mpseq induce`'s demonstrations file in its JSON form: n sequences of 5 terminals.
void BM_ReadDemonstrationsJson(benchmark::State& state) {
  std::string s = "{\"sequences\":[";
  for (std::size_t i = 0; i < arg(state); ++i)
    s += std::string(i ? "," : "") + "[\"pick" + std::to_string(i % 50) +
         "\",\"close\",\"place\",\"open\",\"home\"]";
  s += "]}";
  for (auto _ : state) {
    auto corpus = api::read_sequences_document(s);
    if (!corpus) state.SkipWithError(corpus.error().message.c_str());
    benchmark::DoNotOptimize(corpus);
  }
  per_member(state, arg(state), s.size());
}
BENCHMARK(BM_ReadDemonstrationsJson)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
