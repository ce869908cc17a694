#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "engine/primitives/dmp.hpp"
#include "engine/primitives/promp.hpp"

namespace mpseq::primitives {

namespace {

// d/dz of samples y at non-uniform phases z: second-order central differences inside (as numpy's
// gradient), first-order one-sided at the ends.
Eigen::MatrixXd phase_derivative(const Eigen::VectorXd& z, const Eigen::MatrixXd& y) {
  const Eigen::Index t = z.size();
  Eigen::MatrixXd dy(t, y.cols());
  dy.row(0) = (y.row(1) - y.row(0)) / (z[1] - z[0]);
  dy.row(t - 1) = (y.row(t - 1) - y.row(t - 2)) / (z[t - 1] - z[t - 2]);
  for (Eigen::Index i = 1; i + 1 < t; ++i) {
    const double hm = z[i] - z[i - 1], hp = z[i + 1] - z[i];
    dy.row(i) = (hm * hm * y.row(i + 1) - hp * hp * y.row(i - 1) + (hp * hp - hm * hm) * y.row(i)) /
                (hm * hp * (hm + hp));
  }
  return dy;
}

// Mean and covariance of the rows of x, plus lambda I (lambda = regulariser * max(1, tr/d)).
Gaussian region_of(const Eigen::MatrixXd& x, double regulariser) {
  Gaussian g;
  g.mean = x.colwise().mean().transpose();
  g.cov = Eigen::MatrixXd::Zero(x.cols(), x.cols());
  if (x.rows() > 1) {
    const Eigen::MatrixXd centred = x.rowwise() - g.mean.transpose();
    g.cov = centred.transpose() * centred / static_cast<double>(x.rows() - 1);
  }
  g.cov.diagonal().array() += regulariser * std::max(1.0, g.cov.trace() / static_cast<double>(x.cols()));
  return g;
}

}  // namespace

Expected<std::shared_ptr<const DMP>> learn_dmp(const std::vector<MovementRecording>& demos, int dims,
                                               const LearnOptions& options, DmpGains gains) {
  if (auto ok = check_demonstrations(demos, dims); !ok) return ok.error();
  if (auto problems = basis_problems(options.basis, dims); !problems.empty())
    return Error::at("/basis" + problems.front().where, problems.front().message);
  const int n = options.basis.n;
  const auto m = static_cast<Eigen::Index>(demos.size());
  const Eigen::Index size = static_cast<Eigen::Index>(n) * dims;
  Eigen::MatrixXd starts(m, dims), goals(m, dims);
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(size);
  for (Eigen::Index k = 0; k < m; ++k) {
    const auto& demo = demos[static_cast<std::size_t>(k)];
    const Eigen::VectorXd z = demonstration_phases(demo);
    const Eigen::MatrixXd& y = demo.points;
    const Eigen::MatrixXd dy = phase_derivative(z, y);
    const Eigen::MatrixXd ddy = phase_derivative(z, dy);
    const Eigen::RowVectorXd y0 = y.row(0), g = y.row(y.rows() - 1);
    starts.row(k) = y0;
    goals.row(k) = g;
    // Design matrix s(z) phi(z)^T and the forcing target per sample.
    Eigen::MatrixXd x = options.basis.matrix(z);
    const Eigen::VectorXd s = z.unaryExpr([&](double zi) { return dmp_gate(gains, zi); });
    x.array().colwise() *= s.array();
    Eigen::MatrixXd target(y.rows(), dims);
    for (Eigen::Index t = 0; t < y.rows(); ++t)
      target.row(t) =
          (ddy.row(t) + gains.damping * dy.row(t)) / gains.stiffness - (g - y.row(t)) + (g - y0) * s[t];
    Eigen::MatrixXd gram = x.transpose() * x;
    gram.diagonal().array() += options.ridge * gram.trace() / n + 1e-12;
    const Eigen::MatrixXd w = Eigen::LLT<Eigen::MatrixXd>(gram).solve(x.transpose() * target);
    for (int d = 0; d < dims; ++d) weights.segment(static_cast<Eigen::Index>(d) * n, n) += w.col(d);
  }
  weights /= static_cast<double>(m);
  Gaussian start = region_of(starts, options.cov_regulariser),
           goal = region_of(goals, options.cov_regulariser);

  // Observation noise: each demonstration's spread around the DMP run from its own start to its goal.
  auto shape = DMP::create(options.basis, gains, weights, start, goal, Eigen::VectorXd::Zero(dims));
  if (!shape) return shape.take_error();
  Eigen::VectorXd squared = Eigen::VectorXd::Zero(dims);
  double samples = 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const auto& demo = demos[static_cast<std::size_t>(k)];
    const Eigen::VectorXd z = demonstration_phases(demo);
    const Eigen::MatrixXd run = (*shape)->rollout(starts.row(k).transpose(), goals.row(k).transpose());
    for (Eigen::Index t = 0; t < z.size(); ++t) {
      const double x = z[t] * kDmpRolloutSteps;
      const int i = std::min(static_cast<int>(x), kDmpRolloutSteps - 1);
      const double f = x - i;
      const Eigen::RowVectorXd at = (1 - f) * run.row(i) + f * run.row(i + 1);
      squared += (demo.points.row(t) - at).array().square().matrix().transpose();
    }
    samples += static_cast<double>(z.size());
  }
  Eigen::VectorXd noise = (squared / samples).cwiseMax(options.noise_floor);
  return DMP::create(options.basis, gains, std::move(weights), std::move(start), std::move(goal),
                     std::move(noise));
}

}  // namespace mpseq::primitives
