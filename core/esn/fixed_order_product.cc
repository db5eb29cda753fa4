#include "core/esn/fixed_order_product.h"

#include <cmath>

#include "core/common/check.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define NICOBENCH_ESN_AVX2 1
#endif

namespace nicobench::esn {
namespace {

#if NICOBENCH_ESN_AVX2
// kVectors x 8 rows by kCols columns; accumulators stay in registers over the whole k loop.
template <int kVectors, int kCols>
inline void MicroKernel(const float* a, int lda, const float* b, int ldb, float* c, int ldc,
                        int k) {
  __m256 acc[kVectors][kCols];
  for (int v = 0; v < kVectors; ++v) {
    for (int j = 0; j < kCols; ++j) acc[v][j] = _mm256_setzero_ps();
  }
  for (int p = 0; p < k; ++p) {
    const float* ap = a + static_cast<long>(p) * lda;
    __m256 av[kVectors];
    for (int v = 0; v < kVectors; ++v) av[v] = _mm256_loadu_ps(ap + 8 * v);
    for (int j = 0; j < kCols; ++j) {
      const __m256 bv = _mm256_broadcast_ss(b + static_cast<long>(j) * ldb + p);
      for (int v = 0; v < kVectors; ++v) acc[v][j] = _mm256_fmadd_ps(av[v], bv, acc[v][j]);
    }
  }
  for (int j = 0; j < kCols; ++j) {
    for (int v = 0; v < kVectors; ++v) {
      _mm256_storeu_ps(c + static_cast<long>(j) * ldc + 8 * v, acc[v][j]);
    }
  }
}

// One column of C: as many independent accumulators as fit, to hide the FMA latency.
void ColumnProduct(const float* a, int lda, const float* b, float* c, int m, int k) {
  int i = 0;
  for (; i + 64 <= m; i += 64) MicroKernel<8, 1>(a + i, lda, b, k, c + i, m, k);
  for (; i + 24 <= m; i += 24) MicroKernel<3, 1>(a + i, lda, b, k, c + i, m, k);
  for (; i < m; i += 8) MicroKernel<1, 1>(a + i, lda, b, k, c + i, m, k);
}
#endif

}  // namespace

void FixedOrderProduct(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int m,
                       int k, int n) {
  NB_DEMAND(m % 8 == 0 && k >= 1 && n >= 0 && lda >= m && ldb >= k && ldc >= m);
#if NICOBENCH_ESN_AVX2
  // Row blocks outside, column panels inside: a 24-row strip of A stays in cache while
  // every panel of B passes over it.
  const int full_panels = n / 4;
  int i = 0;
  for (; i + 24 <= m; i += 24) {
    for (int q = 0; q < full_panels; ++q) {
      MicroKernel<3, 4>(a + i, lda, b + static_cast<long>(4 * q) * ldb, ldb,
                        c + static_cast<long>(4 * q) * ldc + i, ldc, k);
    }
  }
  for (; i < m; i += 8) {
    for (int q = 0; q < full_panels; ++q) {
      MicroKernel<1, 4>(a + i, lda, b + static_cast<long>(4 * q) * ldb, ldb,
                        c + static_cast<long>(4 * q) * ldc + i, ldc, k);
    }
  }
  for (int j = 4 * full_panels; j < n; ++j) {
    ColumnProduct(a, lda, b + static_cast<long>(j) * ldb, c + static_cast<long>(j) * ldc, m, k);
  }
#else
  for (int j = 0; j < n; ++j) {
    const float* bj = b + static_cast<long>(j) * ldb;
    float* cj = c + static_cast<long>(j) * ldc;
    for (int i = 0; i < m; ++i) {
      float acc = 0.0f;
      for (int p = 0; p < k; ++p) acc = std::fma(a[i + static_cast<long>(p) * lda], bj[p], acc);
      cj[i] = acc;
    }
  }
#endif
}

}  // namespace nicobench::esn
