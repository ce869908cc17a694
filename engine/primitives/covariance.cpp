#include "engine/primitives/covariance.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace mpseq::primitives {

std::optional<std::string> covariance_problem(const Eigen::MatrixXd& cov) {
  if (cov.rows() != cov.cols()) return "not square";
  if (!cov.allFinite()) return "not finite";
  if (cov.size() == 0) return std::nullopt;
  const double scale = std::max(cov.cwiseAbs().maxCoeff(), 1e-300);
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < i; ++j)
      if (std::abs(cov(i, j) - cov(j, i)) > kSymmetryTolerance * scale)
        return "not symmetric: [" + std::to_string(i) + "][" + std::to_string(j) + "] differs from [" +
               std::to_string(j) + "][" + std::to_string(i) + "]";
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    if (cov(i, i) < -kPsdTolerance * scale)
      return "negative variance on the diagonal at " + std::to_string(i);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(cov);
  if (ldlt.info() != Eigen::Success) return "factorisation failed";
  const Eigen::VectorXd d = ldlt.vectorD();
  const double min_pivot = d.minCoeff();
  if (min_pivot < -kPsdTolerance * scale)
    return "not positive semi-definite (LDLT pivot " + std::to_string(min_pivot) + ")";
  return std::nullopt;
}

void symmetrise_from_lower(Eigen::MatrixXd& cov) {
  cov.triangularView<Eigen::StrictlyUpper>() = cov.transpose();
  for (Eigen::Index i = 0; i < cov.rows(); ++i) {
    if (cov(i, i) >= 0.0) continue;
    cov.row(i).setZero();
    cov.col(i).setZero();
  }
}

Eigen::VectorXd draw_gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov, Random& rng) {
  Eigen::MatrixXd jittered = cov;
  const double scale = cov.size() ? std::max(cov.diagonal().maxCoeff(), 1e-300) : 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (double jitter = 1e-12; jitter < 1.0; jitter *= 100.0) {
    jittered.diagonal() = cov.diagonal().array() + jitter * scale;
    llt.compute(jittered);
    if (llt.info() == Eigen::Success) break;
  }
  Eigen::VectorXd xi(mean.size());
  for (Eigen::Index i = 0; i < xi.size(); ++i) xi[i] = rng.normal();
  return mean + llt.matrixL() * xi;
}

}  // namespace mpseq::primitives
