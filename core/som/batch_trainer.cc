#include "core/som/batch_trainer.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/metrics/som_metrics.h"
#include "core/som/bmu_search.h"
#include "core/som/som_init.h"

namespace nicobench::som {

namespace {

constexpr double kHexRowSpacing = 0.86602540378443864676;

// numerator/denominator of step 3: out = sums smoothed by h over the grid.
// sums [(d+1) x K]: rows 0..d-1 feature sums, row d the counts.
// Every output block is written by one thread in a fixed order: any thread count gives the
// same bits.
void SmoothOverGrid(const SomGrid& grid, double sigma, const MatrixXd& sums, MatrixXd* out,
                    MatrixXd* scratch, const Parallelism& parallelism) {
  const int rows = grid.rows();
  const int cols = grid.cols();
  const bool hex = grid.topology() == Topology::kHexagonal;
  const int parities = hex ? 2 : 1;
  const double inv = 1.0 / (2.0 * sigma * sigma);
  // gx[target parity][source parity](c_source, c_target)
  MatrixXd gx[2][2];
  for (int pt = 0; pt < parities; ++pt) {
    for (int ps = 0; ps < parities; ++ps) {
      gx[pt][ps].resize(cols, cols);
      for (int cs = 0; cs < cols; ++cs) {
        for (int ct = 0; ct < cols; ++ct) {
          const double dx = (ct + 0.5 * pt) - (cs + 0.5 * ps);
          gx[pt][ps](cs, ct) = std::exp(-dx * dx * inv);
        }
      }
    }
  }
  const double row_unit = hex ? kHexRowSpacing : 1.0;
  MatrixXd gy(rows, rows);
  for (int rs = 0; rs < rows; ++rs) {
    for (int rt = 0; rt < rows; ++rt) {
      const double dy = (rt - rs) * row_unit;
      gy(rs, rt) = std::exp(-dy * dy * inv);
    }
  }
  const Eigen::Index width = sums.rows();
  // Pass 1, along each source row: scratch block pt holds the x-smoothed sums for
  // targets of parity pt.
  scratch->resize(width, static_cast<Eigen::Index>(parities) * grid.size());
  out->setZero(width, grid.size());
#pragma omp parallel num_threads(parallelism.num_threads())
  {
#pragma omp for schedule(static) collapse(2)
    for (int pt = 0; pt < parities; ++pt) {
      for (int rs = 0; rs < rows; ++rs) {
        const int ps = hex ? (rs & 1) : 0;
        scratch->middleCols(static_cast<Eigen::Index>(pt) * grid.size() + rs * cols, cols)
            .noalias() = sums.middleCols(rs * cols, cols) * gx[pt][ps];
      }
    }
    // Pass 2, across rows, each target row summed in source-row order.
#pragma omp for schedule(static)
    for (int rt = 0; rt < rows; ++rt) {
      const int pt = hex ? (rt & 1) : 0;
      auto target = out->middleCols(rt * cols, cols);
      for (int rs = 0; rs < rows; ++rs) {
        target += gy(rs, rt) *
                  scratch->middleCols(static_cast<Eigen::Index>(pt) * grid.size() + rs * cols, cols);
      }
    }
  }
}

}  // namespace

BatchTrainer::BatchTrainer(SomConfig config) : config_(std::move(config)) { config_.Validate(); }

TrainedSom BatchTrainer::Train(ConstRef<MatrixXf> samples, const Parallelism& parallelism,
                               const SequenceShare* share) const {
  const WholeSequence whole(samples.cols());
  const SequenceShare& part = share != nullptr ? *share : whole;
  internal::CheckTrainingSamples(samples, part.total());
  const SomGrid grid = config_.grid();
  const SomMap initial = InitialMap(config_, samples, parallelism, share);
  const int dim = static_cast<int>(samples.rows());
  const int n = static_cast<int>(samples.cols());
  const int k = grid.size();
  const bool second = config_.record_history && k >= 2;

  MatrixXf codebook = initial.codebook();
  VectorXf norms = initial.squared_norms();
  std::vector<int> bmu(n), second_bmu(second ? n : 0), offsets(k + 1), members(n);
  std::vector<float> distance(config_.record_history ? n : 0);
  MatrixXd sums(dim + 1, k), smoothed, scratch;
  TrainedSom result{initial, {}};

  auto record = [&](int epoch, double sigma) {
    BmuResult view;
    view.bmu = Eigen::Map<const VectorXi>(bmu.data(), n);
    if (second) view.second = Eigen::Map<const VectorXi>(second_bmu.data(), n);
    view.distance = Eigen::Map<const VectorXf>(distance.data(), n);
    EpochStats stats;
    stats.epoch = epoch;
    stats.sigma = sigma;
    stats.quantization_error = metrics::QuantizationError(view, part);
    stats.topographic_error = second ? metrics::TopographicError(grid, view, part) : 0.0;
    result.history.push_back(stats);
  };

  double previous_sigma = 0;
  for (int epoch = 0; epoch < config_.epochs; ++epoch) {
    const double t = config_.epochs > 1 ? static_cast<double>(epoch) / (config_.epochs - 1) : 1.0;
    const double sigma = config_.sigma.At(t);
    FindBmusInto(codebook, norms, samples, parallelism, bmu.data(),
                 second ? second_bmu.data() : nullptr,
                 config_.record_history ? distance.data() : nullptr);
    // These BMUs describe the map the previous epoch produced.
    if (config_.record_history && epoch > 0) record(epoch - 1, previous_sigma);

    // Group samples by BMU, keeping sample order within each neuron (counting sort).
    std::fill(offsets.begin(), offsets.end(), 0);
    for (int s = 0; s < n; ++s) ++offsets[bmu[s] + 1];
    for (int j = 0; j < k; ++j) offsets[j + 1] += offsets[j];
    std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
    for (int s = 0; s < n; ++s) members[cursor[bmu[s]]++] = s;

    // Each part continues the sums the parts before it left. Neurons hold very different
    // sample counts: dynamic chunks balance the threads.
    sums.setZero();
    part.InOrder({sums.data(), static_cast<std::size_t>(sums.size())}, [&](std::span<double> s) {
      Eigen::Map<MatrixXd> running(s.data(), dim + 1, k);
#pragma omp parallel for schedule(dynamic, 16) num_threads(parallelism.num_threads())
      for (int j = 0; j < k; ++j) {
        auto column = running.col(j);
        for (int m = offsets[j]; m < offsets[j + 1]; ++m) {
          column.head(dim) += samples.col(members[m]).cast<double>();
        }
        column(dim) += offsets[j + 1] - offsets[j];
      }
    });

    SmoothOverGrid(grid, sigma, sums, &smoothed, &scratch, parallelism);
#pragma omp parallel for schedule(static) num_threads(parallelism.num_threads())
    for (int j = 0; j < k; ++j) {
      const double denominator = smoothed(dim, j);
      if (denominator > 0) {
        codebook.col(j) = (smoothed.col(j).head(dim) / denominator).cast<float>();
      }
      norms(j) = codebook.col(j).squaredNorm();
    }
    previous_sigma = sigma;
  }
  if (config_.record_history) {
    FindBmusInto(codebook, norms, samples, parallelism, bmu.data(),
                 second ? second_bmu.data() : nullptr, distance.data());
    record(config_.epochs - 1, previous_sigma);
  }
  result.map = SomMap(grid, std::move(codebook));
  return result;
}

}  // namespace nicobench::som
