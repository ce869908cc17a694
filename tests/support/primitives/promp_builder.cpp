#include "promp_builder.hpp"

#include <stdexcept>

#include <Eigen/Cholesky>

namespace mpseq::testing {

namespace {

// Weights whose basis expansion best fits f on a fine grid (ridge least squares).
Eigen::VectorXd fit(const primitives::GaussianBasis& basis, const Eigen::VectorXd& phases,
                    const Eigen::VectorXd& f) {
  const Eigen::MatrixXd phi = basis.matrix(phases);
  Eigen::MatrixXd gram = phi.transpose() * phi;
  gram.diagonal().array() += 1e-9;
  return gram.ldlt().solve(phi.transpose() * f);
}

}  // namespace

std::shared_ptr<const primitives::ProMP> make_promp(const std::vector<DimensionSpec>& dims, int basis_n,
                                                    double noise) {
  primitives::GaussianBasis basis;
  basis.n = basis_n;
  const int d = static_cast<int>(dims.size());
  const Eigen::Index n = basis_n;
  const Eigen::VectorXd phases = Eigen::VectorXd::LinSpaced(201, 0.0, 1.0);
  const Eigen::VectorXd s = phases.array().square() * (3.0 - 2.0 * phases.array());  // smoothstep
  const Eigen::VectorXd up = fit(basis, phases, s);
  const Eigen::VectorXd down = fit(basis, phases, (1.0 - s.array()).matrix());
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd bump = fit(basis, phases, (4.0 * phases.array() * (1.0 - phases.array())).matrix());

  Eigen::VectorXd mean(n * d);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n * d, n * d);
  for (int i = 0; i < d; ++i) {
    const auto& spec = dims[static_cast<std::size_t>(i)];
    mean.segment(i * n, n) = spec.from * down + spec.to * up + spec.arc * bump;
    auto block = cov.block(i * n, i * n, n, n);
    if (spec.rigid) {
      block = spec.sd_start * spec.sd_start * ones * ones.transpose() +
              spec.drift * spec.drift * up * up.transpose();
    } else {
      block = spec.sd_start * spec.sd_start * down * down.transpose() +
              spec.sd_end * spec.sd_end * up * up.transpose();
    }
    block.diagonal().array() += 1e-8;
  }
  auto promp = primitives::ProMP::create(basis, d, std::move(mean), std::move(cov),
                                         Eigen::VectorXd::Constant(d, noise));
  if (!promp) throw std::runtime_error("make_promp: " + promp.error().message);
  return std::move(promp).value();
}

}  // namespace mpseq::testing
