#include "bench/pipeline/esn_stage.h"

#include <algorithm>
#include <exception>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>

#include "bench/pipeline/distributed_esn.h"
#include "bench/pipeline/distributed_esn_grid.h"
#include "bench/pipeline/esn_model_header.h"
#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/progress.h"
#include "core/esn/prediction_statistics.h"
#include "core/esn/state_collection.h"
#include "datasets/esn_model_file.h"
#include "datasets/schema.h"

namespace nicobench::pipeline {
namespace {

constexpr int kEatAction = 1;

}  // namespace

std::vector<esn::RawTrialSteps> ExtractTrialSteps(ConstRef<MatrixXf> frames,
                                                  const Eigen::VectorXi& phases,
                                                  const std::vector<std::int64_t>& starts,
                                                  const std::vector<std::int64_t>& lengths,
                                                  const std::vector<int>& actions,
                                                  const EsnColumnLayout& layout, int stride) {
  NB_THROW_UNLESS(starts.size() == lengths.size() && starts.size() == actions.size(),
                  "esn: trial table: expected equal numbers of starts, lengths and actions");
  NB_THROW_UNLESS(phases.size() == frames.cols(), "esn: expected one phase per frame, got "
                                                      << phases.size() << " for " << frames.cols()
                                                      << " frames");
  auto check_row = [&](int row, const char* what) {
    NB_THROW_UNLESS(row >= 0 && row < frames.rows(), "esn: " << what << " column " << row
                                                             << " is outside the frame's "
                                                             << frames.rows() << " variables");
  };
  for (int r : layout.arm) check_row(r, "arm feature");
  for (int r : layout.hand) check_row(r, "hand feature");
  check_row(layout.distance, "palm_object_distance");
  check_row(layout.contact, "object_contact");
  std::vector<esn::RawTrialSteps> out(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    NB_THROW_UNLESS(starts[i] >= 0 && lengths[i] >= 0 && starts[i] + lengths[i] <= frames.cols(),
                    "esn: trial " << i << ": frames [" << starts[i] << ", "
                                  << starts[i] + lengths[i] << ") outside the " << frames.cols()
                                  << " frames");
    esn::RawTrialSteps& t = out[i];
    t.trial_id = static_cast<int>(i);
    t.action = actions[i];
    t.frame = esn::SubsampleFrames(static_cast<int>(lengths[i]), stride);
    const int steps = t.steps();
    t.phase.resize(steps);
    t.arm.resize(layout.arm.size(), steps);
    t.hand.resize(layout.hand.size(), steps);
    t.distance.resize(steps);
    t.contact.resize(steps);
    for (int s = 0; s < steps; ++s) {
      const Eigen::Index f = starts[i] + t.frame[s];
      t.phase[s] = phases[f];
      for (std::size_t k = 0; k < layout.arm.size(); ++k) t.arm(k, s) = frames(layout.arm[k], f);
      for (std::size_t k = 0; k < layout.hand.size(); ++k) {
        t.hand(k, s) = frames(layout.hand[k], f);
      }
      t.distance[s] = frames(layout.distance, f);
      t.contact[s] = frames(layout.contact, f);
    }
  }
  return out;
}

EncodedTrials EncodeTrials(const std::vector<esn::RawTrialSteps>& trials,
                           const esn::InputEncoder& encoder, const Parallelism& parallelism) {
  EncodedTrials out;
  out.trials.resize(trials.size());
  std::vector<std::string> errors(trials.size());
#pragma omp parallel for schedule(dynamic, 16) num_threads(parallelism.num_threads())
  for (std::size_t i = 0; i < trials.size(); ++i) {
    try {
      out.trials[i] = esn::EncodeTrial(encoder, trials[i]);
    } catch (const InputError& e) {
      errors[i] = e.what();
    }
  }
  for (const std::string& e : errors) NB_THROW_UNLESS(e.empty(), "esn: " << e);
  return out;
}

ContextInputs::ContextInputs(const EncodedTrials& encoded, const esn::InputEncoder& encoder,
                             esn::Context context)
    : encoded_(&encoded) {
  columns_.reserve(encoded.trials.size());
  for (const esn::EncodedTrial& e : encoded.trials) columns_.emplace_back(encoder, e, context);
}

esn::SequenceRef ContextInputs::operator[](int trial) const {
  return {nullptr, &encoded_->trials[static_cast<std::size_t>(trial)].phase,
          &columns_[static_cast<std::size_t>(trial)]};
}

PredictionBaselines BuildPredictionBaselines(const EncodedTrials& encoded,
                                             const std::vector<int>& train, int arm_neurons,
                                             int hand_neurons, int horizon) {
  std::vector<const std::vector<int>*> arm_seqs, hand_seqs;
  esn::NeuronPhaseTable phases(arm_neurons, hand_neurons);
  for (int i : train) {
    const esn::EncodedTrial& e = encoded.trials[i];
    arm_seqs.push_back(&e.arm_bmu);
    hand_seqs.push_back(&e.hand_bmu);
    for (int t = 0; t < e.steps(); ++t) phases.Add(e.arm_bmu[t], e.hand_bmu[t], e.phase[t]);
  }
  return {std::move(phases), esn::MarkovChain(arm_seqs, arm_neurons, horizon),
          esn::MarkovChain(hand_seqs, hand_neurons, horizon)};
}

namespace {

// The test trials' predictions after the warm-up, with their ground truth and frames.
std::vector<esn::TrialPredictions> TestPredictions(const std::vector<std::vector<int>>& predicted,
                                                   const EncodedTrials& encoded,
                                                   const esn::TrialSplit& split, int warmup) {
  std::vector<esn::TrialPredictions> out;
  for (std::size_t k = 0; k < split.test.size(); ++k) {
    const esn::EncodedTrial& e = encoded.trials[split.test[k]];
    esn::TrialPredictions tp;
    tp.trial_id = e.trial_id;
    tp.predicted = predicted[k];
    const int warm = std::min(warmup, e.steps());
    tp.truth.assign(e.phase.begin() + warm, e.phase.end());
    tp.frame.assign(e.frame.begin() + warm, e.frame.end());
    out.push_back(std::move(tp));
  }
  return out;
}

// One run and context: reservoir (W_res shared by the run's contexts), training pass,
// ridge solve, lockstep test pass and scoring.
EsnRunResult RunOne(const EsnRunSpec& spec, esn::Context context, const MatrixXf& w_res,
                    double w_res_seconds, const esn::InputEncoder& encoder,
                    const EncodedTrials& encoded, const esn::TrialSplit& split, const EsnGrid& grid,
                    const Parallelism& parallelism, const Communicator* ranks,
                    CommunicationVolume* volume, const PredictionStatisticsRequest* prediction,
                    const PredictionBaselines* baselines) {
  const StageClock::time_point run_start = StageClock::now();
  EsnRunResult run;
  run.run = spec.name;
  run.context = context;
  run.reservoir = spec.reservoir;
  run.lambda = spec.lambda;
  run.dims = encoder.dims(context);
  StageClock::time_point t0 = StageClock::now();
  const esn::Reservoir reservoir(spec.reservoir, w_res,
                                 esn::MakeInputMatrix(spec.reservoir, run.dims));
  const double w_res_share = w_res_seconds / grid.contexts.size();
  run.seconds_reservoir = w_res_share + SecondsSince(t0);
  const ContextInputs u(encoded, encoder, context);
  std::vector<esn::SequenceRef> train, test;
  for (int i : split.train) train.push_back(u[i]);
  for (int i : split.test) test.push_back(u[i]);
  esn::LockstepOptions options;
  options.warmup_steps = grid.warmup_steps;
  options.batch_size = grid.batch_size;
  const bool distributed = ranks != nullptr && ranks->distributed();
  t0 = StageClock::now();
  std::optional<esn::RidgeReadout> readout;
  const bool with_prediction =
      prediction != nullptr && grid.input.IsDefault() && prediction->Wants(spec.name, context);
  const double prediction_lambda =
      prediction != nullptr && prediction->lambda >= 0.0 ? prediction->lambda : spec.lambda;
  const esn::PredictionTargets targets{encoder.bmu_dims(),
                                       prediction != nullptr ? prediction->horizon : 1,
                                       prediction != nullptr && prediction->readout_input};
  std::optional<esn::RidgeAccumulator> prediction_equations;
  std::shared_ptr<EsnPredictionResult> predicted;
  if (distributed && with_prediction) {
    // Both readouts' training pass and solves over the team's ranks.
    ReadoutsOverRanks both =
        TrainReadoutsOverRanks(reservoir, train, kPhaseCount, grid.readout_bias, targets, options,
                               spec.lambda, prediction_lambda, parallelism, *ranks, volume);
    run.train_steps = both.samples;
    run.seconds_solve = both.solve_seconds;
    run.seconds_train = SecondsSince(t0) - both.solve_seconds - both.prediction_solve_seconds;
    readout.emplace(std::move(both.phase));
    predicted =
        std::make_shared<EsnPredictionResult>(EsnPredictionResult{std::move(both.prediction),
                                                                  prediction->horizon,
                                                                  prediction->readout_input,
                                                                  prediction_lambda,
                                                                  both.prediction_samples,
                                                                  both.prediction_solve_seconds,
                                                                  {}});
  } else if (distributed) {
    // The training pass and Eq. 4 over the team's ranks; seconds_train holds both there.
    readout.emplace(TrainReadoutOverRanks(reservoir, train, kPhaseCount, grid.readout_bias, options,
                                          spec.lambda, parallelism, *ranks, volume,
                                          &run.train_steps, &run.seconds_solve));
    run.seconds_train = SecondsSince(t0) - run.seconds_solve;
  } else {
    esn::RidgeAccumulator acc = [&] {
      if (!with_prediction) {
        return esn::CollectRidgeStatistics(reservoir, train, kPhaseCount, grid.readout_bias,
                                           options, parallelism);
      }
      // The same recognition sums, bit for bit, and the prediction readout's beside them.
      esn::TrainingStatistics stats = esn::CollectTrainingStatistics(
          reservoir, train, kPhaseCount, grid.readout_bias, targets, options, parallelism);
      prediction_equations.emplace(stats.PredictionEquations());
      return std::move(stats.phase);
    }();
    run.seconds_train = SecondsSince(t0);
    run.train_steps = acc.samples();
    t0 = StageClock::now();
    readout.emplace(esn::SolveRidge(acc, spec.lambda));
    run.seconds_solve = SecondsSince(t0);
  }
  std::optional<esn::PrimitivePredictor> predictor;
  if (prediction_equations.has_value()) {
    t0 = StageClock::now();
    predicted = std::make_shared<EsnPredictionResult>(EsnPredictionResult{
        esn::SolveRidgeExtended(*prediction_equations, reservoir.units(), prediction_lambda),
        prediction->horizon,
        prediction->readout_input,
        prediction_lambda,
        prediction_equations->samples(),
        0.0,
        {}});
    prediction_equations.reset();
    predicted->seconds_solve = SecondsSince(t0);
  }
  if (predicted != nullptr) {
    predictor.emplace(predicted->readout, encoder.arm(), encoder.hand(), prediction->horizon);
  }
  t0 = StageClock::now();
  std::vector<std::vector<int>> phases;
  std::vector<esn::PredictionTruth> truth;
  std::vector<esn::DecodedPredictions> decoded;
  esn::TransitionSupport support;
  if (predicted != nullptr) {
    NB_DEMAND(baselines != nullptr);
    support = {&baselines->arm_chain, &baselines->hand_chain};
    for (int i : split.test) {
      const esn::EncodedTrial& e = encoded.trials[i];
      truth.push_back({&e.arm_bmu, &e.hand_bmu, &e.phase});
    }
  }
  if (distributed && predicted != nullptr) {
    decoded = DecodeLockstepOverRanks(reservoir, *predictor, test, truth, options, parallelism,
                                      *readout, &phases, &support, *ranks, volume);
  } else if (distributed) {
    phases =
        PredictLockstepOverRanks(reservoir, *readout, test, options, parallelism, *ranks, volume);
  } else if (predicted != nullptr) {
    // The prediction readout on the same states: one more product per step.
    decoded = esn::DecodePrimitivesLockstep(reservoir, *predictor, test, truth, options,
                                            parallelism, &*readout, &phases, &support);
  } else {
    phases = esn::PredictLockstep(reservoir, *readout, test, options, parallelism);
  }
  // A split unit's other members hold their own groups' predictions only: the team's first
  // rank, which has them all, scores the unit and sends its result.
  const bool scores = !distributed || predicted == nullptr || ranks->is_root();
  if (scores) {
    run.test_predictions = TestPredictions(phases, encoded, split, grid.warmup_steps);
    run.evaluation = esn::EvaluatePhases(run.test_predictions, kPhaseCount);
    run.test_steps = run.evaluation.scored_steps;
  }
  run.seconds_test = SecondsSince(t0);
  if (predicted != nullptr && scores) {
    // Scored here, so the decoded steps are not kept.
    t0 = StageClock::now();
    predicted->evaluation = esn::EvaluateDecodedPrediction(
        decoded, truth, *predictor, baselines->arm_chain, baselines->hand_chain, baselines->phases,
        prediction->widths, grid.warmup_steps, parallelism);
    predicted->seconds_score = SecondsSince(t0);
  }
  run.prediction = std::move(predicted);
  run.w_res = w_res;
  run.w_in = reservoir.w_in();
  run.w_out = readout->w_out();
  run.seconds = SecondsSince(run_start) + w_res_share;
  return run;
}

// Per neuron, the share of each phase among the training trials' steps it won, for the
// neurons of `bmus` in order; rows of neurons that won nothing are 0.
MatrixXd PhaseDistributions(const EncodedTrials& encoded, const std::vector<int>& train, bool arm,
                            int neurons, const std::vector<int>& bmus) {
  MatrixXd histogram = MatrixXd::Zero(neurons, kPhaseCount);
  for (int i : train) {
    const esn::EncodedTrial& e = encoded.trials[i];
    const std::vector<int>& won = arm ? e.arm_bmu : e.hand_bmu;
    for (int s = 0; s < e.steps(); ++s) histogram(won[s], e.phase[s]) += 1.0;
  }
  MatrixXd out = MatrixXd::Zero(static_cast<Eigen::Index>(bmus.size()), kPhaseCount);
  for (std::size_t s = 0; s < bmus.size(); ++s) {
    const double total = histogram.row(bmus[s]).sum();
    if (total > 0) out.row(static_cast<Eigen::Index>(s)) = histogram.row(bmus[s]) / total;
  }
  return out;
}

// The Eat test trial with the lowest trial index that outlasts the warm-up (paper Fig. 5).
SingleTrialAnalysis AnalyseSingleTrial(const EsnStageResult& result, const EncodedTrials& encoded,
                                       const EsnGrid& grid, int arm_neurons, int hand_neurons) {
  SingleTrialAnalysis st;
  for (std::size_t k = 0; k < result.split.test.size(); ++k) {
    const esn::EncodedTrial& e = encoded.trials[result.split.test[k]];
    if (e.action != kEatAction || e.steps() <= grid.warmup_steps) continue;
    st.present = true;
    st.trial_id = e.trial_id;
    st.action = e.action;
    st.run = grid.single_trial_run;
    st.steps = e.steps();
    const int warm = grid.warmup_steps;
    st.frame.assign(e.frame.begin() + warm, e.frame.end());
    st.truth.assign(e.phase.begin() + warm, e.phase.end());
    st.arm_bmu.assign(e.arm_bmu.begin() + warm, e.arm_bmu.end());
    st.hand_bmu.assign(e.hand_bmu.begin() + warm, e.hand_bmu.end());
    for (const EsnRunResult& run : result.runs) {
      if (run.run != st.run) continue;
      const esn::TrialPredictions& tp = run.test_predictions[k];
      if (run.context == esn::Context::kNone) {
        st.ctx_no = tp.predicted;
        st.ctx_no_accuracy = esn::TrialAccuracy(tp);
      } else if (run.context == esn::Context::kAll) {
        st.ctx_all = tp.predicted;
        st.ctx_all_accuracy = esn::TrialAccuracy(tp);
      }
    }
    st.arm_distribution =
        PhaseDistributions(encoded, result.split.train, true, arm_neurons, st.arm_bmu);
    st.hand_distribution =
        PhaseDistributions(encoded, result.split.train, false, hand_neurons, st.hand_bmu);
    st.unique_arm_neurons =
        static_cast<int>(std::set<int>(e.arm_bmu.begin(), e.arm_bmu.end()).size());
    break;
  }
  return st;
}

// The units (a run with one context) this process runs: all of them in one process; under
// mpirun those of its team of ranks (distributed_esn_grid.h).
struct UnitAssignment {
  EsnTeamPlan plan;
  std::optional<Communicator> team;  // under mpirun
  int my_team = 0;
};

// The time model's cost of every unit, in grid order (esn_team_plan.h).
std::vector<EsnUnitCost> UnitCosts(const EsnGrid& grid, const esn::InputEncoder& encoder,
                                   const EncodedTrials& encoded, const esn::TrialSplit& split,
                                   const EsnPlanMachine& machine) {
  // The steps each pass collects (after the warm-up), the same for every unit.
  const auto scored = [&](const std::vector<int>& trials) {
    std::int64_t steps = 0;
    for (int i : trials) steps += std::max(0, encoded.trials[i].steps() - grid.warmup_steps);
    return steps;
  };
  std::vector<EsnUnitCost> costs;
  for (const EsnRunSpec& spec : grid.runs) {
    for (esn::Context context : grid.contexts) {
      EsnUnitShape shape;
      shape.units = spec.reservoir.units;
      shape.dims = encoder.dims(context);
      shape.connectivity = spec.reservoir.connectivity;
      shape.train_steps = scored(split.train);
      shape.test_steps = scored(split.test);
      shape.classes = kPhaseCount;
      shape.bias = grid.readout_bias;
      costs.push_back(EstimateEsnUnitCost(shape, machine));
    }
  }
  return costs;
}

UnitAssignment AssignUnits(const EsnGrid& grid, const esn::InputEncoder& encoder,
                           const EncodedTrials& encoded, const esn::TrialSplit& split,
                           const Parallelism& parallelism, const Communicator* ranks,
                           int rank_teams) {
  UnitAssignment a;
  const std::size_t units = grid.runs.size() * grid.contexts.size();
  if (ranks == nullptr || !ranks->distributed()) {
    a.plan.team_of_unit.assign(units, 0);
    return a;
  }
  const EsnPlanMachine machine = EsnPlanMachine::Measured(parallelism.num_threads());
  a.plan = PlanEsnTeams(UnitCosts(grid, encoder, encoded, split, machine), ranks->size(),
                        rank_teams, machine);
  a.my_team = a.plan.team_of_rank[static_cast<std::size_t>(ranks->rank())];
  a.team.emplace(ranks->Split(a.my_team));
  return a;
}

// One process with T threads runs min(T, units) units side by side, each on T / workers
// threads: a unit's groups leave threads idle at its end and its serial parts (W_res, the
// solve, scoring) run alone, which whole units beside each other fill. A unit's results do
// not depend on its thread count, so the runs are the same bits either way.
int UnitWorkers(const Parallelism& parallelism, std::int64_t units) {
  return static_cast<int>(
      std::max<std::int64_t>(1, std::min<std::int64_t>(parallelism.num_threads(), units)));
}

// Every unit of the grid on `workers` threads, the longest first by the time model
// (esn_team_plan.h), so the last units to start are the short ones; the runs in grid order.
// @throws InputError as MakeReservoirMatrix and RunOne: the first error in grid order.
std::vector<EsnRunResult> RunUnitsSideBySide(const EsnGrid& grid, const esn::InputEncoder& encoder,
                                             const EncodedTrials& encoded,
                                             const esn::TrialSplit& split,
                                             const Parallelism& parallelism, int workers,
                                             const PredictionStatisticsRequest* prediction,
                                             const PredictionBaselines* baselines,
                                             Progress* progress) {
  const Parallelism per_unit(std::max(1, parallelism.num_threads() / workers));
  const std::size_t contexts = grid.contexts.size();
  const std::size_t units = grid.runs.size() * contexts;
  // W_res of every run (one draw and one spectral radius per run, shared by its contexts).
  std::vector<MatrixXf> w_res(grid.runs.size());
  std::vector<double> w_res_seconds(grid.runs.size());
  std::vector<std::exception_ptr> errors(std::max(grid.runs.size(), units));
  const auto rethrow_first = [&errors] {
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  };
#pragma omp parallel for schedule(dynamic, 1) num_threads(workers)
  for (std::size_t r = 0; r < grid.runs.size(); ++r) {
    try {
      const StageClock::time_point t0 = StageClock::now();
      w_res[r] = esn::MakeReservoirMatrix(grid.runs[r].reservoir).cast<float>();
      w_res_seconds[r] = SecondsSince(t0);
    } catch (...) {
      errors[r] = std::current_exception();
    }
  }
  rethrow_first();
  const std::vector<EsnUnitCost> costs =
      UnitCosts(grid, encoder, encoded, split, EsnPlanMachine::Measured(per_unit.num_threads()));
  std::vector<std::size_t> order(units);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return costs[a].seconds > costs[b].seconds;
  });
  std::vector<EsnRunResult> runs(units);
#pragma omp parallel for schedule(dynamic, 1) num_threads(workers)
  for (std::size_t k = 0; k < units; ++k) {
    const std::size_t u = order[k];
    const std::size_t r = u / contexts;
    try {
      CommunicationVolume none;
      runs[u] =
          RunOne(grid.runs[r], grid.contexts[u % contexts], w_res[r], w_res_seconds[r], encoder,
                 encoded, split, grid, per_unit, nullptr, &none, prediction, baselines);
    } catch (...) {
      errors[u] = std::current_exception();
    }
#pragma omp critical(esn_progress)
    progress->Advance();
  }
  rethrow_first();
  return runs;
}

}  // namespace

bool PredictionStatisticsRequest::Wants(const std::string& run, esn::Context context) const {
  return std::find(runs.begin(), runs.end(), run) != runs.end() &&
         std::find(contexts.begin(), contexts.end(), context) != contexts.end();
}

EsnStageResult RunEsnStage(const std::vector<esn::RawTrialSteps>& trials,
                           const esn::SomCodebook& arm, const esn::SomCodebook& hand,
                           const EsnGrid& grid, const Parallelism& parallelism, bool show_progress,
                           const esn::SomCodebook* combined, const Communicator* ranks,
                           const PredictionStatisticsRequest* prediction, int rank_teams) {
  const StageClock::time_point start = StageClock::now();
  NB_THROW_UNLESS(!trials.empty(), "esn: the dataset has no trials");
  EsnStageResult result;
  std::vector<int> actions;
  for (const esn::RawTrialSteps& t : trials) actions.push_back(t.action);
  result.split = esn::StratifiedSplit(actions, grid.train_fraction, grid.seed);
  NB_THROW_UNLESS(!result.split.train.empty() && !result.split.test.empty(),
                  "esn: the split of " << trials.size() << " trials left "
                                       << result.split.train.size() << " training and "
                                       << result.split.test.size() << " test trials");
  result.distance = esn::FitDistanceNormaliser(trials, result.split.train);
  NB_THROW_UNLESS(grid.input.maps != esn::MapSet::kCombined || combined != nullptr,
                  "esn: maps 'combined': expected a combined SOM (som.combined), got none");
  const esn::InputEncoder encoder(arm, hand, result.distance, grid.input,
                                  combined != nullptr ? *combined : esn::SomCodebook{});
  result.arm_dims = arm.dims();
  result.hand_dims = hand.dims();

  // BMUs of every step, once (they do not depend on the context or the reservoir).
  StageClock::time_point t0 = StageClock::now();
  const bool distributed = ranks != nullptr && ranks->distributed();
  CommunicationVolume encode_volume;
  EncodedTrials encoding =
      distributed ? EncodeTrialsOverRanks(trials, encoder, parallelism, *ranks, &encode_volume)
                  : EncodeTrials(trials, encoder, parallelism);
  const double encode_seconds = SecondsSince(t0);
  const UnitAssignment assigned =
      AssignUnits(grid, encoder, encoding, result.split, parallelism, ranks, rank_teams);
  const EsnTeamPlan& plan = assigned.plan;
  const int my_team = assigned.my_team;
  const std::optional<Communicator>& team = assigned.team;
  result.encoded = std::make_shared<const EncodedTrials>(std::move(encoding));
  const EncodedTrials& encoded = *result.encoded;
  result.seconds_encode = encode_seconds;
  result.encode_communication_bytes = encode_volume.bytes;
  result.encode_communication_seconds = encode_volume.seconds;
  if (distributed) result.plan = plan;
  const std::int64_t my_units =
      std::count(plan.team_of_unit.begin(), plan.team_of_unit.end(), my_team);
  // The support decoder's chains and the neurons' phases (the training trials' steps), for
  // the prediction readout's test pass and its scores.
  if (prediction != nullptr && grid.input.IsDefault()) {
    result.baselines = std::make_shared<const PredictionBaselines>(BuildPredictionBaselines(
        encoded, result.split.train, arm.neurons(), hand.neurons(), prediction->horizon));
  }
  const PredictionBaselines* baselines = result.baselines.get();
  Progress progress("esn", my_units, "runs", show_progress && StderrIsTerminal());
  const int workers =
      distributed || !grid.units_side_by_side ? 1 : UnitWorkers(parallelism, my_units);
  result.unit_workers = workers;
  if (workers > 1) {
    result.runs = RunUnitsSideBySide(grid, encoder, encoded, result.split, parallelism, workers,
                                     prediction, baselines, &progress);
  } else {
    // One unit after the other on every thread (under mpirun: this team's units).
    std::size_t unit = 0;
    for (const EsnRunSpec& spec : grid.runs) {
      MatrixXf w_res;  // drawn by the first of this team's units of the run
      double w_res_seconds = 0.0;
      for (esn::Context context : grid.contexts) {
        if (plan.team_of_unit[unit++] != my_team) continue;
        if (w_res.size() == 0) {
          t0 = StageClock::now();
          w_res = esn::MakeReservoirMatrix(spec.reservoir).cast<float>();
          w_res_seconds = SecondsSince(t0);
        }
        CommunicationVolume volume;
        result.runs.push_back(RunOne(
            spec, context, w_res, w_res_seconds, encoder, encoded, result.split, grid, parallelism,
            team.has_value() ? &*team : nullptr, &volume, prediction, baselines));
        result.communication_bytes += volume.bytes;
        result.communication_seconds += volume.seconds;
        progress.Advance();
      }
    }
  }
  progress.Finish();
  if (distributed) {
    CommunicationVolume volume;
    result.runs =
        GatherEsnRunsToRoot(std::move(result.runs), plan, grid, kPhaseCount, *ranks, &volume);
    result.communication_bytes += volume.bytes;
    result.communication_seconds += volume.seconds;
    // Only rank 0 holds every run.
    if (!ranks->is_root()) {
      result.seconds_total = SecondsSince(start);
      return result;
    }
  }
  result.single_trial = AnalyseSingleTrial(result, encoded, grid, arm.neurons(), hand.neurons());
  result.seconds_total = SecondsSince(start);
  return result;
}

namespace {

nlohmann::json RunJson(const EsnRunResult& run) {
  const esn::PhaseEvaluation& e = run.evaluation;
  nlohmann::json confusion = nlohmann::json::array();
  for (int i = 0; i < e.classes; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < e.classes; ++j) row.push_back(e.confusion(i, j));
    confusion.push_back(row);
  }
  return {{"run", run.run},
          {"context", std::string(esn::ContextName(run.context))},
          {"N", run.reservoir.units},
          {"rho", run.reservoir.spectral_radius},
          {"alpha", run.reservoir.leak},
          {"lambda", run.lambda},
          {"input_scaling", run.reservoir.input_scaling},
          {"connectivity", run.reservoir.connectivity},
          {"dims", run.dims},
          {"train_steps", run.train_steps},
          {"test_steps", run.test_steps},
          {"pra", e.pra},
          {"phase_changes", e.total_changes},
          {"phase_changes_recognised", e.total_recognised},
          {"mean_delay_steps", e.overall_mean_delay},
          {"mean_delay_steps_per_phase", e.mean_delay},
          {"recall_per_phase", e.recall},
          {"delay_histogram", e.delay_histogram},
          {"confusion", confusion},
          {"seconds", run.seconds},
          {"seconds_reservoir", run.seconds_reservoir},
          {"seconds_train", run.seconds_train},
          {"seconds_solve", run.seconds_solve},
          {"seconds_test", run.seconds_test},
          {"reservoir_seed", esn::ReservoirKey(run.reservoir.seed, run.reservoir.run_index)}};
}

nlohmann::json MatrixRowsJson(const MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> row(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j) row[j] = m(i, j);
    out.push_back(row);
  }
  return out;
}

nlohmann::json SingleTrialJson(const SingleTrialAnalysis& st, int warmup_steps) {
  if (!st.present) return nullptr;
  return {{"trial", st.trial_id},
          {"action", st.action},
          {"run", st.run},
          {"steps", st.steps},
          {"scored_steps", st.truth.size()},
          {"first_step", warmup_steps},
          {"ctx_no_accuracy", st.ctx_no_accuracy},
          {"ctx_all_accuracy", st.ctx_all_accuracy},
          {"unique_neurons", st.unique_arm_neurons},
          {"frame", st.frame},
          {"truth", st.truth},
          {"ctx_no", st.ctx_no},
          {"ctx_all", st.ctx_all},
          {"arm_bmu", st.arm_bmu},
          {"hand_bmu", st.hand_bmu},
          {"arm_distribution", MatrixRowsJson(st.arm_distribution)},
          {"hand_distribution", MatrixRowsJson(st.hand_distribution)}};
}

nlohmann::json InputLayoutJson(const EsnStageResult& r, const EsnColumnLayout& layout) {
  return {{"arm_features", layout.arm_names},
          {"hand_features", layout.hand_names},
          {"arm_rows", {0, r.arm_dims}},
          {"hand_rows", {r.arm_dims, r.arm_dims + r.hand_dims}},
          {"action_one_hot", "ctx-act, ctx-dst, ctx-all: 7 rows after the BMU vectors"},
          {"distance",
           {{"column", "palm_object_distance"},
            {"normalisation", "z-score with the training trials' subsampled steps"},
            {"mean", r.distance.mean},
            {"stddev", r.distance.stddev}}},
          {"contact", "ctx-all: object_contact (0/1), last row"}};
}

}  // namespace

nlohmann::json EsnStageToJson(const EsnStageResult& r, const EsnGrid& grid,
                              const EsnColumnLayout& layout, int threads) {
  nlohmann::json runs = nlohmann::json::array();
  for (const EsnRunResult& run : r.runs) runs.push_back(RunJson(run));
  nlohmann::json out = {{"grid", EsnGridToJson(grid)},
                        {"threads", threads},
                        {"units_side_by_side", r.unit_workers},
                        {"train_trials", r.split.train.size()},
                        {"test_trials", r.split.test.size()},
                        {"test_trial_ids", r.split.test},
                        {"input_layout", InputLayoutJson(r, layout)},
                        {"seconds_encode", r.seconds_encode},
                        {"seconds_total", r.seconds_total},
                        {"runs", runs},
                        {"single_trial", SingleTrialJson(r.single_trial, grid.warmup_steps)}};
  if (r.plan.has_value()) {
    // Under mpirun: the plan the runs were divided by (units in grid order, run major).
    out["mpi_plan"] = {{"teams", r.plan->teams},
                       {"team_sizes", r.plan->team_size},
                       {"team_of_unit", r.plan->team_of_unit},
                       {"planned", r.plan->automatic},
                       {"predicted_seconds", r.plan->predicted_seconds}};
  }
  return out;
}

EsnColumnLayout LayoutOfFeatureSets(const FeatureSets& sets) {
  EsnColumnLayout layout;
  layout.arm = sets.arm_columns;
  layout.hand = sets.hand_columns;
  layout.arm_names = sets.arm_names;
  layout.hand_names = sets.hand_names;
  layout.distance = ColumnIndex("palm_object_distance");
  layout.contact = ColumnIndex("object_contact");
  return layout;
}

std::vector<esn::RawTrialSteps> ExtractDatasetTrialSteps(const Dataset& dataset,
                                                         const EsnColumnLayout& layout,
                                                         int stride) {
  std::vector<std::int64_t> starts, lengths;
  std::vector<int> actions;
  for (const TrialRecord& t : dataset.header.trials) {
    starts.push_back(t.start);
    lengths.push_back(t.length);
    actions.push_back(t.action);
  }
  return ExtractTrialSteps(dataset.FrameColumns(), dataset.phases, starts, lengths, actions, layout,
                           stride);
}

EsnInputs MakeEsnInputs(const Dataset& dataset, const FeatureSets& sets, const SomArtifacts& som,
                        int stride) {
  EsnInputs inputs;
  inputs.layout = LayoutOfFeatureSets(sets);
  inputs.trials = ExtractDatasetTrialSteps(dataset, inputs.layout, stride);
  inputs.arm = som.arm_codebook;
  inputs.hand = som.hand_codebook;
  inputs.combined = som.combined_codebook;
  return inputs;
}

EsnArtifacts EsnStage::Run(const EsnInputs& inputs, const EsnGrid& grid,
                           const Parallelism& parallelism, bool show_progress,
                           const Communicator* ranks, const PredictionStatisticsRequest* prediction,
                           int rank_teams) const {
  return EsnArtifacts{
      grid, inputs.layout,
      RunEsnStage(inputs.trials, inputs.arm, inputs.hand, grid, parallelism, show_progress,
                  inputs.combined.codebook.size() > 0 ? &inputs.combined : nullptr, ranks,
                  prediction, rank_teams),
      parallelism.num_threads()};
}

std::string InputLayoutText(const EsnColumnLayout& layout, esn::Context context) {
  std::ostringstream o;
  const std::size_t a = layout.arm_names.size(), h = layout.hand_names.size();
  o << "rows [0," << a << "): A-SOM BMU weight vector (z-scored " << a << " arm features); [" << a
    << "," << a + h << "): H-SOM BMU weight vector";
  std::size_t row = a + h;
  if (esn::UsesAction(context)) {
    o << "; [" << row << "," << row + 7 << "): action one-hot";
    row += 7;
  }
  if (esn::UsesDistance(context)) {
    o << "; " << row++ << ": palm_object_distance z-scored with the training steps' statistics";
  }
  if (esn::UsesContact(context)) o << "; " << row++ << ": object_contact (0/1)";
  return o.str();
}

nlohmann::json EsnArtifacts::Write(const std::filesystem::path& dir,
                                   const nlohmann::json& provenance, bool models) const {
  nlohmann::json j = EsnStageToJson(result, grid, layout, threads);
  for (const auto& [key, value] : provenance.items()) j[key] = value;
  for (std::size_t k = 0; models && k < result.runs.size(); ++k) {
    const EsnRunResult& run = result.runs[k];
    const std::string name = run.run + "_" + std::string(esn::ContextName(run.context)) + ".h5";
    datasets::EsnModel m = EsnModelHeader(run.run, run.context, run.reservoir, run.lambda, grid,
                                          result.distance, layout);
    m.w_res = run.w_res;
    m.w_in = run.w_in;
    m.w_out = run.w_out;
    m.test = run.test_predictions;
    datasets::WriteEsnModel(dir / "models" / name, m);
    j["runs"][k]["model_file"] = "models/" + name;
  }
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir / "esn.json", j.dump(2) + "\n");
  return j;
}

}  // namespace nicobench::pipeline
