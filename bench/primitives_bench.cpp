// Movement primitives: ProMP conditioning (against the bare rank-d covariance update it cannot
// avoid), reachability with the most-likely-phase search, learning, and the DMP.
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include "engine/core/random.hpp"
#include "engine/primitives/covariance.hpp"
#include "engine/primitives/dmp.hpp"
#include "engine/primitives/learning.hpp"
#include "engine/primitives/preparation.hpp"
#include "engine/primitives/promp.hpp"

namespace {

using namespace mpseq;
using namespace mpseq::primitives;

std::shared_ptr<const ProMP> bench_promp(int dims, int n) {
  Random rng(1234);
  const Eigen::Index size = static_cast<Eigen::Index>(dims) * n;
  Eigen::MatrixXd a(size, size);
  for (Eigen::Index i = 0; i < size; ++i)
    for (Eigen::Index j = 0; j < size; ++j) a(i, j) = rng.normal();
  Eigen::MatrixXd cov = a * a.transpose() / static_cast<double>(size);
  cov.diagonal().array() += 1e-3;
  Eigen::VectorXd mean(size);
  for (Eigen::Index i = 0; i < size; ++i) mean[i] = rng.normal();
  // Prepared, as a library primitive is when its library is loaded.
  return ProMP::create(GaussianBasis{n, 0.7}, dims, mean, cov, Eigen::VectorXd::Constant(dims, 1e-4))
      .value()
      ->prepared({kDefaultTrajectorySamples});
}

Point full_point(int dims, double value) {
  Point p;
  for (int i = 0; i < dims; ++i) p.dims.push_back(i);
  p.values = Eigen::VectorXd::Constant(dims, value);
  return p;
}

// One conditioning on a full point at phase 0.5: the new primitive, covariance copy included.
void BM_ProMPCondition(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto promp = bench_promp(dims, n);
  const Point p = full_point(dims, 0.3);
  for (auto _ : state) {
    auto c = promp->condition_promp(p, 0.5);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ProMPCondition)->Args({2, 10})->Args({7, 20})->Args({7, 35})->Unit(benchmark::kMicrosecond);

// The floor of any conditioning that returns a new covariance: Sigma - B B^T (N x N, B N x d already
// known) into a new matrix, exactly symmetric, as the conditioning does it (covariance.hpp).
void BM_CovarianceRankUpdate(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto promp = bench_promp(dims, n);
  Random rng(5);
  Eigen::MatrixXd b(promp->cov().rows(), dims);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = 1e-3 * rng.normal();
  for (auto _ : state) {
    Eigen::MatrixXd cov = subtract_outer_product(promp->cov(), b);
    benchmark::DoNotOptimize(cov.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CovarianceRankUpdate)
    ->Args({2, 10})
    ->Args({7, 20})
    ->Args({7, 35})
    ->Unit(benchmark::kMicrosecond);

// The downdate on each vector path (0 scalar, 1 sse2, 2 avx): all give the same bits,
// so this is the only place the paths differ.
void BM_CovarianceRankUpdateByPath(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto path = static_cast<VectorPath>(state.range(2));
  if (!vector_path_available(path)) {
    state.SkipWithError("this CPU lacks the path");
    return;
  }
  const auto promp = bench_promp(dims, n);
  Random rng(5);
  Eigen::MatrixXd b(promp->cov().rows(), dims);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = 1e-3 * rng.normal();
  for (auto _ : state) {
    Eigen::MatrixXd cov = subtract_outer_product(promp->cov(), b, path);
    benchmark::DoNotOptimize(cov.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(to_string(path));
}
BENCHMARK(BM_CovarianceRankUpdateByPath)
    ->ArgsProduct({{7}, {20, 35}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

// The same with Eigen's symmetric rank-d update (copy, SYRK on the lower triangle, mirror), for
// comparison with the panel kernel above.
void BM_CovarianceRankUpdateEigen(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto promp = bench_promp(dims, n);
  Random rng(5);
  Eigen::MatrixXd b(promp->cov().rows(), dims);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = 1e-3 * rng.normal();
  for (auto _ : state) {
    Eigen::MatrixXd cov = promp->cov();
    cov.selfadjointView<Eigen::Lower>().rankUpdate(b, -1.0);
    cov.triangularView<Eigen::StrictlyUpper>() = cov.transpose();
    benchmark::DoNotOptimize(cov.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CovarianceRankUpdateEigen)
    ->Args({2, 10})
    ->Args({7, 20})
    ->Args({7, 35})
    ->Unit(benchmark::kMicrosecond);

// Just the N x N copy, to split the rank-update figure into memory and arithmetic.
void BM_CovarianceCopy(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto promp = bench_promp(dims, n);
  for (auto _ : state) {
    Eigen::MatrixXd cov = promp->cov();
    benchmark::DoNotOptimize(cov.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CovarianceCopy)->Args({2, 10})->Args({7, 20})->Args({7, 35})->Unit(benchmark::kMicrosecond);

// reachable(a, p) at a given phase.
void BM_ProMPReachAtPhase(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto promp = bench_promp(dims, n);
  const Point p = full_point(dims, 0.3);
  const ReachOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(promp->reach(p, 0.5, options));
}
BENCHMARK(BM_ProMPReachAtPhase)->Args({2, 10})->Args({7, 20})->Args({7, 35})->Unit(benchmark::kMicrosecond);

// reachable(a, p) at the most likely phase: 101-point grid plus golden-section refinement.
void BM_ProMPReachMostLikelyPhase(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto promp = bench_promp(dims, n);
  const Point p = full_point(dims, 0.3);
  ReachOptions options;
  options.metric = state.range(2) ? Metric::mahalanobis : Metric::per_dimension;
  for (auto _ : state) benchmark::DoNotOptimize(promp->reach(p, std::nullopt, options));
}
BENCHMARK(BM_ProMPReachMostLikelyPhase)
    ->ArgNames({"dims", "n", "mahalanobis"})
    ->Args({2, 10, 0})
    ->Args({7, 20, 0})
    ->Args({7, 20, 1})
    ->Args({7, 35, 0})
    ->Unit(benchmark::kMicrosecond);

std::vector<MovementRecording> bench_demonstrations(int dims, int count, int samples) {
  Random rng(77);
  std::vector<MovementRecording> demos;
  for (int k = 0; k < count; ++k) {
    MovementRecording d;
    d.points.resize(samples, dims);
    const double phase_shift = 0.2 * rng.normal();
    for (int t = 0; t < samples; ++t)
      for (int j = 0; j < dims; ++j)
        d.points(t, j) = std::sin(3.0 * t / samples + j + phase_shift) + 0.01 * rng.normal();
    demos.push_back(std::move(d));
  }
  return demos;
}

// Learning a ProMP: dims / n / demonstrations of 200 samples each.
void BM_ProMPLearn(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto demos = bench_demonstrations(dims, static_cast<int>(state.range(2)), 200);
  LearnOptions options;
  options.basis.n = n;
  for (auto _ : state) benchmark::DoNotOptimize(learn_promp(demos, dims, options));
}
BENCHMARK(BM_ProMPLearn)
    ->ArgNames({"dims", "n", "demos"})
    ->Args({7, 20, 20})
    ->Args({7, 35, 100})
    ->Unit(benchmark::kMillisecond);

void BM_DMPLearn(benchmark::State& state) {
  const auto demos = bench_demonstrations(7, 20, 200);
  LearnOptions options;
  options.basis.n = 20;
  for (auto _ : state) benchmark::DoNotOptimize(learn_dmp(demos, 7, options));
}
BENCHMARK(BM_DMPLearn)->Unit(benchmark::kMillisecond);

// Conditioning a DMP on a new goal: a region update and a fresh rollout.
void BM_DMPConditionGoal(benchmark::State& state) {
  const auto demos = bench_demonstrations(7, 20, 200);
  LearnOptions options;
  options.basis.n = 20;
  const auto dmp = learn_dmp(demos, 7, options).value();
  const Point p = full_point(7, 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(dmp->condition(p, 1.0));
}
BENCHMARK(BM_DMPConditionGoal)->Unit(benchmark::kMicrosecond);

}  // namespace
