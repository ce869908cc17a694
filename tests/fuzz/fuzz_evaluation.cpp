// A whole evaluation (engine/evaluation/evaluate.hpp) on a fuzzed grammar (text notation) and a
// fuzzed scene — transition, via-points, targets, mode, options, seed — over the small fixed library
// of fuzz_support. Bounds stay small so that one input takes milliseconds. Properties: no crash or
// sanitizer report, the evaluation ends within its deadline (plus slack), and every sequence is
// well formed: one step per terminal, a tree rooted at a start symbol, a probability in [0, 1] (it may
// underflow to 0). Then the same evaluation through an adaptation cache shared by every input (small, so it
// evicts), as a server runs it: the same result, bit for bit, unless the wall-clock deadline cut either.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include <fuzzer/FuzzedDataProvider.h>

#include "engine/evaluation/evaluate.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "fuzz_support.hpp"

using namespace mpseq;

namespace {

double coordinate(FuzzedDataProvider& in) {
  // Mostly in the library's range; sometimes any double, NaN and infinities included.
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0) return in.ConsumeFloatingPoint<double>();
  return in.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
}

primitives::Point point(FuzzedDataProvider& in, int dims) {
  primitives::Point p;
  std::vector<double> values;
  for (int d = 0; d < dims; ++d)
    if (in.ConsumeBool()) {
      p.dims.push_back(d);
      values.push_back(coordinate(in));
    }
  p.values = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) p.noise = in.ConsumeFloatingPointInRange<double>(-1e-3, 1e-2);
  return p;
}

}  // namespace

// Input: the grammar text, a NUL byte, then the scene bytes (read by FuzzedDataProvider).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  if (nul == nullptr) return 0;
  const std::string text(reinterpret_cast<const char*>(data), static_cast<std::size_t>(nul - data));
  FuzzedDataProvider in(nul + 1, size - static_cast<std::size_t>(nul - data) - 1);
  const auto& library = *fuzz::small_library();
  const int dims = static_cast<int>(library.dims.size());

  evaluation::Request request;
  request.mode = static_cast<evaluation::Mode>(in.ConsumeIntegralInRange<int>(0, 2));
  request.n = in.ConsumeIntegralInRange<std::uint32_t>(0, 4);
  request.k = in.ConsumeIntegralInRange<std::uint32_t>(0, 4);
  request.seed = in.ConsumeIntegral<std::uint64_t>();
  auto& o = request.options;
  o.k_sigma = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? in.ConsumeFloatingPoint<double>()
                                                         : in.ConsumeFloatingPointInRange<double>(0.5, 6.0);
  o.metric = in.ConsumeBool() ? primitives::Metric::mahalanobis : primitives::Metric::per_dimension;
  o.max_depth = in.ConsumeIntegralInRange<std::uint32_t>(0, 24);
  o.max_evaluations = in.ConsumeIntegralInRange<std::uint64_t>(0, 3000);
  o.deadline_ms = 100.0;
  o.trajectory_samples = in.ConsumeIntegralInRange<int>(-1, 6);
  o.condition_on_transition = in.ConsumeBool();
  request.transition = point(in, dims);
  const int viapoints = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < viapoints; ++i) request.viapoints.push_back({point(in, dims), std::to_string(i)});
  static const char* const kKeys[] = {"stone", "field", "other"};
  for (const char* key : kKeys) {
    if (!in.ConsumeBool()) continue;
    evaluation::TargetList list{key, {}};
    const int count = in.ConsumeIntegralInRange<int>(0, 3);
    for (int i = 0; i < count; ++i) list.points.push_back({point(in, dims), std::to_string(i)});
    request.targets.push_back(std::move(list));
  }
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) request.start = in.ConsumeRandomLengthString(16);

  auto spec = grammar::parse_notation(text);
  if (!spec) return 0;
  auto built = grammar::Grammar::build(std::move(*spec));
  if (!built) return 0;

  const auto began = std::chrono::steady_clock::now();
  auto result = evaluation::evaluate(*built, library, request);
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
  // Sanitizers slow everything several times over: the slack is generous, a hang is not.
  MPSEQ_FUZZ_CHECK(elapsed_ms < 20 * o.deadline_ms + 2000, "the evaluation overran its deadline");
  if (!result) {
    MPSEQ_FUZZ_CHECK(!result.error().message.empty(), "a refused request without a message");
    return 0;
  }
  for (const auto& s : result->sequences) {
    MPSEQ_FUZZ_CHECK(s.steps.size() == s.terminals.size(), "a sequence without one step per terminal");
    MPSEQ_FUZZ_CHECK(!s.tree.empty(), "a sequence without a parse tree");
    MPSEQ_FUZZ_CHECK(std::isfinite(s.probability) && s.probability >= 0.0 && s.probability <= 1.0 + 1e-9,
                     "a derivation probability outside [0, 1]");
    for (const auto& node : s.tree)
      for (auto child : node.children) MPSEQ_FUZZ_CHECK(child < s.tree.size(), "a tree child out of range");
  }
  if (result->status == evaluation::Status::solved)
    MPSEQ_FUZZ_CHECK(!result->sequences.empty(), "solved without a sequence");
  else
    MPSEQ_FUZZ_CHECK(!result->reason.empty(), "unsolvable or out of budget without a reason");

  static primitives::AdaptationCache cache(1 << 20);
  evaluation::Control control;
  control.adaptations = &cache;
  auto cached = evaluation::evaluate(*built, library, request, control);
  MPSEQ_FUZZ_CHECK(cached.has_value(), "the cache turned an accepted request into a refused one");
  if (result->bound == evaluation::Bound::deadline || cached->bound == evaluation::Bound::deadline) return 0;
  MPSEQ_FUZZ_CHECK(cached->status == result->status && cached->reason == result->reason,
                   "the cache changed the outcome");
  MPSEQ_FUZZ_CHECK(cached->sequences.size() == result->sequences.size(), "the cache changed the sequences");
  const auto same_bits = [](const auto& a, const auto& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           (a.size() == 0 ||
            std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
  };
  for (std::size_t i = 0; i < result->sequences.size(); ++i) {
    const auto& x = result->sequences[i];
    const auto& y = cached->sequences[i];
    MPSEQ_FUZZ_CHECK(x.terminals == y.terminals && x.steps.size() == y.steps.size() &&
                         std::memcmp(&x.probability, &y.probability, sizeof(double)) == 0,
                     "the cache changed a sequence");
    for (std::size_t k = 0; k < x.steps.size(); ++k) {
      MPSEQ_FUZZ_CHECK(
          same_bits(x.steps[k].end, y.steps[k].end) && same_bits(x.steps[k].start, y.steps[k].start),
          "the cache changed a step's ends");
      MPSEQ_FUZZ_CHECK(same_bits(x.steps[k].trajectory.mean, y.steps[k].trajectory.mean) &&
                           same_bits(x.steps[k].trajectory.std, y.steps[k].trajectory.std),
                       "the cache changed a trajectory");
    }
  }
  return 0;
}
