#pragma once
// Grammar and library checked against each other before any evaluation: every terminal must run a
// primitive the library has. (Keywords without targets are a property of a request, checked there.)
#include <vector>

#include "engine/core/error.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::evaluation {

// Every problem, each located at the terminal's JSON pointer ("/terminals/pick_far") or, for
// terminals with no explicit entry, at the first rule that uses it ("/rules/3").
std::vector<Problem> check_compatibility(const grammar::Grammar& grammar, const primitives::Library& library);

}  // namespace mpseq::evaluation
