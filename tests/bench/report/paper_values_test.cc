#include "bench/report/paper_values.h"

#include <gtest/gtest.h>

#include "bench/report/json_path.h"
#include "bench/report/results_document.h"

namespace nicobench::report {
namespace {

TEST(PaperValuesTest, TablesAsPublished) {
  const PaperValues& p = Paper();
  ASSERT_EQ(p.som.size(), 2u);
  EXPECT_EQ(p.som[0].rows, 35);
  EXPECT_DOUBLE_EQ(p.som[0].phase_purity, 0.739);
  EXPECT_DOUBLE_EQ(p.som[1].grasp_purity, 0.972);
  ASSERT_EQ(p.esn_runs.size(), 4u);
  EXPECT_STREQ(p.esn_runs[1].run, "R5");
  EXPECT_DOUBLE_EQ(p.esn_runs[1].pra[3], 0.949);
  EXPECT_DOUBLE_EQ(p.esn_runs[3].pra[3], 0.973);
  EXPECT_EQ(p.dataset.frames, 1284794);
  EXPECT_EQ(p.dataset.windows_per_action * 7, p.dataset.windows_total);
  EXPECT_EQ(p.dataset.arm_features + p.dataset.hand_features, p.dataset.selected);
  EXPECT_EQ(p.dataset.train_trials + p.dataset.test_trials, p.dataset.trials);
  EXPECT_NEAR(static_cast<double>(p.single_trial.ctx_no_correct) / p.single_trial.evaluated_steps,
              p.single_trial.ctx_no_accuracy, 5e-4);
}

TEST(PaperValuesTest, AsResultsUsesTheResultsKeysAndIsValid) {
  const nlohmann::json& r = PaperAsResults();
  EXPECT_EQ(*FindJsonPath(r, "esn.runs[run=R1,context=ctx-act].pra"), 0.790);
  EXPECT_EQ(*FindJsonPath(r, "esn.runs[run=R5,context=ctx-all].dims"), 31);
  EXPECT_EQ(*FindJsonPath(r, "som.hand.active"), 0.515);
  EXPECT_EQ(*FindJsonPath(r, "windows.total"), 61523);
  EXPECT_TRUE(ValidateResults(r).empty());
}

}  // namespace
}  // namespace nicobench::report
