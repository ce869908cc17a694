#include "engine/primitives/basis_tables.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/primitives/reach_search.hpp"

namespace mpseq::primitives {

namespace {
constexpr std::size_t kMaxCachedSampleCounts = 8;
constexpr long long kMaxCachedEntries = 1 << 20;  // 8 MB per table at most

Eigen::MatrixXd evenly_spaced_matrix(const GaussianBasis& basis, int samples) {
  Eigen::MatrixXd m(samples, basis.n);
  Eigen::VectorXd row(basis.n);
  for (int s = 0; s < samples; ++s) {
    basis.activations(samples == 1 ? 0.0 : static_cast<double>(s) / (samples - 1), row);
    m.row(s) = row.transpose();
  }
  return m;
}
}  // namespace

namespace {
// Every ProMP and DMP is built on tables, and their activations at one phase live in a fixed
// buffer (Activations): a basis past the documented limit must stop here, not overrun it.
GaussianBasis checked(GaussianBasis basis) {
  if (basis.n < 1 || basis.n > limits::kMaxBasisFunctions)
    throw std::length_error("basis functions per dimension must be between 1 and " +
                            std::to_string(limits::kMaxBasisFunctions));
  return basis;
}
}  // namespace

BasisTables::BasisTables(GaussianBasis basis)
    : basis_(checked(basis)), grid_(evenly_spaced_matrix(basis_, kPhaseGridPoints)) {}

std::shared_ptr<const Eigen::MatrixXd> BasisTables::evenly_spaced(int samples) const {
  if (samples == kPhaseGridPoints) return std::shared_ptr<const Eigen::MatrixXd>(std::shared_ptr<void>(), &grid_);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [count, table] : spaced_)
      if (count == samples) return table;
  }
  auto table = std::make_shared<const Eigen::MatrixXd>(evenly_spaced_matrix(basis_, samples));
  if (static_cast<long long>(samples) * basis_.n <= kMaxCachedEntries) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (spaced_.size() < kMaxCachedSampleCounts) spaced_.emplace_back(samples, table);
  }
  return table;
}

void BasisTables::activations(double z, Eigen::Ref<Eigen::VectorXd> out) const {
  const double scaled = z * (kPhaseGridPoints - 1);
  const double i = std::round(scaled);
  if (i >= 0.0 && i < kPhaseGridPoints && i / (kPhaseGridPoints - 1) == z) {
    out = grid_.row(static_cast<Eigen::Index>(i)).transpose();
    return;
  }
  basis_.activations(z, out);
}

}  // namespace mpseq::primitives
