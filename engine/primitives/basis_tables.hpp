#pragma once
// The activations of one basis at the phases the primitives read over and over: the
// most-likely-phase grid (computed once, at construction) and evenly spaced trajectory phases
// (computed on first use per sample count, behind a mutex). Immutable to its users and shared by
// a ProMP and every ProMP conditioned from it, so a reach search or a trajectory costs no exp().
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/primitives/basis.hpp"

namespace mpseq::primitives {

class BasisTables {
 public:
  explicit BasisTables(GaussianBasis basis);

  const GaussianBasis& basis() const { return basis_; }
  // kPhaseGridPoints x n: row i at phase i / (kPhaseGridPoints - 1), as most_likely_phase visits them.
  const Eigen::MatrixXd& grid() const { return grid_; }
  // samples x n: row s at phase s / (samples - 1) (0 when samples == 1), as trajectory() samples.
  std::shared_ptr<const Eigen::MatrixXd> evenly_spaced(int samples) const;
  // The activations at z into `out` (n), from the grid when z is one of its phases (bit-identical
  // to GaussianBasis::activations, which computes the same numbers).
  void activations(double z, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  GaussianBasis basis_;
  Eigen::MatrixXd grid_;
  mutable std::mutex mutex_;
  mutable std::vector<std::pair<int, std::shared_ptr<const Eigen::MatrixXd>>> spaced_;
};

}  // namespace mpseq::primitives
