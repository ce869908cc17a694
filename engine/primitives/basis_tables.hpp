#pragma once
// The activations of one basis at the phases the primitives read over and over, all computed at
// construction: the most-likely-phase grid and evenly spaced trajectory phases at each sample count
// it is built with (preparation.hpp decides which). Immutable, and shared by a ProMP and every ProMP
// conditioned from it, so a reach search or a trajectory at a prepared count costs no exp(); any
// other count is computed by the caller into scratch of its own.
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/primitives/basis.hpp"

namespace mpseq::primitives {

class BasisTables {
 public:
  // Throws std::length_error for a basis outside 1..kMaxBasisFunctions (the activation buffer's size).
  explicit BasisTables(GaussianBasis basis, const std::vector<int>& sample_counts = {});

  const GaussianBasis& basis() const { return basis_; }
  // kPhaseGridPoints x n: row i at phase i / (kPhaseGridPoints - 1), as most_likely_phase visits them.
  const Eigen::MatrixXd& grid() const { return grid_; }
  // samples x n: row s at phase s / (samples - 1) (0 when samples == 1), as trajectory() samples:
  // the table built for that count, else computed into `scratch` and returned from there.
  const Eigen::MatrixXd& evenly_spaced(int samples, Eigen::MatrixXd& scratch) const;
  // The table built for `samples` (the grid for kPhaseGridPoints), or null.
  const Eigen::MatrixXd* table(int samples) const;
  // The sample counts built besides the grid, in the order given.
  std::vector<int> sample_counts() const;
  // The activations at z into `out` (n), from the grid when z is one of its phases (bit-identical
  // to GaussianBasis::activations, which computes the same numbers).
  void activations(double z, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  GaussianBasis basis_;
  Eigen::MatrixXd grid_;
  std::vector<std::pair<int, Eigen::MatrixXd>> spaced_;
};

// samples x n activations at evenly spaced phases, computed (what BasisTables tabulates).
Eigen::MatrixXd evenly_spaced_activations(const GaussianBasis& basis, int samples);

}  // namespace mpseq::primitives
