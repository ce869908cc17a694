#include "engine/primitives/basis.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mpseq::primitives {

std::vector<Problem> basis_problems(const GaussianBasis& basis, long long dims) {
  std::vector<Problem> problems;
  const bool n_fits = basis.n >= 1 && basis.n <= limits::kMaxBasisFunctions;
  if (!n_fits)
    problems.push_back(
        {"/n", "must be an integer between 1 and " + std::to_string(limits::kMaxBasisFunctions)});
  if (!(basis.overlap > 0.0 && basis.overlap < 1.0)) problems.push_back({"/overlap", "must be in (0, 1)"});
  if (n_fits && basis.n * dims > limits::kMaxWeights)
    problems.push_back({"/n", "n * dims = " + std::to_string(basis.n * dims) + " exceeds the limit of " +
                                  std::to_string(limits::kMaxWeights)});
  return problems;
}

double GaussianBasis::width() const {
  return -1.0 / (8.0 * static_cast<double>(n) * static_cast<double>(n) * std::log(overlap));
}

double GaussianBasis::centre(int i) const {
  return n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
}

void GaussianBasis::activations(double z, Eigen::Ref<Eigen::VectorXd> out) const {
  z = std::clamp(z, 0.0, 1.0);
  const double h = width();
  // Subtract the largest exponent before exp so narrow bases cannot underflow to an all-zero row.
  double max_exponent = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const double d = z - centre(i);
    out[i] = -d * d / (2.0 * h);
    max_exponent = std::max(max_exponent, out[i]);
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    out[i] = std::exp(out[i] - max_exponent);
    sum += out[i];
  }
  out /= sum;
}

Eigen::VectorXd GaussianBasis::activations(double z) const {
  Eigen::VectorXd out(n);
  activations(z, out);
  return out;
}

Eigen::MatrixXd GaussianBasis::matrix(const Eigen::VectorXd& phases) const {
  Eigen::MatrixXd m(phases.size(), n);
  Eigen::VectorXd row(n);
  for (Eigen::Index t = 0; t < phases.size(); ++t) {
    activations(phases[t], row);
    m.row(t) = row.transpose();
  }
  return m;
}

}  // namespace mpseq::primitives
