#include "core/windowing/standardizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"
#include "tests/common/threaded_parts.h"

namespace nicobench::windowing {
namespace {

// [5 x n] windows with very different means and scales (deg/s next to metres).
MatrixXf MixedScaleSamples(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed, 0);
  const double mean[5] = {120.0, -0.03, 0.98, 0.0, 4e3};
  const double scale[5] = {45.0, 0.002, 0.01, 1.0, 250.0};
  MatrixXf x(5, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (int i = 0; i < 5; ++i) x(i, j) = static_cast<float>(mean[i] + scale[i] * rng.Normal());
  }
  return x;
}

TEST(StandardizerTest, TrainingWindowsGetZeroMeanUnitVariance) {
  const MatrixXf train = MixedScaleSamples(5000, 1);
  const Standardizer s = Standardizer::Fit(train);
  const MatrixXd z = s.Transform(train).cast<double>();
  for (Eigen::Index i = 0; i < 5; ++i) {
    const double mean = z.row(i).mean();
    const double var = (z.row(i).array() - mean).square().mean();
    EXPECT_NEAR(mean, 0.0, 1e-5) << i;
    EXPECT_NEAR(var, 1.0, 1e-5) << i;
  }
}

TEST(StandardizerTest, MatchesDirectStatistics) {
  MatrixXf x(2, 4);
  x << 1, 2, 3, 4,  //
      10, 10, 20, 20;
  const Standardizer s = Standardizer::Fit(x);
  EXPECT_DOUBLE_EQ(s.mean()(0), 2.5);
  EXPECT_DOUBLE_EQ(s.stddev()(0), std::sqrt(1.25));  // population: (2.25+0.25+0.25+2.25)/4
  EXPECT_DOUBLE_EQ(s.mean()(1), 15.0);
  EXPECT_DOUBLE_EQ(s.stddev()(1), 5.0);
  const MatrixXf z = s.Transform(x);
  EXPECT_FLOAT_EQ(z(1, 0), -1.0f);
  EXPECT_FLOAT_EQ(z(1, 3), 1.0f);
}

// The samples split into parts, each fitted by its own holder through the share: every
// holder gets one process's statistics, bit for bit, also the sequential sum's bits (the
// large offsets make the order of addition visible), and all of them see a bad part.
TEST(StandardizerTest, PartsOfTheSamplesFitTheStatisticsOfOneProcess) {
  const MatrixXf x = MixedScaleSamples(3001, 4);
  const Standardizer whole = Standardizer::Fit(x);
  VectorXd sequential = VectorXd::Zero(5);
  for (Eigen::Index j = 0; j < x.cols(); ++j) sequential += x.col(j).cast<double>();
  EXPECT_EQ(whole.mean(), VectorXd(sequential / 3001.0));
  for (const std::vector<std::int64_t>& bounds :
       std::vector<std::vector<std::int64_t>>{{0, 1, 3001}, {0, 1000, 1001, 3001}, {0, 0, 3001}}) {
    nicobench::testing::RunInParts(bounds, [&](int p, const SequenceShare& share) {
      const auto mine = x.middleCols(bounds[p], bounds[p + 1] - bounds[p]);
      const Standardizer part = Standardizer::Fit(mine, {}, share);
      EXPECT_EQ(part.mean(), whole.mean());
      EXPECT_EQ(part.stddev(), whole.stddev());
    });
  }
  MatrixXf bad = x;
  bad(2, 2000) = NAN;
  nicobench::testing::RunInParts({0, 1000, 3001}, [&](int p, const SequenceShare& share) {
    const auto mine = bad.middleCols(p == 0 ? 0 : 1000, p == 0 ? 1000 : 2001);
    EXPECT_THROW(Standardizer::Fit(mine, {}, share), InputError) << "part " << p;
  });
}

// Arm and hand sets are fitted separately on row blocks of one window matrix (views).
TEST(StandardizerTest, FitsRowBlocksWithoutCopy) {
  const MatrixXf windows = MixedScaleSamples(300, 2);
  const Standardizer arm = Standardizer::Fit(windows.topRows(3));
  const Standardizer hand = Standardizer::Fit(windows.bottomRows(2));
  const Standardizer all = Standardizer::Fit(windows);
  EXPECT_EQ(arm.size(), 3);
  EXPECT_EQ(hand.size(), 2);
  EXPECT_EQ(arm.mean(), all.mean().head(3));
  EXPECT_EQ(hand.stddev(), all.stddev().tail(2));
}

// Stored statistics reproduce the fitted transform (the SOM and ESN stages reload them).
TEST(StandardizerTest, RoundTripThroughStoredStatistics) {
  const MatrixXf train = MixedScaleSamples(1000, 3);
  const Standardizer fitted = Standardizer::Fit(train);
  const Standardizer loaded(fitted.mean(), fitted.stddev());
  const MatrixXf test = MixedScaleSamples(50, 4);
  EXPECT_EQ(fitted.Transform(test), loaded.Transform(test));
}

TEST(StandardizerTest, TransformRowsGathersRawFrames) {
  const MatrixXf frames = MixedScaleSamples(200, 5);  // pretend these are raw frames
  const std::vector<int> rows = {4, 0};
  MatrixXf gathered(2, 200);
  gathered.row(0) = frames.row(4);
  gathered.row(1) = frames.row(0);
  const Standardizer s = Standardizer::Fit(gathered);
  EXPECT_EQ(s.TransformRows(frames, rows), s.Transform(gathered));
  MatrixXf into(2, 200);
  s.TransformRowsInto(frames, rows, into, Parallelism(2));
  EXPECT_EQ(into, s.Transform(gathered));
  MatrixXf wrong(2, 199);
  EXPECT_THROW(s.TransformRowsInto(frames, rows, wrong), InputError);
  EXPECT_THROW(s.TransformRows(frames, std::vector<int>{0}), InputError);
  EXPECT_THROW(s.TransformRows(frames, std::vector<int>{0, 5}), InputError);
}

TEST(StandardizerTest, ZeroVarianceIsAClearError) {
  MatrixXf x = MixedScaleSamples(100, 6);
  x.row(3).setConstant(0.5f);
  const std::vector<std::string> names = {"a", "b", "c", "aperture_rate", "e"};
  try {
    Standardizer::Fit(x, names);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("feature 3 (aperture_rate)"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("zero variance"), std::string::npos) << e.what();
  }
}

TEST(StandardizerTest, RejectsBadInput) {
  EXPECT_THROW(Standardizer::Fit(MatrixXf(3, 0)), InputError);
  MatrixXf x = MixedScaleSamples(10, 7);
  x(1, 1) = NAN;
  EXPECT_THROW(Standardizer::Fit(x), InputError);
  EXPECT_THROW(Standardizer(VectorXd::Zero(2), VectorXd::Ones(3)), InputError);
  EXPECT_THROW(Standardizer(VectorXd::Zero(2), VectorXd::Zero(2)), InputError);
  const Standardizer s(VectorXd::Zero(2), VectorXd::Ones(2));
  EXPECT_THROW(s.Transform(MatrixXf::Zero(3, 4)), InputError);
  EXPECT_THROW(Standardizer::Fit(MixedScaleSamples(10, 8), std::vector<std::string>{"x"}),
               InputError);
}

}  // namespace
}  // namespace nicobench::windowing
