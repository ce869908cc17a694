// JSON output: the number formatting that dominates writing a sequence response (~2300 doubles in a
// tic-tac-toe move, BM_SequenceHandlerTicTacToe in evaluation_bench.cpp).
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "api/json_writer.hpp"
#include "engine/core/random.hpp"

namespace {

// Doubles like trajectory samples: uniform in [-1, 1] with 53 random bits (16-17 significant
// digits), every 8th a small integer (0, ±1, the gripper's values).
std::vector<double> trajectory_like_numbers() {
  mpseq::Random rng(2024);
  std::vector<double> numbers(4096);
  for (std::size_t i = 0; i < numbers.size(); ++i)
    numbers[i] = i % 8 == 7 ? static_cast<double>(static_cast<int>(rng.below(5)) - 2) : 2 * rng.uniform() - 1;
  return numbers;
}

void BM_JsonNumber(benchmark::State& state) {
  const std::vector<double> numbers = trajectory_like_numbers();
  std::string out;
  out.reserve(numbers.size() * 25);
  for (auto _ : state) {
    out.clear();
    for (const double d : numbers) mpseq::api::append_json_number(out, d);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  // Time per number, not per 4096.
  state.counters["per_number"] =
      benchmark::Counter(static_cast<double>(numbers.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["bytes"] = static_cast<double>(out.size());
}
BENCHMARK(BM_JsonNumber)->Unit(benchmark::kMicrosecond);

// The same numbers as trajectories write them: arrays of 50, each written in place in one piece.
void BM_JsonNumberArrays(benchmark::State& state) {
  const std::vector<double> numbers = trajectory_like_numbers();
  std::string out;
  out.reserve(numbers.size() * 25);
  constexpr std::size_t kSamples = 50;
  for (auto _ : state) {
    out.clear();
    for (std::size_t i = 0; i + kSamples <= numbers.size(); i += kSamples)
      mpseq::api::append_json_numbers(out, numbers.data() + i, kSamples);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_number"] =
      benchmark::Counter(static_cast<double>(numbers.size() / kSamples * kSamples),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_JsonNumberArrays)->Unit(benchmark::kMicrosecond);

}  // namespace
