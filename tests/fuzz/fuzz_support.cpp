#include "fuzz_support.hpp"

#include <cmath>

#include "api/json_body.hpp"
#include "api/library_json.hpp"

namespace mpseq::fuzz {

namespace {

// Three ProMPs over (x, y, gripper) with n = 3: 9 weights each, dimension-major; diagonal weight
// covariances keep them obviously positive definite.
constexpr std::string_view kLibrary = R"json({
  "name": "fuzz-small",
  "dims": ["x", "y", "gripper"],
  "primitives": {
    "a": {"type": "promp", "basis": {"n": 3, "overlap": 0.7},
          "mean": [0.0, 0.1, 0.2,  0.0, 0.0, 0.0,  1.0, 1.0, 0.0],
          "cov": [[0.01,0,0,0,0,0,0,0,0],[0,0.01,0,0,0,0,0,0,0],[0,0,0.01,0,0,0,0,0,0],
                  [0,0,0,0.01,0,0,0,0,0],[0,0,0,0,0.01,0,0,0,0],[0,0,0,0,0,0.01,0,0,0],
                  [0,0,0,0,0,0,0.01,0,0],[0,0,0,0,0,0,0,0.01,0],[0,0,0,0,0,0,0,0,0.01]],
          "noise": 1e-6},
    "b": {"type": "promp", "basis": {"n": 3, "overlap": 0.7},
          "mean": [0.2, 0.6, 1.0,  0.0, 0.1, 0.2,  0.0, 0.0, 1.0],
          "cov": [[0.02,0,0,0,0,0,0,0,0],[0,0.02,0,0,0,0,0,0,0],[0,0,0.02,0,0,0,0,0,0],
                  [0,0,0,0.02,0,0,0,0,0],[0,0,0,0,0.02,0,0,0,0],[0,0,0,0,0,0.02,0,0,0],
                  [0,0,0,0,0,0,0.02,0,0],[0,0,0,0,0,0,0,0.02,0],[0,0,0,0,0,0,0,0,0.02]],
          "noise": [1e-6, 1e-6, 1e-4]},
    "c": {"type": "promp", "basis": {"n": 3, "overlap": 0.5},
          "mean": [0.5, 0.5, 0.5,  0.5, 0.5, 0.5,  0.5, 0.5, 0.5],
          "cov": [[1,0.5,0,0,0,0,0,0,0],[0.5,1,0,0,0,0,0,0,0],[0,0,1,0,0,0,0,0,0],
                  [0,0,0,1,0,0,0,0,0],[0,0,0,0,1,0,0,0,0],[0,0,0,0,0,1,0,0,0],
                  [0,0,0,0,0,0,1,0,0],[0,0,0,0,0,0,0,1,0],[0,0,0,0,0,0,0,0,1]],
          "noise": 1e-6}
  }
})json";

constexpr std::string_view kGrammar = R"(@name fuzz-small
@start START
START -> MOVE (1.00)
MOVE -> a TO (0.40) | b TO (0.30) | c (0.30)
TO -> a (0.50) | b c (0.25) | MOVE (0.25)
@terminal a keywords=stone
@terminal b keywords=field
)";

}  // namespace

bool same_grammar(const grammar::GrammarSpec& a, const grammar::GrammarSpec& b) {
  if (a.name != b.name || a.start != b.start || a.terminals != b.terminals || a.rules.size() != b.rules.size())
    return false;
  for (std::size_t i = 0; i < a.rules.size(); ++i) {
    const auto& x = a.rules[i];
    const auto& y = b.rules[i];
    const bool same_p = x.p == y.p || (std::isnan(x.p) && std::isnan(y.p));
    if (x.lhs != y.lhs || x.rhs != y.rhs || !same_p) return false;
  }
  return true;
}

std::string_view small_library_json() { return kLibrary; }
std::string_view small_grammar_text() { return kGrammar; }

const std::shared_ptr<const primitives::Library>& small_library() {
  static const std::shared_ptr<const primitives::Library> library = [] {
    auto json = api::parse_json_body(kLibrary);
    MPSEQ_FUZZ_CHECK(json.has_value(), "the fixture library is not JSON");
    auto decoded = api::library_from_json(*json);
    if (!decoded) {
      for (const auto& p : decoded.error().problems) std::fprintf(stderr, "  %s: %s\n", p.where.c_str(), p.message.c_str());
      property_failed("the fixture library is refused", __FILE__, __LINE__);
    }
    return *decoded;
  }();
  return library;
}

}  // namespace mpseq::fuzz
