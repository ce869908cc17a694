#include "engine/grammar/names.hpp"

#include "engine/grammar/limits.hpp"

namespace mpseq::grammar {

std::string_view name_defect(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > limits::kMaxNameBytes) return "is longer than 128 bytes";
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (!is_name_char(name[i])) return "contains a character other than letters, digits, '_', '.' and '-'";
    if (name[i] == '-' && i + 1 < name.size() && name[i + 1] == '>') return "contains '->'";
  }
  return {};
}

bool is_valid_name(std::string_view name) {
  return name_defect(name).empty();
}

}  // namespace mpseq::grammar
