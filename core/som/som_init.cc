#include "core/som/som_init.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/features/moments.h"

namespace nicobench::som {

namespace {
void CheckSamples(ConstRef<MatrixXf> samples) {
  NB_THROW_UNLESS(samples.rows() >= 1, "som samples: expected dimension >= 1, got 0");
  NB_THROW_UNLESS(samples.cols() >= 1, "som samples: expected at least 1 sample, got 0");
  NB_THROW_UNLESS(samples.allFinite(), "som samples: expected finite values, got NaN or inf");
}
}  // namespace

SomMap RandomSampleInit(const SomGrid& grid, ConstRef<MatrixXf> samples, std::uint64_t seed) {
  CheckSamples(samples);
  const int k = grid.size();
  const std::size_t n = static_cast<std::size_t>(samples.cols());
  Rng rng(seed, Stream::kSomInit);
  MatrixXf codebook(samples.rows(), k);
  if (n >= static_cast<std::size_t>(k)) {
    // Partial Fisher-Yates: the first K positions become a uniform K-subset.
    std::vector<Eigen::Index> index(n);
    std::iota(index.begin(), index.end(), Eigen::Index{0});
    for (int i = 0; i < k; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng.UniformInt(n - i));
      std::swap(index[i], index[j]);
      codebook.col(i) = samples.col(index[i]);
    }
  } else {
    for (int i = 0; i < k; ++i) codebook.col(i) = samples.col(rng.UniformInt(n));
  }
  return SomMap(grid, std::move(codebook));
}

SomMap PcaInit(const SomGrid& grid, ConstRef<MatrixXf> samples, const Parallelism& parallelism) {
  CheckSamples(samples);
  const Eigen::Index d = samples.rows();
  std::vector<int> rows(static_cast<std::size_t>(d));
  std::iota(rows.begin(), rows.end(), 0);
  const features::Moments moments =
      features::ComputeMoments(samples, rows, parallelism, "som samples");
  const VectorXd& mean = moments.mean;
  // The solver reads the lower triangle, the one the moments hold.
  const MatrixXd covariance =
      moments.m / std::max<double>(1.0, static_cast<double>(samples.cols() - 1));
  Eigen::SelfAdjointEigenSolver<MatrixXd> solver(covariance);
  NB_DEMAND(solver.info() == Eigen::Success);
  // Eigenvalues ascend: the last two columns are the leading components.
  auto component = [&](Eigen::Index rank, VectorXd* axis) {
    if (rank >= d) {
      axis->setZero(d);
      return;
    }
    const Eigen::Index c = d - 1 - rank;
    VectorXd e = solver.eigenvectors().col(c);
    Eigen::Index largest;
    e.cwiseAbs().maxCoeff(&largest);
    if (e(largest) < 0) e = -e;
    *axis = e * std::sqrt(std::max(0.0, solver.eigenvalues()(c)));
  };
  VectorXd first, second;
  component(0, &first);
  component(1, &second);
  const bool first_along_cols = grid.cols() >= grid.rows();
  // Spread over the planar positions so a hexagonal grid keeps its geometry.
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  for (int k = 0; k < grid.size(); ++k) {
    min_x = std::min(min_x, grid.X(k));
    max_x = std::max(max_x, grid.X(k));
    min_y = std::min(min_y, grid.Y(k));
    max_y = std::max(max_y, grid.Y(k));
  }
  auto unit = [](double value, double lo, double hi) {
    return hi > lo ? 2.0 * (value - lo) / (hi - lo) - 1.0 : 0.0;
  };
  MatrixXf codebook(d, grid.size());
  for (int k = 0; k < grid.size(); ++k) {
    const double u = unit(grid.X(k), min_x, max_x);
    const double v = unit(grid.Y(k), min_y, max_y);
    const VectorXd w = first_along_cols ? VectorXd(mean + u * first + v * second)
                                        : VectorXd(mean + v * first + u * second);
    codebook.col(k) = w.cast<float>();
  }
  return SomMap(grid, std::move(codebook));
}

SomMap InitialMap(const SomConfig& config, ConstRef<MatrixXf> samples,
                  const Parallelism& parallelism) {
  if (config.initialisation == Initialisation::kPca) {
    return PcaInit(config.grid(), samples, parallelism);
  }
  return RandomSampleInit(config.grid(), samples, config.seed);
}

}  // namespace nicobench::som
