#pragma once
// A ProMP's weight covariance together with what follows from it alone, shared by every ProMP that
// has this covariance. Conditioning changes the mean by the point's values but the covariance only
// by where and how noisily it observes: an evaluation conditions each library primitive on the
// previous step's end at phase 0 with the primitive's own noise, so that update, and the variances
// the target search and the trajectory then read, are the same for every request. A prepared
// library primitive (preparation.hpp) is built with them, once, so they are one-time work per
// library primitive instead of per step; a covariance built with the matrix alone computes what it
// is asked into the caller's scratch. Immutable after construction.
#include <memory>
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
  std::shared_ptr<const WeightCovariance> conditioned;  // empty: the update does not exist
};

class WeightCovariance {
 public:
  // The matrix alone: variances are computed when asked, and there is no start update.
  explicit WeightCovariance(Eigen::MatrixXd matrix) : matrix_(std::move(matrix)) {}
  // The matrix with its variances at the grid and at every sample count `tables` holds, and the
  // update on a full point at phase 0 with the primitive's own noise (`start`, computed by the
  // caller; an empty `start.conditioned` records that it does not exist).
  WeightCovariance(Eigen::MatrixXd matrix, const BasisTables& tables, int dims, CovarianceUpdate start);
  // The matrix with its variances, without a start update (a start-conditioned covariance).
  WeightCovariance(Eigen::MatrixXd matrix, const BasisTables& tables, int dims);

  const Eigen::MatrixXd& matrix() const { return matrix_; }

  // phi_s^T Sigma_ii phi_s for every row phi_s of tables.evenly_spaced(samples) (rows) and every
  // dimension i (columns), noise not included: the table built for that count, else computed into
  // `scratch` and returned from there.
  const Eigen::MatrixXd& variances(const BasisTables& tables, int samples, int dims,
                                   Eigen::MatrixXd& scratch) const;

  // The start update when this covariance was built with one, else null (callers then take the
  // general path, which computes the same bits).
  const CovarianceUpdate* start_update() const { return has_start_ ? &start_ : nullptr; }

 private:
  Eigen::MatrixXd matrix_;
  std::vector<std::pair<int, Eigen::MatrixXd>> variances_;  // per sample count, the grid's included
  bool has_start_ = false;
  CovarianceUpdate start_;
};

// What WeightCovariance::variances computes, into `out` (phi.rows() x dims).
void variances_of(const Eigen::MatrixXd& sigma, const Eigen::MatrixXd& phi, int dims, Eigen::MatrixXd& out);

}  // namespace mpseq::primitives
