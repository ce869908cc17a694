#pragma once
// Dynamic movement primitive behind the same interface as the ProMP. Per dimension, over phase
// z = t / tau in [0, 1] with tau = 1 (the demonstration's duration), the transformation system of
// Hoffmann et al. (2009), which generalises to any start y0 and goal g (also g = y0):
//   y'' = K (g - y) - D y' - K (g - y0) s + K f(z),   f(z) = s(z) * sum_i phi_i(z) w_i,
// with the phase gate s(z) = (exp(-alpha_s z) - exp(-alpha_s)) / (1 - exp(-alpha_s)), the canonical
// system's exponential decay shifted to end exactly at 0, so at z = 1 only the spring towards g acts;
// phi is the normalised Gaussian basis on [0, 1]. The rollout ends within ~1% of the movement of g
// (the spring's lag); the mean adds a correction linear in phase so that it ends exactly at g.
//
// Reachability rule (a DMP alone is deterministic, so its spread comes from the demonstrations):
// the starts and goals of the demonstrations give Gaussian regions N(start) and N(goal); at phase z
// the state is N(rollout(z), (1 - z) Cov(start) + z Cov(goal) + diag(noise)), where rollout is the
// DMP run from the start mean to the goal mean and noise is the demonstrations' spread around their
// own rollouts. So a point at phase 0 is tested against the start region, at phase 1 against the
// goal region, and in between against the interpolated spread around the trajectory.
// Conditioning at phase 0 conditions the start region on the point, at phase 1 the goal region;
// any other phase is refused with a clear error.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/core/expected.hpp"
#include "engine/primitives/basis.hpp"
#include "engine/primitives/learning.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::primitives {

struct DmpGains {
  double stiffness = 625.0;  // K = alpha * beta with alpha = 50, beta = alpha / 4: critically damped
  double damping = 50.0;     // D = alpha
  double alpha_phase = 4.605170185988091;  // exp(-alpha_phase) = 0.01
};

// s(z): 1 at the start, 0 at the end.
double dmp_gate(const DmpGains& gains, double phase);

inline constexpr int kDmpRolloutSteps = 1000;  // integration steps over z in [0, 1]

class DMP final : public Primitive {
 public:
  // Checks sizes, finiteness, gains > 0, PSD start and goal covariances and non-negative noise.
  static Expected<std::shared_ptr<const DMP>> create(GaussianBasis basis, DmpGains gains,
                                                     Eigen::VectorXd weights, Gaussian start, Gaussian goal,
                                                     Eigen::VectorXd noise);

  std::string_view type() const override { return "dmp"; }
  int dims() const override { return static_cast<int>(noise_.size()); }
  Gaussian state(double phase) const override;
  Reach reach(const Point& p, std::optional<double> phase, const ReachOptions& options) const override;
  Expected<std::shared_ptr<const Primitive>> condition(const Point& p, double phase) const override;
  Eigen::VectorXd endpoint() const override;
  Trajectory trajectory(int samples) const override;
  Trajectory trajectory_at(const std::vector<double>& phases) const override;
  // Start and goal drawn from their regions, then the DMP run between them.
  Eigen::MatrixXd sample(std::uint64_t seed, int samples) const override;

  const GaussianBasis& basis() const { return basis_; }
  const DmpGains& gains() const { return gains_; }
  const Eigen::VectorXd& weights() const { return weights_; }  // dimension-major, n per dimension
  const Gaussian& start() const { return start_; }
  const Gaussian& goal() const { return goal_; }
  const Eigen::VectorXd& noise() const { return noise_; }

  // The DMP run from y0 to g (every dimension) at kDmpRolloutSteps + 1 evenly spaced phases.
  Eigen::MatrixXd rollout(const Eigen::VectorXd& y0, const Eigen::VectorXd& g) const;

  DMP(GaussianBasis basis, DmpGains gains, Eigen::VectorXd weights, Gaussian start, Gaussian goal,
      Eigen::VectorXd noise);

 private:
  Eigen::VectorXd mean_at(double phase) const;

  GaussianBasis basis_;
  DmpGains gains_;
  Eigen::VectorXd weights_;
  Gaussian start_, goal_;
  Eigen::VectorXd noise_;
  Eigen::MatrixXd mean_rollout_;  // (steps + 1) x dims, from start mean to goal mean
};

// Learns a DMP: per demonstration and dimension the forcing term's weights by ridge regression
// on the target f(z) = (y'' + D y')/K - (g - y) + (g - y0) s(z) (finite differences in phase),
// their average as the DMP's weights; start and goal regions are the mean and covariance of the
// demonstrations' first and last samples plus lambda I (lambda = cov_regulariser * max(1, tr/d)).
Expected<std::shared_ptr<const DMP>> learn_dmp(const std::vector<MovementRecording>& demos, int dims,
                                               const LearnOptions& options, DmpGains gains = {});

}  // namespace mpseq::primitives
