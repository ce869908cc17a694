#pragma once
// Checks and repairs shared by every Gaussian in the primitives: is a matrix a valid covariance,
// and keeping one valid after an update that rounding may push slightly outside the PSD cone.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "engine/core/random.hpp"
#include "engine/primitives/vector_path.hpp"

namespace mpseq::primitives {

// Relative tolerances: entries are compared against the largest magnitude in the matrix.
inline constexpr double kSymmetryTolerance = 1e-9;
inline constexpr double kPsdTolerance = 1e-9;

// Empty when `cov` is finite, square, symmetric and positive semi-definite (checked by a pivoted
// LDLT factorisation, not by looking at the diagonal, after a Cholesky factorisation that settles
// the positive definite ones faster); otherwise what is wrong with it.
std::optional<std::string> covariance_problem(const Eigen::MatrixXd& cov);

// Makes `cov` exactly symmetric from its lower triangle and removes negative variance left by
// rounding: a negative diagonal entry becomes 0 together with its row and column (a variance of
// zero admits no covariance), which is what the exact result would have been.
void symmetrise_from_lower(Eigen::MatrixXd& cov);

// cov - b b^T (b: N x d, d small) for a symmetric `cov`, exactly symmetric, with negative variance
// repaired as symmetrise_from_lower does. One pass over the lower triangle in column panels: each
// panel is copied, updated and mirrored while it is in cache, with no packing (d is tiny). The sums
// are fused multiply-adds, so every `path` gives the same bits: avx tiles on a CPU with FMA, scalar
// std::fma otherwise (sse2 runs the scalar loop); the default is the widest.
Eigen::MatrixXd subtract_outer_product(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& b,
                                       VectorPath path = widest_vector_path());

// mean + L xi with L L^T = cov (plus a jitter of 1e-12 of the largest variance, so a PSD but
// singular covariance factorises) and xi standard normal from `rng`.
Eigen::VectorXd draw_gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov, Random& rng);

}  // namespace mpseq::primitives
