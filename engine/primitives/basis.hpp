#pragma once
// The common ProMP basis: n normalised Gaussians per dimension with centres evenly spaced on [0, 1]
// and width h = -1 / (8 n^2 ln overlap), so neighbouring activations cross at `overlap`-ish heights.
#include <vector>

#include <Eigen/Core>

#include "engine/core/error.hpp"
#include "engine/primitives/limits.hpp"

namespace mpseq::primitives {

inline constexpr double kDefaultOverlap = 0.7;

// The activations at one phase, kept on the stack (n <= limits::kMaxBasisFunctions): the reach search and
// conditioning compute one per step and would otherwise allocate each time.
using Activations = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, limits::kMaxBasisFunctions, 1>;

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

// What is wrong with a basis for a primitive over `dims` dimensions, located within the basis
// object ("/n", "/overlap"): 1 <= n <= limits::kMaxBasisFunctions, overlap in (0, 1) and
// n * dims <= limits::kMaxWeights. Empty when it is fine. Every reader and constructor of a
// primitive asks this one check; a reader prefixes its own pointer ("/basis").
std::vector<Problem> basis_problems(const GaussianBasis& basis, long long dims);

}  // namespace mpseq::primitives
