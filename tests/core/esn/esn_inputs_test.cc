#include "core/esn/esn_inputs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/common/check.h"
#include "core/common/isa.h"
#include "core/common/random.h"
#include "core/esn/simd_kernels.h"
#include "tests/core/esn/esn_test_data.h"

namespace nicobench::esn {
namespace {

SomCodebook Som(int d, int k, float offset) {
  SomCodebook s;
  s.codebook.resize(d, k);
  for (int i = 0; i < s.codebook.size(); ++i) s.codebook.data()[i] = offset + 0.01f * i;
  s.mean = VectorXf::Zero(d);
  s.stddev = VectorXf::Ones(d);
  return s;
}

// The paper's dimensions: 13 + 9 BMU features, then 22 / 29 / 30 / 31.
TEST(EsnInputsTest, ContextsHaveThePapersDimensions) {
  const InputEncoder enc(Som(13, 35 * 35, 0.0f), Som(9, 18 * 18, 5.0f), {});
  EXPECT_EQ(enc.dims(Context::kNone), 22);
  EXPECT_EQ(enc.dims(Context::kAction), 29);
  EXPECT_EQ(enc.dims(Context::kDistance), 30);
  EXPECT_EQ(enc.dims(Context::kAll), 31);
  EXPECT_EQ(ParseContext("ctx-dst", "grid"), Context::kDistance);
  EXPECT_THROW(ParseContext("ctx-foo", "grid.json: contexts[1]"), InputError);
}

TEST(EsnInputsTest, InputLayoutIsBmuVectorsThenContext) {
  const InputEncoder enc(Som(2, 3, 0.0f), Som(1, 2, 5.0f), DistanceNormaliser{0.5f, 0.25f});
  VectorXf u(enc.dims(Context::kAll));
  enc.WriteInput(Context::kAll, /*arm_bmu=*/2, /*hand_bmu=*/1, /*action=*/3, 0.75f, 1.0f, u.data());
  VectorXf expected(12);
  expected << enc.arm().codebook.col(2), enc.hand().codebook.col(1), 0, 0, 0, 1, 0, 0, 0, 1.0f,
      1.0f;
  EXPECT_EQ(u, expected);
  VectorXf none(3);
  enc.WriteInput(Context::kNone, 0, 0, -1, 0, 0, none.data());
  EXPECT_EQ(none.head(2), enc.arm().codebook.col(0));
}

TEST(EsnInputsTest, BmuUsesZScoresAndTiesGoToLowestIndex) {
  SomCodebook s;
  s.codebook.resize(1, 4);
  s.codebook << 0.0f, 2.0f, 4.0f, 2.0f;  // neurons 1 and 3 tie
  s.mean = VectorXf::Constant(1, 10.0f);
  s.stddev = VectorXf::Constant(1, 2.0f);
  const InputEncoder enc(s, s, {});
  int a = -1, h = -1;
  const float raw_a = 14.2f, raw_h = 17.0f;  // z = 2.1 -> neuron 1; z = 3.5 -> neuron 2
  enc.FindBmus(&raw_a, &raw_h, &a, &h);
  EXPECT_EQ(a, 1);
  EXPECT_EQ(h, 2);
  const float z = 2.0f;
  EXPECT_EQ(FindBmu(s, &z), 1);
}

// Over all neurons the restricted search is FindBmu (many exact ties); restricted, it is the
// nearest of the set, the extra neuron taking its place in index order.
TEST(EsnInputsTest, BmuAmongASetIsFindBmuOnThatSet) {
  Rng rng(22, 0);
  SomCodebook s;
  s.codebook.resize(3, 40);
  for (int i = 0; i < s.codebook.size(); ++i) {
    s.codebook.data()[i] = static_cast<float>(rng.UniformInt(3)) * 0.5f;
  }
  std::vector<int> all(40);
  for (int i = 0; i < 40; ++i) all[i] = i;
  for (int trial = 0; trial < 200; ++trial) {
    VectorXf z(3);
    for (int k = 0; k < 3; ++k) z[k] = static_cast<float>(rng.UniformInt(3)) * 0.5f;
    ASSERT_EQ(FindBmuAmong(s, all, -1, z.data()), FindBmu(s, z.data())) << trial;
    ASSERT_EQ(FindBmuAmong(s, std::span<const int>(all).subspan(1), 0, z.data()),
              FindBmu(s, z.data()))
        << trial;
  }
  SomCodebook line;
  line.codebook.resize(1, 5);
  line.codebook << 0.0f, 1.0f, 2.0f, 3.0f, 1.0f;  // neurons 1 and 4 tie
  const float x = 2.9f;
  const std::vector<int> low = {0, 1}, tie = {4};
  EXPECT_EQ(FindBmuAmong(line, low, -1, &x), 1);
  EXPECT_EQ(FindBmuAmong(line, low, 3, &x), 3);
  EXPECT_EQ(FindBmuAmong(line, tie, 1, &x), 1);  // tie: the lower index, whichever came first
  EXPECT_EQ(FindBmuAmong(line, {}, 2, &x), 2);
  EXPECT_EQ(FindBmuAmong(line, {}, -1, &x), -1);
}

// The vectorised search (8 or 16 lanes) returns FindBmu's neuron for any size, including many exact
// ties (values on a coarse grid) and neurons past the last full group of 8, whatever neuron bounds
// it.
TEST(EsnInputsTest, TransposedBmuSearchEqualsFindBmu) {
  Rng rng(21, 0);
  for (int neurons : {1, 7, 8, 9, 15, 16, 17, 31, 33, 324, 1225}) {
    for (int dims : {1, 3, 13}) {
      SomCodebook s;
      s.codebook.resize(dims, neurons);
      for (int i = 0; i < s.codebook.size(); ++i) {
        s.codebook.data()[i] = static_cast<float>(rng.UniformInt(5)) * 0.5f;
      }
      const MatrixXf wt = s.codebook.transpose();
      for (int trial = 0; trial < 50; ++trial) {
        VectorXf z(dims);
        for (int k = 0; k < dims; ++k) {
          z[k] = trial % 2 ? static_cast<float>(rng.UniformInt(5)) * 0.5f
                           : static_cast<float>(rng.Normal());
        }
        const int expected = FindBmu(s, z.data());
        // Without a guess, with the answer itself (or one of its ties) and with any neuron.
        for (const int guess : {-1, expected, static_cast<int>(rng.UniformInt(neurons))}) {
          ASSERT_EQ(FindBmuTransposed(wt.data(), neurons, dims, z.data(), guess), expected)
              << neurons << " " << dims << " " << trial << " " << guess;
          // Its kernel at both lane widths, whichever ISA is active.
          const int bound_by = guess >= 0 ? guess : 0;
          int nearest = -1;
          bool decided = false;
          v3::NearestNeuronsMany(wt.data(), neurons, dims, z.data(), dims, 1, &bound_by, &nearest,
                                 &decided);
          ASSERT_TRUE(decided && nearest == expected) << neurons << " " << dims << " " << trial;
#if defined(NICOBENCH_HAVE_V4_KERNELS)
          if (CpuHasV4()) {
            v4::NearestNeuronsMany(wt.data(), neurons, dims, z.data(), dims, 1, &bound_by,
                                   &nearest, &decided);
            ASSERT_TRUE(decided && nearest == expected) << neurons << " " << dims << " " << trial;
          }
#endif
        }
      }
    }
  }
}

TEST(EsnInputsTest, SubsamplingKeepsEveryStrideFrame) {
  EXPECT_EQ(SubsampleFrames(11, 5), (std::vector<int>{0, 5, 10}));
  EXPECT_EQ(SubsampleFrames(10, 5), (std::vector<int>{0, 5}));
  EXPECT_EQ(SubsampleFrames(306, 5).size(), 62u);
  EXPECT_TRUE(SubsampleFrames(0, 5).empty());
  EXPECT_THROW(SubsampleFrames(10, 0), InputError);
}

// 4,200 trials, 600 per action -> 3,360 / 840, exactly 80:20 within every action.
TEST(EsnInputsTest, SplitIsStratifiedSeededAndDisjoint) {
  std::vector<int> actions(4200);
  for (int i = 0; i < 4200; ++i) actions[i] = (i * 5) % 7;
  const TrialSplit split = StratifiedSplit(actions, 0.8, 42);
  EXPECT_EQ(split.train.size(), 3360u);
  EXPECT_EQ(split.test.size(), 840u);
  std::vector<int> per_action(7, 0);
  for (int t : split.test) ++per_action[actions[t]];
  for (int a = 0; a < 7; ++a) EXPECT_EQ(per_action[a], 120);
  std::set<int> all(split.train.begin(), split.train.end());
  all.insert(split.test.begin(), split.test.end());
  EXPECT_EQ(all.size(), 4200u);
  EXPECT_TRUE(std::is_sorted(split.test.begin(), split.test.end()));
  EXPECT_EQ(StratifiedSplit(actions, 0.8, 42).test, split.test);
  EXPECT_NE(StratifiedSplit(actions, 0.8, 43).test, split.test);
  EXPECT_THROW(StratifiedSplit(actions, 1.0, 1), InputError);
  actions[7] = 9;
  EXPECT_THROW(StratifiedSplit(actions, 0.8, 1), InputError);
}

TEST(EsnInputsTest, EncodedTrialAndDistanceNormaliser) {
  const testing::SyntheticProblem p = testing::MakeSyntheticProblem(14, 3);
  const std::vector<int> which = {0, 1, 2};
  const DistanceNormaliser dn = FitDistanceNormaliser(p.trials, which);
  // z-scored distances over the fitting trials have mean 0 and variance 1.
  double sum = 0, sum_sq = 0;
  int n = 0;
  for (int t : which) {
    for (float d : p.trials[t].distance) {
      sum += dn.Apply(d);
      sum_sq += dn.Apply(d) * dn.Apply(d);
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 1e-4);
  EXPECT_NEAR(sum_sq / n, 1.0, 1e-3);
  const InputEncoder enc(p.arm, p.hand, dn);
  const EncodedTrial e = EncodeTrial(enc, p.trials[5]);
  const MatrixXf u = BuildInputs(enc, e, Context::kAll);
  EXPECT_EQ(u.rows(), 4 + 3 + 9);
  EXPECT_EQ(u.cols(), p.trials[5].steps());
  EXPECT_EQ(u.col(0).head(4), p.arm.codebook.col(e.arm_bmu[0]));
  RawTrialSteps bad = p.trials[5];
  bad.arm.conservativeResize(3, Eigen::NoChange);
  EXPECT_THROW(EncodeTrial(enc, bad), InputError);
  SomCodebook broken = p.arm;
  broken.stddev[0] = 0.0f;
  EXPECT_THROW(InputEncoder(broken, p.hand, dn), InputError);
}

}  // namespace
}  // namespace nicobench::esn
