// The ablations' ESN inputs (InputVariant, core/esn/esn_inputs.h): their documented
// dimensions and contents.
#include <gtest/gtest.h>

#include "core/common/check.h"
#include "core/esn/esn_inputs.h"

namespace nicobench::esn {
namespace {

SomCodebook Som(int d, int k, float offset, float mean = 0.0f, float stddev = 1.0f) {
  SomCodebook s;
  s.codebook.resize(d, k);
  for (int i = 0; i < s.codebook.size(); ++i) s.codebook.data()[i] = offset + 0.01f * i;
  s.mean = VectorXf::Constant(d, mean);
  s.stddev = VectorXf::Constant(d, stddev);
  return s;
}

InputEncoder PaperEncoder(MapSet maps, SomInput input) {
  return InputEncoder(Som(13, 35 * 35, 0.0f), Som(9, 18 * 18, 5.0f), {}, {maps, input},
                      Som(22, 39 * 39, 1.0f));
}

// The table in esn_inputs.h with the paper's maps; removing the SOM (raw features) keeps
// the 22 rows, one-hot BMUs give one row per neuron.
TEST(EsnInputVariantTest, DimensionsAsDocumented) {
  struct Case {
    MapSet maps;
    SomInput input;
    int dims;
  };
  const Case cases[] = {
      {MapSet::kBoth, SomInput::kBmuWeights, 22},  {MapSet::kArm, SomInput::kBmuWeights, 13},
      {MapSet::kHand, SomInput::kBmuWeights, 9},   {MapSet::kCombined, SomInput::kBmuWeights, 22},
      {MapSet::kBoth, SomInput::kRawFeatures, 22}, {MapSet::kArm, SomInput::kRawFeatures, 13},
      {MapSet::kHand, SomInput::kRawFeatures, 9},  {MapSet::kBoth, SomInput::kBmuOneHot, 1549},
      {MapSet::kArm, SomInput::kBmuOneHot, 1225},  {MapSet::kHand, SomInput::kBmuOneHot, 324},
      {MapSet::kCombined, SomInput::kBmuOneHot, 1521},
  };
  for (const Case& c : cases) {
    const InputEncoder enc = PaperEncoder(c.maps, c.input);
    EXPECT_EQ(enc.dims(Context::kNone), c.dims) << MapSetName(c.maps) << SomInputName(c.input);
    EXPECT_EQ(enc.dims(Context::kAll), c.dims + 9);
  }
}

RawTrialSteps Trial() {
  RawTrialSteps t;
  t.trial_id = 0;
  t.action = 2;
  t.frame = {0, 5};
  t.phase = {0, 1};
  t.arm.resize(2, 2);
  t.arm << 1.0f, 3.0f, 5.0f, 7.0f;
  t.hand.resize(1, 2);
  t.hand << 9.0f, 11.0f;
  t.distance = VectorXf::Constant(2, 0.5f);
  t.contact = VectorXf::Zero(2);
  return t;
}

TEST(EsnInputVariantTest, RawFeaturesAreTheZScoredStepsWithoutBmus) {
  const InputEncoder enc(Som(2, 4, 0.0f, 1.0f, 2.0f), Som(1, 3, 5.0f, 9.0f, 0.5f), {},
                         {MapSet::kBoth, SomInput::kRawFeatures});
  const EncodedTrial e = EncodeTrial(enc, Trial());
  const MatrixXf u = BuildInputs(enc, e, Context::kAction);
  ASSERT_EQ(u.rows(), 3 + 7);
  // Step 1: arm (3 - 1) / 2, (7 - 1) / 2; hand (11 - 9) / 0.5; then the action one-hot.
  EXPECT_FLOAT_EQ(u(0, 1), 1.0f);
  EXPECT_FLOAT_EQ(u(1, 1), 3.0f);
  EXPECT_FLOAT_EQ(u(2, 1), 4.0f);
  EXPECT_FLOAT_EQ(u(3 + 2, 1), 1.0f);
  EXPECT_FLOAT_EQ(u.col(1).tail(7).sum(), 1.0f);
}

TEST(EsnInputVariantTest, OneHotMarksEachMapsBmu) {
  const InputEncoder enc(Som(2, 4, 0.0f), Som(1, 3, 5.0f), {},
                         {MapSet::kBoth, SomInput::kBmuOneHot});
  const EncodedTrial e = EncodeTrial(enc, Trial());
  const MatrixXf u = BuildInputs(enc, e, Context::kNone);
  ASSERT_EQ(u.rows(), 7);
  for (int t = 0; t < 2; ++t) {
    EXPECT_FLOAT_EQ(u.col(t).head(4).sum(), 1.0f);
    EXPECT_FLOAT_EQ(u(e.arm_bmu[t], t), 1.0f);
    EXPECT_FLOAT_EQ(u.col(t).tail(3).sum(), 1.0f);
    EXPECT_FLOAT_EQ(u(4 + e.hand_bmu[t], t), 1.0f);
  }
}

TEST(EsnInputVariantTest, SingleMapsAndTheDefaultAgreeWithTheirParts) {
  const SomCodebook arm = Som(2, 4, 0.0f), hand = Som(1, 3, 5.0f);
  const RawTrialSteps raw = Trial();
  const InputEncoder both(arm, hand, {});
  const InputEncoder arm_only(arm, hand, {}, {MapSet::kArm, SomInput::kBmuWeights});
  const InputEncoder hand_only(arm, hand, {}, {MapSet::kHand, SomInput::kBmuWeights});
  const MatrixXf u = BuildInputs(both, EncodeTrial(both, raw), Context::kAll);
  const MatrixXf ua = BuildInputs(arm_only, EncodeTrial(arm_only, raw), Context::kAll);
  const MatrixXf uh = BuildInputs(hand_only, EncodeTrial(hand_only, raw), Context::kAll);
  EXPECT_EQ(ua.topRows(2), u.topRows(2));
  EXPECT_EQ(uh.topRows(1), u.middleRows(2, 1));
  EXPECT_EQ(ua.bottomRows(9), u.bottomRows(9));
  EXPECT_EQ(uh.bottomRows(9), u.bottomRows(9));
  // The default variant's batch inputs equal the streaming WriteInput.
  const EncodedTrial e = EncodeTrial(both, raw);
  VectorXf step(both.dims(Context::kAll));
  both.WriteInput(Context::kAll, e.arm_bmu[1], e.hand_bmu[1], raw.action, raw.distance[1],
                  raw.contact[1], step.data());
  EXPECT_EQ(step, u.col(1));
}

TEST(EsnInputVariantTest, CombinedMapUsesItsOwnBmuAndNeedsTheRightSize) {
  SomCodebook combined = Som(3, 5, 0.0f);
  const InputEncoder enc(Som(2, 4, 0.0f), Som(1, 3, 5.0f), {},
                         {MapSet::kCombined, SomInput::kBmuWeights}, combined);
  const EncodedTrial e = EncodeTrial(enc, Trial());
  ASSERT_EQ(e.combined_bmu.size(), 2u);
  const MatrixXf u = BuildInputs(enc, e, Context::kNone);
  for (int t = 0; t < 2; ++t) EXPECT_EQ(u.col(t), combined.codebook.col(e.combined_bmu[t]));
  EXPECT_THROW(InputEncoder(Som(2, 4, 0.0f), Som(1, 3, 5.0f), {},
                            {MapSet::kCombined, SomInput::kBmuWeights}, Som(2, 5, 0.0f)),
               InputError);
  EXPECT_THROW(InputEncoder(Som(2, 4, 0.0f), Som(1, 3, 5.0f), {},
                            {MapSet::kCombined, SomInput::kBmuWeights}),
               InputError);
}

TEST(EsnInputVariantTest, NamesRoundTrip) {
  for (MapSet m : {MapSet::kBoth, MapSet::kArm, MapSet::kHand, MapSet::kCombined}) {
    EXPECT_EQ(ParseMapSet(MapSetName(m), "x"), m);
  }
  for (SomInput i : {SomInput::kBmuWeights, SomInput::kRawFeatures, SomInput::kBmuOneHot}) {
    EXPECT_EQ(ParseSomInput(SomInputName(i), "x"), i);
  }
  EXPECT_THROW(ParseMapSet("three", "grid.json: maps"), InputError);
  EXPECT_THROW(ParseSomInput("pca", "grid.json: som_input"), InputError);
}

}  // namespace
}  // namespace nicobench::esn
