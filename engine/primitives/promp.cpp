#include "engine/primitives/promp.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "engine/primitives/column_combination.hpp"
#include "engine/primitives/covariance.hpp"
#include "engine/primitives/quadratic_forms.hpp"
#include "engine/primitives/reach_search.hpp"

namespace mpseq::primitives {

template <class MeanAndVariance>
Reach ProMP::per_dimension_reach(const Point& p, double k_sigma, MeanAndVariance&& mean_and_variance) {
  Reach r;
  const Eigen::Index m = static_cast<Eigen::Index>(p.size());
  double worst = m == 0 ? 0.0 : -1.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto [mean, variance] = mean_and_variance(j);
    const double zj = standardised_distance(p.values[j] - mean, variance);
    if (zj > worst) {
      worst = zj;
      r.worst_dim = p.dims[static_cast<std::size_t>(j)];
    }
  }
  r.distance = worst;
  r.reachable = m == 0 || worst <= k_sigma;
  return r;
}

ProMP::ProMP(GaussianBasis basis, int dims, Eigen::VectorXd mean, Eigen::MatrixXd cov, Eigen::VectorXd noise)
    : ProMP(std::make_shared<const BasisTables>(basis), dims, std::move(mean), std::move(cov), std::move(noise)) {}

ProMP::ProMP(std::shared_ptr<const BasisTables> tables, int dims, Eigen::VectorXd mean, Eigen::MatrixXd cov,
             Eigen::VectorXd noise)
    : basis_(tables->basis()),
      tables_(std::move(tables)),
      dims_(dims),
      mean_(std::move(mean)),
      cov_(std::make_shared<const WeightCovariance>(std::move(cov))),
      noise_(std::move(noise)) {}

ProMP::ProMP(std::shared_ptr<const BasisTables> tables, int dims, Eigen::VectorXd mean,
             std::shared_ptr<const WeightCovariance> cov, Eigen::VectorXd noise)
    : basis_(tables->basis()),
      tables_(std::move(tables)),
      dims_(dims),
      mean_(std::move(mean)),
      cov_(std::move(cov)),
      noise_(std::move(noise)) {}

Expected<std::shared_ptr<const ProMP>> ProMP::create(GaussianBasis basis, int dims, Eigen::VectorXd mean,
                                                     Eigen::MatrixXd cov, Eigen::VectorXd noise) {
  if (auto problems = basis_problems(basis, dims); !problems.empty())
    return Error::at("/basis" + problems.front().where, problems.front().message);
  if (dims < 1) return Error::at("", "a primitive needs at least one dimension");
  const long long weights = static_cast<long long>(basis.n) * dims;
  if (mean.size() != weights)
    return Error::at("/mean", "must have n * dims = " + std::to_string(weights) + " entries");
  if (!mean.allFinite()) return Error::at("/mean", "must be finite");
  if (cov.rows() != weights || cov.cols() != weights)
    return Error::at("/cov", "must be " + std::to_string(weights) + " x " + std::to_string(weights));
  if (auto problem = covariance_problem(cov)) return Error::at("/cov", *problem);
  if (noise.size() != dims) return Error::at("/noise", "must have one entry per dimension");
  for (Eigen::Index i = 0; i < noise.size(); ++i)
    if (!(std::isfinite(noise[i]) && noise[i] >= 0.0)) return Error::at("/noise", "must be finite and >= 0");
  // Store the symmetric part exactly so every later update starts from a symmetric matrix.
  Eigen::MatrixXd sym = 0.5 * (cov + cov.transpose());
  return std::make_shared<const ProMP>(basis, dims, std::move(mean), std::move(sym), std::move(noise));
}

std::shared_ptr<const ProMP> ProMP::prepared(const std::vector<int>& sample_counts) const {
  auto tables = std::make_shared<const BasisTables>(basis_, sample_counts);
  // The start update as condition_promp computes it on a full point at phase 0 (the values do not
  // enter the covariance), on tables of the same basis (the same activations).
  std::vector<int> all(static_cast<std::size_t>(dims_));
  for (int i = 0; i < dims_; ++i) all[static_cast<std::size_t>(i)] = i;
  Point full;
  full.dims = all;
  full.values = Eigen::VectorXd::Zero(dims_);
  Activations phi(basis_.n);
  tables->activations(0.0, phi);
  CovarianceUpdate start = covariance_update(full, phi);
  if (start.conditioned)
    start.conditioned = std::make_shared<const WeightCovariance>(start.conditioned->matrix(), *tables, dims_);
  auto cov = std::make_shared<const WeightCovariance>(cov_->matrix(), *tables, dims_, std::move(start));
  return std::make_shared<const ProMP>(std::move(tables), dims_, mean_, std::move(cov), noise_);
}

Gaussian ProMP::marginal(const std::vector<int>& given, double phase) const {
  return marginal(given, phase, false);
}

Gaussian ProMP::marginal(const std::vector<int>& given, double phase, bool diagonal_only) const {
  Activations phi(basis_.n);
  tables_->activations(phase, phi);
  const Eigen::Index m = static_cast<Eigen::Index>(given.size());
  Gaussian g{Eigen::VectorXd(m), Eigen::MatrixXd::Zero(m, m)};
  marginal_into(given, phi, diagonal_only, g);
  return g;
}

void ProMP::marginal_into(const std::vector<int>& given, const Activations& phi, bool diagonal_only,
                          Gaussian& g) const {
  const int n = basis_.n;
  const Eigen::Index m = static_cast<Eigen::Index>(given.size());
  for (Eigen::Index j = 0; j < m; ++j) {
    const int dj = given[static_cast<std::size_t>(j)];
    const Eigen::Index oj = static_cast<Eigen::Index>(dj) * n;
    // The mean and the variance by the kernels' formulas: the same bits as a trajectory or the grid
    // at that phase.
    g.mean[j] = mean_along(phi.data(), 1, dj);
    g.cov(j, j) = quadratic_form(phi.data(), 1, cov().block(oj, oj, n, n)) + noise_[dj];
    for (Eigen::Index k = 0; !diagonal_only && k < j; ++k) {
      const Eigen::Index ok = static_cast<Eigen::Index>(given[static_cast<std::size_t>(k)]) * n;
      g.cov(j, k) = g.cov(k, j) = bilinear_form(phi.data(), 1, cov().block(oj, ok, n, n));
    }
  }
}

Reach ProMP::best_on_grid(const Point& p, const ReachOptions& options) const {
  // Means and (co)variances of the given dimensions at all grid phases as a few (grid x n) products;
  // the variances come from the covariance's table when it was built with one.
  const int n = basis_.n;
  const Eigen::MatrixXd& grid = tables_->grid();
  const Eigen::Index m = static_cast<Eigen::Index>(p.size());
  const bool diagonal_only = options.metric == Metric::per_dimension;
  Eigen::MatrixXd means(grid.rows(), m);
  Eigen::MatrixXd scratch;
  const Eigen::MatrixXd& grid_variances = cov_->variances(*tables_, kPhaseGridPoints, dims_, scratch);
  for (Eigen::Index j = 0; j < m; ++j)
    combine_columns(grid, 0, mean_.segment(static_cast<Eigen::Index>(p.dims[static_cast<std::size_t>(j)]) * n, n),
                    means.col(j));
  // The first grid point with the smallest distance wins, as most_likely_phase expects.
  Reach best;
  best.distance = std::numeric_limits<double>::infinity();
  bool have_best = false;
  auto offer = [&](Reach r, Eigen::Index i) {
    r.phase = static_cast<double>(i) / (kPhaseGridPoints - 1);
    if (!have_best || r.distance < best.distance) {
      best = r;
      have_best = true;
    }
  };
  if (diagonal_only) {
    // distance_from's per-dimension metric read off the tables, so nothing is copied per phase.
    for (Eigen::Index i = 0; i < grid.rows(); ++i)
      offer(per_dimension_reach(p, options.k_sigma,
                                [&](Eigen::Index j) {
                                  const int dj = p.dims[static_cast<std::size_t>(j)];
                                  return std::pair{means(i, j), grid_variances(i, dj) + noise_[dj]};
                                }),
            i);
    return best;
  }
  // The cross-covariances by the same form a single phase uses (Mahalanobis only reads them).
  Gaussian g{Eigen::VectorXd(m), Eigen::MatrixXd::Zero(m, m)};
  for (Eigen::Index i = 0; i < grid.rows(); ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const int dj = p.dims[static_cast<std::size_t>(j)];
      const Eigen::Index oj = static_cast<Eigen::Index>(dj) * n;
      g.mean[j] = means(i, j);
      for (Eigen::Index k = 0; k < j; ++k) {
        const Eigen::Index ok = static_cast<Eigen::Index>(p.dims[static_cast<std::size_t>(k)]) * n;
        g.cov(j, k) = g.cov(k, j) = bilinear_form(grid.data() + i, grid.rows(), cov().block(oj, ok, n, n));
      }
      g.cov(j, j) = grid_variances(i, dj) + noise_[dj];
    }
    offer(distance_from(p, g.mean, g.cov, options), i);
  }
  return best;
}

Gaussian ProMP::state(double phase) const {
  std::vector<int> all(static_cast<std::size_t>(dims_));
  for (int i = 0; i < dims_; ++i) all[static_cast<std::size_t>(i)] = i;
  return marginal(all, phase);
}

Reach ProMP::reach(const Point& p, std::optional<double> phase, const ReachOptions& options) const {
  if (!point_is_valid(p, dims_)) {
    Reach bad;
    bad.distance = std::numeric_limits<double>::infinity();
    bad.phase = phase.value_or(0.0);
    return bad;
  }
  const int n = basis_.n;
  Activations phi(n);
  if (options.metric == Metric::per_dimension) {
    // Variances are all this metric reads: no marginal covariance is built.
    auto at = [&](double z) {
      tables_->activations(z, phi);
      Reach r = per_dimension_reach(p, options.k_sigma, [&](Eigen::Index j) {
        const int dj = p.dims[static_cast<std::size_t>(j)];
        const Eigen::Index oj = static_cast<Eigen::Index>(dj) * n;
        return std::pair{mean_along(phi.data(), 1, dj),
                         quadratic_form(phi.data(), 1, cov().block(oj, oj, n, n)) + noise_[dj]};
      });
      r.phase = z;
      return r;
    };
    if (phase) return at(std::clamp(*phase, 0.0, 1.0));
    return most_likely_phase(best_on_grid(p, options), at);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(p.size());
  Gaussian g{Eigen::VectorXd(m), Eigen::MatrixXd::Zero(m, m)};
  auto at = [&](double z) {
    tables_->activations(z, phi);
    marginal_into(p.dims, phi, false, g);
    Reach r = distance_from(p, g.mean, g.cov, options);
    r.phase = z;
    return r;
  };
  if (phase) return at(std::clamp(*phase, 0.0, 1.0));
  return most_likely_phase(best_on_grid(p, options), at);
}

Expected<std::shared_ptr<const Primitive>> ProMP::condition(const Point& p, double phase) const {
  auto conditioned = condition_promp(p, phase);
  if (!conditioned) return conditioned.take_error();
  return std::shared_ptr<const Primitive>(std::move(conditioned).value());
}

CovarianceUpdate ProMP::covariance_update(const Point& p, const Activations& phi) const {
  const Eigen::Index m = static_cast<Eigen::Index>(p.size());
  const int n = basis_.n;
  const Eigen::MatrixXd& sigma = cov();
  CovarianceUpdate update;
  // Psi touches one dimension's n weights per row, so Sigma Psi^T is a set of n-column blocks of
  // Sigma times phi (N x m), never a dense N x N times N x m product.
  Eigen::MatrixXd& b = update.b;
  b.resize(mean_.size(), m);
  for (Eigen::Index j = 0; j < m; ++j)
    combine_columns(sigma, static_cast<Eigen::Index>(p.dims[static_cast<std::size_t>(j)]) * n, phi, b.col(j));
  // S = Sigma* + Psi Sigma Psi^T (m x m), symmetrised; the loops are small enough to write out.
  Eigen::MatrixXd s(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index offset = static_cast<Eigen::Index>(p.dims[static_cast<std::size_t>(j)]) * n;
    // Four sums of the row at a time in registers, each in the order c = 0, 1, ... down a contiguous
    // piece of a column of B: independent chains, no round trip through memory per term.
    Eigen::Index k = 0;
    for (; k + 4 <= m; k += 4) {
      const double* b0 = &b(offset, k);
      const double* b1 = &b(offset, k + 1);
      const double* b2 = &b(offset, k + 2);
      const double* b3 = &b(offset, k + 3);
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (Eigen::Index c = 0; c < n; ++c) {
        s0 += phi[c] * b0[c];
        s1 += phi[c] * b1[c];
        s2 += phi[c] * b2[c];
        s3 += phi[c] * b3[c];
      }
      s(j, k) = s0;
      s(j, k + 1) = s1;
      s(j, k + 2) = s2;
      s(j, k + 3) = s3;
    }
    for (; k < m; ++k) {
      double acc = 0.0;
      for (Eigen::Index c = 0; c < n; ++c) acc += phi[c] * b(offset + c, k);
      s(j, k) = acc;
    }
  }
  s = 0.5 * (s + s.transpose()).eval();
  for (Eigen::Index j = 0; j < m; ++j)
    s(j, j) += p.noise ? *p.noise : noise_[p.dims[static_cast<std::size_t>(j)]];

  // Cholesky of S; a noiseless point on a degenerate direction makes S singular, and then a
  // jitter relative to S's scale stands in for the missing noise.
  Eigen::LLT<Eigen::MatrixXd> llt(s);
  // The scale of the prior variance at this phase, so the jitter is meaningful even when S itself
  // has collapsed to (rounding noise around) zero after earlier noiseless conditionings.
  const double prior_scale = sigma.diagonal().maxCoeff() * phi.squaredNorm();
  const double scale = std::max({s.diagonal().cwiseAbs().maxCoeff(), prior_scale, 1e-300});
  for (double jitter = 1e-14; llt.info() != Eigen::Success && jitter < 1.0; jitter *= 100.0) {
    Eigen::MatrixXd sj = s;
    sj.diagonal().array() += jitter * scale;
    llt.compute(sj);
  }
  if (llt.info() != Eigen::Success) return update;

  // With S = L L^T and B = Sigma Psi^T L^-T (N x m): K (y - Psi mu) = B L^-1 r and K Psi Sigma = B B^T.
  // B column by column (forward substitution over m <= dims columns): plain column operations, so
  // the rounding does not depend on how a library blocks a triangular solve.
  update.l = llt.matrixL();
  const Eigen::MatrixXd& l = update.l;
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index k = 0; k < j; ++k) b.col(j) -= l(j, k) * b.col(k);
    b.col(j) *= 1.0 / l(j, j);  // one division, not one per row (a divide costs ~10 multiplies here)
  }
  update.conditioned = std::make_shared<const WeightCovariance>(subtract_outer_product(sigma, b));
  return update;
}

Expected<std::shared_ptr<const ProMP>> ProMP::condition_promp(const Point& p, double phase) const {
  if (!point_is_valid(p, dims_))
    return Error::invalid(
        "the point must give valid, ascending dimensions with finite values and noise >= 0");
  if (!(phase >= 0.0 && phase <= 1.0)) return Error::invalid("the phase must be in [0, 1]");
  const Eigen::Index m = static_cast<Eigen::Index>(p.size());
  if (m == 0) return std::make_shared<const ProMP>(*this);
  const int n = basis_.n;
  Activations phi(n);
  tables_->activations(phase, phi);

  // A full point at phase 0 with the primitive's own noise (how an evaluation starts every step)
  // changes the covariance the same way every time: a prepared primitive carries that update.
  const bool start = phase == 0.0 && !p.noise && m == dims_;  // valid points list dims ascending
  const CovarianceUpdate* prepared = start ? cov_->start_update() : nullptr;
  CovarianceUpdate general;
  if (!prepared) general = covariance_update(p, phi);
  const CovarianceUpdate& update = prepared ? *prepared : general;
  if (!update.conditioned)
    return Error{ErrorCode::internal, "conditioning: the innovation covariance is not positive definite", {}};

  Eigen::VectorXd residual(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index offset = static_cast<Eigen::Index>(p.dims[static_cast<std::size_t>(j)]) * n;
    residual[j] = p.values[j] - phi.dot(mean_.segment(offset, n));
  }
  update.l.triangularView<Eigen::Lower>().solveInPlace(residual);
  Eigen::VectorXd mean = mean_;
  for (Eigen::Index j = 0; j < m; ++j) mean += residual[j] * update.b.col(j);
  return std::make_shared<const ProMP>(tables_, dims_, std::move(mean), update.conditioned, noise_);
}

Eigen::VectorXd ProMP::mean_at_row(const Eigen::MatrixXd& table, Eigen::Index row) const {
  Eigen::VectorXd out(dims_);
  for (int i = 0; i < dims_; ++i) out[i] = mean_along(table.data() + row, table.rows(), i);
  return out;
}

Eigen::VectorXd ProMP::startpoint() const { return mean_at_row(tables_->grid(), 0); }

Eigen::VectorXd ProMP::endpoint() const { return mean_at_row(tables_->grid(), kPhaseGridPoints - 1); }

Trajectory ProMP::trajectory(int samples) const {
  samples = std::max(samples, 1);
  Trajectory t;
  t.mean.resize(samples, dims_);
  t.std.resize(samples, dims_);
  const int n = basis_.n;
  Eigen::MatrixXd phi_scratch, var_scratch;  // for a sample count the tables were not built with
  const Eigen::MatrixXd& phi = tables_->evenly_spaced(samples, phi_scratch);
  t.phase = evenly_spaced_phases(samples);
  // Per dimension: the means Phi mu_i and the variances diag(Phi Sigma_ii Phi^T), as products.
  const Eigen::MatrixXd& var = cov_->variances(*tables_, samples, dims_, var_scratch);
  for (int i = 0; i < dims_; ++i) {
    const Eigen::Index offset = static_cast<Eigen::Index>(i) * n;
    combine_columns(phi, 0, mean_.segment(offset, n), t.mean.col(i));
    t.std.col(i) = ((var.col(i).array() + noise_[i]).max(0.0)).sqrt();
  }
  return t;
}

// The same products as trajectory(samples) on activations computed for these phases alone (they
// recur less than a sample count does, so nothing is tabulated).
Trajectory ProMP::trajectory_at(const std::vector<double>& phases) const {
  const auto rows = static_cast<Eigen::Index>(phases.size());
  const int n = basis_.n;
  const Eigen::MatrixXd phi = basis_.matrix(Eigen::Map<const Eigen::VectorXd>(phases.data(), rows));
  Trajectory t;
  t.phase = phases;
  t.mean.resize(rows, dims_);
  t.std.resize(rows, dims_);
  Eigen::VectorXd var(rows);
  for (int i = 0; i < dims_; ++i) {
    const Eigen::Index offset = static_cast<Eigen::Index>(i) * n;
    combine_columns(phi, 0, mean_.segment(offset, n), t.mean.col(i));
    quadratic_forms(phi, cov().block(offset, offset, n, n), var);
    t.std.col(i) = ((var.array() + noise_[i]).max(0.0)).sqrt();
  }
  return t;
}

Eigen::MatrixXd ProMP::sample(std::uint64_t seed, int samples) const {
  samples = std::max(samples, 1);
  Random rng(seed);
  const Eigen::VectorXd w = draw_gaussian(mean_, cov(), rng);
  const int n = basis_.n;
  Eigen::MatrixXd scratch;
  const Eigen::MatrixXd& table = tables_->evenly_spaced(samples, scratch);
  Eigen::MatrixXd out(samples, dims_);
  for (int i = 0; i < dims_; ++i)
    out.col(i).noalias() = table * w.segment(static_cast<Eigen::Index>(i) * n, n);
  return out;
}

}  // namespace mpseq::primitives
