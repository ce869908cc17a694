#pragma once
// Learning primitives from demonstrations. Each demonstration's time is normalised to phase [0, 1]
// (evenly spaced when no time is given); demonstrations may have different lengths.
//
// ProMP: per demonstration and dimension, ridge regression of the samples on the basis,
//   w = (Phi^T Phi + lambda_r I)^-1 Phi^T y,  lambda_r = ridge * tr(Phi^T Phi) / n;
// the weight mean is the average of the demonstrations' weights and the covariance
//   Sigma_w = S + lambda_w I,  S the sample covariance (0 for one demonstration),
//   lambda_w = cov_regulariser * max(1, tr(S) / N),
// so Sigma_w is positive definite even for one demonstration; the observation noise per dimension
// is the mean squared regression residual, at least noise_floor.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/expected.hpp"
#include "engine/primitives/basis.hpp"
#include "engine/primitives/promp.hpp"

namespace mpseq::primitives {

// A recorded movement a primitive is learned from (a demonstration: the robot guided by hand, or
// any trajectory of its state).
struct MovementRecording {
  Eigen::VectorXd time;    // one stamp per sample, strictly increasing; empty: evenly spaced
  Eigen::MatrixXd points;  // samples x dims
};

struct LearnOptions {
  GaussianBasis basis;
  double ridge = 1e-6;
  double cov_regulariser = 1e-6;
  double noise_floor = 1e-8;
};

// Phases in [0, 1] of a demonstration's samples.
Eigen::VectorXd demonstration_phases(const MovementRecording& demo);

// What is wrong with one demonstration in `dims` dimensions, at `where` (its pointer) + "/points"
// or "/time…": fewer than 2 samples, a size mismatch, non-finite values or time that does not
// increase strictly; nothing when it can be learned from. The only check of a demonstration:
// check_demonstrations and the readers of a learning request call it.
std::optional<Problem> recording_problem(const MovementRecording& demo, int dims, const std::string& where);

// More than limits::kMaxDemonstrations demonstrations is limit_exceeded at "/demonstrations": the
// only check of that limit, which a reader calls before it reads the demonstrations.
Expected<void> check_demonstration_count(std::size_t count);

// Fails (invalid_input, naming the demonstration) on no dimension, no demonstration, the first
// demonstration recording_problem finds wrong, or limit_exceeded on too many.
Expected<void> check_demonstrations(const std::vector<MovementRecording>& demos, int dims);

Expected<std::shared_ptr<const ProMP>> learn_promp(const std::vector<MovementRecording>& demos, int dims,
                                                   const LearnOptions& options);

}  // namespace mpseq::primitives
