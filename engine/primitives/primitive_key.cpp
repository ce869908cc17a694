#include "engine/primitives/primitive_key.hpp"

#include <bit>
#include <cstring>
#include <optional>

namespace mpseq::primitives {

namespace {

// The point's fields, each spelled out below: a new field must join the words, or two different
// points would share a key.
static_assert(sizeof(Point) ==
                  sizeof(std::vector<int>) + sizeof(Eigen::VectorXd) + sizeof(std::optional<double>),
              "Point changed: update append_point");

// Its length, then its bytes eight to a word: no two texts share words.
void append_text(std::vector<std::uint64_t>& words, std::string_view text) {
  words.push_back(text.size());
  for (std::size_t i = 0; i < text.size(); i += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, text.data() + i, std::min<std::size_t>(8, text.size() - i));
    words.push_back(w);
  }
}

}  // namespace

void append_point(std::vector<std::uint64_t>& words, const Point& p) {
  words.push_back(p.dims.size());
  for (int d : p.dims) words.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(d)));
  words.push_back(static_cast<std::uint64_t>(p.values.size()));
  for (Eigen::Index i = 0; i < p.values.size(); ++i)
    words.push_back(std::bit_cast<std::uint64_t>(p.values[i]));
  words.push_back(p.noise.has_value());
  words.push_back(p.noise ? std::bit_cast<std::uint64_t>(*p.noise) : 0);
}

PrimitiveKey::PrimitiveKey(std::string_view content_id, std::string_view primitive) {
  if (content_id.empty()) return;
  words_.reserve(4 + (content_id.size() + primitive.size()) / 8 + 16);
  append_text(words_, content_id);
  append_text(words_, primitive);
}

void PrimitiveKey::condition(const Point& p, double phase) {
  if (!known()) return;
  append_point(words_, p);
  words_.push_back(std::bit_cast<std::uint64_t>(phase));
}

}  // namespace mpseq::primitives
