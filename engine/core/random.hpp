#pragma once
// Reproducible randomness. std::*_distribution differ between standard libraries, so every draw is
// ours: xoshiro256** for bits, seeded through SplitMix64, and our own transforms to floats.
#include <array>
#include <cstdint>

namespace mpseq {

class Random {
 public:
  explicit Random(std::uint64_t seed);

  // An independent stream for draw number `stream` of the same seed (sample i of n, thread j…).
  static Random stream(std::uint64_t seed, std::uint64_t stream);

  std::uint64_t next_u64();
  // Uniform on [0, 1) with 53 random bits: exact on every IEEE-754 machine.
  double uniform();
  // Uniform integer in [0, n), without modulo bias. n > 0.
  std::uint64_t below(std::uint64_t n);
  // Standard normal by the Marsaglia polar method (uses only sqrt and log).
  double normal();

 private:
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

std::uint64_t splitmix64(std::uint64_t& state);

}  // namespace mpseq
