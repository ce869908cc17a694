#include "api/array_text_cache.hpp"

#include <bit>
#include <cstring>

#include "api/json_writer.hpp"

namespace mpseq::api {
namespace {

bool same_bits(const std::vector<double>& stored, const double* values, std::size_t n) {
  return stored.size() == n && (n == 0 || std::memcmp(stored.data(), values, n * sizeof(double)) == 0);
}

std::size_t charge(std::size_t n, std::size_t text) {
  return n * sizeof(double) + text + ArrayTextCache::kEntryOverhead;
}

}  // namespace

// The bits of the array and its length.
std::uint64_t ArrayTextCache::hash_bits(const double* values, std::size_t n) {
  WordHash h(n);
  for (std::size_t i = 0; i < n; ++i) h.add(std::bit_cast<std::uint64_t>(values[i]));
  return h.value();
}

ArrayTextCache::ArrayTextCache(std::size_t capacity_bytes, std::size_t max_length, Hash hash)
    : max_length_(max_length), hash_(hash), memo_(capacity_bytes) {}

void ArrayTextCache::append(std::string& out, const double* values, std::size_t n) {
  if (n > max_length_ || charge(n, 0) > memo_.shard_capacity()) {
    append_json_numbers(out, values, n);
    return;
  }
  const std::uint64_t h = hash_(values, n);
  const auto same = [values, n](const Entry& e) { return same_bits(e.values, values, n); };
  if (memo_.find(h, same, [&out](const Entry& e) { out += e.text; })) return;
  // Written outside the lock: the other threads' lookups do not wait for the digits.
  const std::size_t start = out.size();
  append_json_numbers(out, values, n);
  Entry entry{std::vector<double>(values, values + n), out.substr(start)};
  const std::size_t size = charge(n, entry.text.size());
  memo_.insert(h, std::move(entry), size, [](const Entry& kept, const Entry& made) {
    return same_bits(kept.values, made.values.data(), made.values.size());
  });
}

ArrayTextCache::Stats ArrayTextCache::stats() const {
  return memo_.stats();
}

}  // namespace mpseq::api
