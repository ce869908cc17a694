#pragma once
// One interface over every movement-primitive representation (ProMP, DMP). The evaluation talks
// only to this. Primitives are immutable: conditioning returns a new one.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/primitives/point.hpp"

namespace mpseq::primitives {

enum class Metric { per_dimension, mahalanobis };

struct ReachOptions {
  double k_sigma = 2.0;
  Metric metric = Metric::per_dimension;
};

// The answer of reachable(a, p): the phase tested (given, or the most likely one found), the
// distance there in standard deviations (max |z_i| per dimension, or Mahalanobis), and the verdict.
struct Reach {
  double phase = 0.0;
  double distance = 0.0;
  bool reachable = false;
  int worst_dim = -1;  // per-dimension metric: the dimension with the largest |z|
};

// Mean and standard deviation per dimension at each phase.
struct Trajectory {
  std::vector<double> phase;
  Eigen::MatrixXd mean;  // phases × dims
  Eigen::MatrixXd std;   // phases × dims
};

class Primitive {
 public:
  virtual ~Primitive() = default;
  virtual std::string_view type() const = 0;  // "promp", "dmp"
  virtual int dims() const = 0;

  // Distribution of the full state at a phase in [0, 1], observation noise included.
  virtual Gaussian state(double phase) const = 0;
  // reachable(a, p) at a given phase, or at the most likely phase when `phase` is empty.
  virtual Reach reach(const Point& p, std::optional<double> phase, const ReachOptions& options) const = 0;
  // The primitive conditioned to pass through p at `phase`.
  virtual Expected<std::shared_ptr<const Primitive>> condition(const Point& p, double phase) const = 0;
  // endpoint(a): the mean at phase 1.
  virtual Eigen::VectorXd endpoint() const = 0;
  // The mean at phase 0, where the primitive starts (state(0).mean, without its covariance).
  virtual Eigen::VectorXd startpoint() const { return state(0.0).mean; }
  // At `samples` phases evenly spaced on [0, 1] (evenly_spaced_phases).
  virtual Trajectory trajectory(int samples) const = 0;
  // At the given phases in [0, 1], in their order: a controller's own time steps. At evenly spaced
  // phases the same bits as trajectory(samples).
  virtual Trajectory trajectory_at(const std::vector<double>& phases) const = 0;
  // One movement drawn from the primitive at `samples` phases evenly spaced on [0, 1]
  // (samples x dims), reproducible from `seed` on any machine. Without observation noise: a
  // smooth movement. The default, for a representation without a distribution, is its mean.
  virtual Eigen::MatrixXd sample(std::uint64_t seed, int samples) const {
    (void)seed;
    return trajectory(samples).mean;
  }
};

using PrimitivePtr = std::shared_ptr<const Primitive>;

// s / (samples - 1) for s = 0 .. samples - 1 (one phase, 0, when samples == 1): the phases of
// trajectory(samples) and sample(seed, samples).
inline std::vector<double> evenly_spaced_phases(int samples) {
  std::vector<double> phases(static_cast<std::size_t>(std::max(samples, 1)));
  for (int s = 0; s < samples; ++s)
    phases[static_cast<std::size_t>(s)] = samples == 1 ? 0.0 : static_cast<double>(s) / (samples - 1);
  return phases;
}

}  // namespace mpseq::primitives
