#include "core/som/online_trainer.h"

#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>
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

// Maps of fewer chunks of neurons than this train on one thread: at the 18x18 H-SOM's 3
// chunks the exchange per step costs more than half a search saves (bench/micro).
constexpr int kMinChunksToSplit = 4;

// One thread's BMU of its half at each step, published for the other: the slot of the step's
// parity is written, then `step` released. A thread is at most one step ahead of the other
// (it waits for the other's step before going on), so the slot it writes is never the one
// the other still reads.
struct alignas(64) BmuExchange {
  std::atomic<std::int64_t> step{-1};
  float distance[2] = {0, 0};
  int index[2] = {0, 0};
};

// The BMU of both halves at `step`: the lower half's unless the upper one's distance is
// strictly smaller, as one search over all neurons in index order decides.
int ExchangeBmus(BmuExchange* exchange, int me, std::int64_t step, int bmu, float distance) {
  const int parity = static_cast<int>(step & 1);
  BmuExchange& mine = exchange[me];
  mine.distance[parity] = distance;
  mine.index[parity] = bmu;
  mine.step.store(step, std::memory_order_release);
  const BmuExchange& other = exchange[1 - me];
  for (int spins = 0; other.step.load(std::memory_order_acquire) < step; ++spins) {
    // A shared machine may have descheduled the other thread: give the core away.
    if (spins < 4096) {
#if defined(__x86_64__)
      _mm_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
  const float other_distance = other.distance[parity];
  const int other_bmu = other.index[parity];
  // Thread 0 owns the lower half.
  if (me == 0) return other_distance < distance ? other_bmu : bmu;
  return distance < other_distance ? bmu : other_bmu;
}

// What the steps of every thread read and write.
struct OnlineSteps {
  const SomConfig& config;
  SomGrid grid;
  bool disc_runs;
  ConstRef<MatrixXf> samples;
  float* wt;  // the feature-major working codebook [dim][k_padded]
  int dim, k, k_padded;
  BmuExchange* exchange = nullptr;  // with 2 threads
  int owned_end[2] = {k_padded, k_padded};
};

struct StepSchedule {
  double alpha = 0, sigma = 0;
};

// Eq. 1 for the samples `order` as the steps first_step, first_step + 1, ..., on the
// neurons of thread `me` (all of them on one thread); returns the last step's schedule.
StepSchedule RunSteps(const OnlineSteps& c, int me, const std::vector<int>& order,
                      std::int64_t first_step) {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  const bool use_v4 = ActiveIsa() == Isa::kV4;
  auto* const find_bmu = use_v4 ? v4::FeatureMajorBmuRange : v3::FeatureMajorBmuRange;
  auto* const update_run = use_v4 ? v4::UpdateRun : v3::UpdateRun;
#else
  auto* const find_bmu = v3::FeatureMajorBmuRange;
  auto* const update_run = v3::UpdateRun;
#endif
  const SomGrid& grid = c.grid;
  const int dim = c.dim;
  const int k_padded = c.k_padded;
  float* const wt = c.wt;
  const int own_begin = me == 0 ? 0 : c.owned_end[0];
  const int own_end = c.owned_end[me];
  const bool hex = grid.topology() == Topology::kHexagonal;
  const double row_unit = hex ? kHexRowSpacing : 1.0;
  const double total_steps = static_cast<double>(c.config.epochs) * c.samples.cols();
  std::vector<double> gx(2 * grid.cols() + 2);  // half-cell column offsets
  std::vector<double> gy(grid.rows());          // whole-row offsets
  // Coefficients indexed by neuron (only the runs being updated are written each step).
  std::vector<float> coef(static_cast<std::size_t>(c.k), 0.0f);
  std::vector<float> col_factor[2] = {std::vector<float>(grid.cols()),
                                      std::vector<float>(grid.cols())};
  std::vector<float> col_dx2[2] = {col_factor[0], col_factor[0]};
  std::vector<std::pair<int, int>> runs;  // [first neuron, count] updated by Eq. 1
  runs.reserve(grid.rows());
  StepSchedule now;
  const int n = static_cast<int>(order.size());
  for (int i = 0; i < n; ++i) {
    const std::int64_t step = first_step + i;
    // The samples come in random order: fetch the next one while this step runs.
    if (i + 1 < n) {
      const float* next = c.samples.col(order[i + 1]).data();
      __builtin_prefetch(next);
      __builtin_prefetch(next + dim - 1);
    }
    const double t = total_steps > 1 ? step / (total_steps - 1) : 0.0;
    now.alpha = c.config.alpha.At(t);
    now.sigma = c.config.sigma.At(t);
    const double alpha = now.alpha, sigma = now.sigma;
    const float* x = c.samples.col(order[i]).data();
    float distance;
    int bmu = find_bmu(wt, k_padded, dim, x, own_begin, own_end, &distance);
    if (c.exchange != nullptr) bmu = ExchangeBmus(c.exchange, me, step, bmu, distance);
    const int r0 = grid.Row(bmu);
    const int c0 = grid.Col(bmu);
    const double cut = c.config.neighbourhood_cutoff * sigma;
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
    // Column factors and squared x offsets for target rows of each parity (hexagonal odd
    // rows sit half a cell to the right).
    for (int parity = 0; parity < (hex ? 2 : 1); ++parity) {
      for (int j = 0; j < count; ++j) {
        const double dx = c_lo + j + 0.5 * parity - x0;
        const int half_cells = static_cast<int>(std::abs(2.0 * dx) + 0.5);
        col_factor[parity][j] = static_cast<float>(alpha * gx[half_cells]);
        col_dx2[parity][j] = static_cast<float>(dx * dx);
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
      if (c.disc_runs) {
        // The inside columns are contiguous: dx^2 grows away from the BMU's column.
        while (first <= last && dx2[first] + dy2 > limit) ++first;
        while (last >= first && dx2[last] + dy2 > limit) --last;
        if (first > last) continue;
      }
      float* row_coef = coef.data() + grid.Index(r, c_lo);
      for (int j = first; j <= last; ++j) {
        // Branch-free so it vectorises: x * 1 == x, x * 0 == 0 for the finite x >= 0 here.
        const float inside = dx2[j] + dy2 <= limit ? 1.0f : 0.0f;
        row_coef[j] = inside * (row_factor * factor[j]);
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
      // This thread's neurons of the run.
      const int lo = std::max(k_first, own_begin);
      const int hi = std::min(k_first + length, own_end);
      if (lo < hi) update_run(wt, k_padded, dim, lo, hi - lo, coef.data() + lo, x);
    }
  }
  return now;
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
  internal::CheckTrainingSamples(samples, samples.cols());
  const SomGrid grid = config_.grid();
  const SomMap initial = InitialMap(config_, samples, parallelism);
  const int dim = static_cast<int>(samples.rows());
  const int n = static_cast<int>(samples.cols());
  const int k = grid.size();
  const int k_padded = (k + kChunk - 1) / kChunk * kChunk;

  // Feature-major working codebook: wt(j, f), neuron j contiguous per feature.
  MatrixXf wt = MatrixXf::Constant(k_padded, dim, kPaddingWeight);
  wt.topRows(k) = initial.codebook().transpose();

  OnlineSteps c{config_, grid, shortcuts_.disc_runs, samples, wt.data(), dim, k, k_padded};
  // With 2 threads each owns half the neurons (whole chunks): it searches its half, the two
  // halves' BMUs are exchanged, and it applies Eq. 1 to its half. Every neuron gets the same
  // float operations as on one thread, so the codebook is the same bit for bit.
  const int chunks = k_padded / kChunk;
  const int threads = parallelism.num_threads() >= 2 && chunks >= kMinChunksToSplit ? 2 : 1;
  BmuExchange exchange[2];
  if (threads == 2) {
    c.exchange = exchange;
    c.owned_end[0] = (chunks + 1) / 2 * kChunk;
  }

  std::vector<int> order(n);
  const Rng order_base(config_.seed, Stream::kSomOrder);
  TrainedSom result{initial, {}};
  for (int epoch = 0; epoch < config_.epochs; ++epoch) {
    Rng rng(order_base.DeriveSeed(static_cast<std::uint64_t>(epoch)),
            static_cast<std::uint64_t>(epoch));
    std::iota(order.begin(), order.end(), 0);
    rng.Shuffle(order);
    const std::int64_t first_step = static_cast<std::int64_t>(epoch) * n;
    StepSchedule last;
    if (threads == 1) {
      last = RunSteps(c, 0, order, first_step);
    } else {
#pragma omp parallel num_threads(2)
      {
        const int me = omp_get_thread_num();
        const StepSchedule mine = RunSteps(c, me, order, first_step);
        if (me == 0) last = mine;
      }
    }
    if (config_.record_history) {
      const SomMap map(grid, wt.topRows(k).transpose());
      EpochStats stats = EvaluateEpoch(map, samples, parallelism);
      stats.epoch = epoch;
      stats.sigma = last.sigma;
      stats.alpha = last.alpha;
      result.history.push_back(stats);
    }
  }
  result.map = SomMap(grid, wt.topRows(k).transpose());
  return result;
}

}  // namespace nicobench::som
