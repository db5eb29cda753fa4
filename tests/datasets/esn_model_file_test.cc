#include "datasets/esn_model_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/check.h"
#include "core/esn/state_collection.h"
#include "tests/core/esn/esn_test_data.h"
#include "tests/datasets/test_directory.h"

namespace nicobench::datasets {
namespace {

class EsnModelFileTest : public testing::TempDirTest {};

// Train a small model, save it, load it back: weights are bit-identical and the loaded
// model predicts exactly the saved test predictions.
TEST_F(EsnModelFileTest, RoundTripPredictsTheSame) {
  const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(40, 2);
  const esn::InputEncoder enc(p.arm, p.hand, {0.1f, 0.05f});
  std::vector<MatrixXf> inputs;
  std::vector<esn::EncodedTrial> encoded;
  for (const auto& t : p.trials) {
    encoded.push_back(esn::EncodeTrial(enc, t));
    inputs.push_back(esn::BuildInputs(enc, encoded.back(), esn::Context::kAll));
  }
  std::vector<esn::SequenceRef> refs;
  for (std::size_t i = 0; i < inputs.size(); ++i) refs.push_back({&inputs[i], &encoded[i].phase});
  esn::ReservoirConfig c;
  c.units = 45;
  c.seed = 8;
  c.run_index = 3;
  const esn::Reservoir r = esn::Reservoir::Create(c, enc.dims(esn::Context::kAll));
  esn::RidgeAccumulator acc =
      esn::CollectRidgeStatistics(r, refs, kPhaseCount, true, {}, Parallelism(1));
  const esn::RidgeReadout readout = esn::SolveRidge(acc, 1e-4);
  const auto predicted = esn::PredictLockstep(r, readout, refs, {}, Parallelism(1));

  EsnModel m;
  m.run = "R5";
  m.context = esn::Context::kAll;
  m.reservoir = c;
  m.lambda = 1e-4;
  m.distance = enc.distance();
  m.arm_features = {"a0", "a1", "a2", "a3"};
  m.hand_features = {"h0", "h1", "h2"};
  m.input_layout = "A-SOM BMU [0,4), H-SOM BMU [4,7), action [7,14), distance 14, contact 15";
  m.w_res = r.w_res();
  m.w_in = r.w_in();
  m.w_out = readout.w_out();
  for (std::size_t i = 0; i < refs.size(); ++i) {
    esn::TrialPredictions t;
    t.trial_id = static_cast<int>(i);
    t.predicted = predicted[i];
    t.truth.assign(encoded[i].phase.begin() + 5, encoded[i].phase.end());
    t.frame.assign(encoded[i].frame.begin() + 5, encoded[i].frame.end());
    m.test.push_back(t);
  }
  WriteEsnModel(Path("model.h5"), m);
  const EsnModel back = ReadEsnModel(Path("model.h5"));
  EXPECT_EQ(back.w_res, m.w_res);
  EXPECT_EQ(back.w_in, m.w_in);
  EXPECT_EQ(back.w_out, m.w_out);
  EXPECT_EQ(back.context, esn::Context::kAll);
  EXPECT_EQ(back.reservoir.run_index, 3u);
  EXPECT_EQ(back.hand_features, m.hand_features);
  EXPECT_EQ(back.distance.mean, m.distance.mean);
  ASSERT_EQ(back.test.size(), m.test.size());
  const esn::Reservoir r2 = back.MakeReservoir();
  const esn::RidgeReadout readout2 = back.MakeReadout();
  const auto again = esn::PredictLockstep(r2, readout2, refs, {}, Parallelism(2));
  for (std::size_t i = 0; i < refs.size(); ++i) {
    EXPECT_EQ(again[i], back.test[i].predicted) << i;
    EXPECT_EQ(back.test[i].frame, m.test[i].frame);
  }
  EXPECT_FALSE(back.prediction.has_value());

  // With a prediction readout of the extended state [x; u; 1]: kept bit for bit, and a shape
  // that does not fit the model is refused on writing.
  const int d = static_cast<int>(m.w_in.cols());
  m.prediction = EsnPredictionReadout{2, true, 1e-3, MatrixXd::Random(c.units + d + 1, 2 * 7)};
  WriteEsnModel(Path("predicting.h5"), m);
  const EsnModel p2 = ReadEsnModel(Path("predicting.h5"));
  ASSERT_TRUE(p2.prediction.has_value());
  EXPECT_EQ(p2.prediction->w_out, m.prediction->w_out);
  EXPECT_EQ(p2.prediction->horizon, 2);
  EXPECT_TRUE(p2.prediction->readout_input);
  EXPECT_EQ(p2.prediction->lambda, 1e-3);
  EXPECT_EQ(p2.MakePredictionReadout().inputs(), d);
  m.prediction->w_out = MatrixXd::Zero(c.units + 1, 14);  // misses the u rows
  EXPECT_THROW(WriteEsnModel(Path("bad.h5"), m), InputError);
}

TEST_F(EsnModelFileTest, RejectsMissingAndForeignFiles) {
  EXPECT_THROW(ReadEsnModel(Path("missing.h5")), InputError);
  std::ofstream(Path("junk.h5")) << "not hdf5";
  EXPECT_THROW(ReadEsnModel(Path("junk.h5")), InputError);
}

}  // namespace
}  // namespace nicobench::datasets
