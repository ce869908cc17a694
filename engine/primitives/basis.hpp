#pragma once
// The common ProMP basis: n normalised Gaussians per dimension with centres evenly spaced on [0, 1]
// and width h = -1 / (8 n^2 ln overlap), so neighbouring activations cross at `overlap`-ish heights.
#include <Eigen/Core>

namespace mpseq::primitives {

inline constexpr int kMaxBasisFunctions = 200;  // per dimension; documented limit
inline constexpr double kDefaultOverlap = 0.7;

// The activations at one phase, kept on the stack (n <= kMaxBasisFunctions): the reach search and
// conditioning compute one per step and would otherwise allocate each time.
using Activations = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBasisFunctions, 1>;

struct GaussianBasis {
  int n = 10;
  double overlap = kDefaultOverlap;  // in (0, 1)

  double width() const;  // h, the variance of each Gaussian
  double centre(int i) const;
  // The n activations at phase z (clamped to [0, 1]), normalised to sum to 1.
  Eigen::VectorXd activations(double z) const;
  void activations(double z, Eigen::Ref<Eigen::VectorXd> out) const;
  // One row of activations per phase (phases × n).
  Eigen::MatrixXd matrix(const Eigen::VectorXd& phases) const;
};

}  // namespace mpseq::primitives
