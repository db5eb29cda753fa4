#include "core/som/online_trainer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/som/som_init.h"

namespace nicobench::som {

namespace {

constexpr int kChunk = internal::kOnlineChunk;  // 4 AVX2 registers of neurons
constexpr float kPaddingWeight = 1e18f;         // padded neurons: distance ~1e36, never a BMU
constexpr double kHexRowSpacing = 0.86602540378443864676;

// table[m] = exp(-(m unit)^2 / (2 sigma^2)) for m = 0 .. count-1, by the recurrence
// g(m+1) = g(m) q^(2m+1) with q = exp(-unit^2 / (2 sigma^2)).
void GaussianTable(double unit, double sigma, int count, double* table) {
  const double q = std::exp(-unit * unit / (2.0 * sigma * sigma));
  const double q2 = q * q;
  double value = 1.0;
  double ratio = q;
  for (int m = 0; m < count; ++m) {
    table[m] = value;
    value *= ratio;
    ratio *= q2;
  }
}

// Index of the lowest-index minimum of ||x - w_j||^2 over the K real neurons.
// AVX2 path: 32 neurons per chunk in 4 registers, with partial-distance elimination:
// every 4 features, a chunk none of whose partial sums is below the best distance so far
// is abandoned. Partial sums of squares never decrease, so this is exact, and surviving
// chunks accumulate in the same order as the plain loop.
}  // namespace

int internal::FeatureMajorBmu(const float* wt, int k_padded, int dim, const float* x) {
  float best = std::numeric_limits<float>::infinity();
  int best_index = 0;
  alignas(32) float acc[kChunk];
  for (int j0 = 0; j0 < k_padded; j0 += kChunk) {
#if defined(__AVX2__)
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    const __m256 bound = _mm256_set1_ps(best);
    bool beaten = false;
    for (int f = 0; f < dim; ++f) {
      const float* w = wt + static_cast<std::size_t>(f) * k_padded + j0;
      const __m256 xf = _mm256_set1_ps(x[f]);
      const __m256 d0 = _mm256_sub_ps(_mm256_loadu_ps(w), xf);
      const __m256 d1 = _mm256_sub_ps(_mm256_loadu_ps(w + 8), xf);
      const __m256 d2 = _mm256_sub_ps(_mm256_loadu_ps(w + 16), xf);
      const __m256 d3 = _mm256_sub_ps(_mm256_loadu_ps(w + 24), xf);
      a0 = _mm256_fmadd_ps(d0, d0, a0);
      a1 = _mm256_fmadd_ps(d1, d1, a1);
      a2 = _mm256_fmadd_ps(d2, d2, a2);
      a3 = _mm256_fmadd_ps(d3, d3, a3);
      if ((f & 3) == 3 || f == dim - 1) {
        const __m256 lt = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(a0, bound, _CMP_LT_OQ),
                                                    _mm256_cmp_ps(a1, bound, _CMP_LT_OQ)),
                                       _mm256_or_ps(_mm256_cmp_ps(a2, bound, _CMP_LT_OQ),
                                                    _mm256_cmp_ps(a3, bound, _CMP_LT_OQ)));
        if (_mm256_movemask_ps(lt) == 0) break;
        beaten = f == dim - 1;
      }
    }
    if (!beaten) continue;
    _mm256_store_ps(acc, a0);
    _mm256_store_ps(acc + 8, a1);
    _mm256_store_ps(acc + 16, a2);
    _mm256_store_ps(acc + 24, a3);
#else
    for (int jj = 0; jj < kChunk; ++jj) acc[jj] = 0.0f;
    for (int f = 0; f < dim; ++f) {
      const float* w = wt + static_cast<std::size_t>(f) * k_padded + j0;
      const float xf = x[f];
      for (int jj = 0; jj < kChunk; ++jj) {
        const float diff = w[jj] - xf;
        acc[jj] += diff * diff;
      }
    }
#endif
    for (int jj = 0; jj < kChunk; ++jj) {
      if (acc[jj] < best) {
        best = acc[jj];
        best_index = j0 + jj;
      }
    }
  }
  return best_index;
}

OnlineTrainer::OnlineTrainer(SomConfig config) : config_(std::move(config)) { config_.Validate(); }

TrainedSom OnlineTrainer::Train(ConstRef<MatrixXf> samples, const Parallelism& parallelism) const {
  internal::CheckTrainingSamples(samples);
  const SomGrid grid = config_.grid();
  const SomMap initial = InitialMap(config_, samples, parallelism);
  const int dim = static_cast<int>(samples.rows());
  const int n = static_cast<int>(samples.cols());
  const int k = grid.size();
  const int k_padded = (k + kChunk - 1) / kChunk * kChunk;
  const bool hex = grid.topology() == Topology::kHexagonal;
  const double row_unit = hex ? kHexRowSpacing : 1.0;

  // Feature-major working codebook: wt(j, f), neuron j contiguous per feature.
  MatrixXf wt = MatrixXf::Constant(k_padded, dim, kPaddingWeight);
  wt.topRows(k) = initial.codebook().transpose();

  std::vector<double> gx(2 * grid.cols() + 2);  // half-cell column offsets
  std::vector<double> gy(grid.rows());          // whole-row offsets
  std::vector<float> coef(static_cast<std::size_t>(grid.size()));  // [rows updated x count]
  std::vector<float> col_factor[2] = {std::vector<float>(grid.cols()),
                                      std::vector<float>(grid.cols())};
  std::vector<float> col_dx2[2] = {col_factor[0], col_factor[0]};
  std::vector<int> order(n);
  const Rng order_base(config_.seed, Stream::kSomOrder);
  const double total_steps = static_cast<double>(config_.epochs) * n;

  TrainedSom result{initial, {}};
  std::int64_t step = 0;
  for (int epoch = 0; epoch < config_.epochs; ++epoch) {
    Rng rng(order_base.DeriveSeed(static_cast<std::uint64_t>(epoch)),
            static_cast<std::uint64_t>(epoch));
    std::iota(order.begin(), order.end(), 0);
    rng.Shuffle(order);
    double alpha = 0, sigma = 0;
    for (const int s : order) {
      const double t = total_steps > 1 ? step / (total_steps - 1) : 0.0;
      alpha = config_.alpha.At(t);
      sigma = config_.sigma.At(t);
      const float* x = samples.col(s).data();
      const int bmu = internal::FeatureMajorBmu(wt.data(), k_padded, dim, x);
      const int r0 = grid.Row(bmu);
      const int c0 = grid.Col(bmu);
      const double cut = config_.neighbourhood_cutoff * sigma;
      const double cut2 = cut * cut;
      const int row_reach = std::min(grid.rows() - 1, static_cast<int>(cut / row_unit));
      const int col_reach = std::min(grid.cols(), static_cast<int>(cut) + 1);
      GaussianTable(0.5, sigma, 2 * col_reach + 2, gx.data());
      GaussianTable(row_unit, sigma, row_reach + 1, gy.data());
      const int r_lo = std::max(0, r0 - row_reach);
      const int r_hi = std::min(grid.rows() - 1, r0 + row_reach);
      const int c_lo = std::max(0, c0 - col_reach);
      const int c_hi = std::min(grid.cols() - 1, c0 + col_reach);
      const int count = c_hi - c_lo + 1;
      const double x0 = grid.X(bmu);
      // Column factors and squared x offsets for target rows of each parity (hexagonal
      // odd rows sit half a cell to the right).
      for (int parity = 0; parity < (hex ? 2 : 1); ++parity) {
        for (int i = 0; i < count; ++i) {
          const double dx = c_lo + i + 0.5 * parity - x0;
          const int half_cells = static_cast<int>(std::abs(2.0 * dx) + 0.5);
          col_factor[parity][i] = static_cast<float>(alpha * gx[half_cells]);
          col_dx2[parity][i] = static_cast<float>(dx * dx);
        }
      }
      // The coefficients of the rows r_lo..r_hi, row after row. When the reach spans whole
      // rows they are one contiguous run of neurons (row-major grid): Eq. 1 is then one long
      // loop per feature instead of one short loop per row and feature. Each weight gets
      // the same coefficient and the same arithmetic either way.
      const float limit = static_cast<float>(cut2);
      for (int r = r_lo; r <= r_hi; ++r) {
        const int dr = std::abs(r - r0);
        const float dy2 = static_cast<float>(dr * row_unit * dr * row_unit);
        const int parity = hex ? (r & 1) : 0;
        const float row_factor = static_cast<float>(gy[dr]);
        const float* factor = col_factor[parity].data();
        const float* dx2 = col_dx2[parity].data();
        float* row_coef = coef.data() + static_cast<std::size_t>(r - r_lo) * count;
        for (int i = 0; i < count; ++i) {
          row_coef[i] = dx2[i] + dy2 <= limit ? row_factor * factor[i] : 0.0f;
        }
      }
      const bool whole_rows = count == grid.cols();
      const int spans = whole_rows ? 1 : r_hi - r_lo + 1;
      const int span = whole_rows ? count * (r_hi - r_lo + 1) : count;
      for (int q = 0; q < spans; ++q) {
        const int k_lo = grid.Index(r_lo + q, c_lo);
        const float* c = coef.data() + static_cast<std::size_t>(q) * count;
        for (int f = 0; f < dim; ++f) {
          float* w = wt.data() + static_cast<std::size_t>(f) * k_padded + k_lo;
          const float xf = x[f];
          for (int i = 0; i < span; ++i) w[i] += c[i] * (xf - w[i]);
        }
      }
      ++step;
    }
    if (config_.record_history) {
      const SomMap map(grid, wt.topRows(k).transpose());
      EpochStats stats = EvaluateEpoch(map, samples, parallelism);
      stats.epoch = epoch;
      stats.sigma = sigma;
      stats.alpha = alpha;
      result.history.push_back(stats);
    }
  }
  result.map = SomMap(grid, wt.topRows(k).transpose());
  return result;
}

}  // namespace nicobench::som
