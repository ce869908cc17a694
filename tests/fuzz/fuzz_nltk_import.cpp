// NLTK's PCFG notation (engine/grammar/nltk_import.hpp) on arbitrary bytes: no crash, located errors,
// and an imported grammar survives the round trip through mpseq's own canonical text.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/grammar/grammar.hpp"
#include "engine/grammar/nltk_import.hpp"
#include "engine/grammar/notation.hpp"
#include "fuzz_support.hpp"

using namespace mpseq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)grammar::looks_like_nltk(text);
  auto spec = grammar::import_nltk(text);
  if (!spec) {
    MPSEQ_FUZZ_CHECK(!spec.error().message.empty(), "an error without a message");
    return 0;
  }
  const std::string canonical = grammar::print_notation(*spec);
  auto again = grammar::parse_notation(canonical);
  MPSEQ_FUZZ_CHECK(again.has_value(), "an imported NLTK grammar does not print as parseable notation");
  MPSEQ_FUZZ_CHECK(fuzz::same_grammar(*again, *spec), "NLTK -> mpseq text -> grammar changed the grammar");
  (void)grammar::Grammar::build(*spec);
  return 0;
}
