#pragma once
// Shared fixtures for the primitive tests: random ProMPs, sampling by our own Cholesky, and the
// textbook (dense) Gaussian conditioning used as the independent reference.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "engine/core/random.hpp"
#include "engine/primitives/promp.hpp"

namespace mpseq::primitives::testing {

inline Eigen::VectorXd normal_vector(Random& rng, Eigen::Index n) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = rng.normal();
  return v;
}

// A random SPD matrix A A^T / n + eps I: correlated across dimensions, well conditioned.
inline Eigen::MatrixXd random_spd(Random& rng, Eigen::Index n, double scale = 1.0, double eps = 1e-3) {
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = rng.normal();
  Eigen::MatrixXd s = scale * (a * a.transpose()) / static_cast<double>(n);
  s.diagonal().array() += eps * scale;
  return s;
}

inline std::shared_ptr<const ProMP> random_promp(Random& rng, int dims, int n, double noise = 1e-4,
                                                 double overlap = 0.7) {
  const Eigen::Index size = static_cast<Eigen::Index>(dims) * n;
  auto p = ProMP::create(GaussianBasis{n, overlap}, dims, normal_vector(rng, size), random_spd(rng, size),
                         Eigen::VectorXd::Constant(dims, noise));
  EXPECT_TRUE(p.has_value());
  return p.value();
}

// A draw from N(mean, cov) with a Cholesky factor we compute ourselves (with a tiny jitter for PSD input).
inline Eigen::VectorXd sample_gaussian(Random& rng, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov) {
  Eigen::MatrixXd c = cov;
  c.diagonal().array() += 1e-12;
  const Eigen::Index n = mean.size();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = c(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    l(j, j) = std::sqrt(std::max(d, 0.0));
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = c(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = l(j, j) > 0 ? v / l(j, j) : 0.0;
    }
  }
  return mean + l * normal_vector(rng, n);
}

// The dense observation matrix Psi (m x N) for the given dimensions at `phase`, built from the
// basis definition directly (not through GaussianBasis).
inline Eigen::MatrixXd dense_psi(int n, double overlap, int dims, const std::vector<int>& given,
                                 double phase) {
  const double h = -1.0 / (8.0 * n * n * std::log(overlap));
  Eigen::VectorXd phi(n);
  for (int i = 0; i < n; ++i) {
    const double c = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    phi[i] = std::exp(-(phase - c) * (phase - c) / (2 * h));
  }
  phi /= phi.sum();
  Eigen::MatrixXd psi =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(given.size()), static_cast<Eigen::Index>(dims) * n);
  for (std::size_t j = 0; j < given.size(); ++j)
    psi.block(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(given[j]) * n, 1, n) = phi.transpose();
  return psi;
}

// Textbook conditioning of the joint Gaussian of (w, y) with y = Psi w + eps, eps ~ N(0, R):
// mean_w|y = mu + C_wy C_yy^-1 (y - Psi mu), cov = Sigma - C_wy C_yy^-1 C_yw, dense LU solve.
struct DenseConditioned {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};
inline DenseConditioned dense_condition(const Eigen::VectorXd& mu, const Eigen::MatrixXd& sigma,
                                        const Eigen::MatrixXd& psi, const Eigen::VectorXd& y,
                                        const Eigen::MatrixXd& r) {
  const Eigen::Index total = mu.size() + y.size();
  Eigen::MatrixXd joint(total, total);
  joint.topLeftCorner(mu.size(), mu.size()) = sigma;
  joint.topRightCorner(mu.size(), y.size()) = sigma * psi.transpose();
  joint.bottomLeftCorner(y.size(), mu.size()) = psi * sigma;
  joint.bottomRightCorner(y.size(), y.size()) = psi * sigma * psi.transpose() + r;
  const Eigen::MatrixXd c_wy = joint.topRightCorner(mu.size(), y.size());
  const Eigen::MatrixXd c_yy = joint.bottomRightCorner(y.size(), y.size());
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(c_yy);
  DenseConditioned out;
  out.mean = mu + c_wy * lu.solve(y - psi * mu);
  out.cov = sigma - c_wy * lu.solve(c_wy.transpose());
  return out;
}

inline Point make_point(std::vector<int> dims, std::vector<double> values) {
  Point p;
  p.dims = std::move(dims);
  p.values = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  return p;
}

}  // namespace mpseq::primitives::testing
