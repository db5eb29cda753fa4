#include "core/som/bmu_search.h"

#include <algorithm>
#include <limits>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "core/common/check.h"

namespace nicobench::som {

namespace {

// Lowest-index minimum and runner-up of norms[j] + d[j] over j in [0, k).
// The branchy scalar update is exact; the AVX2 path only skips 8-wide chunks that hold
// no value below the current runner-up, so it returns the same indices.
template <bool kSecond>
inline void ArgMin2(const float* norms, const float* d, int k, int* best_out, int* second_out) {
  float best = std::numeric_limits<float>::infinity();
  float runner = std::numeric_limits<float>::infinity();
  int best_index = 0;
  int runner_index = -1;
  auto visit = [&](int j) {
    const float v = norms[j] + d[j];
    if (kSecond) {
      if (v < runner) {
        if (v < best) {
          runner = best;
          runner_index = best_index;
          best = v;
          best_index = j;
        } else {
          runner = v;
          runner_index = j;
        }
      }
    } else if (v < best) {
      best = v;
      best_index = j;
    }
  };
  int j = 0;
#if defined(__AVX2__)
  for (; j + 8 <= k; j += 8) {
    const __m256 v = _mm256_add_ps(_mm256_loadu_ps(norms + j), _mm256_loadu_ps(d + j));
    const __m256 bound = _mm256_set1_ps(kSecond ? runner : best);
    if (_mm256_movemask_ps(_mm256_cmp_ps(v, bound, _CMP_LT_OQ)) != 0) {
      for (int jj = j; jj < j + 8; ++jj) visit(jj);
    }
  }
#endif
  for (; j < k; ++j) visit(j);
  // A first chunk of all +inf would leave best_index at 0: that is the lowest index.
  *best_out = best_index;
  if (kSecond) *second_out = runner_index;
}

}  // namespace

void FindBmusInto(ConstRef<MatrixXf> codebook, ConstRef<VectorXf> squared_norms,
                  ConstRef<MatrixXf> samples, const Parallelism& parallelism, int* bmu, int* second,
                  float* distance) {
  // Indices are int (BMUs are stored as int32): a map or a sample count beyond INT_MAX
  // would wrap around, so it is refused before narrowing.
  constexpr Eigen::Index kMaxIndex = std::numeric_limits<int>::max();
  NB_THROW_UNLESS(codebook.cols() <= kMaxIndex,
                  "som: expected at most " << kMaxIndex << " neurons, got " << codebook.cols());
  NB_THROW_UNLESS(samples.cols() <= kMaxIndex - kBmuBlockSamples,
                  "som: expected at most " << kMaxIndex - kBmuBlockSamples << " samples, got "
                                           << samples.cols());
  const Eigen::Index dim = codebook.rows();
  const int k = static_cast<int>(codebook.cols());
  const int n = static_cast<int>(samples.cols());
  NB_DEMAND(samples.rows() == dim && squared_norms.size() == k && k >= 1);
  NB_DEMAND(second == nullptr || k >= 2);
  if (n == 0) return;
  // -2 W^T, scaled once: multiplying by -2 is exact in binary floating point.
  const MatrixXf minus_two_wt = -2.0f * codebook.transpose();
  const int num_blocks = (n + kBmuBlockSamples - 1) / kBmuBlockSamples;
#pragma omp parallel num_threads(parallelism.num_threads())
  {
    MatrixXf d(k, kBmuBlockSamples);
#pragma omp for schedule(static)
    for (int b = 0; b < num_blocks; ++b) {
      const int start = b * kBmuBlockSamples;
      const int count = std::min(kBmuBlockSamples, n - start);
      auto block = d.leftCols(count);
      block.noalias() = minus_two_wt * samples.middleCols(start, count);
      for (int i = 0; i < count; ++i) {
        const int s = start + i;
        if (second != nullptr) {
          ArgMin2<true>(squared_norms.data(), block.col(i).data(), k, &bmu[s], &second[s]);
        } else {
          ArgMin2<false>(squared_norms.data(), block.col(i).data(), k, &bmu[s], nullptr);
        }
        if (distance != nullptr) {
          distance[s] = (samples.col(s) - codebook.col(bmu[s])).norm();
        }
      }
    }
  }
}

BmuResult FindBmus(const SomMap& map, ConstRef<MatrixXf> samples, const Parallelism& parallelism,
                   bool with_second) {
  NB_THROW_UNLESS(samples.rows() == map.dimension(), "som samples: expected dimension "
                                                         << map.dimension() << " (the map's), got "
                                                         << samples.rows());
  NB_THROW_UNLESS(samples.allFinite(), "som samples: expected finite values, got NaN or inf");
  const Eigen::Index n = samples.cols();
  BmuResult result;
  result.bmu.resize(n);
  result.distance.resize(n);
  const bool second = with_second && map.size() >= 2;
  if (second) result.second.resize(n);
  FindBmusInto(map.codebook(), map.squared_norms(), samples, parallelism, result.bmu.data(),
               second ? result.second.data() : nullptr, result.distance.data());
  return result;
}

}  // namespace nicobench::som
