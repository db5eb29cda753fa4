#include "core/som/som_init.h"

#include <gtest/gtest.h>

#include <set>

#include "core/common/check.h"
#include "tests/core/som/som_test_data.h"

namespace nicobench::som {
namespace {

int FindColumn(const MatrixXf& x, const VectorXf& w) {
  for (int i = 0; i < x.cols(); ++i) {
    if (x.col(i) == w) return i;
  }
  return -1;
}

TEST(RandomSampleInitTest, NeuronsAreDistinctSamplesAndSeeded) {
  const MatrixXf x = testing::GaussianBlobs(200, 4, 3, 1);
  const SomMap a = RandomSampleInit(SomGrid(5, 6), x, 42);
  std::set<int> used;
  for (int j = 0; j < a.size(); ++j) {
    const int i = FindColumn(x, a.codebook().col(j));
    ASSERT_GE(i, 0);
    used.insert(i);
  }
  EXPECT_EQ(used.size(), 30u);  // without replacement
  EXPECT_EQ(RandomSampleInit(SomGrid(5, 6), x, 42).codebook(), a.codebook());
  EXPECT_NE(RandomSampleInit(SomGrid(5, 6), x, 43).codebook(), a.codebook());
}

TEST(RandomSampleInitTest, FewerSamplesThanNeuronsDrawsWithReplacement) {
  const MatrixXf x = testing::GaussianBlobs(3, 2, 1, 2);
  const SomMap map = RandomSampleInit(SomGrid(4, 4), x, 1);
  for (int j = 0; j < map.size(); ++j) EXPECT_GE(FindColumn(x, map.codebook().col(j)), 0);
}

TEST(PcaInitTest, SpansTheLeadingComponentsAroundTheMean) {
  // Points on a line through (1, 1, 1): the first component is the line, the second ~0.
  MatrixXf x = testing::PointsOnLine(500, 3, 3);
  x.colwise() += Eigen::Vector3f::Ones();
  const SomGrid grid(3, 7);
  const SomMap map = PcaInit(grid, x, Parallelism(1));
  const VectorXf mean = x.rowwise().mean();
  // The centre neuron is the mean; the corners along columns are mean +- sqrt(l1) e1.
  EXPECT_LT((map.codebook().col(grid.Index(1, 3)) - mean).norm(), 1e-5);
  const VectorXf along = map.codebook().col(grid.Index(1, 6)) - mean;
  const double stddev = std::sqrt((x.colwise() - mean).squaredNorm() / (x.cols() - 1));
  EXPECT_NEAR(along.norm(), stddev, 1e-4);
  // e1 is parallel to the line's direction and its largest component is positive.
  const VectorXf direction = x.col(0) - mean;
  EXPECT_NEAR(std::abs(along.normalized().dot(direction.normalized())), 1.0, 1e-5);
  EXPECT_GT(along.maxCoeff(), 0);
  // Columns step evenly along e1.
  for (int c = 0; c + 1 < grid.cols(); ++c) {
    const VectorXf step =
        map.codebook().col(grid.Index(0, c + 1)) - map.codebook().col(grid.Index(0, c));
    EXPECT_NEAR(step.norm(), stddev / 3.0, 1e-4);
  }
}

TEST(PcaInitTest, SameCodebookOnOneAndTwoThreads) {
  // More samples than one parallel chunk of the covariance pass, so both threads work.
  const MatrixXf x = testing::GaussianBlobs(70000, 5, 4, 3);
  const SomGrid grid(9, 12);
  EXPECT_EQ(PcaInit(grid, x, Parallelism(1)).codebook(), PcaInit(grid, x, Parallelism(2)).codebook());
}

TEST(PcaInitTest, OneDimensionalDataAndOneNeuron) {
  const MatrixXf x = testing::PointsOnLine(100, 1, 4);
  const SomMap line = PcaInit(SomGrid(1, 5), x, Parallelism(1));
  EXPECT_TRUE(line.codebook().allFinite());
  const SomMap single = PcaInit(SomGrid(1, 1), x, Parallelism(1));
  EXPECT_NEAR(single.codebook()(0, 0), x.mean(), 1e-5);
}

TEST(SomInitTest, EmptyDataIsAnInputError) {
  EXPECT_THROW(PcaInit(SomGrid(2, 2), MatrixXf(3, 0), Parallelism(1)), InputError);
  EXPECT_THROW(RandomSampleInit(SomGrid(2, 2), MatrixXf(3, 0), 1), InputError);
  EXPECT_THROW(PcaInit(SomGrid(2, 2), MatrixXf(0, 5), Parallelism(1)), InputError);
}

}  // namespace
}  // namespace nicobench::som
