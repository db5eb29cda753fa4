// The body of simd_kernels_v3.cc and simd_kernels_v4.cc (see simd_kernels.h). Included
// inside namespace nicobench::esn::NICOBENCH_SIMD_NAMESPACE after <immintrin.h>.
// Nothing here may call an inline function of another header (std::, Eigen): an inline
// function compiled with -march=x86-64-v4 could be merged at link time with the v3 copy.
// Intrinsics and __builtin_fmaf are safe; every helper has internal linkage.

namespace {

// 8 float lanes (AVX2 + FMA, also available in the v4 build).
struct Ymm {
  using V = __m256;
  static constexpr int kWidth = 8;
  static V Zero() { return _mm256_setzero_ps(); }
  static V Load(const float* p) { return _mm256_loadu_ps(p); }
  static void Store(float* p, V v) { _mm256_storeu_ps(p, v); }
  static V Set1(float x) { return _mm256_set1_ps(x); }
  static V Broadcast(const float* p) { return _mm256_broadcast_ss(p); }
  static V Fma(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  // c[0..8) += v, converted to double (exact).
  static void AddToDouble(double* c, V v) {
    const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(v));
    const __m256d hi = _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1));
    _mm256_storeu_pd(c, _mm256_add_pd(_mm256_loadu_pd(c), lo));
    _mm256_storeu_pd(c + 4, _mm256_add_pd(_mm256_loadu_pd(c + 4), hi));
  }
};

#if defined(__AVX512F__) && defined(__AVX512DQ__)
// 16 float lanes (AVX-512).
struct Zmm {
  using V = __m512;
  static constexpr int kWidth = 16;
  static V Zero() { return _mm512_setzero_ps(); }
  static V Load(const float* p) { return _mm512_loadu_ps(p); }
  static void Store(float* p, V v) { _mm512_storeu_ps(p, v); }
  static V Set1(float x) { return _mm512_set1_ps(x); }
  static V Broadcast(const float* p) { return _mm512_set1_ps(*p); }
  static V Fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static void AddToDouble(double* c, V v) {
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
    const __m512d hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(v, 1));
    _mm512_storeu_pd(c, _mm512_add_pd(_mm512_loadu_pd(c), lo));
    _mm512_storeu_pd(c + 8, _mm512_add_pd(_mm512_loadu_pd(c + 8), hi));
  }
};
using Wide = Zmm;
#else
using Wide = Ymm;
#endif

// kV vectors of L lanes by kCols columns of C = A B, the accumulators in registers over the
// whole k loop; every element one FMA chain over p = 0..k-1 from +0.
template <typename L, int kV, int kCols>
void DenseTile(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int k) {
  typename L::V acc[kV][kCols];
  for (int v = 0; v < kV; ++v) {
    for (int j = 0; j < kCols; ++j) acc[v][j] = L::Zero();
  }
  for (int p = 0; p < k; ++p) {
    const float* ap = a + static_cast<long>(p) * lda;
    typename L::V av[kV];
    for (int v = 0; v < kV; ++v) av[v] = L::Load(ap + L::kWidth * v);
    for (int j = 0; j < kCols; ++j) {
      const typename L::V bv = L::Broadcast(b + static_cast<long>(j) * ldb + p);
      for (int v = 0; v < kV; ++v) acc[v][j] = L::Fma(av[v], bv, acc[v][j]);
    }
  }
  for (int j = 0; j < kCols; ++j) {
    for (int v = 0; v < kV; ++v) L::Store(c + static_cast<long>(j) * ldc + L::kWidth * v, acc[v][j]);
  }
}

// Rows of a column-blocked CSR matrix times a row-major panel: kWide vectors of Wide lanes
// and kNarrow of Ymm lanes per row of the panel. Block b's nonzeros of row i continue the
// FMA chain its earlier blocks left in ct (block 0 starts it at +0), so every element is
// one chain over the columns in ascending order whatever the blocking.
template <int kWide, int kNarrow>
void CsrRows(int rows, int blocks, const int* row_start, const int* col, const float* value,
             const float* bt, int width, float* ct) {
  for (int b = 0; b < blocks; ++b) {
    const int* starts = row_start + static_cast<long>(b) * rows;
    for (int i = 0; i < rows; ++i) {
      float* out = ct + static_cast<long>(i) * width;
      Wide::V acc[kWide > 0 ? kWide : 1];
      Ymm::V tail[kNarrow > 0 ? kNarrow : 1];
      for (int q = 0; q < kWide; ++q) {
        acc[q] = b == 0 ? Wide::Zero() : Wide::Load(out + Wide::kWidth * q);
      }
      for (int q = 0; q < kNarrow; ++q) {
        tail[q] = b == 0 ? Ymm::Zero() : Ymm::Load(out + Wide::kWidth * kWide + 8 * q);
      }
      for (int e = starts[i]; e < starts[i + 1]; ++e) {
        const float* row = bt + static_cast<long>(col[e]) * width;
        const Wide::V w = Wide::Set1(value[e]);
        for (int q = 0; q < kWide; ++q) {
          acc[q] = Wide::Fma(w, Wide::Load(row + Wide::kWidth * q), acc[q]);
        }
        if constexpr (kNarrow > 0) {
          const Ymm::V wn = Ymm::Set1(value[e]);
          for (int q = 0; q < kNarrow; ++q) {
            tail[q] = Ymm::Fma(wn, Ymm::Load(row + Wide::kWidth * kWide + 8 * q), tail[q]);
          }
        }
      }
      for (int q = 0; q < kWide; ++q) Wide::Store(out + Wide::kWidth * q, acc[q]);
      for (int q = 0; q < kNarrow; ++q) Ymm::Store(out + Wide::kWidth * kWide + 8 * q, tail[q]);
    }
  }
}

template <int kEights>
void CsrRowsOfWidth(int rows, int blocks, const int* row_start, const int* col,
                    const float* value, const float* bt, float* ct) {
  constexpr int kPerWide = Wide::kWidth / 8;
  CsrRows<kEights / kPerWide, kEights % kPerWide>(rows, blocks, row_start, col, value, bt,
                                                  8 * kEights, ct);
}

// Rows and columns per Gram tile: 3 x 8 accumulators in AVX-512's 32 registers (with 3
// loads and 1 broadcast; 8 columns halve the passes over the row tile against 4), 2 x 4 in
// AVX2's 16 (3 x 4 + 3 loads + 1 broadcast would spill).
constexpr int kGramTileRows = (Wide::kWidth == 16 ? 3 : 2) * Wide::kWidth;
constexpr int kGramTileCols = Wide::kWidth == 16 ? 8 : 4;

// One tile of A A^T from the packed block (tile-major: tile t holds rows [t H, t H + H) of
// every sample, sample after sample): rows of tile `t` by columns [j0, j0 + C), each element
// one FMA chain over p = 0..k-1, then added in double to the elements of c with row and
// column < n.
void GramTile(const float* packed, int k, int t, int j0, int n, double* c, int ldc) {
  constexpr int kH = kGramTileRows;
  constexpr int kV = kH / Wide::kWidth;
  constexpr int kC = kGramTileCols;
  const float* at = packed + static_cast<long>(t) * kH * k;
  const float* bt = packed + static_cast<long>(j0 / kH) * kH * k + j0 % kH;
  Wide::V acc[kV][kC];
  for (int v = 0; v < kV; ++v) {
    for (int j = 0; j < kC; ++j) acc[v][j] = Wide::Zero();
  }
  for (int p = 0; p < k; ++p) {
    const float* ap = at + static_cast<long>(p) * kH;
    const float* bp = bt + static_cast<long>(p) * kH;
    Wide::V av[kV];
    for (int v = 0; v < kV; ++v) av[v] = Wide::Load(ap + Wide::kWidth * v);
    for (int j = 0; j < kC; ++j) {
      const Wide::V bv = Wide::Broadcast(bp + j);
      for (int v = 0; v < kV; ++v) acc[v][j] = Wide::Fma(av[v], bv, acc[v][j]);
    }
  }
  const int i0 = t * kH;
  if (i0 + kH <= n && j0 + kC <= n) {
    for (int j = 0; j < kC; ++j) {
      double* cj = c + static_cast<long>(j0 + j) * ldc + i0;
      for (int v = 0; v < kV; ++v) Wide::AddToDouble(cj + Wide::kWidth * v, acc[v][j]);
    }
    return;
  }
  // The tile crosses row or column n: through a buffer, so that acc is only ever indexed
  // by constants (otherwise the compiler keeps it in memory inside the loop above).
  float tile[kC][kH];
  for (int j = 0; j < kC; ++j) {
    for (int v = 0; v < kV; ++v) Wide::Store(&tile[j][Wide::kWidth * v], acc[v][j]);
  }
  for (int j = 0; j < kC && j0 + j < n; ++j) {
    double* cj = c + static_cast<long>(j0 + j) * ldc;
    for (int r = 0; r < kH && i0 + r < n; ++r) cj[i0 + r] += tile[j][r];
  }
}

}  // namespace

void CsrPanel(int rows, int blocks, const int* row_start, const int* col, const float* value,
              const float* bt, int width, float* ct) {
  switch (width / 8) {
    case 1:
      return CsrRowsOfWidth<1>(rows, blocks, row_start, col, value, bt, ct);
    case 2:
      return CsrRowsOfWidth<2>(rows, blocks, row_start, col, value, bt, ct);
    case 3:
      return CsrRowsOfWidth<3>(rows, blocks, row_start, col, value, bt, ct);
    case 4:
      return CsrRowsOfWidth<4>(rows, blocks, row_start, col, value, bt, ct);
    case 5:
      return CsrRowsOfWidth<5>(rows, blocks, row_start, col, value, bt, ct);
    case 6:
      return CsrRowsOfWidth<6>(rows, blocks, row_start, col, value, bt, ct);
    case 7:
      return CsrRowsOfWidth<7>(rows, blocks, row_start, col, value, bt, ct);
    default:
      return CsrRowsOfWidth<8>(rows, blocks, row_start, col, value, bt, ct);
  }
}

void DenseProduct(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int m,
                  int k, int n) {
  // 3 vectors by 4 columns (AVX2: 12 of 16 registers) or by 8 (AVX-512: 24 of 32); row
  // blocks outside, column panels inside, so a strip of A stays in cache over B's panels.
  constexpr int kW = Wide::kWidth;
  constexpr int kCols = kW == 16 ? 8 : 4;
  const int panels = n / kCols;
  auto rows_of = [&](auto tile, int rows, int& i) __attribute__((always_inline)) {
    for (; i + rows <= m; i += rows) {
      for (int q = 0; q < panels; ++q) {
        tile(a + i, b + static_cast<long>(kCols * q) * ldb, c + static_cast<long>(kCols * q) * ldc + i);
      }
    }
  };
  int i = 0;
  rows_of([&](const float* ai, const float* bq, float* cq) {
    DenseTile<Wide, 3, kCols>(ai, lda, bq, ldb, cq, ldc, k);
  }, 3 * kW, i);
  rows_of([&](const float* ai, const float* bq, float* cq) {
    DenseTile<Wide, 1, kCols>(ai, lda, bq, ldb, cq, ldc, k);
  }, kW, i);
  rows_of([&](const float* ai, const float* bq, float* cq) {
    DenseTile<Ymm, 1, kCols>(ai, lda, bq, ldb, cq, ldc, k);
  }, 8, i);
  // The remaining columns one at a time, with as many independent accumulators as fit.
  for (int j = kCols * panels; j < n; ++j) {
    const float* bj = b + static_cast<long>(j) * ldb;
    float* cj = c + static_cast<long>(j) * ldc;
    int r = 0;
    for (; r + 8 * kW <= m; r += 8 * kW) DenseTile<Wide, 8, 1>(a + r, lda, bj, ldb, cj + r, ldc, k);
    for (; r + kW <= m; r += kW) DenseTile<Wide, 1, 1>(a + r, lda, bj, ldb, cj + r, ldc, k);
    for (; r < m; r += 8) DenseTile<Ymm, 1, 1>(a + r, lda, bj, ldb, cj + r, ldc, k);
  }
}

int GramWorkspace(int n, int k) {
  return (n + kGramTileRows - 1) / kGramTileRows * kGramTileRows * k;
}

void AddGramLower(const float* a, int lda, int n, int k, double* c, int ldc, float* work) {
  constexpr int kH = kGramTileRows;
  const int tiles = (n + kH - 1) / kH;
  // Pack tile-major so that both operands stream through contiguous memory (in a block
  // with 1,000 features every sample would otherwise start a new 4 KiB page).
  for (int t = 0; t < tiles; ++t) {
    float* dst = work + static_cast<long>(t) * kH * k;
    const int rows = n - t * kH < kH ? n - t * kH : kH;
    for (int p = 0; p < k; ++p) {
      const float* src = a + static_cast<long>(p) * lda + t * kH;
      float* out = dst + static_cast<long>(p) * kH;
      for (int r = 0; r < rows; ++r) out[r] = src[r];
      for (int r = rows; r < kH; ++r) out[r] = 0.0f;
    }
  }
  for (int t = 0; t < tiles; ++t) {
    // Column panels that reach the lower triangle of this row tile.
    for (int j0 = 0; j0 < (t + 1) * kH && j0 < n; j0 += kGramTileCols) {
      GramTile(work, k, t, j0, n, c, ldc);
    }
  }
}

namespace {

// The smaller of two (distance, neuron) candidates: ties to the lower neuron.
void TakeIfNearer(float distance, int neuron, float* best_distance, int* best) {
  if (distance < *best_distance || (distance == *best_distance && neuron < *best)) {
    *best_distance = distance;
    *best = neuron;
  }
}

// Per-lane minima (no NaN lane) merged into (*best_distance, *best) as TakeIfNearer over the
// lanes in any order would: the smallest distance, ties to the lowest neuron. Without a
// branch per lane (which mispredicts on near-equal lanes).
#if defined(__AVX512F__)
// (The masked forms with every lane set: GCC 12's unmasked ones pass an undefined source
// that -Wuninitialized flags in the sanitizer build.)
void TakeLanesIfNearer(__m512 d, __m512i n, float* best_distance, int* best) {
  constexpr __mmask16 kAll = 0xffff;
  const auto min_of = [&](__m512 v, __m512 w) { return _mm512_mask_min_ps(v, kAll, v, w); };
  __m512 m = min_of(d, _mm512_mask_shuffle_f32x4(d, kAll, d, d, 0x4e));  // 128-bit lanes 2301
  m = min_of(m, _mm512_mask_shuffle_f32x4(m, kAll, m, m, 0xb1));         // 1032
  m = min_of(m, _mm512_mask_permute_ps(m, kAll, m, 0x4e));               // within a lane: 2301
  m = min_of(m, _mm512_mask_permute_ps(m, kAll, m, 0xb1));               // 1032
  const __mmask16 at = _mm512_cmp_ps_mask(d, m, _CMP_EQ_OQ);
  __m512i i = _mm512_mask_blend_epi32(at, _mm512_set1_epi32(0x7fffffff), n);
  const auto imin_of = [&](__m512i v, __m512i w) { return _mm512_mask_min_epi32(v, kAll, v, w); };
  i = imin_of(i, _mm512_mask_shuffle_i32x4(i, kAll, i, i, 0x4e));
  i = imin_of(i, _mm512_mask_shuffle_i32x4(i, kAll, i, i, 0xb1));
  i = imin_of(i, _mm512_mask_shuffle_epi32(i, kAll, i, static_cast<_MM_PERM_ENUM>(0x4e)));
  i = imin_of(i, _mm512_mask_shuffle_epi32(i, kAll, i, static_cast<_MM_PERM_ENUM>(0xb1)));
  TakeIfNearer(_mm_cvtss_f32(_mm512_castps512_ps128(m)),
               _mm_cvtsi128_si32(_mm512_castsi512_si128(i)), best_distance, best);
}
#else
void TakeLanesIfNearer(__m256 d, __m256i n, float* best_distance, int* best) {
  __m256 m = _mm256_min_ps(d, _mm256_permute2f128_ps(d, d, 1));
  m = _mm256_min_ps(m, _mm256_permute_ps(m, 0x4e));  // lanes 2, 3, 0, 1 of each half
  m = _mm256_min_ps(m, _mm256_permute_ps(m, 0xb1));  // lanes 1, 0, 3, 2
  const __m256i at = _mm256_castps_si256(_mm256_cmp_ps(d, m, _CMP_EQ_OQ));
  __m256i i = _mm256_blendv_epi8(_mm256_set1_epi32(0x7fffffff), n, at);
  i = _mm256_min_epi32(i, _mm256_permute2x128_si256(i, i, 1));
  i = _mm256_min_epi32(i, _mm256_shuffle_epi32(i, 0x4e));
  i = _mm256_min_epi32(i, _mm256_shuffle_epi32(i, 0xb1));
  TakeIfNearer(_mm256_cvtss_f32(m), _mm256_cvtsi256_si32(i), best_distance, best);
}
#endif

}  // namespace


namespace {

constexpr int kMaxQueries = 8;

// NearestAndMaskedNearest for Q queries at once (see NearestAndMaskedNearestMany): every
// codebook line is loaded once for all Q, and the Q FMA chains of a group are independent.
// Each query's distances are its own chains, its minima its own lanes, so each query gets
// the neurons it would get alone. kMasked false: the nearest of all only (FindBmu's), with
// masks, masked_guesses and masked unread.
template <int Q, bool kMasked = true>
void NearestAndMaskedOf(const float* wt, int neurons, int dims, const float* x, int x_stride,
                        const std::uint64_t* const* masks, const int* guesses,
                        const int* masked_guesses, int* nearest, int* masked, bool* decided) {
  const float inf = __builtin_inff();
  // The guesses' distances bound the two minima from the start (a neuron of the mask is a
  // neuron too).
  float bound[Q], masked_bound[Q];
  for (int q = 0; q < Q; ++q) {
    const float* xq = x + static_cast<long>(q) * x_stride;
    float b = 0.0f, mb = 0.0f;
    for (int k = 0; k < dims; ++k) {
      const float diff = wt[static_cast<long>(k) * neurons + guesses[q]] - xq[k];
      b = __builtin_fmaf(diff, diff, b);
      if constexpr (kMasked) {
        const float masked_diff = wt[static_cast<long>(k) * neurons + masked_guesses[q]] - xq[k];
        mb = __builtin_fmaf(masked_diff, masked_diff, mb);
      }
    }
    bound[q] = kMasked && mb < b ? mb : b;
    masked_bound[q] = mb;
  }
  // Per query and lane the first nearest neuron of all and of the mask's (strict <: ties
  // keep the lower neuron, as the neurons come in ascending order), merged over the lanes at
  // the end.
  float best_all[Q], best_masked[Q];
  int all_at[Q], masked_at[Q];
  for (int q = 0; q < Q; ++q) {
    best_all[q] = best_masked[q] = inf;
    all_at[q] = masked_at[q] = 0;
  }
  int i = 0;
  // A group of neurons is abandoned once, for every query, no partial sum is both below its
  // lane's best of all and at most the bound of all (nor, for a neuron of the mask, below its
  // lane's best of the mask and at most the mask's bound): partial sums only grow, so none of
  // them could win a minimum (a neuron as far as a guess is kept: it may come first).
#if defined(__AVX512F__)
  if (neurons >= 16) {
    __m512 lane_all[Q], lane_masked[Q], bound16[Q], masked_bound16[Q];
    __m512i index_all[Q], index_masked[Q];
    for (int q = 0; q < Q; ++q) {
      lane_all[q] = lane_masked[q] = _mm512_set1_ps(inf);
      index_all[q] = index_masked[q] = _mm512_setzero_si512();
      bound16[q] = _mm512_set1_ps(bound[q]);
      masked_bound16[q] = _mm512_set1_ps(masked_bound[q]);
    }
    const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    for (; i + 16 <= neurons; i += 16) {
      // i % 16 == 0: the 16 bits lie in one word.
      __mmask16 in[Q];
      __m512 sum[Q];
      for (int q = 0; q < Q; ++q) {
        in[q] = kMasked ? static_cast<__mmask16>(masks[q][i >> 6] >> (i & 63)) : 0;
        sum[q] = _mm512_setzero_ps();
      }
      bool abandoned = false;
      for (int k = 0; k < dims; ++k) {
        const __m512 w = _mm512_loadu_ps(wt + static_cast<long>(k) * neurons + i);
        for (int q = 0; q < Q; ++q) {
          const __m512 diff = _mm512_sub_ps(w, _mm512_set1_ps(x[static_cast<long>(q) * x_stride + k]));
          sum[q] = _mm512_fmadd_ps(diff, diff, sum[q]);
        }
        if ((k & 3) == 3 && k + 1 < dims) {
          __mmask16 live = 0;
          for (int q = 0; q < Q; ++q) {
            live |= _mm512_mask_cmp_ps_mask(_mm512_cmp_ps_mask(sum[q], bound16[q], _CMP_LE_OQ),
                                            sum[q], lane_all[q], _CMP_LT_OQ);
            if constexpr (kMasked) {
              live |= _mm512_mask_cmp_ps_mask(
                  _mm512_mask_cmp_ps_mask(in[q], sum[q], masked_bound16[q], _CMP_LE_OQ), sum[q],
                  lane_masked[q], _CMP_LT_OQ);
            }
          }
          if (live == 0) {
            abandoned = true;
            break;
          }
        }
      }
      if (abandoned) continue;
      const __m512i index = _mm512_add_epi32(lanes, _mm512_set1_epi32(i));
      for (int q = 0; q < Q; ++q) {
        const __mmask16 better = _mm512_cmp_ps_mask(sum[q], lane_all[q], _CMP_LT_OQ);
        lane_all[q] = _mm512_mask_mov_ps(lane_all[q], better, sum[q]);
        index_all[q] = _mm512_mask_mov_epi32(index_all[q], better, index);
        if constexpr (!kMasked) continue;
        const __mmask16 better_masked =
            _mm512_mask_cmp_ps_mask(in[q], sum[q], lane_masked[q], _CMP_LT_OQ);
        lane_masked[q] = _mm512_mask_mov_ps(lane_masked[q], better_masked, sum[q]);
        index_masked[q] = _mm512_mask_mov_epi32(index_masked[q], better_masked, index);
      }
    }
    for (int q = 0; q < Q; ++q) {
      TakeLanesIfNearer(lane_all[q], index_all[q], &best_all[q], &all_at[q]);
      if constexpr (kMasked) {
        TakeLanesIfNearer(lane_masked[q], index_masked[q], &best_masked[q], &masked_at[q]);
      }
    }
  }
#else
  if (neurons >= 8) {
    __m256 lane_all[Q], lane_masked[Q], bound8[Q], masked_bound8[Q];
    __m256i index_all[Q], index_masked[Q];
    for (int q = 0; q < Q; ++q) {
      lane_all[q] = lane_masked[q] = _mm256_set1_ps(inf);
      index_all[q] = index_masked[q] = _mm256_setzero_si256();
      bound8[q] = _mm256_set1_ps(bound[q]);
      masked_bound8[q] = _mm256_set1_ps(masked_bound[q]);
    }
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    for (; i + 8 <= neurons; i += 8) {
      // i % 8 == 0: the 8 bits lie in one word; each lane's bit spread over the lane.
      __m256 in[Q], sum[Q];
      for (int q = 0; q < Q; ++q) {
        const int byte = kMasked ? static_cast<int>((masks[q][i >> 6] >> (i & 63)) & 0xffu) : 0;
        in[q] = _mm256_castsi256_ps(
            _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(byte), bit), bit));
        sum[q] = _mm256_setzero_ps();
      }
      bool abandoned = false;
      for (int k = 0; k < dims; ++k) {
        const __m256 w = _mm256_loadu_ps(wt + static_cast<long>(k) * neurons + i);
        for (int q = 0; q < Q; ++q) {
          const __m256 diff = _mm256_sub_ps(w, _mm256_set1_ps(x[static_cast<long>(q) * x_stride + k]));
          sum[q] = _mm256_fmadd_ps(diff, diff, sum[q]);
        }
        if ((k & 3) == 3 && k + 1 < dims) {
          __m256 live = _mm256_setzero_ps();
          for (int q = 0; q < Q; ++q) {
            const __m256 live_all = _mm256_and_ps(_mm256_cmp_ps(sum[q], bound8[q], _CMP_LE_OQ),
                                                  _mm256_cmp_ps(sum[q], lane_all[q], _CMP_LT_OQ));
            live = _mm256_or_ps(live, live_all);
            if constexpr (kMasked) {
              live = _mm256_or_ps(
                  live, _mm256_and_ps(_mm256_and_ps(in[q], _mm256_cmp_ps(sum[q], masked_bound8[q],
                                                                         _CMP_LE_OQ)),
                                      _mm256_cmp_ps(sum[q], lane_masked[q], _CMP_LT_OQ)));
            }
          }
          if (_mm256_movemask_ps(live) == 0) {
            abandoned = true;
            break;
          }
        }
      }
      if (abandoned) continue;
      const __m256i index = _mm256_add_epi32(lanes, _mm256_set1_epi32(i));
      for (int q = 0; q < Q; ++q) {
        const __m256 better = _mm256_cmp_ps(sum[q], lane_all[q], _CMP_LT_OQ);
        lane_all[q] = _mm256_blendv_ps(lane_all[q], sum[q], better);
        index_all[q] = _mm256_castps_si256(_mm256_blendv_ps(
            _mm256_castsi256_ps(index_all[q]), _mm256_castsi256_ps(index), better));
        if constexpr (!kMasked) continue;
        const __m256 better_masked =
            _mm256_and_ps(in[q], _mm256_cmp_ps(sum[q], lane_masked[q], _CMP_LT_OQ));
        lane_masked[q] = _mm256_blendv_ps(lane_masked[q], sum[q], better_masked);
        index_masked[q] = _mm256_castps_si256(_mm256_blendv_ps(
            _mm256_castsi256_ps(index_masked[q]), _mm256_castsi256_ps(index), better_masked));
      }
    }
    for (int q = 0; q < Q; ++q) {
      TakeLanesIfNearer(lane_all[q], index_all[q], &best_all[q], &all_at[q]);
      if constexpr (kMasked) {
        TakeLanesIfNearer(lane_masked[q], index_masked[q], &best_masked[q], &masked_at[q]);
      }
    }
  }
#endif
  for (int q = 0; q < Q; ++q) {
    const float* xq = x + static_cast<long>(q) * x_stride;
    for (int r = i; r < neurons; ++r) {
      float sum = 0.0f;
      for (int k = 0; k < dims; ++k) {
        const float diff = wt[static_cast<long>(k) * neurons + r] - xq[k];
        sum = __builtin_fmaf(diff, diff, sum);
      }
      if (sum < best_all[q]) {
        best_all[q] = sum;
        all_at[q] = r;
      }
      if (kMasked && ((masks[q][r >> 6] >> (r & 63)) & 1u) != 0 && sum < best_masked[q]) {
        best_masked[q] = sum;
        masked_at[q] = r;
      }
    }
    // No finite minimum (a NaN or +inf distance, or an empty mask): the caller decides.
    decided[q] = best_all[q] < inf && (!kMasked || best_masked[q] < inf);
    nearest[q] = all_at[q];
    if (kMasked) masked[q] = masked_at[q];
  }
}

}  // namespace

bool NearestAndMaskedNearest(const float* wt, int neurons, int dims, const float* x,
                             const std::uint64_t* mask, int guess, int masked_guess,
                             int* nearest, int* masked) {
  int n = 0, m = 0;
  bool decided = false;
  NearestAndMaskedOf<1>(wt, neurons, dims, x, dims, &mask, &guess, &masked_guess, &n, &m,
                        &decided);
  if (!decided) return false;
  *nearest = n;
  *masked = m;
  return true;
}

namespace {

// NearestAndMaskedOf<Q, kMasked> over `queries` queries, up to kMaxQueries per pass.
template <bool kMasked>
void ManyQueriesInPasses(const float* wt, int neurons, int dims, const float* x, int x_stride,
                         int queries, const std::uint64_t* const* masks, const int* guesses,
                         const int* masked_guesses, int* nearest, int* masked, bool* decided) {
  using Kernel = void (*)(const float*, int, int, const float*, int, const std::uint64_t* const*,
                          const int*, const int*, int*, int*, bool*);
  static constexpr Kernel kOf[kMaxQueries] = {
      &NearestAndMaskedOf<1, kMasked>, &NearestAndMaskedOf<2, kMasked>,
      &NearestAndMaskedOf<3, kMasked>, &NearestAndMaskedOf<4, kMasked>,
      &NearestAndMaskedOf<5, kMasked>, &NearestAndMaskedOf<6, kMasked>,
      &NearestAndMaskedOf<7, kMasked>, &NearestAndMaskedOf<8, kMasked>};
  for (int q = 0; q < queries; q += kMaxQueries) {
    const int count = queries - q < kMaxQueries ? queries - q : kMaxQueries;
    // Without a mask the mask arguments are null, and stay so (no offset on a null pointer).
    kOf[count - 1](wt, neurons, dims, x + static_cast<long>(q) * x_stride,
                   x_stride, kMasked ? masks + q : nullptr, guesses + q,
                   kMasked ? masked_guesses + q : nullptr, nearest + q,
                   kMasked ? masked + q : nullptr, decided + q);
  }
}

}  // namespace

void NearestAndMaskedNearestMany(const float* wt, int neurons, int dims, const float* x,
                                 int x_stride, int queries, const std::uint64_t* const* masks,
                                 const int* guesses, const int* masked_guesses, int* nearest,
                                 int* masked, bool* decided) {
  ManyQueriesInPasses<true>(wt, neurons, dims, x, x_stride, queries, masks, guesses,
                            masked_guesses, nearest, masked, decided);
}

void NearestNeuronsMany(const float* wt, int neurons, int dims, const float* x, int x_stride,
                        int queries, const int* guesses, int* nearest, bool* decided) {
  ManyQueriesInPasses<false>(wt, neurons, dims, x, x_stride, queries, nullptr, guesses, nullptr,
                             nearest, nullptr, decided);
}
