// The ESN stage of the pipeline (EsnStage: EsnInputs -> EsnArtifacts): from raw per-trial feature
// columns and the two SOMs to the grid of runs x contexts, each trained on the training trials and
// scored online on the test trials, plus the single-trial analysis of one Eat test trial (paper
// Fig. 5).
//
// Order of work: split (stratified by action, Rng(seed, kDatasetSplit)); distance
// normaliser from the training trials' subsampled steps; BMUs of every step (once, shared
// by all runs); for each run, W_res drawn and scaled once and shared by its contexts
// (W_in extends with the input dimension); training pass + ridge solve; lockstep test pass.
//
// Single-trial analysis: the Eat test trial with the lowest trial index; per scored step
// the ground truth, the predictions of `single_trial_run` with ctx-no and ctx-all (when
// those contexts are in the grid), the BMUs, and the phase distribution of the active A-SOM
// and H-SOM neuron, i.e. the share of each phase among the training trials' steps that
// neuron won (computed on the ESN's subsampled training steps).
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_team_plan.h"
#include "bench/pipeline/feature_stage.h"
#include "bench/pipeline/som_stage.h"
#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/distributed/communicator.h"
#include "core/esn/esn_inputs.h"
#include "core/esn/phase_evaluation.h"
#include "core/esn/primitive_prediction.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"

namespace nicobench::pipeline {

// Where the ESN's raw values sit in a frame matrix.
struct EsnColumnLayout {
  std::vector<int> arm;   // row indices of the A-SOM features in the frame matrix
  std::vector<int> hand;  // row indices of the H-SOM features
  int distance = -1;      // palm_object_distance
  int contact = -1;       // object_contact
  std::vector<std::string> arm_names, hand_names;
};

// Per-trial raw steps from a [variables x frames] matrix (one frame per column), trial
// table (start, length, action) and per-frame phases, subsampled at `stride`.
// @throws InputError on out-of-range rows or trials outside the frame range.
std::vector<esn::RawTrialSteps> ExtractTrialSteps(ConstRef<MatrixXf> frames,
                                                  const Eigen::VectorXi& phases,
                                                  const std::vector<std::int64_t>& starts,
                                                  const std::vector<std::int64_t>& lengths,
                                                  const std::vector<int>& actions,
                                                  const EsnColumnLayout& layout, int stride);

// The layout of the selected arm and hand features (features.json), plus the dataset's
// palm_object_distance and object_contact columns.
EsnColumnLayout LayoutOfFeatureSets(const FeatureSets& sets);

// ExtractTrialSteps over every trial of `dataset`, in file order.
std::vector<esn::RawTrialSteps> ExtractDatasetTrialSteps(const Dataset& dataset,
                                                         const EsnColumnLayout& layout, int stride);

// The BMU-encoded steps of every trial. The ESN inputs u(t) are not stored: the passes
// compute them from these steps where they read them (ContextInputs).
struct EncodedTrials {
  std::vector<esn::EncodedTrial> trials;
};
// @throws InputError naming the trial's problem when a trial does not fit the encoder.
EncodedTrials EncodeTrials(const std::vector<esn::RawTrialSteps>& trials,
                           const esn::InputEncoder& encoder, const Parallelism& parallelism);

// One context's inputs of every trial, computed from the encoded steps at each read
// (esn::EncodedInputColumns). Holds references to `encoded` and `encoder`.
class ContextInputs {
 public:
  ContextInputs(const EncodedTrials& encoded, const esn::InputEncoder& encoder,
                esn::Context context);
  // The trial's sequence: its inputs, and its phases as labels.
  esn::SequenceRef operator[](int trial) const;

 private:
  const EncodedTrials* encoded_;
  std::vector<esn::EncodedInputColumns> columns_;  // [trials]
};

struct EsnRunResult {
  std::string run;
  esn::Context context = esn::Context::kNone;
  esn::ReservoirConfig reservoir;
  double lambda = 0.0;
  int dims = 0;
  std::int64_t train_steps = 0;  // post-warm-up training steps (rows of X)
  std::int64_t test_steps = 0;   // post-warm-up test steps scored
  esn::PhaseEvaluation evaluation;
  double seconds_reservoir = 0.0;  // drawing and scaling W_res (shared per run), W_in
  double seconds_train = 0.0;      // training pass (states + X^T X)
  double seconds_solve = 0.0;      // Eq. 4
  double seconds_test = 0.0;       // lockstep test pass + scoring
  double seconds = 0.0;            // total of this run and context
  // Trained model (kept for model files and the single-trial analysis).
  MatrixXf w_res, w_in;
  MatrixXd w_out;
  std::vector<esn::TrialPredictions> test_predictions;  // in test-trial order
  // When the run and context were asked for (PredictionStatisticsRequest): the prediction
  // readout solved from the same training pass and its test predictions decoded and scored
  // in the same test pass; null otherwise. A caller may release it.
  std::shared_ptr<const struct EsnPredictionResult> prediction;
};

// The next-primitive readout of a run and context trained in the ESN stage's training pass
// (its statistics beside recognition's, prediction_statistics.h) and run in its test pass
// (one more product on the states recognition scores), for the request's horizon, readout
// input and lambda. Its decoded test predictions are scored there against the baselines
// (EvaluateDecodedPrediction with PredictionBaselines) and not kept: 5 horizons x 40 B a
// test step.
struct EsnPredictionResult {
  esn::RidgeReadout readout;
  int horizon = 0;
  bool readout_input = false;
  double lambda = 0.0;
  std::int64_t train_samples = 0;  // prediction samples (steps with all H targets)
  double seconds_solve = 0.0;
  esn::PredictionEvaluation evaluation;
  double seconds_score = 0.0;
};

// The neurons' phases and the two Markov chains, from the training trials' steps.
struct PredictionBaselines {
  esn::NeuronPhaseTable phases;
  esn::MarkovChain arm_chain, hand_chain;
};
PredictionBaselines BuildPredictionBaselines(const EncodedTrials& encoded,
                                             const std::vector<int>& train, int arm_neurons,
                                             int hand_neurons, int horizon);

// Runs and contexts whose training and test passes also train, run and score the
// next-primitive readout, so that the prediction stage does not step the reservoirs over
// the training and test trials again. Only with the default ESN input (the targets are its
// BMU rows).
struct PredictionStatisticsRequest {
  std::vector<std::string> runs;
  std::vector<esn::Context> contexts;
  int horizon = 1;
  bool readout_input = true;
  double lambda = -1.0;  // of the prediction readout; < 0: the run's own
  esn::MapWidths widths;  // of the two maps, for the grid distances
  bool Wants(const std::string& run, esn::Context context) const;
};

struct SingleTrialAnalysis {
  bool present = false;
  int trial_id = -1;
  int action = -1;
  std::string run;
  std::vector<int> frame, truth, ctx_no, ctx_all;  // per scored step (ctx_* empty if absent)
  std::vector<int> arm_bmu, hand_bmu;
  MatrixXd arm_distribution, hand_distribution;  // [scored steps x 27], rows sum to 1 (or 0)
  double ctx_no_accuracy = -1.0, ctx_all_accuracy = -1.0;
  int unique_arm_neurons = 0;
  int steps = 0;  // all steps of the trial (warm-up included)
};

struct EsnStageResult {
  esn::TrialSplit split;
  esn::DistanceNormaliser distance;
  int arm_dims = 0, hand_dims = 0;
  std::vector<EsnRunResult> runs;
  SingleTrialAnalysis single_trial;
  double seconds_encode = 0.0;
  double seconds_total = 0.0;
  // Collectives of the runs split over ranks and of gathering them (zero for one process).
  std::int64_t communication_bytes = 0;
  double communication_seconds = 0.0;
  // Under mpirun: the encoded steps exchanged (each rank encodes its share of the trials).
  std::int64_t encode_communication_bytes = 0;
  double encode_communication_seconds = 0.0;
  // Under mpirun: the teams of ranks the runs were divided over (esn_team_plan.h).
  std::optional<EsnTeamPlan> plan;
  // In one process: the units run side by side, each on threads / unit_workers threads (its
  // `seconds` are then its own wall time beside the others).
  int unit_workers = 1;
  // The BMU-encoded steps, for the stages that follow on the same inputs (the prediction
  // stage); a caller may release them.
  std::shared_ptr<const EncodedTrials> encoded;
  // With a prediction request: the baselines its runs were scored with (the request's
  // horizon), for the prediction stage.
  std::shared_ptr<const PredictionBaselines> baselines;
};

// `combined` (may be null) is the combined map, needed when grid.input.maps is kCombined.
// `ranks` (may be null: this process alone): every rank of it calls with the same trials;
// the runs (each with one context) are divided over `rank_teams` teams of ranks (0: the
// plan of least predicted time, esn_team_plan.h), each run split over its team's ranks by lockstep
// groups (bench/pipeline/distributed_esn_grid.h). Rank 0 gets the result of one process; another
// rank gets its team's runs only (and no single-trial analysis).
// @throws InputError if there are no trials, dimensions disagree with the SOMs, or the
// split leaves no training or no test trial.
// `prediction` (may be null): the runs and contexts that also train and run the prediction
// readout (under mpirun by the unit's team, split like recognition's readout when the team
// has several ranks; the result is gathered with the unit's).
EsnStageResult RunEsnStage(const std::vector<esn::RawTrialSteps>& trials,
                           const esn::SomCodebook& arm, const esn::SomCodebook& hand,
                           const EsnGrid& grid, const Parallelism& parallelism,
                           bool show_progress = true, const esn::SomCodebook* combined = nullptr,
                           const Communicator* ranks = nullptr,
                           const PredictionStatisticsRequest* prediction = nullptr,
                           int rank_teams = 0);

// esn.json: grid settings, split sizes, input layout, every run (parameters, dims, steps,
// PRA, delays, confusion, timings) and the single-trial analysis.
nlohmann::json EsnStageToJson(const EsnStageResult& result, const EsnGrid& grid,
                              const EsnColumnLayout& layout, int threads);

// What the ESN stage reads: the raw per-trial steps of the selected features and the two
// maps' codebooks.
struct EsnInputs {
  EsnColumnLayout layout;
  std::vector<esn::RawTrialSteps> trials;
  esn::SomCodebook arm, hand;
  esn::SomCodebook combined;  // empty unless the SOM stage trained a combined map
};

// The steps of every trial of `dataset` at `stride`, with the layout of the feature sets and
// the SOM stage's codebooks.
EsnInputs MakeEsnInputs(const Dataset& dataset, const FeatureSets& sets, const SomArtifacts& som,
                        int stride);

// What the ESN stage hands on: every run's model and scores and the single-trial analysis.
struct EsnArtifacts {
  EsnGrid grid;
  EsnColumnLayout layout;
  EsnStageResult result;
  int threads = 1;

  // esn.json (EsnStageToJson, plus `provenance`'s keys) and, when `models`, one model file
  // per run and context, models/<run>_<context>.h5 (datasets/esn_model_file.h), under `dir`.
  // @return the esn.json document written.
  nlohmann::json Write(const std::filesystem::path& dir, const nlohmann::json& provenance,
                       bool models) const;
};

class EsnStage {
 public:
  // RunEsnStage on the inputs with `grid` (over `ranks` in `rank_teams` when not null).
  EsnArtifacts Run(const EsnInputs& inputs, const EsnGrid& grid, const Parallelism& parallelism,
                   bool show_progress = false, const Communicator* ranks = nullptr,
                   const PredictionStatisticsRequest* prediction = nullptr,
                   int rank_teams = 0) const;
};

// The rows of a run's input vector, in words (model files).
std::string InputLayoutText(const EsnColumnLayout& layout, esn::Context context);

}  // namespace nicobench::pipeline
