// The paper's reported numbers (Gregor & Farkas, "Motion Primitive Discovery in a Humanoid
// Robot via Self-Organising Maps for Phase Recognition"), as data: Tables 1-3, the dataset
// and the single-trial analysis. Percentages are stored as fractions in [0, 1].
#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "bench/report/results_schema.h"
#include "core/esn/context.h"

namespace nicobench::report {

// The paper's input dims of the four ESN contexts (esn::kContextNames order).
inline constexpr std::array<int, 4> kContextDims = {22, 29, 30, 31};

struct PaperSomRow {  // Table 1
  const char* map;    // "arm" or "hand"
  int rows;
  int cols;
  double active;
  double phase_purity;
  double action_purity;
  double grasp_purity;
};

struct PaperEsnRun {  // Table 3 (R5 is Table 2)
  const char* run;
  int n;
  double rho;
  double alpha;
  double lambda;
  std::array<double, 4> pra;  // in esn::kContextNames order
};

struct PaperDataset {
  int trials = 4200;
  int frames = 1284794;
  int mean_frames_per_trial = 306;
  int variables = 108;
  int actions = 7;
  int phases = 27;
  int candidates = 57;
  int selected = 22;
  int arm_features = 13;
  int hand_features = 9;
  double tau = 0.7;
  int windows_per_action = 8789;
  int windows_total = 61523;
  int esn_train_steps = 190603;
  int train_trials = 3360;
  int test_trials = 840;
};

struct PaperSingleTrial {
  const char* action = "eat";
  int steps = 68;            // trajectory timesteps on the A-SOM (Fig. 4)
  int evaluated_steps = 64;  // steps scored in the timeline (Fig. 5)
  int ctx_no_correct = 63;
  int ctx_all_correct = 64;
  double ctx_no_accuracy = 0.984;
  double ctx_all_accuracy = 1.0;
  int unique_neurons = 46;
};

struct PaperValues {
  std::vector<PaperSomRow> som;
  std::vector<PaperEsnRun> esn_runs;  // R1, R5, R8, R9
  PaperDataset dataset;
  PaperSingleTrial single_trial;
};

const PaperValues& Paper();

// The paper's values laid out as a results.json (same keys, the subset the paper reports),
// so report.md can set paper and run side by side field by field.
const Results& PaperResults();
// The same as JSON, addressable with the json_path syntax.
const nlohmann::json& PaperAsResults();

}  // namespace nicobench::report
