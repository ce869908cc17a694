#pragma once
// A named set of primitives over one state space. Immutable once built; shared between threads.
// A library as loaded is prepared (preparation.hpp): its primitives carry their derived data, and
// it carries the content id that says what it is.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/primitives/primitive.hpp"
#include "engine/primitives/primitive_key.hpp"

namespace mpseq::primitives {

struct Library {
  std::string name;
  std::vector<std::string> dims;
  std::map<std::string, PrimitivePtr, std::less<>> primitives;
  // What the library is, as an opaque text that two libraries share only when their content is the
  // same (the api gives the SHA-256 of its canonical form, the id the store keeps it under); the
  // adaptation cache keys by it. Empty: no identity, and nothing is cached for it.
  std::string content_id;

  std::optional<int> dim_index(std::string_view dim) const {
    for (std::size_t i = 0; i < dims.size(); ++i)
      if (dims[i] == dim) return static_cast<int>(i);
    return std::nullopt;
  }
  PrimitivePtr find(std::string_view primitive) const {
    auto it = primitives.find(primitive);
    return it == primitives.end() ? nullptr : it->second;
  }
  // What the primitive of that name is, for the adaptation cache (unknown without a content id).
  PrimitiveKey key(std::string_view primitive) const { return PrimitiveKey(content_id, primitive); }
};

}  // namespace mpseq::primitives
