#include "engine/primitives/basis_tables.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/primitives/reach_search.hpp"

namespace mpseq::primitives {

Eigen::MatrixXd evenly_spaced_activations(const GaussianBasis& basis, int samples) {
  Eigen::MatrixXd m(samples, basis.n);
  Eigen::VectorXd row(basis.n);
  for (int s = 0; s < samples; ++s) {
    basis.activations(samples == 1 ? 0.0 : static_cast<double>(s) / (samples - 1), row);
    m.row(s) = row.transpose();
  }
  return m;
}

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

BasisTables::BasisTables(GaussianBasis basis, const std::vector<int>& sample_counts)
    : basis_(checked(basis)), grid_(evenly_spaced_activations(basis_, kPhaseGridPoints)) {
  for (int samples : sample_counts)
    if (samples >= 1 && !table(samples))
      spaced_.emplace_back(samples, evenly_spaced_activations(basis_, samples));
}

const Eigen::MatrixXd* BasisTables::table(int samples) const {
  if (samples == kPhaseGridPoints) return &grid_;
  for (const auto& [count, spaced] : spaced_)
    if (count == samples) return &spaced;
  return nullptr;
}

const Eigen::MatrixXd& BasisTables::evenly_spaced(int samples, Eigen::MatrixXd& scratch) const {
  if (const Eigen::MatrixXd* built = table(samples)) return *built;
  scratch = evenly_spaced_activations(basis_, samples);
  return scratch;
}

std::vector<int> BasisTables::sample_counts() const {
  std::vector<int> counts;
  for (const auto& [count, spaced] : spaced_) counts.push_back(count);
  return counts;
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
