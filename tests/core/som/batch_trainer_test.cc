#include "core/som/batch_trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/metrics/som_metrics.h"
#include "core/som/bmu_search.h"
#include "core/som/online_trainer.h"
#include "core/som/som_init.h"
#include "tests/core/som/som_test_data.h"
#include "tests/core/som/trainer_test_util.h"

namespace nicobench::som {
namespace {

// A search that runs FindBmusInto on shares of whole kBmuBlockSamples blocks, one after
// another, as ranks of a data-parallel run do: the same GEMM blocks, so the same bits.
BmuSearch SharedSearch(int shares, int* calls) {
  return [shares, calls](ConstRef<MatrixXf> codebook, ConstRef<VectorXf> norms,
                         ConstRef<MatrixXf> samples, const Parallelism& parallelism, int* bmu,
                         int* second, float* distance) {
    ++*calls;
    const int n = static_cast<int>(samples.cols());
    const int blocks = (n + kBmuBlockSamples - 1) / kBmuBlockSamples;
    for (int r = 0; r < shares; ++r) {
      const int begin = std::min(n, blocks * r / shares * kBmuBlockSamples);
      const int end = std::min(n, blocks * (r + 1) / shares * kBmuBlockSamples);
      FindBmusInto(codebook, norms, samples.middleCols(begin, end - begin), parallelism,
                   bmu + begin, second != nullptr ? second + begin : nullptr,
                   distance != nullptr ? distance + begin : nullptr);
    }
  };
}

TEST(BatchTrainerTest, BmuSearchOnBlockSharesGivesTheSameMapAndHistory) {
  const MatrixXf x = testing::GaussianBlobs(1000, 4, 5, 3);
  SomConfig config = DefaultSomConfig(6, 7, Algorithm::kBatch);
  config.epochs = 4;
  const TrainedSom plain = BatchTrainer(config).Train(x, Parallelism(2));
  for (int shares : {2, 3, 9}) {
    int calls = 0;
    const TrainedSom split =
        BatchTrainer(config).Train(x, Parallelism(1), SharedSearch(shares, &calls));
    EXPECT_EQ(calls, config.epochs + 1);  // every epoch and the final history entry
    EXPECT_EQ(split.map.codebook(), plain.map.codebook());
    ASSERT_EQ(split.history.size(), plain.history.size());
    for (std::size_t e = 0; e < plain.history.size(); ++e) {
      EXPECT_EQ(split.history[e].quantization_error, plain.history[e].quantization_error);
      EXPECT_EQ(split.history[e].topographic_error, plain.history[e].topographic_error);
    }
    const BmuResult a = FindBmus(plain.map, x, Parallelism(1), true);
    const BmuResult b = FindBmus(plain.map, x, Parallelism(1), true, SharedSearch(shares, &calls));
    EXPECT_EQ(a.bmu, b.bmu);
    EXPECT_EQ(a.second, b.second);
    EXPECT_EQ(a.distance, b.distance);
  }
}

TEST(BatchTrainerTest, OneDimensionalMapOfALineComesOutOrdered) {
  const MatrixXf x = testing::PointsOnLine(2000, 3, 1);
  SomConfig config = DefaultSomConfig(1, 20, Algorithm::kBatch);
  config.initialisation = Initialisation::kRandomSamples;
  config.seed = 9;
  config.epochs = 20;
  const TrainedSom trained = BatchTrainer(config).Train(x, Parallelism(2));
  EXPECT_TRUE(testing::IsOrderedAlong(trained.map, x.col(0).normalized()))
      << trained.map.codebook();
  const BmuResult bmus = FindBmus(trained.map, x, Parallelism(1));
  EXPECT_EQ(metrics::TopographicError(trained.map.grid(), bmus), 0.0);
  EXPECT_EQ(trained.history.back().topographic_error, 0.0);
}

// One epoch against the formula evaluated directly over all K x K neuron pairs.
void ExpectOneEpochMatchesFormula(Topology topology) {
  const MatrixXf x = testing::GaussianBlobs(700, 3, 4, 2);
  SomConfig config = DefaultSomConfig(4, 5, Algorithm::kBatch);
  config.topology = topology;
  config.epochs = 1;
  config.sigma = {1.3, 1.3, Schedule::Kind::kExponential};
  const SomMap initial = InitialMap(config, x, Parallelism(1));
  const BmuResult bmus = FindBmus(initial, x, Parallelism(1));
  const SomGrid grid = config.grid();
  MatrixXd expected(3, grid.size());
  for (int j = 0; j < grid.size(); ++j) {
    VectorXd numerator = VectorXd::Zero(3);
    double denominator = 0;
    for (int s = 0; s < x.cols(); ++s) {
      const double h = std::exp(-grid.SquaredDistance(bmus.bmu(s), j) / (2 * 1.3 * 1.3));
      numerator += h * x.col(s).cast<double>();
      denominator += h;
    }
    expected.col(j) = numerator / denominator;
  }
  const TrainedSom trained = BatchTrainer(config).Train(x, Parallelism(2));
  EXPECT_LT((trained.map.codebook().cast<double>() - expected).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(BatchTrainerTest, OneEpochIsTheNeighbourhoodWeightedMeanRectangular) {
  ExpectOneEpochMatchesFormula(Topology::kRectangular);
}

TEST(BatchTrainerTest, OneEpochIsTheNeighbourhoodWeightedMeanHexagonal) {
  ExpectOneEpochMatchesFormula(Topology::kHexagonal);
}

TEST(BatchTrainerTest, OneAndTwoThreadsGiveIdenticalCodebooks) {
  const MatrixXf x = testing::GaussianBlobs(6000, 13, 8, 3);
  SomConfig config = DefaultSomConfig(12, 12, Algorithm::kBatch);
  config.initialisation = Initialisation::kRandomSamples;
  config.seed = 17;
  const TrainedSom one = BatchTrainer(config).Train(x, Parallelism(1));
  const TrainedSom two = BatchTrainer(config).Train(x, Parallelism(2));
  EXPECT_EQ(one.map.codebook(), two.map.codebook());
  ASSERT_EQ(one.history.size(), two.history.size());
  for (std::size_t e = 0; e < one.history.size(); ++e) {
    EXPECT_EQ(one.history[e].quantization_error, two.history[e].quantization_error);
    EXPECT_EQ(one.history[e].topographic_error, two.history[e].topographic_error);
  }
}

TEST(BatchTrainerTest, OnlineAndBatchReachComparableQuantizationError) {
  const MatrixXf x = testing::GaussianBlobs(3000, 5, 6, 4);
  for (const Initialisation init : {Initialisation::kPca, Initialisation::kRandomSamples}) {
    SomConfig config = DefaultSomConfig(10, 10, Algorithm::kBatch);
    config.initialisation = init;
    const TrainedSom batch = BatchTrainer(config).Train(x, Parallelism(2));
    config.algorithm = Algorithm::kOnline;
    const TrainedSom online = OnlineTrainer(config).Train(x, Parallelism(2));
    const double qe_batch = batch.history.back().quantization_error;
    const double qe_online = online.history.back().quantization_error;
    EXPECT_NEAR(qe_batch / qe_online, 1.0, 0.15) << qe_batch << " vs " << qe_online;
    // Both beat the trivial one-neuron map (QE of the mean) by far.
    const double qe_mean = (x.colwise() - x.rowwise().mean()).colwise().norm().mean();
    EXPECT_LT(qe_batch, 0.5 * qe_mean);
    EXPECT_LT(qe_online, 0.5 * qe_mean);
  }
}

TEST(BatchTrainerTest, HistoryHasOneEntryPerEpochAndEndsAtTheFinalMap) {
  const MatrixXf x = testing::GaussianBlobs(900, 4, 3, 5);
  SomConfig config = DefaultSomConfig(6, 6);
  config.epochs = 4;
  const TrainedSom trained = BatchTrainer(config).Train(x, Parallelism(1));
  ASSERT_EQ(trained.history.size(), 4u);
  EXPECT_NEAR(trained.history.front().sigma, 3.0, 1e-12);
  EXPECT_NEAR(trained.history.back().sigma, 1.0, 1e-12);
  const EpochStats direct = EvaluateEpoch(trained.map, x, Parallelism(2));
  EXPECT_DOUBLE_EQ(direct.quantization_error, trained.history.back().quantization_error);
  EXPECT_DOUBLE_EQ(direct.topographic_error, trained.history.back().topographic_error);
  config.record_history = false;
  const TrainedSom quiet = BatchTrainer(config).Train(x, Parallelism(1));
  EXPECT_TRUE(quiet.history.empty());
  EXPECT_EQ(quiet.map.codebook(), trained.map.codebook());
}

TEST(BatchTrainerTest, TrainSomDispatchesOnTheAlgorithm) {
  const MatrixXf x = testing::GaussianBlobs(400, 3, 3, 6);
  SomConfig config = DefaultSomConfig(4, 4, Algorithm::kOnline);
  config.epochs = 2;
  EXPECT_EQ(TrainSom(x, config, Parallelism(1)).map.codebook(),
            OnlineTrainer(config).Train(x, Parallelism(1)).map.codebook());
  config.algorithm = Algorithm::kBatch;
  EXPECT_EQ(TrainSom(x, config, Parallelism(1)).map.codebook(),
            BatchTrainer(config).Train(x, Parallelism(1)).map.codebook());
}

TEST(BatchTrainerTest, BadInputIsAnInputError) {
  const SomConfig config = DefaultSomConfig(3, 3);
  EXPECT_THROW(BatchTrainer(config).Train(MatrixXf(4, 0), Parallelism(1)), InputError);
  EXPECT_THROW(BatchTrainer(config).Train(MatrixXf(0, 4), Parallelism(1)), InputError);
  SomConfig zero = config;
  zero.cols = 0;
  EXPECT_THROW(BatchTrainer{zero}, InputError);
  SomConfig bad_sigma = config;
  bad_sigma.sigma.end = 0;
  EXPECT_THROW(BatchTrainer{bad_sigma}, InputError);
}

}  // namespace
}  // namespace nicobench::som
