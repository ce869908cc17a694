#pragma once
// What a name may be. Symbols must be writable in the text notation without quoting, so they use
// letters, digits and `_ . -` (a `-` directly followed by `>` ends a symbol: `A->B` is a rule).
// Primitive names and keywords follow the same rule; a grammar's name too, since it appears in URLs.
#include <string_view>

namespace mpseq::grammar {

inline bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '-';
}

// Non-empty, at most limits::kMaxNameBytes, only name characters, and no "->" inside.
bool is_valid_name(std::string_view name);

// Why `name` is not valid, in words ("contains ' '", "is empty"…); empty when it is valid.
std::string_view name_defect(std::string_view name);

}  // namespace mpseq::grammar
