#include "bench/report/paper_values.h"

namespace nicobench::report {

const PaperValues& Paper() {
  static const PaperValues values = [] {
    PaperValues v;
    v.som = {
        {"arm", 35, 35, 0.900, 0.739, 0.669, 0.664},
        {"hand", 18, 18, 0.515, 0.761, 0.729, 0.972},
    };
    v.esn_runs = {
        {"R1", 30, 0.99, 0.50, 1e-4, {0.736, 0.790, 0.755, 0.777}},
        {"R5", 300, 0.99, 0.50, 1e-4, {0.939, 0.946, 0.946, 0.949}},
        {"R8", 500, 0.89, 0.20, 1e-7, {0.958, 0.963, 0.963, 0.967}},
        {"R9", 1000, 0.90, 0.10, 1e-4, {0.967, 0.969, 0.969, 0.973}},
    };
    return v;
  }();
  return values;
}

const Results& PaperResults() {
  static const Results results = [] {
    const PaperValues& p = Paper();
    const PaperDataset& d = p.dataset;
    Results r;
    r.dataset = DatasetSection{.trials = d.trials,
                               .frames = d.frames,
                               .variables = d.variables,
                               .actions = d.actions,
                               .phases = d.phases,
                               .mean_frames_per_trial = d.mean_frames_per_trial};
    r.features = FeaturesSection{.candidates = d.candidates,
                                 .selected = d.selected,
                                 .arm = d.arm_features,
                                 .hand = d.hand_features,
                                 .tau = d.tau};
    r.windows = WindowsSection{.per_action = d.windows_per_action, .total = d.windows_total};
    SomSection& som = r.som.emplace();
    for (const PaperSomRow& row : p.som) {
      (std::string(row.map) == "arm" ? som.arm : som.hand) =
          SomMapSection{.rows = row.rows,
                        .cols = row.cols,
                        .active = row.active,
                        .phase_purity = row.phase_purity,
                        .action_purity = row.action_purity,
                        .grasp_purity = row.grasp_purity};
    }
    EsnSection& esn = r.esn.emplace();
    esn.train_trials = d.train_trials;
    esn.test_trials = d.test_trials;
    esn.runs.emplace();
    for (const PaperEsnRun& run : p.esn_runs) {
      for (std::size_t c = 0; c < esn::kContextNames.size(); ++c) {
        esn.runs->push_back({.run = run.run,
                             .N = run.n,
                             .rho = run.rho,
                             .alpha = run.alpha,
                             .lambda = run.lambda,
                             .context = esn::kContextNames[c],
                             .dims = kContextDims[c],
                             .train_steps = d.esn_train_steps,
                             .pra = run.pra[c]});
      }
    }
    const PaperSingleTrial& t = p.single_trial;
    r.single_trial = SingleTrialSection{.action = t.action,
                                        .steps = t.steps,
                                        .evaluated_steps = t.evaluated_steps,
                                        .ctx_no_correct = t.ctx_no_correct,
                                        .ctx_all_correct = t.ctx_all_correct,
                                        .ctx_no_accuracy = t.ctx_no_accuracy,
                                        .ctx_all_accuracy = t.ctx_all_accuracy,
                                        .unique_neurons = t.unique_neurons};
    return r;
  }();
  return results;
}

const nlohmann::json& PaperAsResults() {
  static const nlohmann::json results = ToJson(PaperResults());
  return results;
}

}  // namespace nicobench::report
