#include "engine/primitives/weight_covariance.hpp"

#include "engine/primitives/quadratic_forms.hpp"
#include "engine/primitives/reach_search.hpp"

namespace mpseq::primitives {

void variances_of(const Eigen::MatrixXd& sigma, const Eigen::MatrixXd& phi, int dims, Eigen::MatrixXd& out) {
  const Eigen::Index n = phi.cols();
  out.resize(phi.rows(), dims);
  for (int i = 0; i < dims; ++i) quadratic_forms(phi, sigma.block(i * n, i * n, n, n), out.col(i));
}

WeightCovariance::WeightCovariance(Eigen::MatrixXd matrix, const BasisTables& tables, int dims)
    : matrix_(std::move(matrix)) {
  std::vector<int> counts = tables.sample_counts();
  counts.insert(counts.begin(), kPhaseGridPoints);
  for (int samples : counts) {
    Eigen::MatrixXd table;
    variances_of(matrix_, *tables.table(samples), dims, table);
    variances_.emplace_back(samples, std::move(table));
  }
}

WeightCovariance::WeightCovariance(Eigen::MatrixXd matrix, const BasisTables& tables, int dims,
                                   CovarianceUpdate start)
    : WeightCovariance(std::move(matrix), tables, dims) {
  has_start_ = true;
  start_ = std::move(start);
}

const Eigen::MatrixXd& WeightCovariance::variances(const BasisTables& tables, int samples, int dims,
                                                   Eigen::MatrixXd& scratch) const {
  for (const auto& [count, table] : variances_)
    if (count == samples) return table;
  Eigen::MatrixXd phi_scratch;
  variances_of(matrix_, tables.evenly_spaced(samples, phi_scratch), dims, scratch);
  return scratch;
}

}  // namespace mpseq::primitives
