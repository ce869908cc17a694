#include "engine/primitives/column_combination.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

namespace mpseq::primitives {

namespace {

void combine_scalar(const double* a, Eigen::Index rows, const double* w, Eigen::Index n, Eigen::Index from,
                    double* o) {
  for (Eigen::Index r = from; r < rows; ++r) {
    double acc = 0.0;
    for (Eigen::Index c = 0; c < n; ++c) acc = acc + a[c * rows + r] * w[c];
    o[r] = acc;
  }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// Sixteen rows per pass, so the accumulators stay in registers while the columns stream past once.
// Returns the first row left to the scalar loop.
__attribute__((target("avx"))) Eigen::Index combine_avx(const double* a, Eigen::Index rows, const double* w,
                                                        Eigen::Index n, double* o) {
  Eigen::Index r = 0;
  for (; r + 16 <= rows; r += 16) {
    __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
    const double* col = a + r;
    for (Eigen::Index c = 0; c < n; ++c, col += rows) {
      const __m256d wc = _mm256_broadcast_sd(w + c);
      a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_loadu_pd(col), wc));
      a1 = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_loadu_pd(col + 4), wc));
      a2 = _mm256_add_pd(a2, _mm256_mul_pd(_mm256_loadu_pd(col + 8), wc));
      a3 = _mm256_add_pd(a3, _mm256_mul_pd(_mm256_loadu_pd(col + 12), wc));
    }
    _mm256_storeu_pd(o + r, a0);
    _mm256_storeu_pd(o + r + 4, a1);
    _mm256_storeu_pd(o + r + 8, a2);
    _mm256_storeu_pd(o + r + 12, a3);
  }
  for (; r + 4 <= rows; r += 4) {
    __m256d acc = _mm256_setzero_pd();
    const double* col = a + r;
    for (Eigen::Index c = 0; c < n; ++c, col += rows)
      acc = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_loadu_pd(col), _mm256_broadcast_sd(w + c)));
    _mm256_storeu_pd(o + r, acc);
  }
  return r;
}
#endif

#if defined(__SSE2__)
Eigen::Index combine_sse2(const double* a, Eigen::Index rows, const double* w, Eigen::Index n, double* o) {
  Eigen::Index r = 0;
  for (; r + 8 <= rows; r += 8) {
    __m128d a0 = _mm_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
    const double* col = a + r;
    for (Eigen::Index c = 0; c < n; ++c, col += rows) {
      const __m128d wc = _mm_set1_pd(w[c]);
      a0 = _mm_add_pd(a0, _mm_mul_pd(_mm_loadu_pd(col), wc));
      a1 = _mm_add_pd(a1, _mm_mul_pd(_mm_loadu_pd(col + 2), wc));
      a2 = _mm_add_pd(a2, _mm_mul_pd(_mm_loadu_pd(col + 4), wc));
      a3 = _mm_add_pd(a3, _mm_mul_pd(_mm_loadu_pd(col + 6), wc));
    }
    _mm_storeu_pd(o + r, a0);
    _mm_storeu_pd(o + r + 2, a1);
    _mm_storeu_pd(o + r + 4, a2);
    _mm_storeu_pd(o + r + 6, a3);
  }
  return r;
}
#endif

}  // namespace

void combine_columns(const Eigen::MatrixXd& a, Eigen::Index first, const Eigen::Ref<const Eigen::VectorXd>& w,
                     Eigen::Ref<Eigen::VectorXd> out, VectorPath path) {
  const Eigen::Index rows = a.rows(), n = w.size();
  const double* cols = a.data() + first * rows;
  double* o = out.data();
  Eigen::Index scalar_from = 0;
  if (!vector_path_available(path)) path = VectorPath::scalar;
  switch (path) {
    case VectorPath::avx:
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
      scalar_from = combine_avx(cols, rows, w.data(), n, o);
#endif
      break;
    case VectorPath::sse2:
#if defined(__SSE2__)
      scalar_from = combine_sse2(cols, rows, w.data(), n, o);
#endif
      break;
    case VectorPath::scalar:
      break;
  }
  combine_scalar(cols, rows, w.data(), n, scalar_from, o);
}

}  // namespace mpseq::primitives
