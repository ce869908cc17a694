#include "engine/primitives/weight_covariance.hpp"

#include "engine/primitives/quadratic_forms.hpp"

namespace mpseq::primitives {

namespace {
constexpr std::size_t kMaxCachedVarianceTables = 4;  // grid, the usual trajectory count, a spare or two
}  // namespace

std::shared_ptr<const Eigen::MatrixXd> WeightCovariance::variances(const BasisTables& tables, int samples,
                                                                   int dims) const {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [count, table] : variances_)
      if (count == samples) return table;
  }
  const auto phi = tables.evenly_spaced(samples);
  const Eigen::Index n = phi->cols();
  auto out = std::make_shared<Eigen::MatrixXd>(phi->rows(), dims);
  for (int i = 0; i < dims; ++i)
    quadratic_forms(*phi, matrix_.block(i * n, i * n, n, n), out->col(i));
  std::shared_ptr<const Eigen::MatrixXd> table = std::move(out);
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [count, existing] : variances_)  // another thread was quicker: keep one copy
    if (count == samples) return existing;
  if (variances_.size() < kMaxCachedVarianceTables) variances_.emplace_back(samples, table);
  return table;
}

}  // namespace mpseq::primitives
