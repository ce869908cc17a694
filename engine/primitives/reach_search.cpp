#include "engine/primitives/reach_search.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace mpseq::primitives {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace


Reach distance_from(const Point& p, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                    const ReachOptions& options) {
  Reach r;
  const Eigen::Index m = static_cast<Eigen::Index>(p.size());
  if (m == 0) {
    r.reachable = true;
    return r;
  }
  // The worst dimension is reported for both metrics: it says which coordinate is furthest out.
  double worst = -1.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double zi = standardised_distance(p.values[i] - mean[i], cov(i, i));
    if (zi > worst) {
      worst = zi;
      r.worst_dim = p.dims[static_cast<std::size_t>(i)];
    }
  }
  if (options.metric == Metric::per_dimension) {
    r.distance = worst;
  } else {
    const Eigen::VectorXd diff = p.values - mean;
    Eigen::LLT<Eigen::MatrixXd> llt(cov);
    if (llt.info() == Eigen::Success) {
      r.distance = std::sqrt(std::max(0.0, llt.matrixL().solve(diff).squaredNorm()));
    } else {
      // A singular marginal: fall back on a pseudo-inverse through the eigen-decomposition, so
      // a direction without variance counts as infinitely far unless the point lies on it.
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
      const double tol = 1e-12 * std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
      const Eigen::VectorXd proj = eig.eigenvectors().transpose() * diff;
      double q = 0.0;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double lambda = eig.eigenvalues()[i];
        if (lambda > tol)
          q += proj[i] * proj[i] / lambda;
        else if (std::abs(proj[i]) > 1e-12 * std::max(1.0, diff.norm()))
          q = kInf;
      }
      r.distance = std::sqrt(q);
    }
  }
  r.reachable = r.distance <= options.k_sigma;
  return r;
}

Reach most_likely_phase(const std::function<Reach(double)>& at) {
  Reach best;
  for (int i = 0; i < kPhaseGridPoints; ++i) {
    const double z = static_cast<double>(i) / (kPhaseGridPoints - 1);
    Reach r = at(z);
    r.phase = z;
    if (i == 0 || r.distance < best.distance) best = r;
  }
  return most_likely_phase(best, at);
}

Reach most_likely_phase(const Reach& best_on_grid, const std::function<Reach(double)>& at) {
  Reach best_reach = best_on_grid;
  if (!std::isfinite(best_reach.distance)) return best_reach;
  const int best = static_cast<int>(std::lround(best_reach.phase * (kPhaseGridPoints - 1)));
  // Brent's minimisation (golden sections with parabolic steps where the distance is smooth) in
  // the bracket around the best grid point, started from that point: a smooth minimum takes a
  // handful of evaluations, a kink (a dimension's mean crossing the point) falls back on golden
  // sections. The result is never worse than the grid's best.
  const double step = 1.0 / (kPhaseGridPoints - 1);
  double lo = std::max(0.0, (best - 1) * step), hi = std::min(1.0, (best + 1) * step);
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  constexpr double tol = 0.25 * kPhaseTolerance;
  double x = best_reach.phase, w = x, v = x;
  double fx = best_reach.distance, fw = fx, fv = fx;
  double d = 0.0, e = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double xm = 0.5 * (lo + hi);
    if (std::abs(x - xm) <= 2.0 * tol - 0.5 * (hi - lo)) break;
    bool golden = true;
    if (std::abs(e) > tol) {
      // The parabola through (x, fx), (w, fw), (v, fv); accepted when its minimum lies inside the
      // bracket and the step is less than half the step before last.
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double before_last = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * before_last) && p > q * (lo - x) && p < q * (hi - x)) {
        d = p / q;
        const double u = x + d;
        if (u - lo < 2.0 * tol || hi - u < 2.0 * tol) d = xm >= x ? tol : -tol;
        golden = false;
      }
    }
    if (golden) {
      e = x >= xm ? lo - x : hi - x;
      d = kGolden * e;
    }
    const double u = std::abs(d) >= tol ? x + d : x + (d >= 0.0 ? tol : -tol);
    Reach ru = at(u);
    ru.phase = u;
    const double fu = ru.distance;
    if (fu < fx) {
      (u >= x ? lo : hi) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
      best_reach = ru;
    } else {
      (u < x ? lo : hi) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  return best_reach;
}

bool point_is_valid(const Point& p, int dims) {
  if (static_cast<Eigen::Index>(p.dims.size()) != p.values.size()) return false;
  for (std::size_t i = 0; i < p.dims.size(); ++i) {
    if (p.dims[i] < 0 || p.dims[i] >= dims) return false;
    if (i > 0 && p.dims[i] <= p.dims[i - 1]) return false;
    if (!std::isfinite(p.values[static_cast<Eigen::Index>(i)])) return false;
  }
  if (p.noise && !(std::isfinite(*p.noise) && *p.noise >= 0.0)) return false;
  return true;
}

}  // namespace mpseq::primitives
