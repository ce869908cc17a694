#include "engine/primitives/covariance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

namespace mpseq::primitives {

std::optional<std::string> covariance_problem(const Eigen::MatrixXd& cov) {
  if (cov.rows() != cov.cols()) return "not square";
  if (!cov.allFinite()) return "not finite";
  if (cov.size() == 0) return std::nullopt;
  const double scale = std::max(cov.cwiseAbs().maxCoeff(), 1e-300);
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < i; ++j)
      if (std::abs(cov(i, j) - cov(j, i)) > kSymmetryTolerance * scale)
        return "not symmetric: [" + std::to_string(i) + "][" + std::to_string(j) + "] differs from [" +
               std::to_string(j) + "][" + std::to_string(i) + "]";
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    if (cov(i, i) < -kPsdTolerance * scale)
      return "negative variance on the diagonal at " + std::to_string(i);
  // A Cholesky factorisation that succeeds proves the matrix positive definite up to its rounding
  // (an eigenvalue of at least about -n * 1e-16 of the scale, far inside the tolerance), so the
  // pivoted LDLT below would accept it too. Eigen's LLT is blocked and about twice as fast at
  // 2000 x 2000; it fails on the semi-definite and indefinite matrices, which the LDLT decides.
  if (Eigen::LLT<Eigen::MatrixXd>(cov).info() == Eigen::Success) return std::nullopt;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(cov);
  if (ldlt.info() != Eigen::Success) return "factorisation failed";
  const Eigen::VectorXd d = ldlt.vectorD();
  const double min_pivot = d.minCoeff();
  if (min_pivot < -kPsdTolerance * scale)
    return "not positive semi-definite (LDLT pivot " + std::to_string(min_pivot) + ")";
  return std::nullopt;
}

void symmetrise_from_lower(Eigen::MatrixXd& cov) {
  cov.triangularView<Eigen::StrictlyUpper>() = cov.transpose();
  for (Eigen::Index i = 0; i < cov.rows(); ++i) {
    if (cov(i, i) >= 0.0) continue;
    cov.row(i).setZero();
    cov.col(i).setZero();
  }
}

namespace {

// cov(a, c) - sum_k b(a, k) b(c, k), accumulated by fused multiply-adds in the order k = 0, 1, ...
// as the AVX tiles do. A fused multiply-add is correctly rounded wherever it runs (std::fma uses the
// instruction when the CPU has it), so every entry has the same bits whichever path computed it.
inline double downdated(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& b, Eigen::Index a,
                        Eigen::Index c) {
  double acc = 0.0;
  for (Eigen::Index k = 0; k < b.cols(); ++k) acc = std::fma(b(a, k), b(c, k), acc);
  return cov(a, c) - acc;
}

}  // namespace

namespace {

void downdate_scalar(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& b, Eigen::Index from, double* o) {
  const Eigen::Index size = cov.rows();
  for (Eigen::Index j = from; j < size; ++j)
    for (Eigen::Index a = j; a < size; ++a) o[j * size + a] = o[a * size + j] = downdated(cov, b, a, j);
}


#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// Stores the 4 x 4 tile whose columns are v0..v3 (rows i..i+3 of columns j..j+3) transposed at its
// mirror place: column i + r, rows j..j+3.
__attribute__((target("avx,fma"))) inline void store_mirror(double* o, Eigen::Index size, Eigen::Index i,
                                                        Eigen::Index j, __m256d v0, __m256d v1, __m256d v2,
                                                        __m256d v3) {
  const __m256d t0 = _mm256_unpacklo_pd(v0, v1), t1 = _mm256_unpackhi_pd(v0, v1);
  const __m256d t2 = _mm256_unpacklo_pd(v2, v3), t3 = _mm256_unpackhi_pd(v2, v3);
  _mm256_storeu_pd(o + i * size + j, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(o + (i + 1) * size + j, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(o + (i + 2) * size + j, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_storeu_pd(o + (i + 3) * size + j, _mm256_permute2f128_pd(t1, t3, 0x31));
}

// v[c] = rows i..i+3 of column j + c of cov - b b^T, each entry's sum fused in the order k = 0, 1, ...
__attribute__((target("avx,fma"))) inline void downdated_tile4(const double* bd, const double* cd,
                                                               Eigen::Index size, Eigen::Index d,
                                                               Eigen::Index i, Eigen::Index j, __m256d v[4]) {
  __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
  const double* bi = bd + i;
  const double* bj = bd + j;
  for (Eigen::Index k = 0; k < d; ++k, bi += size, bj += size) {
    const __m256d r = _mm256_loadu_pd(bi);
    a0 = _mm256_fmadd_pd(r, _mm256_broadcast_sd(bj), a0);
    a1 = _mm256_fmadd_pd(r, _mm256_broadcast_sd(bj + 1), a1);
    a2 = _mm256_fmadd_pd(r, _mm256_broadcast_sd(bj + 2), a2);
    a3 = _mm256_fmadd_pd(r, _mm256_broadcast_sd(bj + 3), a3);
  }
  const double* ci = cd + j * size + i;
  v[0] = _mm256_sub_pd(_mm256_loadu_pd(ci), a0);
  v[1] = _mm256_sub_pd(_mm256_loadu_pd(ci + size), a1);
  v[2] = _mm256_sub_pd(_mm256_loadu_pd(ci + 2 * size), a2);
  v[3] = _mm256_sub_pd(_mm256_loadu_pd(ci + 3 * size), a3);
}

// The lower triangle in panels of 4 columns, tiles of 8 rows (then 4) x 4 columns, each written to
// its place and, transposed, to the mirror place while in registers; diagonal tiles and ragged edges
// are scalar. The same fused multiply-add per k for every entry. Returns the first column left to
// the scalar loop.
__attribute__((target("avx,fma"))) Eigen::Index downdate_avx(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& b,
                                                         double* o) {
  const Eigen::Index size = cov.rows(), d = b.cols();
  const double* bd = b.data();
  const double* cd = cov.data();
  Eigen::Index j = 0;
  for (; j + 4 <= size; j += 4) {
    {
      // The diagonal tile in vectors too (a scalar std::fma is a library call here): all 4 x 4
      // entries by the same fused sums, then the lower ones written to both places.
      __m256d v[4];
      downdated_tile4(bd, cd, size, d, j, j, v);
      alignas(32) double tile[4][4];  // tile[c][r]: row j + r of column j + c
      for (int c = 0; c < 4; ++c) _mm256_store_pd(tile[c], v[c]);
      for (Eigen::Index c = 0; c < 4; ++c)
        for (Eigen::Index r = c; r < 4; ++r) o[(j + c) * size + j + r] = o[(j + r) * size + j + c] = tile[c][r];
    }
    Eigen::Index i = j + 4;
    for (; i + 8 <= size; i += 8) {
      __m256d a0l = _mm256_setzero_pd(), a0h = a0l, a1l = a0l, a1h = a0l, a2l = a0l, a2h = a0l, a3l = a0l,
              a3h = a0l;
      const double* bi = bd + i;
      const double* bj = bd + j;
      for (Eigen::Index k = 0; k < d; ++k, bi += size, bj += size) {
        const __m256d lo = _mm256_loadu_pd(bi), hi = _mm256_loadu_pd(bi + 4);
        const __m256d c0 = _mm256_broadcast_sd(bj), c1 = _mm256_broadcast_sd(bj + 1),
                      c2 = _mm256_broadcast_sd(bj + 2), c3 = _mm256_broadcast_sd(bj + 3);
        a0l = _mm256_fmadd_pd(lo, c0, a0l);
        a0h = _mm256_fmadd_pd(hi, c0, a0h);
        a1l = _mm256_fmadd_pd(lo, c1, a1l);
        a1h = _mm256_fmadd_pd(hi, c1, a1h);
        a2l = _mm256_fmadd_pd(lo, c2, a2l);
        a2h = _mm256_fmadd_pd(hi, c2, a2h);
        a3l = _mm256_fmadd_pd(lo, c3, a3l);
        a3h = _mm256_fmadd_pd(hi, c3, a3h);
      }
      const double* ci = cd + j * size + i;
      const __m256d v0l = _mm256_sub_pd(_mm256_loadu_pd(ci), a0l),
                    v0h = _mm256_sub_pd(_mm256_loadu_pd(ci + 4), a0h);
      const __m256d v1l = _mm256_sub_pd(_mm256_loadu_pd(ci + size), a1l),
                    v1h = _mm256_sub_pd(_mm256_loadu_pd(ci + size + 4), a1h);
      const __m256d v2l = _mm256_sub_pd(_mm256_loadu_pd(ci + 2 * size), a2l),
                    v2h = _mm256_sub_pd(_mm256_loadu_pd(ci + 2 * size + 4), a2h);
      const __m256d v3l = _mm256_sub_pd(_mm256_loadu_pd(ci + 3 * size), a3l),
                    v3h = _mm256_sub_pd(_mm256_loadu_pd(ci + 3 * size + 4), a3h);
      double* oi = o + j * size + i;
      _mm256_storeu_pd(oi, v0l);
      _mm256_storeu_pd(oi + 4, v0h);
      _mm256_storeu_pd(oi + size, v1l);
      _mm256_storeu_pd(oi + size + 4, v1h);
      _mm256_storeu_pd(oi + 2 * size, v2l);
      _mm256_storeu_pd(oi + 2 * size + 4, v2h);
      _mm256_storeu_pd(oi + 3 * size, v3l);
      _mm256_storeu_pd(oi + 3 * size + 4, v3h);
      store_mirror(o, size, i, j, v0l, v1l, v2l, v3l);
      store_mirror(o, size, i + 4, j, v0h, v1h, v2h, v3h);
    }
    for (; i + 4 <= size; i += 4) {
      __m256d v[4];
      downdated_tile4(bd, cd, size, d, i, j, v);
      double* oi = o + j * size + i;
      for (int c = 0; c < 4; ++c) _mm256_storeu_pd(oi + c * size, v[c]);
      store_mirror(o, size, i, j, v[0], v[1], v[2], v[3]);
    }
    for (; i < size; ++i)
      for (Eigen::Index c = 0; c < 4; ++c)
        o[(j + c) * size + i] = o[i * size + j + c] = downdated(cov, b, i, j + c);
  }
  return j;
}
#endif

}  // namespace

Eigen::MatrixXd subtract_outer_product(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& b,
                                       VectorPath path) {
  const Eigen::Index size = cov.rows();
  Eigen::MatrixXd out(size, size);
  double* o = out.data();
  Eigen::Index scalar_from = 0;
  if (!vector_path_available(path)) path = VectorPath::scalar;
  // The tiles need fused multiply-adds (AVX2-era CPUs have both); SSE2 has none, so it and an AVX
  // CPU without FMA take the scalar loop, whose std::fma gives the same bits.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  if (path == VectorPath::avx && __builtin_cpu_supports("fma")) scalar_from = downdate_avx(cov, b, o);
#endif
  downdate_scalar(cov, b, scalar_from, o);
  for (Eigen::Index i = 0; i < size; ++i) {
    if (out(i, i) >= 0.0) continue;
    out.row(i).setZero();
    out.col(i).setZero();
  }
  return out;
}

Eigen::VectorXd draw_gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov, Random& rng) {
  Eigen::MatrixXd jittered = cov;
  const double scale = cov.size() ? std::max(cov.diagonal().maxCoeff(), 1e-300) : 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (double jitter = 1e-12; jitter < 1.0; jitter *= 100.0) {
    jittered.diagonal() = cov.diagonal().array() + jitter * scale;
    llt.compute(jittered);
    if (llt.info() == Eigen::Success) break;
  }
  Eigen::VectorXd xi(mean.size());
  for (Eigen::Index i = 0; i < xi.size(); ++i) xi[i] = rng.normal();
  return mean + llt.matrixL() * xi;
}

}  // namespace mpseq::primitives
