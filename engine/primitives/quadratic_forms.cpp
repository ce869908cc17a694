#include "engine/primitives/quadratic_forms.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define MPSEQ_HAVE_AVX_PATH 1
#endif

namespace mpseq::primitives {

namespace {

using Sigma = Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

void rows_scalar(const Eigen::MatrixXd& phi, const Sigma& sigma, Eigen::Index r,
                 Eigen::Ref<Eigen::VectorXd> out) {
  for (; r < phi.rows(); ++r) out[r] = quadratic_form(phi.data() + r, phi.rows(), sigma);
}

#if defined(__SSE2__)
// 4 packets of 2 rows at a time (four independent chains), then single packets. Returns the first
// row left to the scalar loop.
Eigen::Index rows_sse2(const Eigen::MatrixXd& phi, const Sigma& sigma, Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index rows = phi.rows(), n = phi.cols();
  const double* p = phi.data();
  Eigen::Index r = 0;
  for (; r + 8 <= rows; r += 8) {
    __m128d q0 = _mm_setzero_pd(), q1 = q0, q2 = q0, q3 = q0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double* pk = p + k * rows + r;
      const __m128d half = _mm_set1_pd(0.5 * sigma(k, k)), two = _mm_set1_pd(2.0);
      const __m128d p0 = _mm_loadu_pd(pk), p1 = _mm_loadu_pd(pk + 2), p2 = _mm_loadu_pd(pk + 4),
                    p3 = _mm_loadu_pd(pk + 6);
      __m128d t0 = _mm_mul_pd(half, p0), t1 = _mm_mul_pd(half, p1), t2 = _mm_mul_pd(half, p2),
              t3 = _mm_mul_pd(half, p3);
      for (Eigen::Index l = k + 1; l < n; ++l) {
        const double* pl = p + l * rows + r;
        const __m128d s = _mm_set1_pd(sigma(l, k));
        t0 = _mm_add_pd(t0, _mm_mul_pd(s, _mm_loadu_pd(pl)));
        t1 = _mm_add_pd(t1, _mm_mul_pd(s, _mm_loadu_pd(pl + 2)));
        t2 = _mm_add_pd(t2, _mm_mul_pd(s, _mm_loadu_pd(pl + 4)));
        t3 = _mm_add_pd(t3, _mm_mul_pd(s, _mm_loadu_pd(pl + 6)));
      }
      q0 = _mm_add_pd(q0, _mm_mul_pd(two, _mm_mul_pd(p0, t0)));
      q1 = _mm_add_pd(q1, _mm_mul_pd(two, _mm_mul_pd(p1, t1)));
      q2 = _mm_add_pd(q2, _mm_mul_pd(two, _mm_mul_pd(p2, t2)));
      q3 = _mm_add_pd(q3, _mm_mul_pd(two, _mm_mul_pd(p3, t3)));
    }
    _mm_storeu_pd(out.data() + r, q0);
    _mm_storeu_pd(out.data() + r + 2, q1);
    _mm_storeu_pd(out.data() + r + 4, q2);
    _mm_storeu_pd(out.data() + r + 6, q3);
  }
  for (; r + 2 <= rows; r += 2) {
    __m128d q = _mm_setzero_pd();
    for (Eigen::Index k = 0; k < n; ++k) {
      const __m128d pk = _mm_loadu_pd(p + k * rows + r);
      __m128d t = _mm_mul_pd(_mm_set1_pd(0.5 * sigma(k, k)), pk);
      for (Eigen::Index l = k + 1; l < n; ++l)
        t = _mm_add_pd(t, _mm_mul_pd(_mm_set1_pd(sigma(l, k)), _mm_loadu_pd(p + l * rows + r)));
      q = _mm_add_pd(q, _mm_mul_pd(_mm_set1_pd(2.0), _mm_mul_pd(pk, t)));
    }
    _mm_storeu_pd(out.data() + r, q);
  }
  return r;
}
#endif

#if defined(MPSEQ_HAVE_AVX_PATH)
// The SSE2 scheme four lanes wide: 4 packets of 4 rows, then single packets.
__attribute__((target("avx"))) Eigen::Index rows_avx(const Eigen::MatrixXd& phi, const Sigma& sigma,
                                                     Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index rows = phi.rows(), n = phi.cols();
  const double* p = phi.data();
  const __m256d two = _mm256_set1_pd(2.0);
  Eigen::Index r = 0;
  for (; r + 16 <= rows; r += 16) {
    __m256d q0 = _mm256_setzero_pd(), q1 = q0, q2 = q0, q3 = q0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double* pk = p + k * rows + r;
      const __m256d half = _mm256_set1_pd(0.5 * sigma(k, k));
      const __m256d p0 = _mm256_loadu_pd(pk), p1 = _mm256_loadu_pd(pk + 4), p2 = _mm256_loadu_pd(pk + 8),
                    p3 = _mm256_loadu_pd(pk + 12);
      __m256d t0 = _mm256_mul_pd(half, p0), t1 = _mm256_mul_pd(half, p1), t2 = _mm256_mul_pd(half, p2),
              t3 = _mm256_mul_pd(half, p3);
      for (Eigen::Index l = k + 1; l < n; ++l) {
        const double* pl = p + l * rows + r;
        const __m256d s = _mm256_set1_pd(sigma(l, k));
        t0 = _mm256_add_pd(t0, _mm256_mul_pd(s, _mm256_loadu_pd(pl)));
        t1 = _mm256_add_pd(t1, _mm256_mul_pd(s, _mm256_loadu_pd(pl + 4)));
        t2 = _mm256_add_pd(t2, _mm256_mul_pd(s, _mm256_loadu_pd(pl + 8)));
        t3 = _mm256_add_pd(t3, _mm256_mul_pd(s, _mm256_loadu_pd(pl + 12)));
      }
      q0 = _mm256_add_pd(q0, _mm256_mul_pd(two, _mm256_mul_pd(p0, t0)));
      q1 = _mm256_add_pd(q1, _mm256_mul_pd(two, _mm256_mul_pd(p1, t1)));
      q2 = _mm256_add_pd(q2, _mm256_mul_pd(two, _mm256_mul_pd(p2, t2)));
      q3 = _mm256_add_pd(q3, _mm256_mul_pd(two, _mm256_mul_pd(p3, t3)));
    }
    _mm256_storeu_pd(out.data() + r, q0);
    _mm256_storeu_pd(out.data() + r + 4, q1);
    _mm256_storeu_pd(out.data() + r + 8, q2);
    _mm256_storeu_pd(out.data() + r + 12, q3);
  }
  for (; r + 4 <= rows; r += 4) {
    __m256d q = _mm256_setzero_pd();
    for (Eigen::Index k = 0; k < n; ++k) {
      const __m256d pk = _mm256_loadu_pd(p + k * rows + r);
      __m256d t = _mm256_mul_pd(_mm256_set1_pd(0.5 * sigma(k, k)), pk);
      for (Eigen::Index l = k + 1; l < n; ++l)
        t = _mm256_add_pd(t, _mm256_mul_pd(_mm256_set1_pd(sigma(l, k)), _mm256_loadu_pd(p + l * rows + r)));
      q = _mm256_add_pd(q, _mm256_mul_pd(two, _mm256_mul_pd(pk, t)));
    }
    _mm256_storeu_pd(out.data() + r, q);
  }
  return r;
}
#endif

}  // namespace

void quadratic_forms(const Eigen::MatrixXd& phi, const Sigma& sigma, Eigen::Ref<Eigen::VectorXd> out,
                     VectorPath path) {
  if (!vector_path_available(path)) path = VectorPath::scalar;
  Eigen::Index scalar_from = 0;
  switch (path) {
    case VectorPath::avx:
#if defined(MPSEQ_HAVE_AVX_PATH)
      scalar_from = rows_avx(phi, sigma, out);
#endif
      break;
    case VectorPath::sse2:
#if defined(__SSE2__)
      scalar_from = rows_sse2(phi, sigma, out);
#endif
      break;
    case VectorPath::scalar:
      break;
  }
  rows_scalar(phi, sigma, scalar_from, out);
}

}  // namespace mpseq::primitives
