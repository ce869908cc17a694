#include "engine/primitives/dmp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "engine/primitives/covariance.hpp"
#include "engine/primitives/promp.hpp"
#include "engine/primitives/reach_search.hpp"

namespace mpseq::primitives {

namespace {

constexpr double kEndpointPhaseTolerance = 1e-9;

// Conditions a d-dimensional Gaussian region on the given dimensions of p, observed with
// variance `noise[i]` (or the point's own noise), by a Cholesky solve.
Expected<Gaussian> condition_region(const Gaussian& region, const Point& p, const Eigen::VectorXd& noise) {
  const auto m = static_cast<Eigen::Index>(p.size());
  const Eigen::Index d = region.mean.size();
  Eigen::MatrixXd cross(d, m);  // Sigma Psi^T: the given columns
  Eigen::MatrixXd s(m, m);
  Eigen::VectorXd residual(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const int dj = p.dims[static_cast<std::size_t>(j)];
    cross.col(j) = region.cov.col(dj);
    residual[j] = p.values[j] - region.mean[dj];
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index k = 0; k < m; ++k) s(j, k) = cross(p.dims[static_cast<std::size_t>(j)], k);
    s(j, j) += p.noise ? *p.noise : noise[p.dims[static_cast<std::size_t>(j)]];
  }
  s = 0.5 * (s + s.transpose()).eval();
  Eigen::LLT<Eigen::MatrixXd> llt(s);
  const double scale = std::max(s.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  for (double jitter = 1e-14; llt.info() != Eigen::Success && jitter < 1.0; jitter *= 100.0) {
    Eigen::MatrixXd sj = s;
    sj.diagonal().array() += jitter * scale;
    llt.compute(sj);
  }
  if (llt.info() != Eigen::Success)
    return Error{ErrorCode::internal, "conditioning the DMP region failed", {}};
  const Eigen::MatrixXd b_t = llt.matrixL().solve(cross.transpose());
  Gaussian out{region.mean + b_t.transpose() * llt.matrixL().solve(residual), region.cov};
  out.cov.selfadjointView<Eigen::Lower>().rankUpdate(b_t.transpose(), -1.0);
  symmetrise_from_lower(out.cov);
  return out;
}

}  // namespace

double dmp_gate(const DmpGains& gains, double phase) {
  const double end = std::exp(-gains.alpha_phase);
  return (std::exp(-gains.alpha_phase * phase) - end) / (1.0 - end);
}

DMP::DMP(GaussianBasis basis, DmpGains gains, Eigen::VectorXd weights, Gaussian start, Gaussian goal,
         Eigen::VectorXd noise)
    : basis_(basis),
      gains_(gains),
      weights_(std::move(weights)),
      start_(std::move(start)),
      goal_(std::move(goal)),
      noise_(std::move(noise)) {
  mean_rollout_ = rollout(start_.mean, goal_.mean);
}

Expected<std::shared_ptr<const DMP>> DMP::create(GaussianBasis basis, DmpGains gains, Eigen::VectorXd weights,
                                                 Gaussian start, Gaussian goal, Eigen::VectorXd noise) {
  const Eigen::Index d = noise.size();
  if (auto problems = basis_problems(basis, d); !problems.empty())
    return Error::at("/basis" + problems.front().where, problems.front().message);
  if (d < 1) return Error::at("", "a primitive needs at least one dimension");
  for (auto [value, name] : {std::pair{gains.stiffness, "/stiffness"}, std::pair{gains.damping, "/damping"},
                             std::pair{gains.alpha_phase, "/alpha_phase"}})
    if (!(std::isfinite(value) && value > 0.0)) return Error::at(name, "must be a finite number > 0");
  if (weights.size() != basis.n * d) return Error::at("/weights", "must have n * dims entries");
  if (!weights.allFinite()) return Error::at("/weights", "must be finite");
  for (auto [region, name] :
       {std::pair{&start, std::string("/start")}, std::pair{&goal, std::string("/goal")}}) {
    if (region->mean.size() != d) return Error::at(name + "/mean", "must have one entry per dimension");
    if (!region->mean.allFinite()) return Error::at(name + "/mean", "must be finite");
    if (region->cov.rows() != d || region->cov.cols() != d)
      return Error::at(name + "/cov", "must be dims x dims");
    if (auto problem = covariance_problem(region->cov))
      return Error::at(name + "/cov", "covariance " + *problem);
    region->cov = 0.5 * (region->cov + region->cov.transpose()).eval();
  }
  for (Eigen::Index i = 0; i < d; ++i)
    if (!(std::isfinite(noise[i]) && noise[i] >= 0.0)) return Error::at("/noise", "must be finite and >= 0");
  return std::make_shared<const DMP>(basis, gains, std::move(weights), std::move(start), std::move(goal),
                                     std::move(noise));
}

Eigen::MatrixXd DMP::rollout(const Eigen::VectorXd& y0, const Eigen::VectorXd& g) const {
  const Eigen::Index d = y0.size();
  const int n = basis_.n;
  const double dz = 1.0 / kDmpRolloutSteps;
  Eigen::MatrixXd out(kDmpRolloutSteps + 1, d);
  Eigen::VectorXd y = y0, v = Eigen::VectorXd::Zero(d), phi(n);
  out.row(0) = y.transpose();
  const double k = gains_.stiffness, damping = gains_.damping;
  for (int step = 0; step < kDmpRolloutSteps; ++step) {
    const double z = step * dz;
    const double s = dmp_gate(gains_, z);
    basis_.activations(z, phi);
    for (Eigen::Index i = 0; i < d; ++i) {
      const double f = s * phi.dot(weights_.segment(i * n, n));
      const double acc = k * (g[i] - y[i]) - damping * v[i] - k * (g[i] - y0[i]) * s + k * f;
      v[i] += dz * acc;  // semi-implicit Euler: velocity first, then position with the new velocity
      y[i] += dz * v[i];
    }
    out.row(step + 1) = y.transpose();
  }
  return out;
}

Eigen::VectorXd DMP::mean_at(double phase) const {
  const double z = std::clamp(phase, 0.0, 1.0);
  const double x = z * kDmpRolloutSteps;
  const int i = std::min(static_cast<int>(x), kDmpRolloutSteps - 1);
  const double t = x - i;
  Eigen::VectorXd m = (1.0 - t) * mean_rollout_.row(i).transpose() + t * mean_rollout_.row(i + 1).transpose();
  // The rollout ends within a hair of the goal; a correction linear in phase makes it end exactly there.
  m += z * (goal_.mean - mean_rollout_.row(kDmpRolloutSteps).transpose());
  return m;
}

Gaussian DMP::state(double phase) const {
  const double z = std::clamp(phase, 0.0, 1.0);
  Gaussian g{mean_at(z), (1.0 - z) * start_.cov + z * goal_.cov};
  g.cov.diagonal() += noise_;
  return g;
}

Reach DMP::reach(const Point& p, std::optional<double> phase, const ReachOptions& options) const {
  if (!point_is_valid(p, dims())) {
    Reach bad;
    bad.distance = std::numeric_limits<double>::infinity();
    bad.phase = phase.value_or(0.0);
    return bad;
  }
  auto at = [&](double z) {
    const Gaussian full = state(z);
    const auto m = static_cast<Eigen::Index>(p.size());
    Eigen::VectorXd mean(m);
    Eigen::MatrixXd cov(m, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      mean[j] = full.mean[p.dims[static_cast<std::size_t>(j)]];
      for (Eigen::Index k = 0; k < m; ++k)
        cov(j, k) = full.cov(p.dims[static_cast<std::size_t>(j)], p.dims[static_cast<std::size_t>(k)]);
    }
    Reach r = distance_from(p, mean, cov, options);
    r.phase = z;
    return r;
  };
  if (phase) return at(std::clamp(*phase, 0.0, 1.0));
  return most_likely_phase(at);
}

Expected<std::shared_ptr<const Primitive>> DMP::condition(const Point& p, double phase) const {
  if (!point_is_valid(p, dims()))
    return Error::invalid(
        "the point must give valid, ascending dimensions with finite values and noise >= 0");
  if (!(phase >= 0.0 && phase <= 1.0)) return Error::invalid("the phase must be in [0, 1]");
  const bool at_start = phase <= kEndpointPhaseTolerance, at_goal = phase >= 1.0 - kEndpointPhaseTolerance;
  if (!at_start && !at_goal)
    return Error::invalid(
        "a DMP can be conditioned only at phase 0 (its start) or phase 1 (its goal), not at " +
        std::to_string(phase));
  if (p.size() == 0) return std::shared_ptr<const Primitive>(std::make_shared<const DMP>(*this));
  auto region = condition_region(at_start ? start_ : goal_, p, noise_);
  if (!region) return region.take_error();
  return std::shared_ptr<const Primitive>(
      std::make_shared<const DMP>(basis_, gains_, weights_, at_start ? std::move(region).value() : start_,
                                  at_goal ? std::move(region).value() : goal_, noise_));
}

Eigen::VectorXd DMP::endpoint() const {
  return mean_at(1.0);
}

Trajectory DMP::trajectory(int samples) const {
  return trajectory_at(evenly_spaced_phases(samples));
}

Trajectory DMP::trajectory_at(const std::vector<double>& phases) const {
  const auto rows = static_cast<Eigen::Index>(phases.size());
  Trajectory t;
  t.phase = phases;
  t.mean.resize(rows, dims());
  t.std.resize(rows, dims());
  for (Eigen::Index s = 0; s < rows; ++s) {
    const Gaussian g = state(phases[static_cast<std::size_t>(s)]);
    t.mean.row(s) = g.mean.transpose();
    t.std.row(s) = g.cov.diagonal().cwiseMax(0.0).cwiseSqrt().transpose();
  }
  return t;
}

Eigen::MatrixXd DMP::sample(std::uint64_t seed, int samples) const {
  samples = std::max(samples, 1);
  Random rng(seed);
  const Eigen::VectorXd y0 = draw_gaussian(start_.mean, start_.cov, rng);
  const Eigen::VectorXd g = draw_gaussian(goal_.mean, goal_.cov, rng);
  const Eigen::MatrixXd run = rollout(y0, g);
  Eigen::MatrixXd out(samples, dims());
  for (int s = 0; s < samples; ++s) {
    const double x = (samples == 1 ? 0.0 : static_cast<double>(s) / (samples - 1)) * kDmpRolloutSteps;
    const int i = std::min(static_cast<int>(x), kDmpRolloutSteps - 1);
    const double t = x - i;
    out.row(s) = (1.0 - t) * run.row(i) + t * run.row(i + 1);
  }
  // The same end correction as the mean, so a sample ends exactly at its drawn goal.
  const Eigen::RowVectorXd end_error = g.transpose() - run.row(kDmpRolloutSteps);
  for (int s = 0; s < samples; ++s) out.row(s) += (samples == 1 ? 0.0 : static_cast<double>(s) / (samples - 1)) * end_error;
  return out;
}

}  // namespace mpseq::primitives
