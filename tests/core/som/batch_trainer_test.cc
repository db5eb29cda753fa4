#include "core/som/batch_trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/common/check.h"
#include "core/metrics/som_metrics.h"
#include "core/som/bmu_search.h"
#include "core/som/online_trainer.h"
#include "core/som/som_init.h"
#include "tests/common/threaded_parts.h"
#include "tests/core/som/som_test_data.h"
#include "tests/core/som/trainer_test_util.h"

namespace nicobench::som {
namespace {

// The samples split into parts (multiples of 512, the unit ranks hold), each trained on by
// its own holder: every holder gets the map, history and report of one process, bit for bit.
void ExpectPartsTrainTheMapOfOneProcess(Initialisation initialisation) {
  const MatrixXf x = testing::GaussianBlobs(3000, 4, 5, 3);
  const std::vector<int> labels = [&] {
    std::vector<int> l(static_cast<std::size_t>(x.cols()));
    for (std::size_t s = 0; s < l.size(); ++s) l[s] = static_cast<int>(s * 7 % 5);
    return l;
  }();
  SomConfig config = DefaultSomConfig(6, 7, Algorithm::kBatch);
  config.initialisation = initialisation;
  config.seed = 4;
  config.epochs = 4;
  const TrainedSom whole = BatchTrainer(config).Train(x, Parallelism(2));
  const metrics::SampleLabels whole_labels{labels, labels, labels, 5, 5, 5};
  const metrics::SomReport whole_report =
      metrics::EvaluateSom(whole.map, FindBmus(whole.map, x, Parallelism(1)), whole_labels);
  for (const std::vector<std::int64_t>& bounds : std::vector<std::vector<std::int64_t>>{
           {0, 512, 3000}, {0, 1024, 2048, 3000}, {0, 0, 3000}, {0, 2560, 3000, 3000}}) {
    nicobench::testing::RunInParts(bounds, [&](int p, const SequenceShare& share) {
      const Eigen::Index begin = bounds[p], n = bounds[p + 1] - bounds[p];
      const auto mine = x.middleCols(begin, n);
      const TrainedSom part = BatchTrainer(config).Train(mine, Parallelism(1), &share);
      EXPECT_EQ(part.map.codebook(), whole.map.codebook()) << "part " << p;
      ASSERT_EQ(part.history.size(), whole.history.size());
      for (std::size_t e = 0; e < whole.history.size(); ++e) {
        EXPECT_EQ(part.history[e].quantization_error, whole.history[e].quantization_error);
        EXPECT_EQ(part.history[e].topographic_error, whole.history[e].topographic_error);
      }
      const std::span<const int> my_labels(labels.data() + begin, static_cast<std::size_t>(n));
      const metrics::SomReport report =
          metrics::EvaluateSom(part.map, FindBmus(part.map, mine, Parallelism(1)),
                               {my_labels, my_labels, my_labels, 5, 5, 5}, &share);
      EXPECT_EQ(report.hits, whole_report.hits);
      EXPECT_EQ(report.phase_counts, whole_report.phase_counts);
      EXPECT_EQ(report.phase_purity, whole_report.phase_purity);
      EXPECT_EQ(report.active, whole_report.active);
      EXPECT_EQ(report.quantization_error, whole_report.quantization_error);
      EXPECT_EQ(report.topographic_error, whole_report.topographic_error);
    });
  }
}

TEST(BatchTrainerTest, PartsOfThePcaInitialisedSamplesTrainTheMapOfOneProcess) {
  ExpectPartsTrainTheMapOfOneProcess(Initialisation::kPca);
}

TEST(BatchTrainerTest, PartsOfRandomlyInitialisedSamplesTrainTheMapOfOneProcess) {
  ExpectPartsTrainTheMapOfOneProcess(Initialisation::kRandomSamples);
}

TEST(BatchTrainerTest, TheOnlineTrainerRefusesAPartOfTheSamples) {
  const MatrixXf x = testing::GaussianBlobs(600, 3, 3, 2);
  SomConfig config = DefaultSomConfig(3, 3, Algorithm::kOnline);
  nicobench::testing::RunInParts({0, 512, 600}, [&](int p, const SequenceShare& share) {
    const Eigen::Index begin = p == 0 ? 0 : 512;
    EXPECT_THROW(TrainSom(x.middleCols(begin, p == 0 ? 512 : 88), config, Parallelism(1), &share),
                 InputError);
  });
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
