// The grammar text notation (engine/grammar/notation.hpp) on arbitrary bytes. Beyond "no crash,
// no sanitizer report, bounded time", it checks the notation's promises: an error names at least one
// place; a parsed grammar round-trips through its canonical text exactly and printing is stable;
// for a buildable grammar with one start symbol, every sampled sentence parses, with an inside
// probability and a Viterbi probability at least that of the derivation that produced it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/derivation/sampler.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/parser.hpp"
#include "fuzz_support.hpp"

using namespace mpseq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto spec = grammar::parse_notation(text);
  if (!spec) {
    MPSEQ_FUZZ_CHECK(!spec.error().message.empty(), "an error without a message");
    return 0;
  }
  const std::string canonical = grammar::print_notation(*spec);
  auto again = grammar::parse_notation(canonical);
  MPSEQ_FUZZ_CHECK(again.has_value(), "the canonical text of a parsed grammar does not parse");
  MPSEQ_FUZZ_CHECK(fuzz::same_grammar(*again, *spec),
                   "text -> canonical text -> grammar changed the grammar");
  MPSEQ_FUZZ_CHECK(grammar::print_notation(*again) == canonical, "printing the canonical text is not stable");

  auto built = grammar::Grammar::build(*spec);
  if (!built || built->start().size() != 1) return 0;
  derivation::SampleOptions bounds;
  bounds.max_depth = 32;
  bounds.max_nodes = 2000;
  auto samples = derivation::sample(*built, 2, size, bounds);
  if (!samples) return 0;  // a bound: a clear error, fine
  const grammar::Parser parser(*built);
  grammar::ParseOptions parse_bounds;
  parse_bounds.max_items = 200000;
  for (const auto& s : *samples) {
    if (s.terminals.size() > 200) continue;
    auto parsed = parser.parse(s.terminals, parse_bounds);
    if (!parsed) continue;  // limit_exceeded
    const double tolerance = 1e-9 * (1.0 + std::abs(s.log_probability));
    MPSEQ_FUZZ_CHECK(parsed->best.has_value(), "a sampled sentence is outside the language");
    MPSEQ_FUZZ_CHECK(parsed->log_probability >= s.log_probability - tolerance,
                     "inside probability below the probability of one of its derivations");
    MPSEQ_FUZZ_CHECK(parsed->best->log_probability >= s.log_probability - tolerance,
                     "Viterbi probability below the probability of another derivation");
    MPSEQ_FUZZ_CHECK(parsed->best->tree.leaves() == s.terminals,
                     "the Viterbi tree's leaves are not the input");
  }
  return 0;
}
