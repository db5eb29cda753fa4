#include "core/features/correlation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"

namespace nicobench::features {
namespace {

// The reference: two passes in double over the selected rows (mean first, then centred
// cross-products), the textbook definition of Pearson r.
MatrixXd TwoPassPearson(const MatrixXf& frames, const std::vector<int>& rows) {
  const Eigen::Index d = static_cast<Eigen::Index>(rows.size()), n = frames.cols();
  MatrixXd x(d, n);
  for (Eigen::Index i = 0; i < d; ++i) x.row(i) = frames.row(rows[i]).cast<double>();
  const VectorXd mean = x.rowwise().mean();
  x.colwise() -= mean;
  MatrixXd r(d, d);
  for (Eigen::Index i = 0; i < d; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) {
      r(i, j) = x.row(i).dot(x.row(j)) / std::sqrt(x.row(i).squaredNorm() * x.row(j).squaredNorm());
    }
  }
  return r;
}

// Rows: 0..3 correlated Gaussians with offsets and scales, 4 = 2 * row 0 (exact in float),
// 5 = -row 1 (exact), 6 = constant, 7 = row 2 + 0.5 with row 2 on a 1/64 grid (exact),
// 8 = a large offset (1000) plus small noise.
MatrixXf TestFrames(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed, 0);
  MatrixXf frames(9, n);
  for (Eigen::Index f = 0; f < n; ++f) {
    const double a = rng.Normal(), b = rng.Normal(), c = rng.Normal();
    frames(0, f) = static_cast<float>(3.0 + 2.0 * a);
    frames(1, f) = static_cast<float>(-1.0 + 0.5 * a + 0.7 * b);
    frames(2, f) = static_cast<float>(std::round(64.0 * (b - 0.3 * c)) / 64.0);
    frames(3, f) = static_cast<float>(1e-3 * c);
    frames(4, f) = 2.0f * frames(0, f);
    frames(5, f) = -frames(1, f);
    frames(6, f) = 4.25f;
    frames(7, f) = frames(2, f) + 0.5f;
    frames(8, f) = static_cast<float>(1000.0 + 0.01 * (a + c));
  }
  return frames;
}

TEST(CorrelationTest, MatchesTwoPassDoubleReference) {
  const MatrixXf frames = TestFrames(70001, 1);  // several chunks and a partial block
  const std::vector<int> rows = {0, 1, 2, 3, 4, 5, 7, 8};
  const CorrelationResult result = PearsonCorrelation(frames, rows, Parallelism(2));
  const MatrixXd reference = TwoPassPearson(frames, rows);
  ASSERT_EQ(result.r.rows(), 8);
  for (Eigen::Index i = 0; i < 8; ++i) {
    for (Eigen::Index j = 0; j < 8; ++j) {
      EXPECT_NEAR(result.r(i, j), reference(i, j), 1e-9) << i << "," << j;
    }
  }
  EXPECT_EQ(result.frames, 70001);
}

TEST(CorrelationTest, PerfectCorrelationsAreOneAndMinusOne) {
  const MatrixXf frames = TestFrames(5000, 2);
  const std::vector<int> rows = {0, 1, 2, 4, 5, 7};
  const CorrelationResult result = PearsonCorrelation(frames, rows, Parallelism(1));
  EXPECT_NEAR(result.r(0, 3), 1.0, 1e-12);   // 2 * x
  EXPECT_NEAR(result.r(1, 4), -1.0, 1e-12);  // -x
  EXPECT_NEAR(result.r(2, 5), 1.0, 1e-12);   // x + 0.5
  EXPECT_LE(result.r.cwiseAbs().maxCoeff(), 1.0);
  for (Eigen::Index i = 0; i < 6; ++i) EXPECT_EQ(result.r(i, i), 1.0);
  EXPECT_EQ(result.r, result.r.transpose());
}

TEST(CorrelationTest, ConstantColumnGetsZeroCorrelationNotNaN) {
  const MatrixXf frames = TestFrames(3000, 3);
  const std::vector<int> rows = {0, 6, 1};
  const CorrelationResult result = PearsonCorrelation(frames, rows, Parallelism(2));
  EXPECT_TRUE(result.r.allFinite());
  EXPECT_EQ(result.constant, (std::vector<bool>{false, true, false}));
  EXPECT_EQ(result.r(1, 1), 1.0);
  EXPECT_EQ(result.r(0, 1), 0.0);
  EXPECT_EQ(result.r(1, 2), 0.0);
  EXPECT_EQ(result.stddev(1), 0.0);
  EXPECT_EQ(result.mean(1), 4.25);
  const MatrixXd reference = TwoPassPearson(frames, {0, 1});
  EXPECT_NEAR(result.r(0, 2), reference(0, 1), 1e-9);
}

TEST(CorrelationTest, MeansAndStdsMatchDirectComputation) {
  const MatrixXf frames = TestFrames(40000, 4);
  const std::vector<int> rows = {8, 3, 0};
  const CorrelationResult result = PearsonCorrelation(frames, rows, Parallelism(2));
  for (Eigen::Index i = 0; i < 3; ++i) {
    const Eigen::RowVectorXd x = frames.row(rows[i]).cast<double>();
    const double mean = x.mean();
    const double stddev = std::sqrt((x.array() - mean).square().mean());
    EXPECT_NEAR(result.mean(i), mean, 1e-9 * std::max(1.0, std::abs(mean)));
    EXPECT_NEAR(result.stddev(i), stddev, 1e-9 * stddev);
  }
}

// The contiguous fast path and the gather path give the same numbers.
TEST(CorrelationTest, ContiguousAndGatheredRowsAgree) {
  const MatrixXf frames = TestFrames(20000, 5);
  const CorrelationResult contiguous =
      PearsonCorrelation(frames, std::vector<int>{1, 2, 3}, Parallelism(1));
  const CorrelationResult gathered =
      PearsonCorrelation(frames, std::vector<int>{1, 3, 2}, Parallelism(1));
  EXPECT_NEAR(contiguous.r(0, 1), gathered.r(0, 2), 1e-13);
  EXPECT_NEAR(contiguous.r(0, 2), gathered.r(0, 1), 1e-13);
  EXPECT_NEAR(contiguous.r(1, 2), gathered.r(1, 2), 1e-13);
}

// Fixed chunks merged in chunk order: bit-identical on 1 and 2 threads.
TEST(CorrelationTest, SameResultOnOneAndTwoThreads) {
  const MatrixXf frames = TestFrames(200000, 6);
  const std::vector<int> rows = {0, 1, 2, 3, 8};
  const CorrelationResult one = PearsonCorrelation(frames, rows, Parallelism(1));
  const CorrelationResult two = PearsonCorrelation(frames, rows, Parallelism(2));
  EXPECT_EQ(one.r, two.r);
  EXPECT_EQ(one.mean, two.mean);
  EXPECT_EQ(one.stddev, two.stddev);
}

// A view of part of a bigger matrix (as the dataset's candidate frames are) works
// without a copy.
TEST(CorrelationTest, AcceptsABlockView) {
  const MatrixXf frames = TestFrames(10000, 7);
  const std::vector<int> rows = {0, 1};
  const CorrelationResult view =
      PearsonCorrelation(frames.middleCols(100, 5000), rows, Parallelism(2));
  const MatrixXf copy = frames.middleCols(100, 5000);
  const MatrixXd reference = TwoPassPearson(copy, rows);
  EXPECT_NEAR(view.r(0, 1), reference(0, 1), 1e-9);
}

TEST(CorrelationTest, RejectsBadInput) {
  MatrixXf frames = TestFrames(100, 8);
  EXPECT_THROW(PearsonCorrelation(frames, std::vector<int>{0, 9}, Parallelism(1)), InputError);
  EXPECT_THROW(PearsonCorrelation(frames, std::vector<int>{-1}, Parallelism(1)), InputError);
  EXPECT_THROW(PearsonCorrelation(frames, std::vector<int>{}, Parallelism(1)), InputError);
  EXPECT_THROW(PearsonCorrelation(frames.leftCols(1), std::vector<int>{0}, Parallelism(1)),
               InputError);
  frames(2, 57) = NAN;
  try {
    PearsonCorrelation(frames, std::vector<int>{0, 2}, Parallelism(2));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("candidate 1 (frame row 2)"), std::string::npos) << what;
    EXPECT_NE(what.find("frame 57"), std::string::npos) << what;
  }
}

TEST(CorrelationTest, CondensedDistanceInSciPyOrder) {
  MatrixXd r(3, 3);
  r << 1.0, -0.8, 0.1,  //
      -0.8, 1.0, 0.5,   //
      0.1, 0.5, 1.0;
  const VectorXd d = CorrelationDistance(r);
  ASSERT_EQ(d.size(), 3);
  EXPECT_DOUBLE_EQ(d(0), 0.2);  // (0,1)
  EXPECT_DOUBLE_EQ(d(1), 0.9);  // (0,2)
  EXPECT_DOUBLE_EQ(d(2), 0.5);  // (1,2)
  EXPECT_EQ(CondensedIndex(3, 0, 1), 0);
  EXPECT_EQ(CondensedIndex(3, 2, 0), 1);
  EXPECT_EQ(CondensedIndex(3, 1, 2), 2);
  EXPECT_EQ(CondensedIndex(57, 55, 56), 57 * 56 / 2 - 1);
  EXPECT_EQ(AbsoluteCorrelation(r)(0, 1), 0.8);
}

}  // namespace
}  // namespace nicobench::features
