#include "core/som/online_trainer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/common/isa.h"
#include "core/common/random.h"
#include "core/som/som_init.h"

namespace nicobench::som {

namespace {

constexpr int kChunk = kOnlineChunk;
constexpr float kPaddingWeight = 1e18f;  // padded neurons: distance ~1e36, never a BMU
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

}  // namespace

int internal::FeatureMajorBmu(const float* wt, int k_padded, int dim, const float* x) {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  if (ActiveIsa() == Isa::kV4) return v4::FeatureMajorBmu(wt, k_padded, dim, x);
#endif
  return v3::FeatureMajorBmu(wt, k_padded, dim, x);
}

OnlineTrainer::OnlineTrainer(SomConfig config, internal::OnlineShortcuts shortcuts)
    : config_(std::move(config)), shortcuts_(shortcuts) {
  config_.Validate();
}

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
  // Coefficients indexed by neuron (only the runs being updated are written each step).
  std::vector<float> coef(static_cast<std::size_t>(k), 0.0f);
  std::vector<float> col_factor[2] = {std::vector<float>(grid.cols()),
                                      std::vector<float>(grid.cols())};
  std::vector<float> col_dx2[2] = {col_factor[0], col_factor[0]};
  std::vector<std::pair<int, int>> runs;  // [first neuron, count] updated by Eq. 1
  runs.reserve(grid.rows());
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  const bool use_v4 = ActiveIsa() == Isa::kV4;
  auto* const find_bmu = use_v4 ? v4::FeatureMajorBmu : v3::FeatureMajorBmu;
  auto* const update_run = use_v4 ? v4::UpdateRun : v3::UpdateRun;
#else
  auto* const find_bmu = v3::FeatureMajorBmu;
  auto* const update_run = v3::UpdateRun;
#endif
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
    for (int i = 0; i < n; ++i) {
      const int s = order[i];
      // The samples come in random order: fetch the next one while this step runs.
      if (i + 1 < n) {
        const float* next = samples.col(order[i + 1]).data();
        __builtin_prefetch(next);
        __builtin_prefetch(next + dim - 1);
      }
      const double t = total_steps > 1 ? step / (total_steps - 1) : 0.0;
      alpha = config_.alpha.At(t);
      sigma = config_.sigma.At(t);
      const float* x = samples.col(s).data();
      const int bmu = find_bmu(wt.data(), k_padded, dim, x);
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
      // The coefficients of the rows r_lo..r_hi, 0 outside the disc dx^2 + dy^2 <= cut^2.
      // With disc_runs each row's update is its chord of the disc (zero coefficients change
      // no weight, so leaving them out changes no bit); chords that meet across a row end
      // are one run of neurons (row-major grid), so Eq. 1 is a few long loops per feature.
      const float limit = static_cast<float>(cut2);
      runs.clear();
      for (int r = r_lo; r <= r_hi; ++r) {
        const int dr = std::abs(r - r0);
        const float dy2 = static_cast<float>(dr * row_unit * dr * row_unit);
        const int parity = hex ? (r & 1) : 0;
        const float row_factor = static_cast<float>(gy[dr]);
        const float* factor = col_factor[parity].data();
        const float* dx2 = col_dx2[parity].data();
        int first = 0, last = count - 1;
        if (shortcuts_.disc_runs) {
          // The inside columns are contiguous: dx^2 grows away from the BMU's column.
          while (first <= last && dx2[first] + dy2 > limit) ++first;
          while (last >= first && dx2[last] + dy2 > limit) --last;
          if (first > last) continue;
        }
        float* row_coef = coef.data() + grid.Index(r, c_lo);
        for (int i = first; i <= last; ++i) {
          // Branch-free so it vectorises: x * 1 == x, x * 0 == 0 for the finite x >= 0 here.
          const float inside = dx2[i] + dy2 <= limit ? 1.0f : 0.0f;
          row_coef[i] = inside * (row_factor * factor[i]);
        }
        const int k_first = grid.Index(r, c_lo + first);
        const int length = last - first + 1;
        if (!runs.empty() && runs.back().first + runs.back().second == k_first) {
          runs.back().second += length;
        } else {
          runs.emplace_back(k_first, length);
        }
      }
      for (const auto& [k_first, length] : runs) {
        update_run(wt.data(), k_padded, dim, k_first, length, coef.data() + k_first, x);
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
