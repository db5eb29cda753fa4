#include "core/som/online_trainer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/som/som_init.h"

namespace nicobench::som {

namespace {

constexpr int kChunk = 32;               // neurons per distance chunk (4 AVX2 registers)
constexpr float kPaddingWeight = 1e18f;  // padded neurons: distance ~1e36, never a BMU
constexpr double kHexRowSpacing = 0.86602540378443864676;

// table[m] = exp(-(m unit)^2 / (2 sigma^2)) for m = 0 .. size-1, by the recurrence
// g(m+1) = g(m) q^(2m+1) with q = exp(-unit^2 / (2 sigma^2)).
void GaussianTable(double unit, double sigma, std::vector<double>* table) {
  const double q = std::exp(-unit * unit / (2.0 * sigma * sigma));
  const double q2 = q * q;
  double value = 1.0;
  double ratio = q;
  for (double& entry : *table) {
    entry = value;
    value *= ratio;
    ratio *= q2;
  }
}

// Index of the lowest-index minimum of ||x - w_j||^2 over the K real neurons.
int OnlineBmu(const float* wt, int k_padded, int dim, const float* x) {
  float best = std::numeric_limits<float>::infinity();
  int best_index = 0;
  for (int j0 = 0; j0 < k_padded; j0 += kChunk) {
    float acc[kChunk] = {};
    for (int f = 0; f < dim; ++f) {
      const float* w = wt + static_cast<std::size_t>(f) * k_padded + j0;
      const float xf = x[f];
      for (int jj = 0; jj < kChunk; ++jj) {
        const float diff = w[jj] - xf;
        acc[jj] += diff * diff;
      }
    }
    float chunk_min = acc[0];
    for (int jj = 1; jj < kChunk; ++jj) chunk_min = std::min(chunk_min, acc[jj]);
    if (chunk_min < best) {
      for (int jj = 0; jj < kChunk; ++jj) {
        if (acc[jj] < best) {
          best = acc[jj];
          best_index = j0 + jj;
        }
      }
    }
  }
  return best_index;
}

}  // namespace

OnlineTrainer::OnlineTrainer(SomConfig config) : config_(std::move(config)) { config_.Validate(); }

TrainedSom OnlineTrainer::Train(ConstRef<MatrixXf> samples, const Parallelism& parallelism) const {
  internal::CheckTrainingSamples(samples);
  const SomGrid grid = config_.grid();
  const SomMap initial = InitialMap(config_, samples);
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
  std::vector<float> coef(grid.cols());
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
      const int bmu = OnlineBmu(wt.data(), k_padded, dim, x);
      const int r0 = grid.Row(bmu);
      const int c0 = grid.Col(bmu);
      const double cut = config_.neighbourhood_cutoff * sigma;
      const double cut2 = cut * cut;
      GaussianTable(0.5, sigma, &gx);
      GaussianTable(row_unit, sigma, &gy);
      const int row_reach = static_cast<int>(cut / row_unit);
      const int col_reach = static_cast<int>(cut) + 1;
      const int r_lo = std::max(0, r0 - row_reach);
      const int r_hi = std::min(grid.rows() - 1, r0 + row_reach);
      const int c_lo = std::max(0, c0 - col_reach);
      const int c_hi = std::min(grid.cols() - 1, c0 + col_reach);
      const int count = c_hi - c_lo + 1;
      const double x0 = grid.X(bmu);
      for (int r = r_lo; r <= r_hi; ++r) {
        const int dr = std::abs(r - r0);
        const double dy = dr * row_unit;
        const double shift = hex && (r & 1) ? 0.5 : 0.0;
        for (int c = c_lo; c <= c_hi; ++c) {
          const double dx = c + shift - x0;
          const bool inside = dx * dx + dy * dy <= cut2;
          const int half_cells = static_cast<int>(std::lround(std::abs(dx) * 2.0));
          coef[c - c_lo] = inside ? static_cast<float>(alpha * gy[dr] * gx[half_cells]) : 0.0f;
        }
        // Eq. 1 on one grid row, one feature at a time (contiguous, vectorised).
        const int k_lo = grid.Index(r, c_lo);
        for (int f = 0; f < dim; ++f) {
          float* w = wt.data() + static_cast<std::size_t>(f) * k_padded + k_lo;
          const float xf = x[f];
          for (int i = 0; i < count; ++i) w[i] += coef[i] * (xf - w[i]);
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
