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

void FixedOrderProduct(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int m,
                       int k, int n) {
  NB_DEMAND(m % 8 == 0 && k >= 1 && n >= 0 && lda >= m && ldb >= k && ldc >= m);
#if NICOBENCH_ESN_AVX2
  NICOBENCH_DISPATCH(DenseProduct(a, lda, b, ldb, c, ldc, m, k, n));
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

CsrMatrix ToCsr(const float* a, int lda, int m, int k, int block_cols) {
  NB_DEMAND(block_cols >= 0 && m >= 0 && k >= 0);
  CsrMatrix csr;
  csr.rows = m;
  csr.cols = k;
  csr.block_cols = block_cols == 0 ? k : block_cols;
  csr.row_start.assign(1, 0);
  const int blocks = csr.blocks();
  for (int b = 0; b < blocks; ++b) {
    const int p0 = b * csr.block_cols;
    const int p1 = blocks == 1 ? k : std::min(k, p0 + csr.block_cols);
    for (int i = 0; i < m; ++i) {
      for (int p = p0; p < p1; ++p) {
        const float v = a[i + static_cast<long>(p) * lda];
        if (v != 0.0f) {
          csr.col.push_back(p);
          csr.value.push_back(v);
        }
      }
      csr.row_start.push_back(static_cast<int>(csr.col.size()));
    }
  }
  return csr;
}

namespace {
constexpr int kCsrPanel = 64;  // columns per pass: 8 vector accumulators
int RoundUp8(int n) { return (n + 7) / 8 * 8; }

#if NICOBENCH_ESN_AVX2
// The 8 x 8 block at src (column-major, lds) written transposed at dst (ldd).
inline void Transpose8x8(const float* src, long lds, float* dst, long ldd) {
  __m256 r[8], t[8];
  for (int q = 0; q < 8; ++q) r[q] = _mm256_loadu_ps(src + q * lds);
  for (int q = 0; q < 8; q += 2) {
    t[q] = _mm256_unpacklo_ps(r[q], r[q + 1]);
    t[q + 1] = _mm256_unpackhi_ps(r[q], r[q + 1]);
  }
  for (int q = 0; q < 8; q += 4) {
    r[q] = _mm256_shuffle_ps(t[q], t[q + 2], _MM_SHUFFLE(1, 0, 1, 0));
    r[q + 1] = _mm256_shuffle_ps(t[q], t[q + 2], _MM_SHUFFLE(3, 2, 3, 2));
    r[q + 2] = _mm256_shuffle_ps(t[q + 1], t[q + 3], _MM_SHUFFLE(1, 0, 1, 0));
    r[q + 3] = _mm256_shuffle_ps(t[q + 1], t[q + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int q = 0; q < 4; ++q) {
    _mm256_storeu_ps(dst + q * ldd, _mm256_permute2f128_ps(r[q], r[q + 4], 0x20));
    _mm256_storeu_ps(dst + (q + 4) * ldd, _mm256_permute2f128_ps(r[q], r[q + 4], 0x31));
  }
}
#endif

// dst (rows x dst_cols of it, leading dimension ldd) = the transpose of src [rows_src x
// cols_src] (column-major, lds), i.e. dst(j, p) = src(p, j) for p < rows_src, j < cols_src;
// the columns of dst in [cols_src, dst_cols) are zeroed (the panel's padding). A pure
// copy: no arithmetic, so the layout changes no bit.
void TransposeInto(const float* src, int lds, int rows_src, int cols_src, float* dst, int ldd,
                   int dst_cols = -1) {
  if (dst_cols < 0) dst_cols = ldd;
  const int copy_cols = std::min(cols_src, dst_cols);
  int p = 0;
#if NICOBENCH_ESN_AVX2
  for (; p + 8 <= rows_src; p += 8) {
    int j = 0;
    for (; j + 8 <= copy_cols; j += 8) {
      Transpose8x8(src + p + static_cast<long>(j) * lds, lds, dst + j + static_cast<long>(p) * ldd,
                   ldd);
    }
    for (; j < copy_cols; ++j) {
      for (int q = 0; q < 8; ++q) {
        dst[j + static_cast<long>(p + q) * ldd] = src[p + q + static_cast<long>(j) * lds];
      }
    }
  }
#endif
  for (; p < rows_src; ++p) {
    float* row = dst + static_cast<long>(p) * ldd;
    for (int j = 0; j < copy_cols; ++j) row[j] = src[p + static_cast<long>(j) * lds];
  }
  for (int q = 0; q < rows_src; ++q) {
    float* row = dst + static_cast<long>(q) * ldd;
    for (int j = copy_cols; j < dst_cols; ++j) row[j] = 0.0f;
  }
}

}  // namespace

int CsrProductWorkspace(const CsrMatrix& a, int n) {
  const int width = RoundUp8(std::min(n, kCsrPanel));
  return (a.cols + a.rows) * width;
}

void CsrProduct(const CsrMatrix& a, const float* b, int ldb, float* c, int ldc, int n,
                float* workspace) {
  NB_DEMAND(n >= 0 && ldb >= a.cols && ldc >= a.rows);
  const int blocks = a.blocks();
  for (int j0 = 0; j0 < n; j0 += kCsrPanel) {
    const int cols = std::min(kCsrPanel, n - j0);
    const int width = RoundUp8(cols);
    float* bt = workspace;                                      // [k x width], row-major
    float* ct = workspace + static_cast<long>(a.cols) * width;  // [m x width], row-major
    TransposeInto(b + static_cast<long>(j0) * ldb, ldb, a.cols, cols, bt, width);
#if NICOBENCH_ESN_AVX2
    NICOBENCH_DISPATCH(
        CsrPanel(a.rows, blocks, a.row_start.data(), a.col.data(), a.value.data(), bt, width, ct));
#else
    for (int blk = 0; blk < blocks; ++blk) {
      for (int i = 0; i < a.rows; ++i) {
        float* out = ct + static_cast<long>(i) * width;
        if (blk == 0) std::fill(out, out + width, 0.0f);
        const long r = static_cast<long>(blk) * a.rows + i;
        for (int e = a.row_start[r]; e < a.row_start[r + 1]; ++e) {
          const float* row = bt + static_cast<long>(a.col[e]) * width;
          for (int j = 0; j < width; ++j) out[j] = std::fma(a.value[e], row[j], out[j]);
        }
      }
    }
#endif
    // ct [m x width] row-major is C's panel transposed.
    TransposeInto(ct, width, cols, a.rows, c + static_cast<long>(j0) * ldc, ldc,
                  /*dst_cols=*/a.rows);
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
