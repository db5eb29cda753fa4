#include "core/som/online_trainer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/check.h"
#include "core/metrics/som_metrics.h"
#include "core/som/bmu_search.h"
#include "tests/core/som/som_test_data.h"
#include "tests/core/som/trainer_test_util.h"

namespace nicobench::som {
namespace {

SomConfig LineConfig(int neurons) {
  SomConfig config = DefaultSomConfig(1, neurons, Algorithm::kOnline);
  config.initialisation = Initialisation::kRandomSamples;  // unordered start
  config.seed = 9;
  return config;
}

TEST(OnlineTrainerTest, OneDimensionalMapOfALineComesOutOrdered) {
  const MatrixXf x = testing::PointsOnLine(2000, 3, 1);
  const TrainedSom trained = OnlineTrainer(LineConfig(20)).Train(x, Parallelism(1));
  const VectorXf direction = x.col(0).normalized();
  EXPECT_TRUE(testing::IsOrderedAlong(trained.map, direction)) << trained.map.codebook();
  const BmuResult bmus = FindBmus(trained.map, x, Parallelism(1));
  EXPECT_EQ(metrics::TopographicError(trained.map.grid(), bmus), 0.0);
  ASSERT_EQ(trained.history.size(), 10u);
  EXPECT_EQ(trained.history.back().topographic_error, 0.0);
  // 20 neurons evenly on a segment of length 2: mean distance ~ 2 / 20 / 4.
  EXPECT_LT(trained.history.back().quantization_error, 0.05);
}

TEST(OnlineTrainerTest, HistoryTracksTheEpochs) {
  const MatrixXf x = testing::GaussianBlobs(1500, 4, 5, 2);
  SomConfig config = DefaultSomConfig(8, 8, Algorithm::kOnline);
  config.epochs = 5;
  const TrainedSom trained = OnlineTrainer(config).Train(x, Parallelism(2));
  ASSERT_EQ(trained.history.size(), 5u);
  for (int e = 0; e < 5; ++e) EXPECT_EQ(trained.history[e].epoch, e);
  EXPECT_LT(trained.history.back().quantization_error, trained.history.front().quantization_error);
  EXPECT_NEAR(trained.history.back().sigma, 1.0, 1e-9);
  EXPECT_NEAR(trained.history.back().alpha, 0.01, 1e-9);
  const EpochStats direct = EvaluateEpoch(trained.map, x, Parallelism(1));
  EXPECT_DOUBLE_EQ(direct.quantization_error, trained.history.back().quantization_error);
  EXPECT_DOUBLE_EQ(direct.topographic_error, trained.history.back().topographic_error);
}

TEST(OnlineTrainerTest, SeededAndThreadIndependent) {
  const MatrixXf x = testing::GaussianBlobs(800, 3, 4, 3);
  SomConfig config = DefaultSomConfig(6, 6, Algorithm::kOnline);
  config.epochs = 3;
  config.seed = 5;
  const TrainedSom a = OnlineTrainer(config).Train(x, Parallelism(1));
  const TrainedSom b = OnlineTrainer(config).Train(x, Parallelism(2));
  EXPECT_EQ(a.map.codebook(), b.map.codebook());
  config.seed = 6;
  const TrainedSom c = OnlineTrainer(config).Train(x, Parallelism(1));
  EXPECT_NE(a.map.codebook(), c.map.codebook());
}

TEST(OnlineTrainerTest, HexagonalGridAndLinearSchedulesTrain) {
  const MatrixXf x = testing::GaussianBlobs(1000, 2, 3, 4);
  SomConfig config = DefaultSomConfig(7, 7, Algorithm::kOnline);
  config.topology = Topology::kHexagonal;
  config.alpha.kind = Schedule::Kind::kLinear;
  config.sigma.kind = Schedule::Kind::kLinear;
  const TrainedSom trained = OnlineTrainer(config).Train(x, Parallelism(1));
  EXPECT_TRUE(trained.map.codebook().allFinite());
  EXPECT_LT(trained.history.back().quantization_error, 0.4);
}

TEST(OnlineTrainerTest, BadInputIsAnInputError) {
  SomConfig config = DefaultSomConfig(3, 3, Algorithm::kOnline);
  EXPECT_THROW(OnlineTrainer(config).Train(MatrixXf(2, 0), Parallelism(1)), InputError);
  MatrixXf nan = MatrixXf::Zero(2, 4);
  nan(0, 1) = std::nanf("");
  EXPECT_THROW(OnlineTrainer(config).Train(nan, Parallelism(1)), InputError);
  config.epochs = 0;
  EXPECT_THROW(OnlineTrainer{config}, InputError);
  config = DefaultSomConfig(3, 3, Algorithm::kOnline);
  config.alpha.start = 1.5;
  EXPECT_THROW(OnlineTrainer{config}, InputError);
  config = DefaultSomConfig(3, 3, Algorithm::kOnline);
  config.rows = 0;
  EXPECT_THROW(OnlineTrainer{config}, InputError);
}

// The pruned AVX2 kernel against a plain double-precision scan, ties included.
TEST(OnlineTrainerTest, FeatureMajorBmuIsTheExactArgmin) {
  const int dim = 13, k = 1225, k_padded = 1248;
  const MatrixXf x = testing::GaussianBlobs(400, dim, 6, 8);
  MatrixXf wt = MatrixXf::Constant(k_padded, dim, 1e18f);
  wt.topRows(k) = testing::GaussianBlobs(k, dim, 6, 9).transpose();
  wt.row(700) = wt.row(300);  // an exact tie: 300 must win
  MatrixXf queries = x;
  queries.col(0) = wt.row(300).transpose();
  for (int s = 0; s < queries.cols(); ++s) {
    int best = 0;
    double best_d = 1e300;
    for (int j = 0; j < k; ++j) {
      const double d = (wt.row(j).transpose() - queries.col(s)).cast<double>().squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
    const int got = internal::FeatureMajorBmu(wt.data(), k_padded, dim, queries.col(s).data());
    const double got_d = (wt.row(got).transpose() - queries.col(s)).cast<double>().squaredNorm();
    // Equal, or a float near-tie with the double reference.
    EXPECT_TRUE(got == best || std::abs(got_d - best_d) < 1e-5 * best_d) << s;
  }
  EXPECT_EQ(internal::FeatureMajorBmu(wt.data(), k_padded, dim, queries.col(0).data()), 300);
}

}  // namespace
}  // namespace nicobench::som
