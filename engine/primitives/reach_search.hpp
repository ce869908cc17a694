#pragma once
// Reachability arithmetic shared by the representations: the distance of a point from a Gaussian
// over its given dimensions, and the search for the phase where that distance is smallest.
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "engine/primitives/point.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::primitives {

inline constexpr int kPhaseGridPoints = 101;

// Distance of p from N(mean, cov), both over p's given dimensions only (in p's order):
// per dimension max_i |p_i - mean_i| / sigma_i (worst_dim = that dimension's library index), or the
// square root of the Mahalanobis form. `phase` of the result is left for the caller.
Reach distance_from(const Point& p, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                    const ReachOptions& options);

// How finely the most likely phase is located: a thousandth of a grid step, far below any phase
// difference that matters to a robot (1e-5 of a 10 s movement is 0.1 ms).
inline constexpr double kPhaseTolerance = 1e-5;

// |diff| / sigma, with a zero-variance dimension at distance 0 when hit exactly and infinite otherwise.
// Inline: the grid search calls it for every phase and dimension.
inline double standardised_distance(double diff, double variance) {
  if (variance > 0.0) return std::abs(diff) / std::sqrt(variance);
  return diff == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
}

// The phase in [0, 1] minimising `at(phase).distance`: a grid of kPhaseGridPoints, then Brent's
// refinement (golden sections and parabolic steps) to kPhaseTolerance in the bracket around the
// first best grid point. The returned Reach carries that phase.
Reach most_likely_phase(const std::function<Reach(double)>& at);
// The same with the grid already searched: `best_on_grid` is the first grid point with the
// smallest distance, its phase i / (kPhaseGridPoints - 1).
Reach most_likely_phase(const Reach& best_on_grid, const std::function<Reach(double)>& at);

// True when every given dimension is a valid index below `dims`, ascending, and the values finite.
bool point_is_valid(const Point& p, int dims);

}  // namespace mpseq::primitives
