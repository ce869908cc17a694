// Every reader runs in time linear in its input (issue 21): reading 8 times the members takes less
// than 24 times as long. A ratio, not a wall time, so the test holds on a slow or busy machine and
// under the sanitizers; a quadratic reader takes 64 times as long. A linear one measures 8 to 12
// times: the std::maps of objects and of the grammar's terminals outgrow the caches on the way.
// Under other tests' load it reaches 20: the process's memory can turn slower between the two
// sizes (one grammar took 7 and 140 ms, where a process measures 7 and 83 ms or 12 and 140 ms).
// Each size is timed several times in this thread's processor time and the fastest kept, which
// drops most of the noise of other work on the machine.
#include <gtest/gtest.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "api/grammar_handlers.hpp"
#include "api/json_body.hpp"
#include "engine/grammar/nltk_import.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::api {
namespace {

constexpr double kMaxRatio = 24;  // for 8 times the members
constexpr int kRepetitions = 5;

// The processor time this thread spends in `run` until it returns its result (other processes
// on the machine do not count); the result is destroyed after the clock stops (a large object's
// destruction is bound by cache misses, not by the reader).
template <class Run>
double seconds(const Run& run) {
  const auto now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const double start = now();
  const auto result = run();
  return now() - start;
}

// The fastest of kRepetitions runs of `big` over the fastest of `small`, the small ones first (run
// in turns, the small size reuses the big one's warm memory and measures too fast). A run of `big`
// far beyond the bound ends the measuring there: a quadratic reader would take minutes more.
template <class Small, class Big>
double time_ratio(const Small& small, const Big& big) {
  double fastest_small = 1e300, fastest_big = 1e300;
  for (int i = 0; i < kRepetitions; ++i) fastest_small = std::min(fastest_small, seconds(small));
  for (int i = 0; i < kRepetitions; ++i) {
    fastest_big = std::min(fastest_big, seconds(big));
    if (fastest_big > 4 * kMaxRatio * fastest_small) break;
  }
  std::printf("    %.2f ms, then %.2f ms: %.1f times\n", fastest_small * 1e3, fastest_big * 1e3,
              fastest_big / fastest_small);
  return fastest_big / fastest_small;
}

std::string probability(std::size_t n) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", 1.0 / static_cast<double>(n));
  return buffer;
}

// ---- The JSON reader.

// {"k0":{},"k1":{},...}: the shape of "terminals".
std::string object_of_objects(std::size_t n) {
  std::string s = "{";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":{}";
  return s + "}";
}

std::string array_of_objects(std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += i ? ",{\"a\":1}" : "{\"a\":1}";
  return s + "]";
}

Expected<nlohmann::json> read_json(const std::string& text) {
  auto j = parse_json_body(text);
  EXPECT_TRUE(j) << j.error().message;
  return j;
}

TEST(LinearTimeReaders, JsonObjectOfObjects) {
  const std::string small = object_of_objects(20000), big = object_of_objects(160000);
  EXPECT_LT(time_ratio([&] { return read_json(small); }, [&] { return read_json(big); }), kMaxRatio);
}

TEST(LinearTimeReaders, JsonArrayOfObjects) {
  const std::string small = array_of_objects(20000), big = array_of_objects(160000);
  EXPECT_LT(time_ratio([&] { return read_json(small); }, [&] { return read_json(big); }), kMaxRatio);
}

// ---- `mpseq validate --grammar FILE`: read, validate and answer (api::handle_validate).

// The shape: a "terminals" object of n entries, one of them used by the only rule (so the
// others are problems, one each), or all n used by n rules of START (valid).
std::string grammar_with_terminals(std::size_t n, bool used) {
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

Response validate(const std::string& document, int status) {
  Response r = handle_validate(document, nullptr);
  EXPECT_EQ(r.status, status);
  return r;
}

TEST(LinearTimeReaders, ValidateGrammarJsonWithUnusedTerminals) {
  const std::string small = grammar_with_terminals(4000, false), big = grammar_with_terminals(32000, false);
  EXPECT_LT(time_ratio([&] { return validate(small, 422); }, [&] { return validate(big, 422); }), kMaxRatio);
}

TEST(LinearTimeReaders, ValidateGrammarJsonWithUsedTerminals) {
  const std::string small = grammar_with_terminals(4000, true), big = grammar_with_terminals(32000, true);
  EXPECT_LT(time_ratio([&] { return validate(small, 200); }, [&] { return validate(big, 200); }), kMaxRatio);
}

// With a library: each terminal the library lacks is placed at its declaration, or at the first
// rule using it, found by a search of every rule per terminal.
TEST(LinearTimeReaders, ValidateGrammarWithALibraryLackingItsPrimitives) {
  const auto grammar_text = [](std::size_t n) {
    const std::string p = probability(n);
    std::string s = "START -> t0 (" + p + ")\n";
    for (std::size_t i = 1; i < n; ++i) s += "  | t" + std::to_string(i) + " (" + p + ")\n";
    return s;
  };
  primitives::Library empty;
  empty.name = "empty";
  const std::string small = grammar_text(4000), big = grammar_text(32000);
  const auto check = [&](const std::string& text) {
    Response r = handle_validate(text, &empty);
    EXPECT_EQ(r.status, 422);
    return r;
  };
  EXPECT_LT(time_ratio([&] { return check(small); }, [&] { return check(big); }), kMaxRatio);
}

// ---- The text readers: every symbol's place is a line:column, counted on from the last one.

// One line of n alternatives (8000 fill a 64 KiB line).
std::string notation_line(std::size_t n) {
  std::string s = "S -> a (1)";
  for (std::size_t i = 1; i < n; ++i) s += " | a (1)";
  return s + "\n";
}

std::string nltk_line(std::size_t n) {
  std::string s = "S -> 'a' [1]";
  for (std::size_t i = 1; i < n; ++i) s += " | 'a' [1]";
  return s + "\n";
}

TEST(LinearTimeReaders, NotationAlongOneLine) {
  const std::string small = notation_line(800), big = notation_line(6400);
  const auto read = [](const std::string& text) {
    auto spec = grammar::parse_notation(text);
    EXPECT_TRUE(spec);
    return spec;
  };
  EXPECT_LT(time_ratio([&] { return read(small); }, [&] { return read(big); }), kMaxRatio);
}

TEST(LinearTimeReaders, NltkAlongOneLine) {
  const std::string small = nltk_line(600), big = nltk_line(4800);
  const auto read = [](const std::string& text) {
    auto spec = grammar::import_nltk(text);
    EXPECT_TRUE(spec);
    return spec;
  };
  EXPECT_LT(time_ratio([&] { return read(small); }, [&] { return read(big); }), kMaxRatio);
}

// ---- Validation's fixed points.

// A0 -> A1, ..., A{n-1} -> a: A{i} is productive only once A{i+1} is; a pass over every
// nonterminal per step would be quadratic.
grammar::GrammarSpec chain(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i + 1 < n; ++i)
    s += "A" + std::to_string(i) + " -> A" + std::to_string(i + 1) + " (1)\n";
  auto spec = grammar::parse_notation(s + "A" + std::to_string(n - 1) + " -> a (1)\n");
  EXPECT_TRUE(spec);
  return spec ? std::move(*spec) : grammar::GrammarSpec{};
}

// START -> B0 | ... | B{n-1} with Bi -> Bi: START's n culprits, each looked up among those found.
grammar::GrammarSpec unproductive_fan(std::size_t n) {
  const std::string p = probability(n);
  std::string s = "START -> B0 (" + p + ")\n";
  for (std::size_t i = 1; i < n; ++i) s += "  | B" + std::to_string(i) + " (" + p + ")\n";
  for (std::size_t i = 0; i < n; ++i) s += "B" + std::to_string(i) + " -> B" + std::to_string(i) + " (1)\n";
  auto spec = grammar::parse_notation(s);
  EXPECT_TRUE(spec);
  return spec ? std::move(*spec) : grammar::GrammarSpec{};
}

TEST(LinearTimeReaders, ValidationOfAChain) {
  const auto small = chain(2000), big = chain(16000);
  EXPECT_TRUE(grammar::validate(big).empty());
  EXPECT_LT(time_ratio([&] { return grammar::validate(small); }, [&] { return grammar::validate(big); }),
            kMaxRatio);
}

TEST(LinearTimeReaders, ValidationOfUnproductiveNonterminals) {
  const auto small = unproductive_fan(4000), big = unproductive_fan(32000);
  EXPECT_EQ(grammar::validate(big).size(), 32001u);  // START and every Bi
  EXPECT_LT(time_ratio([&] { return grammar::validate(small); }, [&] { return grammar::validate(big); }),
            kMaxRatio);
}

}  // namespace
}  // namespace mpseq::api
