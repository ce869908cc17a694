#pragma once
// A ProMP's weight covariance together with what follows from it alone, shared by every ProMP that
// has this covariance. Conditioning changes the mean by the point's values but the covariance only
// by where and how noisily it observes: an evaluation conditions each library primitive on the
// previous step's end at phase 0 with the primitive's own noise, so that update, and the variances
// the target search and the trajectory then read, are the same for every request. They are
// computed on first use (thread-safe) and kept here, which makes them one-time work per library
// primitive instead of per step.
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/primitives/basis_tables.hpp"

namespace mpseq::primitives {

class WeightCovariance;

// Sigma' = Sigma - B B^T with S = L L^T the innovation covariance and B = Sigma Psi^T L^-T.
struct CovarianceUpdate {
  Eigen::MatrixXd b;  // N x m
  Eigen::MatrixXd l;  // m x m, lower triangular
  std::shared_ptr<const WeightCovariance> conditioned;
};

class WeightCovariance {
 public:
  explicit WeightCovariance(Eigen::MatrixXd matrix) : matrix_(std::move(matrix)) {}

  const Eigen::MatrixXd& matrix() const { return matrix_; }

  // phi_s^T Sigma_ii phi_s for every row phi_s of tables.evenly_spaced(samples) (rows) and every
  // dimension i (columns), noise not included; kept for a few sample counts.
  std::shared_ptr<const Eigen::MatrixXd> variances(const BasisTables& tables, int samples, int dims) const;

  // The update on a full point at phase 0 with the primitive's own noise, from `compute` the first
  // time (an empty `conditioned` records that it failed; callers then take the general path).
  template <class Compute>
  const CovarianceUpdate& start_update(Compute&& compute) const {
    std::call_once(start_once_, [&] { start_ = compute(); });
    return start_;
  }

 private:
  Eigen::MatrixXd matrix_;
  mutable std::mutex mutex_;
  mutable std::vector<std::pair<int, std::shared_ptr<const Eigen::MatrixXd>>> variances_;
  mutable std::once_flag start_once_;
  mutable CovarianceUpdate start_;
};

}  // namespace mpseq::primitives
