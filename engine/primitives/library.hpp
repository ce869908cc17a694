#pragma once
// A named set of primitives over one state space. Immutable once built; shared between threads.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/primitives/primitive.hpp"

namespace mpseq::primitives {

struct Library {
  std::string name;
  std::vector<std::string> dims;
  std::map<std::string, PrimitivePtr, std::less<>> primitives;

  std::optional<int> dim_index(std::string_view dim) const {
    for (std::size_t i = 0; i < dims.size(); ++i)
      if (dims[i] == dim) return static_cast<int>(i);
    return std::nullopt;
  }
  PrimitivePtr find(std::string_view primitive) const {
    auto it = primitives.find(primitive);
    return it == primitives.end() ? nullptr : it->second;
  }
};

}  // namespace mpseq::primitives
