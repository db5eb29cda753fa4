#include "bench/pipeline/som_stage.h"

#include <gtest/gtest.h>

#include "core/common/random.h"
#include "core/som/grid_search.h"

namespace nicobench::pipeline {
namespace {

// Synthetic windows: 3 arm and 2 hand rows, z-scored statistics given.
FeatureArtifacts Features() {
  FeatureArtifacts f;
  SomInputs& in = f.som_inputs;
  const int n = 300;
  Rng rng(3, 0);
  in.arm.resize(3, n);
  in.hand.resize(2, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) in.arm(k, i) = static_cast<float>(rng.Normal());
    for (int k = 0; k < 2; ++k) in.hand(k, i) = static_cast<float>(rng.Normal());
    in.windows.trial.push_back(i / 10);
    in.windows.start.push_back(0);
    in.windows.phase.push_back(i % 27);
    in.windows.action.push_back(i % 7);
    in.windows.grasp.push_back(i % 3);
  }
  in.windows.features.resize(5, n);
  in.windows.features << in.arm, in.hand;
  in.arm_standardizer.emplace(VectorXd::Constant(3, 1.0), VectorXd::Constant(3, 2.0));
  in.hand_standardizer.emplace(VectorXd::Constant(2, -1.0), VectorXd::Constant(2, 0.5));
  return f;
}

// The combined map: trained only when asked, on the arm rows then the hand rows, with the
// concatenated statistics; the two maps are the same with or without it.
TEST(SomStageTest, CombinedMapOnTheConcatenatedWindows) {
  const FeatureArtifacts f = Features();
  SomStageOptions options;
  options.arm_rows = options.arm_cols = 4;
  options.hand_rows = options.hand_cols = 3;
  options.epochs = 3;
  const SomArtifacts plain = SomStage().Run(f, options, Parallelism(1));
  EXPECT_FALSE(plain.maps.combined.has_value());
  EXPECT_EQ(plain.combined_codebook.codebook.size(), 0);
  EXPECT_FALSE(SomStageToJson(plain.maps, options).contains("combined"));

  options.combined_rows = options.combined_cols = 5;
  const SomArtifacts with = SomStage().Run(f, options, Parallelism(1));
  ASSERT_TRUE(with.maps.combined.has_value());
  EXPECT_EQ(with.combined_codebook.dims(), 5);
  EXPECT_EQ(with.combined_codebook.neurons(), 25);
  EXPECT_EQ(with.combined_codebook.mean[0], 1.0f);
  EXPECT_EQ(with.combined_codebook.mean[4], -1.0f);
  EXPECT_EQ(with.combined_codebook.stddev[3], 0.5f);
  EXPECT_EQ(with.arm_codebook.codebook, plain.arm_codebook.codebook);
  EXPECT_EQ(with.hand_codebook.codebook, plain.hand_codebook.codebook);
  EXPECT_EQ(SomStageToJson(with.maps, options)["combined"]["rows"], 5);
}

// The grid search's row at the A-SOM's size is taken from the A-SOM, not trained again: every
// row, in the configured order, equals the grid search trained from scratch, for both
// algorithms.
TEST(SomStageTest, GridSearchRowsEqualTrainingEverySizeAgain) {
  const FeatureArtifacts f = Features();
  for (const som::Algorithm algorithm : {som::Algorithm::kBatch, som::Algorithm::kOnline}) {
    SomStageOptions options;
    options.algorithm = algorithm;
    options.arm_rows = options.arm_cols = 5;
    options.hand_rows = options.hand_cols = 3;
    options.epochs = 3;
    options.arm_grid_search = {{4, 4}, {5, 5}, {3, 6}};
    const SomArtifacts stage = SomStage().Run(f, options, Parallelism(1));
    const std::vector<som::GridSearchRow> fresh =
        som::RunGridSearch(f.som_inputs.arm, WindowLabels(f.som_inputs.windows),
                           options.arm_grid_search, stage.maps.arm.config, Parallelism(1));
    ASSERT_EQ(stage.maps.grid_search.size(), fresh.size());
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      const som::GridSearchRow& a = stage.maps.grid_search[i];
      const som::GridSearchRow& b = fresh[i];
      EXPECT_EQ(a.rows, b.rows) << i;
      EXPECT_EQ(a.cols, b.cols) << i;
      EXPECT_EQ(a.active, b.active) << i;
      EXPECT_EQ(a.phase_purity, b.phase_purity) << i;
      EXPECT_EQ(a.action_purity, b.action_purity) << i;
      EXPECT_EQ(a.grasp_purity, b.grasp_purity) << i;
      EXPECT_EQ(a.quantization_error, b.quantization_error) << i;
      EXPECT_EQ(a.topographic_error, b.topographic_error) << i;
    }
  }
}

}  // namespace
}  // namespace nicobench::pipeline
