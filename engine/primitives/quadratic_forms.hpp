#pragma once
// The variances a ProMP reads at many phases at once: phi_r^T Sigma phi_r for every row of a table
// of basis activations (the most-likely-phase grid, trajectory phases). Small n makes a matrix
// product spend its time packing, so this is a kernel of its own.
#include <Eigen/Core>

#include "engine/primitives/vector_path.hpp"

namespace mpseq::primitives {

// out[r] = phi_r^T sigma phi_r for every row phi_r of `phi` (rows x n, column-major) and a symmetric
// n x n `sigma` (lower triangle read). Per row q = sum_k 2 phi_k (sigma_kk phi_k / 2 + sum_{l>k}
// sigma_lk phi_l), in that order on every path, so every path gives the same bits.
void quadratic_forms(const Eigen::MatrixXd& phi,
                     const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& sigma,
                     Eigen::Ref<Eigen::VectorXd> out, VectorPath path = widest_vector_path());

// The same form for one vector phi (entries phi[k * stride]), in the same order: the scalar path
// of quadratic_forms and a marginal at one phase agree to the bit with the tabulated ones.
inline double quadratic_form(const double* phi, Eigen::Index stride,
                             const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& sigma) {
  const Eigen::Index n = sigma.rows();
  double q = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double pk = phi[k * stride];
    double t = (0.5 * sigma(k, k)) * pk;
    for (Eigen::Index l = k + 1; l < n; ++l) t = t + sigma(l, k) * phi[l * stride];
    q = q + 2.0 * (pk * t);
  }
  return q;
}

// phi^T c phi for a general (cross-covariance) n x n block `c`: sum over l of phi_l (sum over k of
// phi_k c_kl), both in ascending order. One order for every caller, so a cross-covariance at a grid
// phase and at the same phase computed alone agree to the bit.
inline double bilinear_form(const double* phi, Eigen::Index stride,
                            const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& c) {
  const Eigen::Index n = c.rows();
  double q = 0.0;
  for (Eigen::Index l = 0; l < n; ++l) {
    double t = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) t = t + phi[k * stride] * c(k, l);
    q = q + phi[l * stride] * t;
  }
  return q;
}

}  // namespace mpseq::primitives
