#pragma once
// The documented size limits of a grammar, enforced by every reader (text, NLTK, JSON) so that no
// input can exhaust memory or time before validation even starts. Each is far above what a robot
// task needs (the paper's grammars have a handful of rules).
#include <cstddef>

namespace mpseq::grammar::limits {

inline constexpr std::size_t kMaxDocumentBytes = 8u << 20;  // 8 MiB, the same as an HTTP body
inline constexpr std::size_t kMaxLineBytes = 64u << 10;     // 64 KiB per line of text notation
inline constexpr std::size_t kMaxNameBytes = 128;           // a symbol, primitive, keyword or grammar name
inline constexpr std::size_t kMaxSymbols = 65536;           // distinct symbols
inline constexpr std::size_t kMaxRules = 100000;            // rules (alternatives) in all
inline constexpr std::size_t kMaxRhsLength = 1024;          // symbols on one right-hand side
inline constexpr std::size_t kMaxStartSymbols = 1024;
inline constexpr std::size_t kMaxKeywords = 64;   // keywords of one terminal
inline constexpr std::size_t kMaxProblems = 200;  // reported before giving up on a document
inline constexpr std::size_t kMaxReferenceBytes = 2 * kMaxNameBytes;  // an assignment's target, "A2.depth"
inline constexpr std::size_t kMaxDeclarations = 65536;                // attribute declarations of a grammar
inline constexpr std::size_t kMaxStatements = 256;  // assignments, and conditions, of one rule
// An expression of an attribute program is a tree of at most kMaxExpressionNodes nodes evaluated
// once, so its time is bounded by its size.
inline constexpr std::size_t kMaxExpressionBytes = 1024;
inline constexpr std::size_t kMaxExpressionNodes = 256;
inline constexpr std::size_t kMaxExpressionNesting = 32;   // parentheses and operators within each other
inline constexpr std::size_t kMaxSequenceLength = 10'000;  // terminals parsed at once: Viterbi trees stay
                                                           // shallow enough to print

}  // namespace mpseq::grammar::limits
