#pragma once
// Shared by the libFuzzer targets: property checks that abort (so libFuzzer keeps the input as a
// crash) and the small fixed primitive library the evaluation and request targets run against.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string_view>

#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::fuzz {

// A violated property is a crash: print what and where, then abort for libFuzzer to record it.
[[noreturn]] inline void property_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "fuzz property violated at %s:%d: %s\n", file, line, what);
  std::abort();
}

#define MPSEQ_FUZZ_CHECK(condition, what) \
  do {                                    \
    if (!(condition)) ::mpseq::fuzz::property_failed(what, __FILE__, __LINE__); \
  } while (0)

// GrammarSpec equality as the round-trip promise means it: NaN probabilities (which the notation
// reads and validation then refuses) count as equal to each other, which == on doubles never does.
bool same_grammar(const grammar::GrammarSpec& a, const grammar::GrammarSpec& b);

// The library JSON the evaluation targets use: dims x, y, gripper; three basis functions per
// dimension; primitives a (reaches around the origin), b (around x = 1) and c (wide), so that
// fuzzed scenes hit reachable and unreachable targets alike.
std::string_view small_library_json();

// small_library_json() decoded once (aborts if the library itself is refused: that is a bug here
// or in the decoder, not an input).
const std::shared_ptr<const primitives::Library>& small_library();

// The tic-tac-toe-like grammar in the text notation over the small library, for request targets.
std::string_view small_grammar_text();

}  // namespace mpseq::fuzz
