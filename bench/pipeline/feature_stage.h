// The feature stage of the pipeline (paper Sec. 2.2-2.3) on a loaded dataset:
//   FeatureStage      the stage object: analysis, selection and SOM inputs -> FeatureArtifacts
//   AnalyseFeatures   Stage-1 candidates -> |Pearson r| -> Ward -> cut at tau -> selection
//   WriteFeaturesJson features.json (candidates, R, Z, tau, clusters, selection, windowing)
//   ReadFeatureSets   the selected arm and hand columns back from features.json
//   PrepareSomInputs  windows W/S, action stratification, z-scores per arm / hand set
//
// features.json (format "nicobench.features", version 1), keys:
//   dataset, frames, trials, threads, git_commit, tau, seconds {correlation, linkage}
//   candidates: [{index, column, name, group, side, mean, std, constant, cluster}]  (D = 57)
//   R: D rows of D |r| values; r_signed: the same with signs (Pearson r)
//   Z: D-1 rows [a, b, height, size] (SciPy layout); leaf_order: D candidate indices
//   clusters: [{members: [candidate indices], representative: index or null}]
//   representative_rule: text; selected: {arm, hand, context: names; arm_columns,
//   hand_columns, context_columns: dataset columns}; counts: {candidates, clusters, selected,
//   arm, hand, context}
//   windowing (optional): {width, stride, seed, windows, windows_per_action,
//   stratified_per_action, stratified_windows, arm: {mean, std}, hand: {mean, std}}
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/pipeline/feature_selection_mode.h"
#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/common/sequence_share.h"
#include "core/features/correlation.h"
#include "core/features/feature_selection.h"
#include "core/features/ward_linkage.h"
#include "core/windowing/standardizer.h"
#include "core/windowing/windowing.h"
#include "datasets/dataset_io.h"

namespace nicobench::pipeline {

struct FeatureAnalysis {
  // Stage 1: the candidate dataset columns (ascending), their names and SOM sides.
  std::vector<int> candidate_columns;
  std::vector<std::string> candidate_names;
  std::vector<features::FeatureSide> candidate_sides;
  features::CorrelationResult correlation;  // over all frames
  features::Linkage linkage;                // Ward on d = 1 - |r|
  std::vector<int> leaf_order;              // dendrogram order of the candidates
  features::FeatureSelection selection;     // candidate indices
  int threads = 1;
  double correlation_seconds = 0.0;
  double linkage_seconds = 0.0;

  // Dataset columns of the selected arm / hand / context features.
  std::vector<int> ArmColumns() const;
  std::vector<int> HandColumns() const;
  std::vector<int> ContextColumns() const;
};

// Stage 1 (datasets/schema.h), correlation over all frames, Ward linkage, cut at tau.
// @param frames  [108 x frames] (Dataset::FrameColumns()).
// @throws InputError when frames does not have 108 rows or tau is invalid.
FeatureAnalysis AnalyseFeatures(ConstRef<MatrixXf> frames, double tau,
                                const Parallelism& parallelism);

// The halves of AnalyseFeatures around the correlation: the Stage-1 candidates (names,
// sides, no correlation yet); then, once `correlation` is set, linkage, leaf order and the
// selection at tau.
FeatureAnalysis FeatureCandidates(const Parallelism& parallelism);
void ClusterAndSelect(FeatureAnalysis* analysis, double tau);

// The selected feature sets, as later stages need them.
struct FeatureSets {
  double tau = 0.0;
  std::vector<int> arm_columns, hand_columns;  // dataset columns, in features.json order
  std::vector<std::string> arm_names, hand_names;
};

// The selected arm and hand sets of an analysis, in selection order.
FeatureSets FeatureSetsOf(const FeatureAnalysis& analysis);

// The windows the SOMs train on, z-scored with their own statistics per set. In one process
// all of them; under mpirun a rank may hold only its part of the stratified windows
// (`share`, bench/pipeline/distributed_som.h); the counts and statistics are always those of
// all windows.
struct SomInputs {
  windowing::Windows windows;  // stratified; rows: arm features, then hand features
  Eigen::Index windows_before_stratification = 0;
  std::vector<std::int64_t> windows_per_action;             // before stratification, index = action
  std::vector<std::int64_t> stratified_per_action;          // after, index = action
  MatrixXf arm;                                             // [arm features x windows], z-scored
  MatrixXf hand;                                            // [hand features x windows], z-scored
  std::optional<windowing::Standardizer> arm_standardizer;  // fitted on all the windows
  std::optional<windowing::Standardizer> hand_standardizer;  // (always set)
  // Null: `windows` are all of them. Otherwise they are this rank's part of the sequence.
  std::shared_ptr<const SequenceShare> share;

  Eigen::Index total_windows() const { return share ? share->total() : windows.size(); }
};

// Windows every trial of `dataset` (W, S), labels from the central frame (phase from
// /labels/phase, action and grasp from the trial table), stratifies actions with
// Rng(seed, kWindowStratification) and z-scores the arm and the hand rows separately.
// @throws InputError when a set is empty, a feature has zero variance over the windows,
//         or the dataset has no complete window.
SomInputs PrepareSomInputs(const Dataset& dataset, const FeatureSets& sets,
                           const windowing::WindowParams& params, std::uint64_t seed,
                           const Parallelism& parallelism);

// The two halves of PrepareSomInputs, for ranks that hold some of the trials' frames.
// WindowTrials windows `trials` (records of the whole file; their frames are the columns
// trial.start - first_row of `frames`, with `phases` per column) and numbers their windows'
// trial field from `first_trial` (the position of trials[0] in the trial table).
// SomInputsFromWindows stratifies and z-scores the windows of all trials, in trial order.
windowing::Windows WindowTrials(ConstRef<MatrixXf> frames, std::span<const std::int32_t> phases,
                                std::int64_t first_row, std::span<const TrialRecord> trials,
                                std::int32_t first_trial, const FeatureSets& sets,
                                const windowing::WindowParams& params,
                                const Parallelism& parallelism);
SomInputs SomInputsFromWindows(windowing::Windows all, const FeatureSets& sets,
                               const windowing::WindowParams& params, std::uint64_t seed);
// The last step of SomInputsFromWindows: the z-score statistics fitted on the stratified
// `inputs->windows` (over all parts when `inputs->share` is set), and `arm` and `hand`.
void StandardizeSomInputs(const FeatureSets& sets, SomInputs* inputs);

// The features.json document; `windowing` may be null (no "windowing" key).
nlohmann::json FeatureAnalysisToJson(const FeatureAnalysis& analysis, const std::string& dataset,
                                     const DatasetHeader& header, const SomInputs* som_inputs,
                                     const windowing::WindowParams& params, std::uint64_t seed);

// The dendrogram figure (leaves coloured by cluster, tau drawn, selected features marked)
// of a features.json document to `png_path`, atomically.
// @throws InputError naming the key of a malformed document.
void DrawFeatureDendrogram(const nlohmann::json& features_json,
                           const std::filesystem::path& png_path);

// Writes `document` to `path` atomically (temp file + rename), pretty-printed.
void WriteFeaturesJson(const nlohmann::json& document, const std::filesystem::path& path);

// Reads the selection back. Checks the format tag and version and that every selected
// name is the dataset column at the stored index.
// @throws InputError naming the file and key on a missing or malformed entry.
FeatureSets ReadFeatureSets(const std::filesystem::path& path);
FeatureSets ParseFeatureSets(const std::string& text, const std::string& source);

// The paper's feature sets (13 arm, 9 hand) as the SOM and ESN stages take them.
FeatureSets PaperFeatureSets(double tau);

// The feature stage's configuration.
struct FeatureStageConfig {
  double tau = 0.7;
  windowing::WindowParams windows;
  std::uint64_t seed = 0;  // action stratification of the windows
  FeatureSelectionMode selection = FeatureSelectionMode::kCut;
};

// What the feature stage hands to the SOM and ESN stages.
struct FeatureArtifacts {
  FeatureStageConfig config;
  FeatureAnalysis analysis;
  FeatureSets sets;
  SomInputs som_inputs;

  // `dir`/features.json (FeatureAnalysisToJson with the windowing), atomically. Its
  // "selected" object is what the SOMs use (ReadFeatureSets reads it back); with the
  // paper selection the file also holds "selection": "paper" and the cut's own choice
  // under "cut_selected" (without them, "selected" is the cut).
  void Write(const std::filesystem::path& dir, const std::string& dataset,
             const DatasetHeader& header) const;
};

class FeatureStage {
 public:
  // AnalyseFeatures over all frames, then PrepareSomInputs on the selection.
  FeatureArtifacts Run(const Dataset& dataset, const FeatureStageConfig& config,
                       const Parallelism& parallelism) const;
};

}  // namespace nicobench::pipeline
