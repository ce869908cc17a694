#pragma once
// Probabilistic movement primitive (Paraschos et al.): weights w ~ N(mean, cov) over all dimensions
// jointly, dimension-major (all n weights of dimension 0 first); the state at phase z is
// y_z ~ N(Psi_z mean, Psi_z cov Psi_z^T + diag(noise)) where row i of Psi_z holds the basis
// activations in dimension i's block and zeros elsewhere.
#include <memory>

#include <Eigen/Core>

#include "engine/core/expected.hpp"
#include "engine/primitives/basis.hpp"
#include "engine/primitives/basis_tables.hpp"
#include "engine/primitives/primitive.hpp"
#include "engine/primitives/weight_covariance.hpp"

namespace mpseq::primitives {

class ProMP final : public Primitive {
 public:
  // Checks sizes, finiteness, a symmetric PSD covariance and non-negative noise (one per dimension).
  static Expected<std::shared_ptr<const ProMP>> create(GaussianBasis basis, int dims, Eigen::VectorXd mean,
                                                       Eigen::MatrixXd cov, Eigen::VectorXd noise);

  std::string_view type() const override { return "promp"; }
  int dims() const override { return dims_; }
  Gaussian state(double phase) const override;
  Reach reach(const Point& p, std::optional<double> phase, const ReachOptions& options) const override;
  Expected<std::shared_ptr<const Primitive>> condition(const Point& p, double phase) const override;
  Eigen::VectorXd endpoint() const override;
  Eigen::VectorXd startpoint() const override;
  Trajectory trajectory(int samples) const override;
  Trajectory trajectory_at(const std::vector<double>& phases) const override;
  // Weights drawn from N(mean, cov) through a Cholesky factor, then Phi w at each phase.
  Eigen::MatrixXd sample(std::uint64_t seed, int samples) const override;

  // The same primitive built with its derived data (preparation.hpp): basis tables at the grid and
  // `sample_counts`, its covariance's variances there, and the start update (a full point at phase
  // 0 with its own noise) with the variances of the covariance it leads to. Every answer has the
  // bits of this primitive's; only the work moves here.
  std::shared_ptr<const ProMP> prepared(const std::vector<int>& sample_counts) const;

  // The same conditioning with the concrete type, for callers that chain many updates.
  Expected<std::shared_ptr<const ProMP>> condition_promp(const Point& p, double phase) const;
  // Mean and covariance (noise included) of the given dimensions only, in the point's order.
  Gaussian marginal(const std::vector<int>& given, double phase) const;
  // The same with only the variances filled in (off-diagonal entries 0) when `diagonal_only`.
  Gaussian marginal(const std::vector<int>& given, double phase, bool diagonal_only) const;

  const GaussianBasis& basis() const { return basis_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& cov() const { return cov_->matrix(); }
  const Eigen::VectorXd& noise() const { return noise_; }

  // Trusted construction (inputs already validated); use create() for anything from outside.
  ProMP(GaussianBasis basis, int dims, Eigen::VectorXd mean, Eigen::MatrixXd cov, Eigen::VectorXd noise);
  // The same sharing the basis tables of a ProMP with this basis (conditioning keeps them).
  ProMP(std::shared_ptr<const BasisTables> tables, int dims, Eigen::VectorXd mean, Eigen::MatrixXd cov,
        Eigen::VectorXd noise);
  // The same with a covariance (and what is derived from it) shared with other ProMPs.
  ProMP(std::shared_ptr<const BasisTables> tables, int dims, Eigen::VectorXd mean,
        std::shared_ptr<const WeightCovariance> cov, Eigen::VectorXd noise);

 private:
  // phi^T mu_dim for activations phi[k * stride], summed in the column kernel's order (ascending k),
  // so a mean at one phase has the bits of the tabulated means there.
  double mean_along(const double* phi, Eigen::Index stride, int dim) const {
    const Eigen::Index offset = static_cast<Eigen::Index>(dim) * basis_.n;
    double acc = 0.0;
    for (int k = 0; k < basis_.n; ++k) acc = acc + phi[k * stride] * mean_[offset + k];
    return acc;
  }
  // The mean of every dimension at row `row` of a table of activations (phases x n).
  Eigen::VectorXd mean_at_row(const Eigen::MatrixXd& table, Eigen::Index row) const;
  // The per-dimension distance of p at one phase: mean_and_variance(j) gives dimension j's (of p's
  // list) mean and variance including noise. What distance_from computes for that metric.
  template <class MeanAndVariance>
  static Reach per_dimension_reach(const Point& p, double k_sigma, MeanAndVariance&& mean_and_variance);
  // Mean and the given covariance entries (only variances when `diagonal_only`) at activations phi.
  void marginal_into(const std::vector<int>& given, const Activations& phi, bool diagonal_only,
                     Gaussian& g) const;
  // Sigma' and its factors for a point on p's dimensions at activations phi; an empty
  // `conditioned` when the innovation covariance does not factorise even with jitter.
  CovarianceUpdate covariance_update(const Point& p, const Activations& phi) const;
  // The first most-likely-phase grid point with the smallest distance (phase set), all grid points
  // computed at once from the tabulated activations and variances.
  Reach best_on_grid(const Point& p, const ReachOptions& options) const;

  GaussianBasis basis_;
  std::shared_ptr<const BasisTables> tables_;  // immutable after construction; shared
  int dims_;
  Eigen::VectorXd mean_;
  std::shared_ptr<const WeightCovariance> cov_;
  Eigen::VectorXd noise_;
};

}  // namespace mpseq::primitives
