// The prediction stage (PredictionStage: EsnInputs -> PredictionArtifacts): next-primitive
// prediction (core/esn/primitive_prediction.h) for chosen runs of the ESN grid and contexts,
// with the grid's split, warm-up, reset rules and reservoir weights (the same W_res and
// W_in as the ESN stage's run). One lockstep pass trains both readouts (recognition, Eq. 4,
// and prediction of the BMU vectors at t+1..t+H), one test pass gives both outputs (the ESN
// stage's own passes when it was asked to, StatisticsRequestOf); the
// metrics per horizon are reported beside persistence and a first-order Markov chain per
// map counted on the training trials. Writes prediction.json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "core/common/parallelism.h"
#include "core/esn/primitive_prediction.h"

namespace nicobench::pipeline {

struct PredictionOptions {
  std::vector<std::string> runs = {"R1", "R5", "R8", "R9"};  // names in the ESN grid
  std::vector<esn::Context> contexts = {esn::Context::kNone, esn::Context::kAll};
  int horizon = esn::kDefaultHorizon;  // H, in steps of the grid's stride
  // Ridge lambda of the prediction readout; < 0: the run's own lambda.
  double lambda = -1.0;
  // The prediction readout also sees u(t) ([x(t); u(t)], ridge_readout.h), so it can at
  // least copy the current BMUs; false: x(t) only, as the recognition readout (Eq. 4).
  bool readout_input = true;
  // Closed-loop imagination of every test trial after warm-up + P observed steps (0: off).
  int imagine_prefix = 10;
};

// Means over the test trials long enough for the prefix: the ESN's closed loop decoded to
// the nearest neurons (esn_*), the same readout's loop with the support decoder
// (esn_support_*, esn::Imagination::esn_support) and the greedy Markov rollout (markov_*).
struct ImaginationSummary {
  int trials = 0;
  double esn_steps_until_wrong = 0.0, markov_steps_until_wrong = 0.0;
  double esn_in_order_fraction = 0.0, markov_in_order_fraction = 0.0;
  double mean_imagined_steps = 0.0;
  double esn_support_steps_until_wrong = 0.0, esn_support_in_order_fraction = 0.0;
};

struct PredictionRunResult {
  std::string run;
  esn::Context context = esn::Context::kNone;
  int units = 0;
  double lambda = 0.0;
  std::int64_t train_samples = 0;
  double pra = 0.0;  // recognition on the same pass (equals the ESN stage's run)
  // The readouts and the test scores came from the ESN stage's passes.
  bool from_esn_stage = false;
  esn::PredictionEvaluation evaluation;
  ImaginationSummary imagination;
  double seconds_imagine = 0.0;
  double seconds_train = 0.0;  // the shared pass and both solves
  double seconds_test = 0.0, seconds_score = 0.0;
  double seconds = 0.0;
  // The trained model, for the model files.
  esn::ReservoirConfig reservoir;
  MatrixXf w_res, w_in;
  MatrixXd phase_w_out, prediction_w_out;
  std::vector<esn::TrialPredictions> test_predictions;  // recognition, test-trial order
};

struct PredictionStageResult {
  int horizon = 0;
  esn::DistanceNormaliser distance;
  std::int64_t markov_arm_transitions = 0, markov_hand_transitions = 0;
  std::vector<PredictionRunResult> runs;
  double seconds_encode = 0.0, seconds_total = 0.0;
  // Under mpirun: the runs' models sent for the imagination and its summaries gathered.
  std::int64_t imagine_communication_bytes = 0;
  double imagine_communication_seconds = 0.0;
};

// One run and context trained as the stage trains it when the ESN stage did not (the shared
// pass, both readouts; with `phase_w_out`, the recognition readout the ESN stage solved for
// this run and context is taken as it is and the pass collects the prediction statistics
// only).
// The predictor refers to the encoder's codebooks.
struct TrainedPrediction {
  esn::Reservoir reservoir;
  esn::RidgeReadout phase_readout;
  esn::PrimitivePredictor predictor;
  std::int64_t train_samples = 0;
};
// @throws InputError for a run name not in the grid.
const EsnRunSpec& FindEsnRun(const EsnGrid& grid, const std::string& name);
TrainedPrediction TrainPrediction(const EsnRunSpec& spec, esn::Context context,
                                  const MatrixXf& w_res, const esn::InputEncoder& encoder,
                                  const EncodedTrials& encoded, const std::vector<int>& train,
                                  const EsnGrid& grid, const PredictionOptions& options,
                                  const Parallelism& parallelism,
                                  const MatrixXd* phase_w_out = nullptr);

// What the ESN stage gathers for a later prediction stage with these options and maps.
PredictionStatisticsRequest StatisticsRequestOf(const PredictionOptions& options,
                                                esn::MapWidths widths);

// With `recognition` (the ESN stage's result on the same inputs and grid), its recognition
// readouts and W_res are reused instead of made again, and where it also trained and ran
// the prediction readout (StatisticsRequestOf(options)) its readout and test scores are
// taken as they are: no reservoir pass over the training or test trials.
// With `ranks` (every rank calls, each with its own ESN stage result as `recognition`),
// rank 0 scores every run and gets the result of one process; the closed-loop imagination,
// most of the stage's time, is divided over the ranks by whole runs (the others return no
// runs).
// @throws InputError for a run name not in the grid, a context the grid lacks inputs for,
// or the ESN stage's errors.
PredictionStageResult RunPredictionStage(const EsnInputs& inputs, const EsnGrid& grid,
                                         const PredictionOptions& options, esn::MapWidths widths,
                                         const Parallelism& parallelism,
                                         const EsnStageResult* recognition = nullptr,
                                         const Communicator* ranks = nullptr);

nlohmann::json PredictionStageToJson(const PredictionStageResult& result,
                                     const PredictionOptions& options);

struct PredictionArtifacts {
  EsnGrid grid;
  EsnColumnLayout layout;
  PredictionOptions options;
  PredictionStageResult result;
  // `dir`/prediction.json (with `provenance`'s keys), atomically, and with `models` one
  // model file per run and context with both readouts, prediction_models/<run>_<context>.h5
  // (datasets/esn_model_file.h), which `nicobench imagine --esn` loads. @return the document.
  nlohmann::json Write(const std::filesystem::path& dir, const nlohmann::json& provenance,
                       bool models = true) const;
};

// The model file of one run and context, relative to the directory Write wrote into.
std::string PredictionModelFile(const std::string& run, esn::Context context);

class PredictionStage {
 public:
  PredictionArtifacts Run(const EsnInputs& inputs, const EsnGrid& grid,
                          const PredictionOptions& options, esn::MapWidths widths,
                          const Parallelism& parallelism,
                          const EsnStageResult* recognition = nullptr,
                          const Communicator* ranks = nullptr) const;
};

}  // namespace nicobench::pipeline
