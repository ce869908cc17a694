#include "engine/primitives/learning.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Cholesky>

namespace mpseq::primitives {

Eigen::VectorXd demonstration_phases(const MovementRecording& demo) {
  const Eigen::Index t = demo.points.rows();
  if (demo.time.size() == 0) return Eigen::VectorXd::LinSpaced(t, 0.0, 1.0);
  const double t0 = demo.time[0], span = demo.time[t - 1] - demo.time[0];
  Eigen::VectorXd z = (demo.time.array() - t0) / span;
  z[t - 1] = 1.0;  // exactly, whatever the rounding of the division
  return z;
}

std::optional<Problem> recording_problem(const MovementRecording& demo, int dims, const std::string& where) {
  const auto at = [&](const std::string& field, std::string message) {
    return Problem{where + "/" + field, std::move(message)};
  };
  if (demo.points.rows() < 2) return at("points", "a demonstration needs at least 2 samples");
  if (demo.points.cols() != dims) return at("points", "every sample must give every dimension");
  if (!demo.points.allFinite()) return at("points", "samples must be finite");
  if (demo.time.size() == 0) return std::nullopt;
  if (demo.time.size() != demo.points.rows()) return at("time", "needs one stamp per sample");
  if (!demo.time.allFinite()) return at("time", "stamps must be finite");
  for (Eigen::Index k = 1; k < demo.time.size(); ++k)
    if (!(demo.time[k] > demo.time[k - 1]))
      return at("time/" + std::to_string(k), "time must increase strictly");
  return std::nullopt;
}

Expected<void> check_demonstration_count(std::size_t count) {
  if (count <= static_cast<std::size_t>(limits::kMaxDemonstrations)) return {};
  const std::string more = "more than " + std::to_string(limits::kMaxDemonstrations) + " demonstrations";
  return Error{ErrorCode::limit_exceeded, more, {Problem{"/demonstrations", more + " (limit)"}}};
}

Expected<void> check_demonstrations(const std::vector<MovementRecording>& demos, int dims) {
  if (dims < 1) return Error::at("/dims", "at least one dimension is needed");
  if (demos.empty()) return Error::at("/demonstrations", "at least one demonstration is needed");
  if (auto count = check_demonstration_count(demos.size()); !count) return count.error();
  for (std::size_t i = 0; i < demos.size(); ++i)
    if (auto p = recording_problem(demos[i], dims, "/demonstrations/" + std::to_string(i)))
      return Error::at(std::move(p->where), std::move(p->message));
  return {};
}

Expected<std::shared_ptr<const ProMP>> learn_promp(const std::vector<MovementRecording>& demos, int dims,
                                                   const LearnOptions& options) {
  if (auto ok = check_demonstrations(demos, dims); !ok) return ok.error();
  if (auto problems = basis_problems(options.basis, dims); !problems.empty())
    return Error::at("/basis" + problems.front().where, problems.front().message);
  const int n = options.basis.n;
  const Eigen::Index size = static_cast<Eigen::Index>(n) * dims;
  const auto m = static_cast<Eigen::Index>(demos.size());

  Eigen::MatrixXd weights(size, m);  // one column per demonstration
  Eigen::VectorXd squared_residual = Eigen::VectorXd::Zero(dims);
  double samples = 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const auto& demo = demos[static_cast<std::size_t>(k)];
    const Eigen::MatrixXd phi = options.basis.matrix(demonstration_phases(demo));
    Eigen::MatrixXd gram = phi.transpose() * phi;
    const double lambda = options.ridge * gram.trace() / n + 1e-12;
    gram.diagonal().array() += lambda;
    const Eigen::LLT<Eigen::MatrixXd> llt(gram);
    const Eigen::MatrixXd w = llt.solve(phi.transpose() * demo.points);  // n x dims
    for (int d = 0; d < dims; ++d) weights.col(k).segment(static_cast<Eigen::Index>(d) * n, n) = w.col(d);
    squared_residual += (demo.points - phi * w).colwise().squaredNorm().transpose();
    samples += static_cast<double>(demo.points.rows());
  }
  Eigen::VectorXd mean = weights.rowwise().mean();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(size, size);
  if (m > 1) {
    const Eigen::MatrixXd centred = weights.colwise() - mean;
    cov.noalias() = centred * centred.transpose() / static_cast<double>(m - 1);
  }
  const double lambda_w = options.cov_regulariser * std::max(1.0, cov.trace() / static_cast<double>(size));
  cov.diagonal().array() += lambda_w;
  Eigen::VectorXd noise = (squared_residual / samples).cwiseMax(options.noise_floor);
  return ProMP::create(options.basis, dims, std::move(mean), std::move(cov), std::move(noise));
}

}  // namespace mpseq::primitives
