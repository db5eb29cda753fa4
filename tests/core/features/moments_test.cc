#include "core/features/moments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"

namespace nicobench::features {
namespace {

// 7 rows of correlated Gaussians; rows 1 and 4 carry an offset of 1e3 (where a naive sum of
// squares would cancel), row 6 is a constant.
MatrixXf TestFrames(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed, 0);
  MatrixXf frames(7, n);
  for (Eigen::Index f = 0; f < n; ++f) {
    const double a = rng.Normal(), b = rng.Normal();
    frames(0, f) = static_cast<float>(a);
    frames(1, f) = static_cast<float>(1e3 + 0.5 * a + 0.1 * b);
    frames(2, f) = static_cast<float>(-2.0 + b);
    frames(3, f) = static_cast<float>(a - b + 0.3 * rng.Normal());
    frames(4, f) = static_cast<float>(-1e3 + 0.01 * rng.Normal());
    frames(5, f) = static_cast<float>(rng.Uniform(-1, 1));
    frames(6, f) = 0.25f;
  }
  return frames;
}

const std::vector<int> kRows = {1, 2, 4, 5, 6};            // d = 5, not contiguous
const std::vector<int> kContiguousRows = {0, 1, 2, 3, 4};  // d = 5, one block copy

// Every field ComputeMoments defines, compared exactly (m: its lower triangle only).
void ExpectSameBits(const Moments& a, const Moments& b) {
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.mean, b.mean);
  const MatrixXd lower_a = a.m.triangularView<Eigen::Lower>();
  const MatrixXd lower_b = b.m.triangularView<Eigen::Lower>();
  EXPECT_EQ(lower_a, lower_b);
  EXPECT_EQ(a.min, b.min);
  EXPECT_EQ(a.max, b.max);
  EXPECT_EQ(a.finite, b.finite);
}

// The fold over the pieces [cuts[k], cuts[k + 1]) of `frames`.
Moments FoldOver(const MatrixXf& frames, const std::vector<int>& rows,
                 const std::vector<Eigen::Index>& cuts) {
  MomentsFold fold(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    fold.Add(frames.middleCols(cuts[k], cuts[k + 1] - cuts[k]), rows, "test");
    EXPECT_EQ(fold.columns_seen(), cuts[k + 1]);
  }
  return fold.Result();
}

TEST(MomentsFoldTest, OnePieceEqualsComputeMoments) {
  const MatrixXf frames = TestFrames(70'000, 1);
  for (const auto& rows : {kRows, kContiguousRows}) {
    const Moments expected = ComputeMoments(frames, rows, Parallelism(2), "test");
    ASSERT_EQ(expected.n, 70'000);
    ExpectSameBits(FoldOver(frames, rows, {0, 70'000}), expected);
  }
}

TEST(MomentsFoldTest, PiecesOnBlockBoundariesEqualComputeMomentsBitForBit) {
  // 70,001 columns: two whole chunks of 32,768 and an unfinished third; the last piece has
  // odd length.
  const MatrixXf frames = TestFrames(70'001, 2);
  const Eigen::Index b = kMomentBlockFrames, c = kMomentChunkFrames;
  const std::vector<std::vector<Eigen::Index>> cut_lists = {
      {0, 70'001},
      {0, 10 * b, c, 100 * b, 2 * c + 2 * b, 70'001},    // pieces end on and across chunks
      {0, b, b, 3 * c / 2, 3 * c / 2, 70'001, 70'001},   // empty pieces, also the last
      {0, 0, 63 * b, 65 * b, 127 * b, 129 * b, 70'001},  // an empty first piece
      {0, 2 * c, 136 * b, 70'001},                       // a last piece under a block
  };
  for (const auto& rows : {kRows, kContiguousRows}) {
    const Moments expected = ComputeMoments(frames, rows, Parallelism(1), "test");
    ExpectSameBits(ComputeMoments(frames, rows, Parallelism(2), "test"), expected);
    for (const auto& cuts : cut_lists) {
      SCOPED_TRACE(testing::PrintToString(cuts));
      ExpectSameBits(FoldOver(frames, rows, cuts), expected);
    }
  }
  // The fold is not merely close: the mean of a row with offset 1e3 has rounding to lose.
  const Moments expected = ComputeMoments(frames, kRows, Parallelism(1), "test");
  EXPECT_NEAR(expected.mean(0), 1e3, 0.1);
  EXPECT_GT(expected.m(1, 1), 0.0);
}

TEST(MomentsFoldTest, NoColumnsGivesComputeMomentsOfNone) {
  const MatrixXf frames = TestFrames(0, 3);
  const Moments expected = ComputeMoments(frames, kRows, Parallelism(1), "test");
  ExpectSameBits(FoldOver(frames, kRows, {0, 0}), expected);
  ExpectSameBits(MomentsFold(5).Result(), expected);
}

TEST(MomentsFoldTest, SaveLoadMidChunkThenContinuingKeepsTheBits) {
  const MatrixXf frames = TestFrames(70'001, 4);
  const Moments expected = ComputeMoments(frames, kRows, Parallelism(1), "test");
  for (const Eigen::Index cut : {Eigen::Index{0}, 37 * kMomentBlockFrames, kMomentChunkFrames,
                                 kMomentChunkFrames + 5 * kMomentBlockFrames}) {
    SCOPED_TRACE(cut);
    MomentsFold first(5);
    first.Add(frames.leftCols(cut), kRows, "test");
    const std::vector<double> state = first.Save();
    ASSERT_EQ(state.size(), MomentsFold::StateSize(5));
    MomentsFold second = MomentsFold::Load(state, 5);
    EXPECT_EQ(second.columns_seen(), cut);
    EXPECT_EQ(second.Save(), state);
    ExpectSameBits(second.Result(), first.Result());
    second.Add(frames.rightCols(frames.cols() - cut), kRows, "test");
    ExpectSameBits(second.Result(), expected);
  }
  // A finished fold (after an odd last piece) travels too.
  MomentsFold done(5);
  done.Add(frames, kRows, "test");
  ExpectSameBits(MomentsFold::Load(done.Save(), 5).Result(), expected);
}

TEST(MomentsFoldTest, NonFiniteValueNamesTheColumnOfTheWholeSequence) {
  MatrixXf frames = TestFrames(3 * kMomentChunkFrames, 5);
  const Eigen::Index bad = kMomentChunkFrames + 7'000;
  frames(4, bad) = std::numeric_limits<float>::quiet_NaN();  // candidate 2 (row 4)
  MomentsFold fold(5);
  fold.Add(frames.leftCols(kMomentChunkFrames), kRows, "som samples");
  const Moments before = fold.Result();
  try {
    fold.Add(frames.middleCols(kMomentChunkFrames, kMomentChunkFrames), kRows, "som samples");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("som samples"), std::string::npos) << what;
    EXPECT_NE(what.find("candidate 2 (frame row 4)"), std::string::npos) << what;
    EXPECT_NE(what.find("at frame " + std::to_string(bad)), std::string::npos) << what;
  }
  // The failed piece left the fold as it was.
  EXPECT_EQ(fold.columns_seen(), kMomentChunkFrames);
  ExpectSameBits(fold.Result(), before);
  // ComputeMoments names the same column.
  EXPECT_THROW(
      {
        try {
          ComputeMoments(frames, kRows, Parallelism(2), "som samples");
        } catch (const InputError& error) {
          EXPECT_NE(std::string(error.what()).find("at frame " + std::to_string(bad)),
                    std::string::npos);
          throw;
        }
      },
      InputError);
}

TEST(MomentsFoldTest, MisalignedPiecesAndBadStatesAreBugs) {
  const MatrixXf frames = TestFrames(3'000, 6);
  MomentsFold fold(5);
  fold.Add(frames.leftCols(1'000), kRows, "test");       // not a multiple of 512: must be the last
  fold.Add(frames.middleCols(1'000, 0), kRows, "test");  // an empty piece is harmless
  EXPECT_THROW(fold.Add(frames.rightCols(2'000), kRows, "test"), InternalError);
  EXPECT_EQ(fold.columns_seen(), 1'000);
  EXPECT_THROW(fold.Add(frames.rightCols(2'000), std::vector<int>{1, 2}, "test"), InternalError);

  std::vector<double> state = MomentsFold(5).Save();
  EXPECT_THROW(MomentsFold::Load(state, 4), InternalError);
  state.pop_back();
  EXPECT_THROW(MomentsFold::Load(state, 5), InternalError);
  state = MomentsFold(5).Save();
  state[0] = 512;  // finished chunks that are not whole
  EXPECT_THROW(MomentsFold::Load(state, 5), InternalError);
  state[0] = 0.5;
  EXPECT_THROW(MomentsFold::Load(state, 5), InternalError);
}

}  // namespace
}  // namespace nicobench::features
