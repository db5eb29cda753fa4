#include "bench/pipeline/esn_stage.h"

#include <chrono>
#include <set>

#include "core/common/check.h"
#include "core/common/progress.h"
#include "core/esn/state_collection.h"
#include "datasets/schema.h"

namespace nicobench::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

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

EsnStageResult RunEsnStage(const std::vector<esn::RawTrialSteps>& trials,
                           const esn::SomCodebook& arm, const esn::SomCodebook& hand,
                           const EsnGrid& grid, const Parallelism& parallelism,
                           bool show_progress) {
  const Clock::time_point start = Clock::now();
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
  const esn::InputEncoder encoder(arm, hand, result.distance);
  result.arm_dims = arm.dims();
  result.hand_dims = hand.dims();

  // BMUs of every step, once (they do not depend on the context or the reservoir).
  Clock::time_point t0 = Clock::now();
  std::vector<esn::EncodedTrial> encoded(trials.size());
  std::vector<std::string> errors(trials.size());
#pragma omp parallel for schedule(dynamic, 16) num_threads(parallelism.num_threads())
  for (std::size_t i = 0; i < trials.size(); ++i) {
    try {
      encoded[i] = esn::EncodeTrial(encoder, trials[i]);
    } catch (const InputError& e) {
      errors[i] = e.what();
    }
  }
  for (const std::string& e : errors) NB_THROW_UNLESS(e.empty(), "esn: " << e);
  // Inputs per context for every trial.
  std::vector<std::vector<MatrixXf>> inputs(std::size(esn::kAllContexts));
  for (esn::Context c : grid.contexts) {
    std::vector<MatrixXf>& u = inputs[static_cast<int>(c)];
    u.resize(trials.size());
#pragma omp parallel for schedule(dynamic, 16) num_threads(parallelism.num_threads())
    for (std::size_t i = 0; i < trials.size(); ++i) u[i] = esn::BuildInputs(encoder, encoded[i], c);
  }
  result.seconds_encode = Since(t0);

  esn::LockstepOptions options;
  options.warmup_steps = grid.warmup_steps;
  options.batch_size = grid.batch_size;
  Progress progress("esn", static_cast<std::int64_t>(grid.runs.size() * grid.contexts.size()),
                    "runs", show_progress && StderrIsTerminal());
  for (const EsnRunSpec& spec : grid.runs) {
    t0 = Clock::now();
    const MatrixXf w_res = esn::MakeReservoirMatrix(spec.reservoir).cast<float>();
    const double seconds_w_res = Since(t0);
    for (esn::Context context : grid.contexts) {
      const Clock::time_point run_start = Clock::now();
      EsnRunResult run;
      run.run = spec.name;
      run.context = context;
      run.reservoir = spec.reservoir;
      run.lambda = spec.lambda;
      run.dims = encoder.dims(context);
      t0 = Clock::now();
      const esn::Reservoir reservoir(spec.reservoir, w_res,
                                     esn::MakeInputMatrix(spec.reservoir, run.dims));
      run.seconds_reservoir = seconds_w_res / grid.contexts.size() + Since(t0);
      const std::vector<MatrixXf>& u = inputs[static_cast<int>(context)];
      std::vector<esn::SequenceRef> train, test;
      for (int i : result.split.train) train.push_back({&u[i], &encoded[i].phase});
      for (int i : result.split.test) test.push_back({&u[i], &encoded[i].phase});
      t0 = Clock::now();
      esn::RidgeAccumulator acc = esn::CollectRidgeStatistics(
          reservoir, train, esn::kPhaseCount, grid.readout_bias, options, parallelism);
      run.seconds_train = Since(t0);
      run.train_steps = acc.samples();
      t0 = Clock::now();
      const esn::RidgeReadout readout = esn::SolveRidge(acc, spec.lambda);
      run.seconds_solve = Since(t0);
      t0 = Clock::now();
      const std::vector<std::vector<int>> predicted =
          esn::PredictLockstep(reservoir, readout, test, options, parallelism);
      for (std::size_t k = 0; k < test.size(); ++k) {
        const esn::EncodedTrial& e = encoded[result.split.test[k]];
        esn::TrialPredictions tp;
        tp.trial_id = e.trial_id;
        tp.predicted = predicted[k];
        const int warm = std::min(grid.warmup_steps, e.steps());
        tp.truth.assign(e.phase.begin() + warm, e.phase.end());
        tp.frame.assign(e.frame.begin() + warm, e.frame.end());
        run.test_predictions.push_back(std::move(tp));
      }
      run.evaluation = esn::EvaluatePhases(run.test_predictions, esn::kPhaseCount);
      run.test_steps = run.evaluation.scored_steps;
      run.seconds_test = Since(t0);
      run.w_res = w_res;
      run.w_in = reservoir.w_in();
      run.w_out = readout.w_out();
      run.seconds = Since(run_start) + seconds_w_res / grid.contexts.size();
      result.runs.push_back(std::move(run));
      progress.Advance();
    }
  }
  progress.Finish();

  // Single-trial analysis.
  SingleTrialAnalysis& st = result.single_trial;
  for (std::size_t k = 0; k < result.split.test.size(); ++k) {
    const esn::EncodedTrial& e = encoded[result.split.test[k]];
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
    // Phase distributions of the neurons, from the training trials' steps.
    MatrixXd arm_hist = MatrixXd::Zero(arm.neurons(), esn::kPhaseCount);
    MatrixXd hand_hist = MatrixXd::Zero(hand.neurons(), esn::kPhaseCount);
    for (int i : result.split.train) {
      for (int s = 0; s < encoded[i].steps(); ++s) {
        arm_hist(encoded[i].arm_bmu[s], encoded[i].phase[s]) += 1.0;
        hand_hist(encoded[i].hand_bmu[s], encoded[i].phase[s]) += 1.0;
      }
    }
    const int scored = static_cast<int>(st.truth.size());
    st.arm_distribution = MatrixXd::Zero(scored, esn::kPhaseCount);
    st.hand_distribution = MatrixXd::Zero(scored, esn::kPhaseCount);
    std::set<int> unique;
    for (int s = 0; s < scored; ++s) {
      const double a = arm_hist.row(st.arm_bmu[s]).sum(), h = hand_hist.row(st.hand_bmu[s]).sum();
      if (a > 0) st.arm_distribution.row(s) = arm_hist.row(st.arm_bmu[s]) / a;
      if (h > 0) st.hand_distribution.row(s) = hand_hist.row(st.hand_bmu[s]) / h;
    }
    for (int b : e.arm_bmu) unique.insert(b);
    st.unique_arm_neurons = static_cast<int>(unique.size());
    break;
  }
  result.seconds_total = Since(start);
  return result;
}

nlohmann::json EsnStageToJson(const EsnStageResult& r, const EsnGrid& grid,
                              const EsnColumnLayout& layout, int threads) {
  using nlohmann::json;
  json runs = json::array();
  for (const EsnRunResult& run : r.runs) {
    const esn::PhaseEvaluation& e = run.evaluation;
    json confusion = json::array();
    for (int i = 0; i < e.classes; ++i) {
      json row = json::array();
      for (int j = 0; j < e.classes; ++j) row.push_back(e.confusion(i, j));
      confusion.push_back(row);
    }
    runs.push_back(
        {{"run", run.run},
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
         {"reservoir_seed", esn::ReservoirKey(run.reservoir.seed, run.reservoir.run_index)}});
  }
  const SingleTrialAnalysis& st = r.single_trial;
  json single = nullptr;
  if (st.present) {
    auto rows = [](const MatrixXd& m) {
      json out = json::array();
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        std::vector<double> row(m.cols());
        for (Eigen::Index j = 0; j < m.cols(); ++j) row[j] = m(i, j);
        out.push_back(row);
      }
      return out;
    };
    single = {{"trial", st.trial_id},
              {"action", st.action},
              {"run", st.run},
              {"steps", st.steps},
              {"scored_steps", st.truth.size()},
              {"first_step", grid.warmup_steps},
              {"ctx_no_accuracy", st.ctx_no_accuracy},
              {"ctx_all_accuracy", st.ctx_all_accuracy},
              {"unique_neurons", st.unique_arm_neurons},
              {"frame", st.frame},
              {"truth", st.truth},
              {"ctx_no", st.ctx_no},
              {"ctx_all", st.ctx_all},
              {"arm_bmu", st.arm_bmu},
              {"hand_bmu", st.hand_bmu},
              {"arm_distribution", rows(st.arm_distribution)},
              {"hand_distribution", rows(st.hand_distribution)}};
  }
  return {{"grid", EsnGridToJson(grid)},
          {"threads", threads},
          {"train_trials", r.split.train.size()},
          {"test_trials", r.split.test.size()},
          {"test_trial_ids", r.split.test},
          {"input_layout",
           {{"arm_features", layout.arm_names},
            {"hand_features", layout.hand_names},
            {"arm_rows", {0, r.arm_dims}},
            {"hand_rows", {r.arm_dims, r.arm_dims + r.hand_dims}},
            {"action_one_hot", "ctx-act, ctx-dst, ctx-all: 7 rows after the BMU vectors"},
            {"distance",
             {{"column", "palm_object_distance"},
              {"normalisation", "z-score with the training trials' subsampled steps"},
              {"mean", r.distance.mean},
              {"stddev", r.distance.stddev}}},
            {"contact", "ctx-all: object_contact (0/1), last row"}}},
          {"seconds_encode", r.seconds_encode},
          {"seconds_total", r.seconds_total},
          {"runs", runs},
          {"single_trial", single}};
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

}  // namespace nicobench::pipeline
