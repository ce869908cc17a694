#pragma once
// What a primitive is, spelled in words that two primitives share only when they are the same
// primitive: the content id of the library it comes from (equal ids, equal content), its name
// there, then each conditioning applied to it, in order (the point's dimensions, the bits of its
// values and noise, the bits of the phase; conditioning is a pure function of these). The
// adaptation cache keys by it, so an answer serves every copy of a library, wherever it lives.
// A key of a library without a content id is unknown: nothing is cached for it.
#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/primitives/point.hpp"

namespace mpseq::primitives {

class PrimitiveKey {
 public:
  PrimitiveKey() = default;  // unknown
  // Unknown when `content_id` is empty.
  PrimitiveKey(std::string_view content_id, std::string_view primitive);

  bool known() const { return !words_.empty(); }
  // This key becomes the key of its primitive conditioned on p at `phase` (an unknown key stays so).
  void condition(const Point& p, double phase);
  const std::vector<std::uint64_t>& words() const { return words_; }

 private:
  std::vector<std::uint64_t> words_;
};

// The words of a point: its dimension count, dimensions, value count, the bits of its values, and its noise
// (whether there is one, and its bits). A number's bits, not its value, so -0.0 and 0.0 differ
// (a miss, never a wrong answer).
void append_point(std::vector<std::uint64_t>& words, const Point& p);

}  // namespace mpseq::primitives
