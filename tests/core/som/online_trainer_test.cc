#include "core/som/online_trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/common/check.h"
#include "core/common/isa.h"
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

// Maps of 4 chunks of neurons or more are split over 2 threads, which exchange their
// halves' BMUs each step: the codebook of one thread, bit for bit, on either topology and
// with the halves' boundary inside a grid row (24 x 24: 5 chunks, split 3 / 2).
TEST(OnlineTrainerTest, TwoThreadsSplittingTheMapGiveTheCodebookOfOne) {
  const MatrixXf x = testing::GaussianBlobs(1500, 5, 6, 7);
  for (Topology topology : {Topology::kRectangular, Topology::kHexagonal}) {
    for (int side : {24, 35}) {
      SomConfig config = DefaultSomConfig(side, side, Algorithm::kOnline);
      config.topology = topology;
      config.epochs = 2;
      config.seed = 9;
      const TrainedSom one = OnlineTrainer(config).Train(x, Parallelism(1));
      const TrainedSom two = OnlineTrainer(config).Train(x, Parallelism(2));
      EXPECT_EQ(std::memcmp(one.map.codebook().data(), two.map.codebook().data(),
                            sizeof(float) * one.map.codebook().size()),
                0)
          << side;
      ASSERT_EQ(one.history.size(), two.history.size());
      for (std::size_t e = 0; e < one.history.size(); ++e) {
        EXPECT_EQ(one.history[e].alpha, two.history[e].alpha);
        EXPECT_EQ(one.history[e].sigma, two.history[e].sigma);
      }
    }
  }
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

// The active ISA's kernel against a plain double-precision scan, ties included.
TEST(OnlineTrainerTest, FeatureMajorBmuIsTheExactArgmin) {
  const int dim = 13, k = 1225, k_padded = 1280;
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

// The kernel's float sum against a scalar FMA chain in the same order: the same neuron.
int ScalarBmu(const MatrixXf& wt, int k, const float* x) {
  int best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (int j = 0; j < k; ++j) {
    float sum = 0.0f;
    for (int f = 0; f < wt.cols(); ++f) {
      const float diff = wt(j, f) - x[f];
      sum = std::fma(diff, diff, sum);
    }
    if (sum < best_d) {
      best_d = sum;
      best = j;
    }
  }
  return best;
}

TEST(OnlineTrainerTest, BmuKernelsOfBothIsasEqualTheScalarChain) {
  const int dim = 9, k = 324, k_padded = 384;
  MatrixXf wt = MatrixXf::Constant(k_padded, dim, 1e18f);
  wt.topRows(k) = testing::GaussianBlobs(k, dim, 4, 11).transpose();
  wt.row(200) = wt.row(17);  // ties across blocks and lanes: the lower index wins
  wt.row(18) = wt.row(17);
  MatrixXf queries = testing::GaussianBlobs(300, dim, 4, 12);
  queries.col(0) = wt.row(17).transpose();
  for (int s = 0; s < queries.cols(); ++s) {
    const float* x = queries.col(s).data();
    const int expected = ScalarBmu(wt, k, x);
    EXPECT_EQ(v3::FeatureMajorBmu(wt.data(), k_padded, dim, x), expected) << s;
    if (CpuHasV4() && BuildHasV4Kernels()) {
      EXPECT_EQ(v4::FeatureMajorBmu(wt.data(), k_padded, dim, x), expected) << s;
    }
  }
  EXPECT_EQ(v3::FeatureMajorBmu(wt.data(), k_padded, dim, queries.col(0).data()), 17);
}

// Every run length (full vectors and masked tails) against w + c (x - w) by scalar FMA;
// neurons outside the run keep their bits.
TEST(OnlineTrainerTest, UpdateRunKernelsOfBothIsasEqualTheScalarRule) {
  const int dim = 5, k_padded = 128;
  const MatrixXf start = testing::GaussianBlobs(k_padded, dim, 3, 13).transpose();
  const VectorXf coef = VectorXf::LinSpaced(k_padded, 0.0f, 0.7f);
  const VectorXf x = testing::GaussianBlobs(1, dim, 1, 14).col(0);
  for (int k_lo : {0, 3, 17}) {
    for (int span = 1; span + k_lo <= k_padded && span <= 40; ++span) {
      MatrixXf expected = start;
      for (int f = 0; f < dim; ++f) {
        for (int i = k_lo; i < k_lo + span; ++i) {
          expected(i, f) = std::fma(coef[i], x[f] - expected(i, f), expected(i, f));
        }
      }
      MatrixXf got = start;
      v3::UpdateRun(got.data(), k_padded, dim, k_lo, span, coef.data() + k_lo, x.data());
      EXPECT_EQ(got, expected) << k_lo << " " << span;
      if (CpuHasV4() && BuildHasV4Kernels()) {
        got = start;
        v4::UpdateRun(got.data(), k_padded, dim, k_lo, span, coef.data() + k_lo, x.data());
        EXPECT_EQ(got, expected) << k_lo << " " << span;
      }
    }
  }
}

// Leaving out the bounding rectangle's zero-coefficient neurons changes no bit, on a
// rectangular and a hexagonal map whose early neighbourhoods span whole rows.
TEST(OnlineTrainerTest, DiscChordsGiveTheRectanglesCodebook) {
  const MatrixXf x = testing::GaussianBlobs(1200, 4, 5, 15);
  for (const Topology topology : {Topology::kRectangular, Topology::kHexagonal}) {
    SomConfig config = DefaultSomConfig(12, 15, Algorithm::kOnline);
    config.topology = topology;
    config.epochs = 3;
    config.record_history = false;
    const TrainedSom disc = OnlineTrainer(config).Train(x, Parallelism(1));
    const TrainedSom rectangle =
        OnlineTrainer(config, internal::OnlineShortcuts{.disc_runs = false})
            .Train(x, Parallelism(1));
    EXPECT_EQ(disc.map.codebook(), rectangle.map.codebook());
  }
}

}  // namespace
}  // namespace nicobench::som
