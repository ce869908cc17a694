#pragma once
// A grammar from its text notation, for tests that write their grammars inline.
#include <memory>
#include <string_view>

#include "engine/grammar/grammar.hpp"

namespace mpseq::testing {

// Parses and builds a grammar in the text notation; throws (failing the test) when it is invalid.
std::shared_ptr<const grammar::Grammar> make_grammar(std::string_view text);

}  // namespace mpseq::testing
