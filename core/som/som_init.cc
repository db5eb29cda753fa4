#include "core/som/som_init.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/features/moments.h"

namespace nicobench::som {

namespace {
void CheckSamples(ConstRef<MatrixXf> samples, std::int64_t total) {
  NB_THROW_UNLESS(samples.rows() >= 1, "som samples: expected dimension >= 1, got 0");
  NB_THROW_UNLESS(total >= 1, "som samples: expected at least 1 sample, got 0");
  NB_THROW_UNLESS(samples.allFinite(), "som samples: expected finite values, got NaN or inf");
}

// The moments of all samples: ComputeMoments in one process, its fold through the parts
// otherwise.
features::Moments MomentsOfAll(ConstRef<MatrixXf> samples, std::span<const int> rows,
                               const Parallelism& parallelism, const SequenceShare* share) {
  if (share == nullptr) return features::ComputeMoments(samples, rows, parallelism, "som samples");
  const Eigen::Index d = samples.rows();
  std::vector<double> state = features::MomentsFold(d).Save();
  share->InOrder(state, [&](std::span<double> s) {
    features::MomentsFold fold = features::MomentsFold::Load(s, d);
    fold.Add(samples, rows, "som samples");
    const std::vector<double> next = fold.Save();
    std::copy(next.begin(), next.end(), s.begin());
  });
  return features::MomentsFold::Load(state, d).Result();
}
}  // namespace

SomMap RandomSampleInit(const SomGrid& grid, ConstRef<MatrixXf> samples, std::uint64_t seed,
                        const SequenceShare* share) {
  const WholeSequence whole(samples.cols());
  const SequenceShare& part = share != nullptr ? *share : whole;
  CheckSamples(samples, part.total());
  const int k = grid.size();
  const auto n = static_cast<std::size_t>(part.total());
  Rng rng(seed, Stream::kSomInit);
  std::vector<std::size_t> chosen(static_cast<std::size_t>(k));
  if (n >= static_cast<std::size_t>(k)) {
    // Partial Fisher-Yates: the first K positions become a uniform K-subset. Only the
    // positions a swap touched are stored (the others hold their own index).
    std::unordered_map<std::size_t, std::size_t> moved;
    const auto at = [&](std::size_t i) {
      const auto it = moved.find(i);
      return it == moved.end() ? i : it->second;
    };
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng.UniformInt(n - i));
      const std::size_t at_i = at(i), at_j = at(j);
      moved[i] = at_j;
      moved[j] = at_i;
      chosen[i] = at_j;
    }
  } else {
    for (std::size_t& c : chosen) c = static_cast<std::size_t>(rng.UniformInt(n));
  }
  // Each chosen column is copied by the part that holds it (float -> double -> float is
  // exact).
  const Eigen::Index d = samples.rows();
  MatrixXd columns = MatrixXd::Zero(d, k);
  part.InOrder({columns.data(), static_cast<std::size_t>(columns.size())},
               [&](std::span<double> state) {
                 const auto first = static_cast<std::size_t>(part.first());
                 for (int i = 0; i < k; ++i) {
                   const std::size_t c = chosen[static_cast<std::size_t>(i)];
                   if (c < first || c >= first + static_cast<std::size_t>(samples.cols())) continue;
                   for (Eigen::Index r = 0; r < d; ++r) {
                     state[static_cast<std::size_t>(i * d + r)] =
                         static_cast<double>(samples(r, static_cast<Eigen::Index>(c - first)));
                   }
                 }
               });
  return SomMap(grid, columns.cast<float>());
}

SomMap PcaInit(const SomGrid& grid, ConstRef<MatrixXf> samples, const Parallelism& parallelism,
               const SequenceShare* share) {
  CheckSamples(samples, share != nullptr ? share->total() : samples.cols());
  const Eigen::Index d = samples.rows();
  std::vector<int> rows(static_cast<std::size_t>(d));
  std::iota(rows.begin(), rows.end(), 0);
  const features::Moments moments = MomentsOfAll(samples, rows, parallelism, share);
  const VectorXd& mean = moments.mean;
  // The solver reads the lower triangle, the one the moments hold.
  const MatrixXd covariance = moments.m / std::max<double>(1.0, static_cast<double>(moments.n - 1));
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
                  const Parallelism& parallelism, const SequenceShare* share) {
  if (config.initialisation == Initialisation::kPca) {
    return PcaInit(config.grid(), samples, parallelism, share);
  }
  return RandomSampleInit(config.grid(), samples, config.seed, share);
}

}  // namespace nicobench::som
