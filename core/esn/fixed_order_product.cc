#include "core/esn/fixed_order_product.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/common/isa.h"
#include "core/esn/simd_kernels.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define NICOBENCH_ESN_AVX2 1
#endif

// Calls v4::call when the v4 kernels are active, else v3::call.
#if defined(NICOBENCH_HAVE_V4_KERNELS)
#define NICOBENCH_DISPATCH(call)          \
  do {                                    \
    if (ActiveIsa() == Isa::kV4) {        \
      v4::call;                           \
    } else {                              \
      v3::call;                           \
    }                                     \
  } while (false)
#else
#define NICOBENCH_DISPATCH(call) v3::call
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

CsrMatrix ToCsr(const float* a, int lda, int m, int k) {
  CsrMatrix csr;
  csr.rows = m;
  csr.cols = k;
  csr.row_start.assign(1, 0);
  for (int i = 0; i < m; ++i) {
    for (int p = 0; p < k; ++p) {
      const float v = a[i + static_cast<long>(p) * lda];
      if (v != 0.0f) {
        csr.col.push_back(p);
        csr.value.push_back(v);
      }
    }
    csr.row_start.push_back(static_cast<int>(csr.col.size()));
  }
  return csr;
}

namespace {
constexpr int kCsrPanel = 64;  // columns per pass: 8 vector accumulators
int RoundUp8(int n) { return (n + 7) / 8 * 8; }

}  // namespace

int CsrProductWorkspace(const CsrMatrix& a, int n) {
  const int width = RoundUp8(std::min(n, kCsrPanel));
  return (a.cols + a.rows) * width;
}

void CsrProduct(const CsrMatrix& a, const float* b, int ldb, float* c, int ldc, int n,
                float* workspace) {
  NB_DEMAND(n >= 0 && ldb >= a.cols && ldc >= a.rows);
  for (int j0 = 0; j0 < n; j0 += kCsrPanel) {
    const int cols = std::min(kCsrPanel, n - j0);
    const int width = RoundUp8(cols);
    float* bt = workspace;                                      // [k x width], row-major
    float* ct = workspace + static_cast<long>(a.cols) * width;  // [m x width], row-major
    for (int p = 0; p < a.cols; ++p) {
      float* row = bt + static_cast<long>(p) * width;
      for (int j = 0; j < cols; ++j) row[j] = b[p + static_cast<long>(j0 + j) * ldb];
      for (int j = cols; j < width; ++j) row[j] = 0.0f;
    }
#if NICOBENCH_ESN_AVX2
    NICOBENCH_DISPATCH(CsrPanel(a.rows, a.row_start.data(), a.col.data(), a.value.data(), bt,
                                width, ct));
#else
    for (int i = 0; i < a.rows; ++i) {
      float* out = ct + static_cast<long>(i) * width;
      for (int j = 0; j < width; ++j) out[j] = 0.0f;
      for (int e = a.row_start[i]; e < a.row_start[i + 1]; ++e) {
        const float* row = bt + static_cast<long>(a.col[e]) * width;
        for (int j = 0; j < width; ++j) out[j] = std::fma(a.value[e], row[j], out[j]);
      }
    }
#endif
    for (int j = 0; j < cols; ++j) {
      float* out = c + static_cast<long>(j0 + j) * ldc;
      for (int i = 0; i < a.rows; ++i) out[i] = ct[static_cast<long>(i) * width + j];
    }
  }
}

void AddGramLower(const float* a, int lda, int n, int k, double* c, int ldc) {
  NB_DEMAND(n >= 0 && k >= 0 && lda >= n && ldc >= n);
  if (n == 0 || k == 0) return;
#if NICOBENCH_ESN_AVX2
  // Per thread: the packed block is reused from block to block.
  thread_local std::vector<float> work;
  int floats = v3::GramWorkspace(n, k);
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  floats = std::max(floats, v4::GramWorkspace(n, k));
#endif
  if (work.size() < static_cast<std::size_t>(floats)) work.resize(floats);
  NICOBENCH_DISPATCH(AddGramLower(a, lda, n, k, c, ldc, work.data()));
#else
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      float acc = 0.0f;
      for (int p = 0; p < k; ++p) {
        const float* ap = a + static_cast<long>(p) * lda;
        acc = std::fma(ap[i], ap[j], acc);
      }
      c[i + static_cast<long>(j) * ldc] += acc;
    }
  }
#endif
}

}  // namespace nicobench::esn
