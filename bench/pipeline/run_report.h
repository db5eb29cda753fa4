// `nicobench report RUN_DIR`: every figure and report.md of a run drawn again from the
// files the stages wrote, with no stage run again. `reproduce` draws its own figures and
// report this way, so a copied run directory redraws to the same bytes.
//
//   features/features.json  -> figures/dendrogram.png
//   som/som.h5              -> figures/a_som_phase.png, h_som_grasp.png, a_som_umatrix.png,
//                              h_som_umatrix.png, som_training.png (the maps' metrics are
//                              evaluated again on the training windows stored with them)
//   esn/esn.json            -> figures/bmu_trajectory.png, phase_timeline.png (single trial)
//   results.json            -> figures/esn_pra.png, scaling.png; report.md
// A file that is absent (a stage that did not run) leaves its figures out.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>

#include "bench/pipeline/esn_stage.h"
#include "core/common/parallelism.h"

namespace nicobench::pipeline {

// The paper's Figs. 4-5 for the single-trial analysis into `figures_dir`: bmu_trajectory.png
// on an A-SOM of `arm_rows` x `arm_cols`, and phase_timeline.png. Titles name the trial's
// action. Nothing is drawn when the analysis is absent or empty.
void DrawSingleTrialFigures(const SingleTrialAnalysis& trial, int arm_rows, int arm_cols,
                            const std::filesystem::path& figures_dir);

// The single-trial analysis as esn.json stores it (EsnStageToJson); `present` is false
// for null. @throws InputError naming the key of a malformed entry.
SingleTrialAnalysis SingleTrialFromJson(const nlohmann::json& single_trial);

// Redraws every figure of `run_dir` into run_dir/figures and writes run_dir/report.md.
// @throws InputError when run_dir has no results.json or a file is malformed.
void RedrawRun(const std::filesystem::path& run_dir, const Parallelism& parallelism);

}  // namespace nicobench::pipeline
