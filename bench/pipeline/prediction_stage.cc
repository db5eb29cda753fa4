#include "bench/pipeline/prediction_stage.h"

#include <algorithm>
#include <memory>
#include <optional>

#include "bench/pipeline/esn_model_header.h"
#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/distributed/byte_buffer.h"
#include "core/esn/imagination.h"
#include "core/esn/phase_evaluation.h"
#include "core/esn/state_collection.h"
#include "datasets/esn_model_file.h"

namespace nicobench::pipeline {

const EsnRunSpec& FindEsnRun(const EsnGrid& grid, const std::string& name) {
  const auto it = std::find_if(grid.runs.begin(), grid.runs.end(),
                               [&](const EsnRunSpec& spec) { return spec.name == name; });
  NB_THROW_UNLESS(it != grid.runs.end(),
                  "prediction.runs: expected a run of the ESN grid, got '" << name << "'");
  return *it;
}

TrainedPrediction TrainPrediction(const EsnRunSpec& spec, esn::Context context,
                                  const MatrixXf& w_res, const esn::InputEncoder& encoder,
                                  const EncodedTrials& encoded, const std::vector<int>& train_ids,
                                  const EsnGrid& grid, const PredictionOptions& options,
                                  const Parallelism& parallelism, const MatrixXd* phase_w_out) {
  esn::Reservoir reservoir(spec.reservoir, w_res,
                           esn::MakeInputMatrix(spec.reservoir, encoder.dims(context)));
  esn::RidgeAccumulator phase_acc(reservoir.units(), kPhaseCount, grid.readout_bias);
  esn::RidgeAccumulator acc = [&] {
    const ContextInputs u(encoded, encoder, context);
    std::vector<esn::SequenceRef> train;
    for (int i : train_ids) train.push_back(u[i]);
    esn::LockstepOptions lockstep;
    lockstep.warmup_steps = grid.warmup_steps;
    lockstep.batch_size = grid.batch_size;
    return esn::CollectPredictionStatistics(
        reservoir, train, encoder.bmu_dims(), options.horizon, grid.readout_bias, lockstep,
        parallelism, options.readout_input, phase_w_out == nullptr ? &phase_acc : nullptr);
  }();
  const double lambda = options.lambda >= 0.0 ? options.lambda : spec.lambda;
  esn::RidgeReadout phase_readout =
      phase_w_out == nullptr ? esn::SolveRidge(phase_acc, spec.lambda)
                             : esn::RidgeReadout(reservoir.units(), grid.readout_bias, *phase_w_out);
  esn::PrimitivePredictor predictor(esn::SolveRidgeExtended(acc, reservoir.units(), lambda),
                                    encoder.arm(), encoder.hand(), options.horizon);
  const std::int64_t samples = acc.samples();
  return {std::move(reservoir), std::move(phase_readout), std::move(predictor), samples};
}

PredictionStatisticsRequest StatisticsRequestOf(const PredictionOptions& options,
                                                esn::MapWidths widths) {
  return {options.runs,          options.contexts, options.horizon,
          options.readout_input, options.lambda,   widths};
}

namespace {

// Imagination from the same prefix of every test trial longer than it, averaged.
ImaginationSummary ImagineTestTrials(
    const esn::Reservoir& reservoir, const esn::PrimitivePredictor& predictor,
    const esn::MarkovChain& arm_chain, const esn::MarkovChain& hand_chain,
    const esn::NeuronPhaseTable& phases, const ContextInputs& u, const EncodedTrials& encoded,
    const esn::TrialSplit& split, const EsnGrid& grid, int prefix, const Parallelism& parallelism) {
  std::vector<esn::ImaginationTrial> trials;
  for (int i : split.test) {
    const esn::EncodedTrial& e = encoded.trials[i];
    if (e.steps() > prefix) trials.push_back({u[i], &e.arm_bmu, &e.hand_bmu, &e.phase});
  }
  const esn::TransitionSupport support{&arm_chain, &hand_chain};
  const std::vector<esn::Imagination> runs =
      esn::ImagineMany(reservoir, predictor, phases, arm_chain, hand_chain, trials, prefix,
                       grid.batch_size, parallelism, &support);
  ImaginationSummary im;
  im.trials = static_cast<int>(runs.size());
  for (const esn::Imagination& run : runs) {
    im.esn_steps_until_wrong += run.esn.steps_until_wrong;
    im.markov_steps_until_wrong += run.markov.steps_until_wrong;
    im.esn_in_order_fraction += run.esn.in_order_fraction;
    im.markov_in_order_fraction += run.markov.in_order_fraction;
    im.mean_imagined_steps += static_cast<double>(run.esn.phase.size());
    im.esn_support_steps_until_wrong += run.esn_support.steps_until_wrong;
    im.esn_support_in_order_fraction += run.esn_support.in_order_fraction;
  }
  if (im.trials > 0) {
    const double n = im.trials;
    im.esn_steps_until_wrong /= n;
    im.markov_steps_until_wrong /= n;
    im.esn_in_order_fraction /= n;
    im.markov_in_order_fraction /= n;
    im.mean_imagined_steps /= n;
    im.esn_support_steps_until_wrong /= n;
    im.esn_support_in_order_fraction /= n;
  }
  return im;
}

// The test-trial order's truth for the scoring.
std::vector<esn::PredictionTruth> TestTruth(const EncodedTrials& encoded,
                                            const esn::TrialSplit& split) {
  std::vector<esn::PredictionTruth> truth;
  for (int i : split.test) {
    const esn::EncodedTrial& e = encoded.trials[i];
    truth.push_back({&e.arm_bmu, &e.hand_bmu, &e.phase});
  }
  return truth;
}

// With `done` (the prediction readout of `trained_run`, the ESN stage's run and context),
// the ESN stage's readouts and decoded test predictions are taken as they are and only
// scored here; else both readouts are trained here (TrainPrediction, with the recognition
// readout of `trained_run` when not null) and the test pass is made here. With `baselines`
// (another run's evaluation: the same test steps), its baselines' scores are taken.
PredictionRunResult RunOne(const EsnRunSpec& spec, esn::Context context, const MatrixXf& w_res,
                           const esn::InputEncoder& encoder, const EncodedTrials& encoded,
                           const esn::TrialSplit& split, const EsnGrid& grid,
                           const PredictionOptions& options, const esn::MarkovChain& arm_chain,
                           const esn::MarkovChain& hand_chain,
                           const esn::NeuronPhaseTable& phases, esn::MapWidths widths,
                           const Parallelism& parallelism, const EsnRunResult* trained_run,
                           const EsnPredictionResult* done,
                           const esn::PredictionEvaluation* baselines) {
  const StageClock::time_point start = StageClock::now();
  PredictionRunResult r;
  r.run = spec.name;
  r.context = context;
  r.units = spec.reservoir.units;
  r.lambda = options.lambda >= 0.0 ? options.lambda : spec.lambda;
  const std::vector<esn::PredictionTruth> truth = TestTruth(encoded, split);
  StageClock::time_point t0 = StageClock::now();
  std::optional<TrainedPrediction> trained;
  std::vector<esn::DecodedPredictions> decoded;
  std::vector<esn::TrialPredictions> scored;
  if (done != nullptr) {
    NB_DEMAND(done->horizon == options.horizon && done->readout_input == options.readout_input &&
              done->lambda == r.lambda);
    trained.emplace(TrainedPrediction{
        esn::Reservoir(spec.reservoir, w_res,
                       esn::MakeInputMatrix(spec.reservoir, encoder.dims(context))),
        esn::RidgeReadout(spec.reservoir.units, grid.readout_bias, trained_run->w_out),
        esn::PrimitivePredictor(done->readout, encoder.arm(), encoder.hand(), options.horizon),
        done->train_samples});
    r.seconds_train = SecondsSince(t0);  // solved in the ESN stage
    r.from_esn_stage = true;
    scored = trained_run->test_predictions;
  } else {
    trained.emplace(TrainPrediction(spec, context, w_res, encoder, encoded, split.train, grid,
                                    options, parallelism,
                                    trained_run != nullptr ? &trained_run->w_out : nullptr));
    r.seconds_train = SecondsSince(t0);  // the shared pass and both solves
    t0 = StageClock::now();
    const ContextInputs u(encoded, encoder, context);
    std::vector<esn::SequenceRef> test;
    for (int i : split.test) test.push_back(u[i]);
    esn::LockstepOptions lockstep;
    lockstep.warmup_steps = grid.warmup_steps;
    lockstep.batch_size = grid.batch_size;
    std::vector<std::vector<int>> recognised;
    const esn::TransitionSupport support{&arm_chain, &hand_chain};
    decoded =
        esn::DecodePrimitivesLockstep(trained->reservoir, trained->predictor, test, truth, lockstep,
                                      parallelism, &trained->phase_readout, &recognised, &support);
    for (std::size_t k = 0; k < split.test.size(); ++k) {
      const esn::EncodedTrial& e = encoded.trials[split.test[k]];
      esn::TrialPredictions tp;
      tp.trial_id = e.trial_id;
      tp.predicted = std::move(recognised[k]);
      const int warm = std::min(grid.warmup_steps, e.steps());
      tp.truth.assign(e.phase.begin() + warm, e.phase.end());
      tp.frame.assign(e.frame.begin() + warm, e.frame.end());
      scored.push_back(std::move(tp));
    }
    r.seconds_test = SecondsSince(t0);
  }
  r.train_samples = trained->train_samples;
  const esn::Reservoir& reservoir = trained->reservoir;
  const esn::PrimitivePredictor& predictor = trained->predictor;
  t0 = StageClock::now();
  r.pra = esn::EvaluatePhases(scored, kPhaseCount).pra;
  // Scored in the ESN stage's test pass when it ran the readout (the same call there).
  r.evaluation = done != nullptr ? done->evaluation
                                 : esn::EvaluateDecodedPrediction(
                                       decoded, truth, predictor, arm_chain, hand_chain, phases,
                                       widths, grid.warmup_steps, parallelism, baselines);
  r.seconds_score = SecondsSince(t0) + (done != nullptr ? done->seconds_score : 0.0);
  r.reservoir = spec.reservoir;
  r.w_res = w_res;
  r.w_in = reservoir.w_in();
  r.phase_w_out = trained->phase_readout.w_out();
  r.prediction_w_out = predictor.readout().w_out();
  r.test_predictions = std::move(scored);
  r.seconds = SecondsSince(start);
  return r;
}

// The ranks that imagine the predicted runs (one process: all on rank 0): longest first
// (a step costs about N^2, the reservoir product), each to the least loaded rank, ties to
// the lower index; from the runs' sizes alone, so every rank computes the same.
std::vector<int> ImaginationRanks(const std::vector<int>& units, int ranks) {
  std::vector<int> order(units.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return units[a] > units[b]; });
  std::vector<double> load(static_cast<std::size_t>(ranks), 0.0);
  std::vector<int> rank_of(units.size(), 0);
  for (int k : order) {
    const auto least = std::min_element(load.begin(), load.end()) - load.begin();
    rank_of[k] = static_cast<int>(least);
    load[least] += static_cast<double>(units[k]) * units[k];
  }
  return rank_of;
}

// Closed-loop imagination of every predicted run (result->runs on the scoring rank, in run
// order). Under mpirun each run is imagined on one rank (ImaginationRanks): rank 0 sends
// the others their runs' W_res and prediction readouts and gathers the summaries, which
// are those of one process bit for bit (the same call on the same trials; W_in is drawn
// again, a function of the run's seed).
void ImagineRuns(const std::vector<const EsnRunSpec*>& specs,
                 const std::vector<esn::Context>& contexts, const esn::InputEncoder& encoder,
                 const EncodedTrials& encoded, const esn::TrialSplit& split, const EsnGrid& grid,
                 const PredictionOptions& options, const PredictionBaselines& baselines,
                 const Parallelism& parallelism, const Communicator* ranks,
                 PredictionStageResult* result) {
  const std::size_t n = specs.size();
  const bool distributed = ranks != nullptr && ranks->distributed();
  const bool root = !distributed || ranks->is_root();
  std::vector<int> units;
  for (const EsnRunSpec* spec : specs) units.push_back(spec->reservoir.units);
  const std::vector<int> rank_of = ImaginationRanks(units, distributed ? ranks->size() : 1);
  const int me = distributed ? ranks->rank() : 0;
  NB_DEMAND(!root || result->runs.size() == n);
  std::vector<MatrixXf> w_res(n);
  std::vector<MatrixXd> w_out(n);
  CommunicationVolume volume;
  if (distributed) {
    ByteWriter models;
    for (std::size_t k = 0; root && k < n; ++k) {
      if (rank_of[k] == 0) continue;
      PutMatrix(models, result->runs[k].w_res);
      PutMatrix(models, result->runs[k].prediction_w_out);
    }
    std::string bytes = std::move(models.data());
    const auto start = StageClock::now();
    ranks->Broadcast(&bytes);
    volume.bytes += static_cast<std::int64_t>(bytes.size()) * (root ? ranks->size() - 1 : 1);
    volume.seconds += SecondsSince(start);
    if (!root) {
      ByteReader in(bytes);
      for (std::size_t k = 0; k < n; ++k) {
        if (rank_of[k] == 0) continue;
        MatrixXf res = GetMatrix<MatrixXf>(in);
        MatrixXd out = GetMatrix<MatrixXd>(in);
        if (rank_of[k] != me) continue;
        w_res[k] = std::move(res);
        w_out[k] = std::move(out);
      }
      NB_DEMAND(in.done());
    }
  }
  ByteWriter mine;
  for (std::size_t k = 0; k < n; ++k) {
    if (rank_of[k] != me) continue;
    const EsnRunSpec& spec = *specs[k];
    const esn::Context context = contexts[k];
    const MatrixXf& res = root ? result->runs[k].w_res : w_res[k];
    const MatrixXd& out = root ? result->runs[k].prediction_w_out : w_out[k];
    const StageClock::time_point t0 = StageClock::now();
    const esn::Reservoir reservoir(spec.reservoir, res,
                                   esn::MakeInputMatrix(spec.reservoir, encoder.dims(context)));
    const int inputs =
        static_cast<int>(out.rows()) - spec.reservoir.units - (grid.readout_bias ? 1 : 0);
    const esn::PrimitivePredictor predictor(
        esn::RidgeReadout(spec.reservoir.units, inputs, grid.readout_bias, out), encoder.arm(),
        encoder.hand(), options.horizon);
    const ContextInputs u(encoded, encoder, context);
    const ImaginationSummary im = ImagineTestTrials(
        reservoir, predictor, baselines.arm_chain, baselines.hand_chain, baselines.phases, u,
        encoded, split, grid, grid.warmup_steps + options.imagine_prefix, parallelism);
    const double seconds = SecondsSince(t0);
    if (root) {
      result->runs[k].imagination = im;
      result->runs[k].seconds_imagine = seconds;
      result->runs[k].seconds += seconds;
      continue;
    }
    mine.Put(static_cast<std::uint64_t>(k));
    mine.Put(im.trials);
    for (double v : {im.esn_steps_until_wrong, im.markov_steps_until_wrong,
                     im.esn_in_order_fraction, im.markov_in_order_fraction, im.mean_imagined_steps,
                     im.esn_support_steps_until_wrong, im.esn_support_in_order_fraction, seconds}) {
      mine.Put(v);
    }
  }
  if (!distributed) return;
  const auto start = StageClock::now();
  const std::vector<std::string> parts = ranks->GatherToRoot(mine.data());
  volume.bytes += static_cast<std::int64_t>(root ? 0 : mine.data().size());
  for (const std::string& part : parts) volume.bytes += static_cast<std::int64_t>(part.size());
  volume.seconds += SecondsSince(start);
  result->imagine_communication_bytes = volume.bytes;
  result->imagine_communication_seconds = volume.seconds;
  if (!root) return;
  for (std::size_t r = 1; r < parts.size(); ++r) {
    ByteReader in(parts[r]);
    while (!in.done()) {
      const auto k = static_cast<std::size_t>(in.Get<std::uint64_t>());
      NB_DEMAND(k < n && rank_of[k] == static_cast<int>(r));
      PredictionRunResult& run = result->runs[k];
      run.imagination.trials = in.Get<int>();
      for (double* v :
           {&run.imagination.esn_steps_until_wrong, &run.imagination.markov_steps_until_wrong,
            &run.imagination.esn_in_order_fraction, &run.imagination.markov_in_order_fraction,
            &run.imagination.mean_imagined_steps, &run.imagination.esn_support_steps_until_wrong,
            &run.imagination.esn_support_in_order_fraction, &run.seconds_imagine}) {
        *v = in.Get<double>();
      }
      run.seconds += run.seconds_imagine;
    }
  }
}

nlohmann::json HorizonJson(const esn::HorizonMetrics& m) {
  return {{"h", m.horizon},
          {"samples", m.samples},
          {"arm_top1", m.arm_top1},
          {"hand_top1", m.hand_top1},
          {"both_top1", m.both_top1},
          {"arm_grid_distance", m.arm_grid_distance},
          {"hand_grid_distance", m.hand_grid_distance},
          {"rmse", m.rmse},
          {"phase_accuracy", m.phase_accuracy},
          {"arm_change_fraction", m.arm_change_fraction},
          {"hand_change_fraction", m.hand_change_fraction},
          {"arm_change_top1", m.arm_change_top1},
          {"hand_change_top1", m.hand_change_top1},
          {"arm_predicted_stay", m.arm_predicted_stay},
          {"hand_predicted_stay", m.hand_predicted_stay},
          {"snap_rmse", m.snap_rmse}};
}

nlohmann::json MethodJson(const std::vector<esn::HorizonMetrics>& per_h) {
  nlohmann::json out = nlohmann::json::array();
  for (const esn::HorizonMetrics& m : per_h) out.push_back(HorizonJson(m));
  return out;
}

// The ESN stage's encoding when it kept one (same split, hence the same normaliser and
// BMUs), else encoded here.
std::shared_ptr<const EncodedTrials> EncodingOf(const EsnInputs& inputs,
                                                const esn::InputEncoder& encoder,
                                                const EsnStageResult* recognition,
                                                const Parallelism& parallelism) {
  if (recognition != nullptr && recognition->encoded != nullptr &&
      recognition->encoded->trials.size() == inputs.trials.size()) {
    return recognition->encoded;
  }
  return std::make_shared<const EncodedTrials>(EncodeTrials(inputs.trials, encoder, parallelism));
}

// W_res as the ESN stage drew it for this run (the same matrix: one draw and one spectral
// radius per run), else drawn here.
MatrixXf ReservoirMatrixOf(const EsnRunSpec& spec, const EsnStageResult* recognition) {
  if (recognition != nullptr) {
    for (const EsnRunResult& run : recognition->runs) {
      if (run.run == spec.name && run.w_res.size() > 0) return run.w_res;
    }
  }
  return esn::MakeReservoirMatrix(spec.reservoir).cast<float>();
}

}  // namespace

PredictionStageResult RunPredictionStage(const EsnInputs& inputs, const EsnGrid& grid,
                                         const PredictionOptions& options, esn::MapWidths widths,
                                         const Parallelism& parallelism,
                                         const EsnStageResult* recognition,
                                         const Communicator* ranks) {
  const StageClock::time_point start = StageClock::now();
  NB_THROW_UNLESS(!inputs.trials.empty(), "prediction: the dataset has no trials");
  NB_THROW_UNLESS(options.horizon >= 1,
                  "prediction.horizon: expected >= 1, got " << options.horizon);
  NB_THROW_UNLESS(grid.input.IsDefault(),
                  "prediction: expected the default ESN input (both maps' BMU weight vectors)");
  NB_THROW_UNLESS(widths.arm >= 1 && widths.hand >= 1, "prediction: map widths: expected >= 1");
  std::vector<int> actions;
  for (const esn::RawTrialSteps& t : inputs.trials) actions.push_back(t.action);
  const esn::TrialSplit split = esn::StratifiedSplit(actions, grid.train_fraction, grid.seed);
  NB_THROW_UNLESS(!split.train.empty() && !split.test.empty(),
                  "prediction: the split left no training or no test trial");
  const esn::InputEncoder encoder(inputs.arm, inputs.hand,
                                  esn::FitDistanceNormaliser(inputs.trials, split.train));
  NB_DEMAND(recognition == nullptr ||
            (recognition->split.train == split.train && recognition->split.test == split.test &&
             recognition->distance.mean == encoder.distance().mean &&
             recognition->distance.stddev == encoder.distance().stddev));
  StageClock::time_point t0 = StageClock::now();
  const std::shared_ptr<const EncodedTrials> shared =
      EncodingOf(inputs, encoder, recognition, parallelism);
  const EncodedTrials& encoded = *shared;
  PredictionStageResult result;
  result.horizon = options.horizon;
  result.distance = encoder.distance();
  result.seconds_encode = SecondsSince(t0);

  // Baselines and the neurons' phases from the training trials (all steps): the ESN
  // stage's when it built them for this horizon.
  const std::shared_ptr<const PredictionBaselines> built =
      recognition != nullptr && recognition->baselines != nullptr &&
              recognition->baselines->arm_chain.max_horizon() == options.horizon
          ? recognition->baselines
          : std::make_shared<const PredictionBaselines>(
                BuildPredictionBaselines(encoded, split.train, inputs.arm.neurons(),
                                         inputs.hand.neurons(), options.horizon));
  const PredictionBaselines& baselines = *built;
  const esn::MarkovChain& arm_chain = baselines.arm_chain;
  const esn::MarkovChain& hand_chain = baselines.hand_chain;
  const esn::NeuronPhaseTable& phases = baselines.phases;
  result.markov_arm_transitions = arm_chain.transitions();
  result.markov_hand_transitions = hand_chain.transitions();

  // Under mpirun rank 0 scores every run; the imagination is divided over the ranks.
  const bool scores = ranks == nullptr || ranks->is_root();
  std::vector<const EsnRunSpec*> specs;
  std::vector<esn::Context> contexts;
  for (const std::string& name : options.runs) {
    const EsnRunSpec& spec = FindEsnRun(grid, name);
    for (esn::Context context : options.contexts) {
      specs.push_back(&spec);
      contexts.push_back(context);
    }
  }
  for (std::size_t n = 0; scores && n < options.runs.size(); ++n) {
    const std::string& name = options.runs[n];
    const EsnRunSpec& spec = FindEsnRun(grid, name);
    const MatrixXf w_res = ReservoirMatrixOf(spec, recognition);
    const double lambda = options.lambda >= 0.0 ? options.lambda : spec.lambda;
    for (esn::Context context : options.contexts) {
      const EsnRunResult* trained_run = nullptr;
      for (std::size_t k = 0; recognition != nullptr && k < recognition->runs.size(); ++k) {
        const EsnRunResult& run = recognition->runs[k];
        if (run.run == name && run.context == context) trained_run = &run;
      }
      // Its prediction readout only if trained as asked (else trained here).
      const EsnPredictionResult* p =
          trained_run != nullptr ? trained_run->prediction.get() : nullptr;
      const bool as_asked = p != nullptr && p->horizon == options.horizon &&
                            p->readout_input == options.readout_input && p->lambda == lambda;
      result.runs.push_back(RunOne(
          spec, context, w_res, encoder, encoded, split, grid, options, arm_chain, hand_chain,
          phases, widths, parallelism, trained_run, as_asked ? p : nullptr,
          result.runs.empty() ? nullptr : &result.runs.front().evaluation));
    }
  }
  if (options.imagine_prefix > 0) {
    ImagineRuns(specs, contexts, encoder, encoded, split, grid, options, baselines, parallelism,
                ranks, &result);
  }
  result.seconds_total = SecondsSince(start);
  return result;
}

nlohmann::json PredictionStageToJson(const PredictionStageResult& r,
                                     const PredictionOptions& options) {
  nlohmann::json runs = nlohmann::json::array();
  for (const PredictionRunResult& run : r.runs) {
    runs.push_back(
        {{"run", run.run},
         {"context", std::string(esn::ContextName(run.context))},
         {"N", run.units},
         {"lambda", run.lambda},
         {"train_samples", run.train_samples},
         {"pra", run.pra},
         {"from_esn_stage", run.from_esn_stage},
         {"model", MethodJson(run.evaluation.model)},
         {"persistence", MethodJson(run.evaluation.persistence)},
         {"markov", MethodJson(run.evaluation.markov)},
         {"model_support", MethodJson(run.evaluation.support)},
         {"imagination",
          {{"trials", run.imagination.trials},
           {"mean_imagined_steps", run.imagination.mean_imagined_steps},
           {"esn_steps_until_wrong", run.imagination.esn_steps_until_wrong},
           {"markov_steps_until_wrong", run.imagination.markov_steps_until_wrong},
           {"esn_in_order_fraction", run.imagination.esn_in_order_fraction},
           {"markov_in_order_fraction", run.imagination.markov_in_order_fraction},
           {"esn_support_steps_until_wrong", run.imagination.esn_support_steps_until_wrong},
           {"esn_support_in_order_fraction", run.imagination.esn_support_in_order_fraction}}},
         {"seconds_imagine", run.seconds_imagine},
         {"seconds", run.seconds},
         {"seconds_train", run.seconds_train},
         {"seconds_test", run.seconds_test},
         {"seconds_score", run.seconds_score}});
  }
  std::vector<std::string> contexts;
  for (esn::Context c : options.contexts) contexts.emplace_back(esn::ContextName(c));
  nlohmann::json out = {{"horizon", r.horizon},
                        {"runs_selected", options.runs},
                        {"contexts", contexts},
                        {"lambda", options.lambda},
                        {"readout_input", options.readout_input},
                        {"imagine_prefix", options.imagine_prefix},
                        {"targets", "A-SOM then H-SOM BMU weight vectors (z-units) at t+1..t+H"},
                        {"markov_transitions",
                         {{"arm", r.markov_arm_transitions}, {"hand", r.markov_hand_transitions}}},
                        {"seconds_encode", r.seconds_encode},
                        {"seconds_total", r.seconds_total},
                        {"runs", runs}};
  if (r.imagine_communication_bytes > 0) {
    // Under mpirun: the models sent for the imagination and the summaries gathered.
    out["mpi_imagination"] = {{"bytes", r.imagine_communication_bytes},
                              {"seconds", r.imagine_communication_seconds}};
  }
  return out;
}

std::string PredictionModelFile(const std::string& run, esn::Context context) {
  return "prediction_models/" + run + "_" + std::string(esn::ContextName(context)) + ".h5";
}

nlohmann::json PredictionArtifacts::Write(const std::filesystem::path& dir,
                                          const nlohmann::json& provenance, bool models) const {
  nlohmann::json j = PredictionStageToJson(result, options);
  for (const auto& [key, value] : provenance.items()) j[key] = value;
  for (std::size_t k = 0; models && k < result.runs.size(); ++k) {
    const PredictionRunResult& run = result.runs[k];
    datasets::EsnModel m =
        EsnModelHeader(run.run, run.context, run.reservoir, FindEsnRun(grid, run.run).lambda,
                       grid, result.distance, layout);
    m.w_res = run.w_res;
    m.w_in = run.w_in;
    m.w_out = run.phase_w_out;
    m.test = run.test_predictions;
    m.prediction = datasets::EsnPredictionReadout{options.horizon, options.readout_input,
                                                  run.lambda, run.prediction_w_out};
    const std::string file = PredictionModelFile(run.run, run.context);
    datasets::WriteEsnModel(dir / file, m);
    j["runs"][k]["model_file"] = file;
  }
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir / "prediction.json", j.dump(2) + "\n");
  return j;
}

PredictionArtifacts PredictionStage::Run(const EsnInputs& inputs, const EsnGrid& grid,
                                         const PredictionOptions& options, esn::MapWidths widths,
                                         const Parallelism& parallelism,
                                         const EsnStageResult* recognition,
                                         const Communicator* ranks) const {
  return {grid, inputs.layout, options,
          RunPredictionStage(inputs, grid, options, widths, parallelism, recognition, ranks)};
}

}  // namespace nicobench::pipeline
