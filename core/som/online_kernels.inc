// The body of online_kernels_v3.cc and online_kernels_v4.cc (see online_kernels.h).
// Included inside namespace nicobench::som::v3 or ::v4. Nothing here may call an inline
// function of another header (std::, Eigen): an inline function compiled with
// -march=x86-64-v4 could be merged at link time with the v3 copy. Intrinsics and
// __builtin_fmaf are safe; every helper has internal linkage.

namespace {

#if defined(__AVX512F__)
// 16 float lanes (AVX-512); masks are bit masks.
struct Lanes {
  using V = __m512;
  using M = __mmask16;
  static constexpr int kWidth = 16;
  static V Load(const float* p) { return _mm512_loadu_ps(p); }
  static void Store(float* p, V v) { _mm512_storeu_ps(p, v); }
  static V Set1(float x) { return _mm512_set1_ps(x); }
  static V Sub(V a, V b) { return _mm512_sub_ps(a, b); }
  static V Fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static V Min(V a, V b) { return _mm512_min_ps(a, b); }
  static float HorizontalMin(V v) { return _mm512_reduce_min_ps(v); }
  static bool AnyLess(V v, float bound) {
    return _mm512_cmp_ps_mask(v, _mm512_set1_ps(bound), _CMP_LT_OQ) != 0;
  }
  // Bit l set where lane l equals value.
  static unsigned EqualBits(V v, float value) {
    return _mm512_cmp_ps_mask(v, _mm512_set1_ps(value), _CMP_EQ_OQ);
  }
  // The first n < kWidth lanes.
  static M First(int n) { return static_cast<M>((1u << n) - 1u); }
  static V LoadFirst(const float* p, M m) { return _mm512_maskz_loadu_ps(m, p); }
  static void StoreFirst(float* p, M m, V v) { _mm512_mask_storeu_ps(p, m, v); }
};
#elif defined(__AVX2__) && defined(__FMA__)
// 8 float lanes (AVX2 + FMA); masks are all-ones lanes.
struct Lanes {
  using V = __m256;
  using M = __m256;
  static constexpr int kWidth = 8;
  static V Load(const float* p) { return _mm256_loadu_ps(p); }
  static void Store(float* p, V v) { _mm256_storeu_ps(p, v); }
  static V Set1(float x) { return _mm256_set1_ps(x); }
  static V Sub(V a, V b) { return _mm256_sub_ps(a, b); }
  static V Fma(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  static V Min(V a, V b) { return _mm256_min_ps(a, b); }
  static float HorizontalMin(V v) {
    __m128 m = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    m = _mm_min_ps(m, _mm_shuffle_ps(m, m, 0x4e));
    m = _mm_min_ps(m, _mm_shuffle_ps(m, m, 0xb1));
    return _mm_cvtss_f32(m);
  }
  static bool AnyLess(V v, float bound) {
    return _mm256_movemask_ps(_mm256_cmp_ps(v, _mm256_set1_ps(bound), _CMP_LT_OQ)) != 0;
  }
  static unsigned EqualBits(V v, float value) {
    return static_cast<unsigned>(
        _mm256_movemask_ps(_mm256_cmp_ps(v, _mm256_set1_ps(value), _CMP_EQ_OQ)));
  }
  static M First(int n) {
    return _mm256_cmp_ps(_mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), Set1(static_cast<float>(n)),
                         _CMP_LT_OQ);
  }
  static V LoadFirst(const float* p, M m) { return _mm256_maskload_ps(p, _mm256_castps_si256(m)); }
  static void StoreFirst(float* p, M m, V v) { _mm256_maskstore_ps(p, _mm256_castps_si256(m), v); }
};
#else
// One lane: the same operations in plain C++ (other architectures).
struct Lanes {
  using V = float;
  using M = bool;
  static constexpr int kWidth = 1;
  static V Load(const float* p) { return *p; }
  static void Store(float* p, V v) { *p = v; }
  static V Set1(float x) { return x; }
  static V Sub(V a, V b) { return a - b; }
  static V Fma(V a, V b, V c) { return __builtin_fmaf(a, b, c); }
  static V Min(V a, V b) { return b < a ? b : a; }
  static float HorizontalMin(V v) { return v; }
  static bool AnyLess(V v, float bound) { return v < bound; }
  static unsigned EqualBits(V v, float value) { return v == value ? 1u : 0u; }
  static M First(int) { return false; }
  static V LoadFirst(const float* p, M) { return *p; }
  static void StoreFirst(float*, M, V) {}
};
#endif

// Independent FMA chains per block: enough to hide the FMA latency without spilling.
constexpr int kVectors = 8;
constexpr int kBlock = kVectors * Lanes::kWidth;
static_assert(kOnlineChunk % kBlock == 0);

}  // namespace

int FeatureMajorBmu(const float* wt, int k_padded, int dim, const float* x) {
  float distance;
  return FeatureMajorBmuRange(wt, k_padded, dim, x, 0, k_padded, &distance);
}

int FeatureMajorBmuRange(const float* wt, int k_padded, int dim, const float* x, int j_begin,
                         int j_end, float* distance) {
  float best = __builtin_inff();
  int best_index = j_begin;
  for (int j0 = j_begin; j0 < j_end; j0 += kBlock) {
    Lanes::V acc[kVectors];
    for (int q = 0; q < kVectors; ++q) acc[q] = Lanes::Set1(0.0f);
    for (int f = 0; f < dim; ++f) {
      const float* w = wt + static_cast<long>(f) * k_padded + j0;
      const Lanes::V xf = Lanes::Set1(x[f]);
      for (int q = 0; q < kVectors; ++q) {
        const Lanes::V diff = Lanes::Sub(Lanes::Load(w + q * Lanes::kWidth), xf);
        acc[q] = Lanes::Fma(diff, diff, acc[q]);
      }
    }
    // Blocks are visited in increasing index and only a strictly smaller distance replaces
    // the best, at its first neuron in the block: the lowest-index argmin.
    Lanes::V block_min = acc[0];
    for (int q = 1; q < kVectors; ++q) block_min = Lanes::Min(block_min, acc[q]);
    if (!Lanes::AnyLess(block_min, best)) continue;
    best = Lanes::HorizontalMin(block_min);
    for (int q = 0; q < kVectors; ++q) {
      const unsigned bits = Lanes::EqualBits(acc[q], best);
      if (bits != 0) {
        best_index = j0 + q * Lanes::kWidth + __builtin_ctz(bits);
        break;
      }
    }
  }
  *distance = best;
  return best_index;
}

void UpdateRun(float* wt, int k_padded, int dim, int k_lo, int span, const float* coef,
               const float* x) {
  const int full = span - span % Lanes::kWidth;
  const Lanes::M tail = Lanes::First(span - full);
  for (int f = 0; f < dim; ++f) {
    float* w = wt + static_cast<long>(f) * k_padded + k_lo;
    const Lanes::V xv = Lanes::Set1(x[f]);
    for (int i = 0; i < full; i += Lanes::kWidth) {
      const Lanes::V wv = Lanes::Load(w + i);
      Lanes::Store(w + i, Lanes::Fma(Lanes::Load(coef + i), Lanes::Sub(xv, wv), wv));
    }
    if (full < span) {  // the same operation on the last lanes only
      const Lanes::V wv = Lanes::LoadFirst(w + full, tail);
      const Lanes::V cv = Lanes::LoadFirst(coef + full, tail);
      Lanes::StoreFirst(w + full, tail, Lanes::Fma(cv, Lanes::Sub(xv, wv), wv));
    }
  }
}
