// A library's content id: the SHA-256 of its canonical text, which canonical_library_text writes
// directly. The text must be byte for byte what dump() writes of library_to_json's tree, the form
// every stored id was made from: the example library keeps its id, and random libraries (random and
// edge-case doubles, names that need escaping, DMPs, covariances given symmetric or an ulp off)
// come out the same as dump() writes them.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "api/resource_handlers.hpp"
#include "tests/support/api/example_catalog.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

std::string dumped(const primitives::Library& library) {
  return library_to_json(library).dump(-1, ' ', false, json::error_handler_t::replace);
}

// The ids the store gave the example libraries: a change of the canonical form would change them,
// and every id stored or handed out before it.
TEST(LibraryContentId, TheExampleLibrariesKeepTheirIds) {
  const struct {
    const char* file;
    const char* id;
  } examples[] = {
      {"library.json", "93da5d2d6763e4da486b82823dcc8537701b778cb1399c0672da272589b33fbd"},
  };
  for (const auto& example : examples) {
    auto library = library_from_json(json::parse(testing::tictactoe_example_file(example.file)));
    ASSERT_TRUE(library.has_value()) << library.error().message;
    EXPECT_EQ((*library)->content_id, example.id) << example.file;
    EXPECT_EQ(canonical_library_text(**library), dumped(**library)) << example.file;
    EXPECT_EQ(sha256_hex(dumped(**library)), example.id) << example.file;
  }
}

// Doubles where number formatting changes its form or is hard: zeros, the subnormal and normal
// extremes, integers around 10^15..10^17 and 2^53 (where dump() switches to the exponent form),
// powers of ten around 10^-4, and values whose shortest text is long.
std::vector<double> edge_cases() {
  std::vector<double> out = {0.0,
                             -0.0,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::min(),
                             std::nextafter(std::numeric_limits<double>::min(), 0.0),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::epsilon(),
                             0x1p53,
                             0x1p53 + 2,
                             0x1p63,
                             0x1p64,
                             0.1,
                             0.2,
                             0.30000000000000004,
                             1.0 / 3.0,
                             2.0 / 3.0,
                             5e-324,
                             1.7976931348623157e308,
                             9007199254740993.0,
                             123456789012345680.0,
                             4.35,
                             0.000123,
                             1.5e-5};
  for (int e = -30; e <= 30; ++e) {
    const double p = std::pow(10.0, e);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), 1.5 * p, 9.999999999999999 * p,
                     123.456 * p, -p})
      out.push_back(v);
  }
  for (double v = 999999999999990.0; v <= 1000000000000010.0; v += 1.0) out.push_back(v);
  for (double v = 1e16 - 10; v <= 1e16 + 10; v += 2.0) out.push_back(v);
  return out;
}

// A finite double drawn uniformly over bit patterns (every exponent as likely), or a decimal-ish
// value like those learning writes.
double random_double(std::mt19937_64& rng) {
  for (;;) {
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v))
      return (rng() & 1) ? v : std::ldexp(std::uniform_real_distribution<>(-1, 1)(rng), -10);
  }
}

json vector_of(std::vector<double> values) {
  json a = json::array();
  for (double v : values) a.push_back(v);
  return a;
}

// A positive definite n x n covariance: a random symmetric matrix with a dominant diagonal. Some
// entries below the diagonal differ from their mirror by an ulp (within the symmetry tolerance):
// the model keeps the symmetric part, which the text must show as dump() does.
json covariance(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<> off(-1.0, 1.0);
  std::vector<std::vector<double>> m(n, std::vector<double>(n, 0.0));
  for (int i = 0; i < n; ++i) {
    m[i][i] = n + std::uniform_real_distribution<>(1.0, 1e3)(rng);
    for (int j = i + 1; j < n; ++j) {
      m[i][j] = (rng() % 5 == 0) ? 0.0 : off(rng) * std::ldexp(1.0, -static_cast<int>(rng() % 40));
      m[j][i] = (rng() % 7 == 0) ? std::nextafter(m[i][j], 2.0) : m[i][j];
    }
  }
  json rows = json::array();
  for (const auto& row : m) rows.push_back(vector_of(row));
  return rows;
}

json region(int dims, std::mt19937_64& rng) {
  std::vector<double> mean;
  for (int i = 0; i < dims; ++i) mean.push_back(random_double(rng));
  return {{"mean", vector_of(mean)}, {"cov", covariance(dims, rng)}};
}

TEST(LibraryContentId, TheCanonicalTextIsDumpsTextForRandomLibraries) {
  std::mt19937_64 rng(20261222);
  const std::vector<double> edges = edge_cases();
  const std::vector<std::string> names = {"x", "y\"quoted\"", "back\\slash",      "tab\t", "\x01control",
                                          "é", "日本",        "\xff\xfe invalid", "z"};
  std::size_t numbers = 0;
  for (int round = 0; round < 6; ++round) {
    std::size_t edge = 0;
    const int dims = 3 + round % 2;
    json dim_names = json::array();
    for (int i = 0; i < dims; ++i)
      dim_names.push_back(names[static_cast<std::size_t>(round + i) % names.size()]);
    json primitives = json::object();
    for (int p = 0; p < 8; ++p) {
      // The first primitive of an even round has room for every edge case.
      const int n = p == 0 && round % 2 == 0 ? static_cast<int>((edges.size() + dims - 1) / dims)
                                             : 5 + static_cast<int>(rng() % 20);
      const int weights = n * dims;
      // The even rounds write every edge case first, then random doubles.
      const auto next_number = [&] {
        return round % 2 == 0 && edge < edges.size() ? edges[edge++] : random_double(rng);
      };
      std::vector<double> mean;
      for (int i = 0; i < weights; ++i) mean.push_back(next_number());
      std::vector<double> noise;
      for (int i = 0; i < dims; ++i) noise.push_back(std::fabs(random_double(rng)));
      json noise_json = (p % 3 == 0) ? json(noise[0]) : vector_of(noise);
      const std::string name = names[static_cast<std::size_t>(p) % names.size()] + std::to_string(p);
      if (p % 4 == 3) {
        std::vector<double> w;
        for (int i = 0; i < weights; ++i) w.push_back(next_number());
        primitives[name] = {
            {"type", "dmp"},
            {"basis", {{"n", n}, {"overlap", 0.25 + 0.5 * (rng() % 100) / 100.0}}},
            {"gains", {{"stiffness", 25.0 + p}, {"damping", 10.0 / 3.0}, {"alpha_phase", 1e-3 * p + 1}}},
            {"weights", vector_of(w)},
            {"start", region(dims, rng)},
            {"goal", region(dims, rng)},
            {"noise", noise_json}};
        numbers += static_cast<std::size_t>(weights + 2 * dims * (dims + 1));
      } else {
        primitives[name] = {{"type", "promp"},
                            {"basis", {{"n", n}, {"overlap", 0.5}}},
                            {"mean", vector_of(mean)},
                            {"cov", covariance(weights, rng)},
                            {"noise", noise_json}};
        numbers += static_cast<std::size_t>(weights * (weights + 1));
      }
    }
    const json document = {{"name", names[static_cast<std::size_t>(round) % names.size()]},
                           {"dims", dim_names},
                           {"primitives", primitives}};
    auto library = library_model_from_json(document);
    ASSERT_TRUE(library.has_value()) << library.error().message;
    const std::string expected = dumped(*library);
    const std::string written = canonical_library_text(*library);
    ASSERT_EQ(written.size(), expected.size()) << "round " << round;
    EXPECT_TRUE(written == expected)
        << "round " << round << ": first difference at byte "
        << std::mismatch(written.begin(), written.end(), expected.begin()).first - written.begin();
    EXPECT_EQ(library_content_id(*library), sha256_hex(expected));
    if (round % 2 == 0) {
      EXPECT_EQ(edge, edges.size()) << "round " << round << " wrote every edge case";
    }
  }
  EXPECT_GT(numbers, 10'000u);  // the rounds wrote many numbers, edge cases among them
}

// An empty name, a dimension-wide noise of zero and a 1 x 1 covariance: the smallest shapes.
TEST(LibraryContentId, TheSmallestLibraryIsDumpsTextToo) {
  const json document = {{"name", ""},
                         {"dims", {"x"}},
                         {"primitives",
                          {{"p",
                            {{"type", "promp"},
                             {"basis", {{"n", 1}, {"overlap", 0.5}}},
                             {"mean", {1}},
                             {"cov", {{2}}},
                             {"noise", 0}}}}}};
  auto library = library_model_from_json(document);
  ASSERT_TRUE(library.has_value()) << library.error().message;
  EXPECT_EQ(canonical_library_text(*library), dumped(*library));
  EXPECT_EQ(canonical_library_text(*library),
            R"({"dims":["x"],"name":"","primitives":{"p":{"basis":{"n":1,"overlap":0.5},"cov":[[2.0]],)"
            R"("mean":[1.0],"noise":0.0,"type":"promp"}}})");
}

}  // namespace
}  // namespace mpseq::api
