#include "bench/report/results_document.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>

#include "bench/report/json_path.h"
#include "bench/report/json_text.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/input_file.h"
#include "core/common/output_file.h"

namespace nicobench::report {

// The documented keys by section; ResultsKeys() lists them in this order.
namespace {

std::vector<ResultsKey> MetaKeys() {
  return {
      {"meta", "object", "", "who, where and how the run was made"},
      {"meta.git_commit", "string", "", "commit of the code (\"-dirty\" with uncommitted changes)"},
      {"meta.seed", "integer", "", "the run seed every random stream is keyed by"},
      {"meta.threads", "integer", "", "thread count of the run (--threads)"},
      {"meta.config", "any", "", "the effective configuration: an object (or a preset name)"},
      {"meta.machine", "string", "", "CPU model, logical cores, memory"},
      {"meta.wall_seconds", "seconds", "s", "wall time of the whole run"},
      {"meta.created_utc", "string", "", "when the file was written, YYYY-MM-DDTHH:MM:SSZ"},
  };
}

std::vector<ResultsKey> DatasetKeys() {
  return {
      {"dataset", "object", "", "the simulated dataset (generate)"},
      {"dataset.trials", "integer", "trials", "trials in the dataset (paper 4,200)"},
      {"dataset.frames", "integer", "frames", "logged frames, all trials (paper 1,284,794)"},
      {"dataset.variables", "integer", "columns", "variables per frame (108)"},
      {"dataset.actions", "integer", "", "distinct actions (7)"},
      {"dataset.phases", "integer", "", "distinct phase labels (27)"},
      {"dataset.mean_frames_per_trial", "number", "frames", "frames / trials (paper 306)"},
      {"dataset.generation_seconds", "seconds", "s", "wall time of the simulation"},
      {"dataset.frames_per_second", "number", "frames/s", "simulated frames per wall second"},
      {"dataset.retries_by_cause", "object", "trials",
       "retried trials per cause, e.g. {\"nan\": 2}"},
  };
}

std::vector<ResultsKey> FeaturesKeys() {
  return {
      {"features", "object", "", "feature selection (features)"},
      {"features.candidates", "integer", "features", "candidates after Stage-1 exclusion (57)"},
      {"features.selected", "integer", "features", "features kept at the cut (paper 22)"},
      {"features.arm", "integer", "features", "selected arm features, the A-SOM input (paper 13)"},
      {"features.hand", "integer", "features", "selected hand features, the H-SOM input (paper 9)"},
      {"features.tau", "number", "1 - abs(r)", "dendrogram cut height (0.7)"},
      {"features.candidate_names", "strings", "", "the candidate column names, dataset order"},
      {"features.selected_names", "strings", "", "the selected column names"},
      {"features.arm_names", "strings", "", "selected arm feature names (A-SOM input order)"},
      {"features.hand_names", "strings", "", "selected hand feature names (H-SOM input order)"},
      {"windows", "object", "", "windowing (W = 30, S = 15) and action stratification"},
      {"windows.per_action", "integer", "windows", "windows kept per action (paper 8,789)"},
      {"windows.total", "integer", "windows", "windows over all actions (paper 61,523)"},
      {"windows.length", "integer", "frames", "window length W (30)"},
      {"windows.stride", "integer", "frames", "window stride S (15)"},
  };
}

std::vector<ResultsKey> SomKeys() {
  return {
      {"som", "object", "", "the two maps (som)"},
      {"som.arm", "object", "", "the A-SOM; som.hand has the same keys for the H-SOM"},
      {"som.arm.rows", "integer", "neurons", "grid rows (paper 35; hand 18)"},
      {"som.arm.cols", "integer", "neurons", "grid columns (paper 35; hand 18)"},
      {"som.arm.active", "fraction", "", "neurons that are the BMU of >= 1 training sample"},
      {"som.arm.phase_purity", "fraction", "",
       "mean over active neurons of the dominant phase's share"},
      {"som.arm.action_purity", "fraction", "", "the same for the action label"},
      {"som.arm.grasp_purity", "fraction", "", "the same for the grasp label"},
      {"som.arm.quantization_error", "number", "z-score units",
       "mean distance sample - BMU weight"},
      {"som.arm.topographic_error", "fraction", "",
       "samples whose 1st and 2nd BMU are not grid neighbours (8-neighbourhood)"},
      {"som.arm.train_seconds", "seconds", "s", "training wall time"},
      {"som.hand", "object", "", "the H-SOM, same keys as som.arm"},
      {"som.hand.rows", "integer", "neurons", "grid rows"},
      {"som.hand.cols", "integer", "neurons", "grid columns"},
      {"som.hand.active", "fraction", "", "active neurons (paper 51.5 %)"},
      {"som.hand.phase_purity", "fraction", "", "phase purity (paper 76.1 %)"},
      {"som.hand.action_purity", "fraction", "", "action purity (paper 72.9 %)"},
      {"som.hand.grasp_purity", "fraction", "", "grasp purity (paper 97.2 %)"},
      {"som.hand.quantization_error", "number", "z-score units", "quantization error"},
      {"som.hand.topographic_error", "fraction", "", "topographic error"},
      {"som.hand.train_seconds", "seconds", "s", "training wall time"},
      {"som.grid_search", "array", "", "one entry per map size tried"},
      {"som.grid_search[].map", "string", "", "\"arm\" or \"hand\""},
      {"som.grid_search[].rows", "integer", "neurons", "grid rows"},
      {"som.grid_search[].cols", "integer", "neurons", "grid columns"},
      {"som.grid_search[].active", "fraction", "", "active neurons"},
      {"som.grid_search[].phase_purity", "fraction", "", "phase purity"},
      {"som.grid_search[].action_purity", "fraction", "", "action purity"},
      {"som.grid_search[].grasp_purity", "fraction", "", "grasp purity"},
      {"som.grid_search[].quantization_error", "number", "z-score units", "quantization error"},
      {"som.grid_search[].topographic_error", "fraction", "", "topographic error"},
  };
}

std::vector<ResultsKey> EsnKeys() {
  return {
      {"esn", "object", "", "phase recognition (esn)"},
      {"esn.train_trials", "integer", "trials",
       "training trials of the stratified split (paper 3,360)"},
      {"esn.test_trials", "integer", "trials", "test trials (paper 840)"},
      {"esn.runs", "array", "", "one entry per reservoir configuration and context"},
      {"esn.runs[].run", "string", "", "configuration name, R1..R9 (paper Table 3)"},
      {"esn.runs[].N", "integer", "neurons", "reservoir size"},
      {"esn.runs[].rho", "number", "", "spectral radius of W_res"},
      {"esn.runs[].alpha", "number", "", "leaking rate"},
      {"esn.runs[].lambda", "number", "", "ridge regularisation"},
      {"esn.runs[].context", "string", "", "ctx-no, ctx-act, ctx-dst or ctx-all"},
      {"esn.runs[].dims", "integer", "", "input dimension (22, 29, 30, 31)"},
      {"esn.runs[].train_steps", "integer", "steps", "post-warm-up training steps (paper 190,603)"},
      {"esn.runs[].test_steps", "integer", "steps", "post-warm-up test steps"},
      {"esn.runs[].pra", "fraction", "", "phase recognition accuracy on the test trials"},
      {"esn.runs[].seconds", "seconds", "s", "wall time of training and evaluation"},
      {"single_trial", "object", "", "the traced test trial (paper Figs. 4-5)"},
      {"single_trial.trial", "integer", "index", "trial index in the dataset"},
      {"single_trial.action", "string", "", "its action (paper: eat)"},
      {"single_trial.run", "string", "", "the ESN run whose predictions are traced (R5)"},
      {"single_trial.steps", "integer", "steps", "subsampled steps of the trajectory (paper 68)"},
      {"single_trial.evaluated_steps", "integer", "steps", "post-warm-up steps scored (paper 64)"},
      {"single_trial.ctx_no_correct", "integer", "steps", "steps ctx-no got right (paper 63)"},
      {"single_trial.ctx_all_correct", "integer", "steps", "steps ctx-all got right (paper 64)"},
      {"single_trial.ctx_no_accuracy", "fraction", "",
       "ctx-no accuracy on this trial (paper 98.4 %)"},
      {"single_trial.ctx_all_accuracy", "fraction", "",
       "ctx-all accuracy on this trial (paper 100 %)"},
      {"single_trial.unique_neurons", "integer", "neurons",
       "distinct A-SOM BMUs visited (paper 46)"},
  };
}

std::vector<ResultsKey> PredictionKeys() {
  return {
      {"prediction", "object", "", "next-primitive prediction and imagination (prediction)"},
      {"prediction.horizon", "integer", "steps", "H: steps predicted ahead (5)"},
      {"prediction.imagine_prefix", "integer", "steps",
       "observed steps after the warm-up before imagining (0: off)"},
      {"prediction.runs", "array", "", "one entry per ESN run and context predicted"},
      {"prediction.runs[].run", "string", "", "ESN grid run (R1, R5, R8, R9)"},
      {"prediction.runs[].context", "string", "", "ctx-no or ctx-all"},
      {"prediction.runs[].N", "integer", "neurons", "reservoir size"},
      {"prediction.runs[].lambda", "number", "", "ridge lambda of the prediction readout"},
      {"prediction.runs[].train_samples", "integer", "steps", "training steps with all H targets"},
      {"prediction.runs[].pra", "fraction", "", "phase recognition on the same pass"},
      {"prediction.runs[].horizons", "array", "", "one entry per horizon and method"},
      {"prediction.runs[].horizons[].h", "integer", "steps", "horizon h = 1..H"},
      {"prediction.runs[].horizons[].method", "string", "",
       "model (the ESN readout), model_support (the same readout decoded among the neurons "
       "the training Markov chain reaches from the current BMU in h steps, plus it), "
       "persistence or markov"},
      {"prediction.runs[].horizons[].samples", "integer", "steps", "test steps scored at h"},
      {"prediction.runs[].horizons[].arm_top1", "fraction", "",
       "predicted A-SOM BMU = true BMU at t+h"},
      {"prediction.runs[].horizons[].hand_top1", "fraction", "", "the same for the H-SOM"},
      {"prediction.runs[].horizons[].both_top1", "fraction", "", "both BMUs right"},
      {"prediction.runs[].horizons[].arm_grid_distance", "number", "neurons",
       "mean grid distance predicted - true A-SOM BMU"},
      {"prediction.runs[].horizons[].hand_grid_distance", "number", "neurons",
       "the same on the H-SOM"},
      {"prediction.runs[].horizons[].rmse", "number", "z-score units",
       "predicted vector - true BMU vectors"},
      {"prediction.runs[].horizons[].phase_accuracy", "fraction", "",
       "dominant phase of the predicted BMUs = true phase at t+h"},
      {"prediction.runs[].imagination", "object", "", "closed-loop imagination, test-trial means"},
      {"prediction.runs[].imagination.trials", "integer", "trials",
       "test trials longer than the prefix"},
      {"prediction.runs[].imagination.mean_imagined_steps", "number", "steps",
       "imagined steps per trial"},
      {"prediction.runs[].imagination.esn_steps_until_wrong", "number", "steps",
       "ESN: steps until the first wrong phase"},
      {"prediction.runs[].imagination.markov_steps_until_wrong", "number", "steps",
       "Markov rollout: the same"},
      {"prediction.runs[].imagination.esn_in_order_fraction", "fraction", "",
       "ESN: share of the true phase sequence visited in order"},
      {"prediction.runs[].imagination.markov_in_order_fraction", "fraction", "",
       "Markov rollout: the same"},
      {"prediction.runs[].imagination.esn_support_steps_until_wrong", "number", "steps",
       "ESN decoded on the Markov support (model_support) in the loop: steps until the first "
       "wrong phase"},
      {"prediction.runs[].imagination.esn_support_in_order_fraction", "fraction", "",
       "the same loop: share of the true phase sequence visited in order"},
      {"prediction.runs[].seconds", "seconds", "s", "wall time of the run and context"},
  };
}

std::vector<ResultsKey> ThroughputKeys() {
  return {
      {"throughput", "array", "", "one entry per stage and thread count (bench, reproduce)"},
      {"throughput[].stage", "string", "", "stage or kernel name, e.g. generate, som_bmu"},
      {"throughput[].threads", "integer", "", "1 or 2"},
      {"throughput[].unit", "string", "", "what value counts, e.g. frames/s, samples/s"},
      {"throughput[].value", "number", "unit", "median over the repetitions"},
      {"throughput[].repetitions", "integer", "", "repetitions the median is over"},
      {"throughput[].wall_seconds", "number", "s",
       "the whole measurement: warm-up, repetitions and their untimed parts"},
      {"scaling", "object", "", "per stage: throughput at 2 threads / at 1 thread"},
      {"scaling.<stage>", "number", "x", "speed-up of that stage"},
      {"throughput_config", "object", "", "what the throughput stages ran with, from their inputs"},
      {"throughput_config.tau", "number", "1 - abs(r)", "the feature stage's cut"},
      {"throughput_config.windows.length", "integer", "frames", "window length W"},
      {"throughput_config.windows.stride", "integer", "frames", "window stride S"},
      {"throughput_config.som.arm.rows", "integer", "neurons", "A-SOM grid rows"},
      {"throughput_config.som.arm.cols", "integer", "neurons", "A-SOM grid columns"},
      {"throughput_config.som.hand.rows", "integer", "neurons", "H-SOM grid rows"},
      {"throughput_config.som.hand.cols", "integer", "neurons", "H-SOM grid columns"},
      {"throughput_config.som.epochs", "integer", "epochs", "SOM training epochs"},
      {"throughput_config.esn.run", "string", "", "the grid's run the esn stage trains"},
      {"throughput_config.esn.context", "string", "", "its context (ctx-no)"},
      {"throughput_config.esn.stride", "integer", "frames", "frames per ESN step"},
      {"throughput_config.esn.warmup_steps", "integer", "steps", "unscored steps per trial"},
      {"throughput_config.ridge.run", "string", "", "the grid's largest run, solved by ridge"},
      {"throughput_config.ridge.N", "integer", "neurons", "its reservoir size"},
      {"throughput_config.slice.trials", "integer", "trials",
       "the run's first trials the measurements read (all but generate)"},
      {"throughput_config.slice.run_trials", "integer", "trials", "the run's trials"},
      {"throughput_config.slice.frames", "integer", "frames", "frames of the slice's trials"},
      {"throughput_config.slice.windows", "integer", "windows",
       "the run's SOM windows of those trials"},
      {"throughput_config.setup_seconds", "number", "s",
       "making the measurements' inputs from the slice"},
      {"throughput_config.peaks_seconds", "number", "s", "measuring the machine peaks"},
      {"machine_peaks", "array", "", "the machine's measured limits (bench, reproduce)"},
      {"machine_peaks[].kernel", "string", "", "sgemm, dgemm (n x n products) or triad"},
      {"machine_peaks[].threads", "integer", "", "threads of the measurement"},
      {"machine_peaks[].unit", "string", "", "GFLOP/s or GB/s"},
      {"machine_peaks[].value", "number", "unit", "best of the repetitions"},
      {"machine_peaks[].size", "integer", "", "n of the product, doubles per triad array"},
      {"peak_fractions", "array", "", "throughput set against the machine peak that bounds it"},
      {"peak_fractions[].stage", "string", "", "a throughput stage with a bounding peak"},
      {"peak_fractions[].threads", "integer", "", "threads of both measurements"},
      {"peak_fractions[].peak", "string", "", "the machine_peaks kernel: sgemm, dgemm or triad"},
      {"peak_fractions[].value", "number", "",
       "the stage's rate in the peak's unit / the peak (stage_bench.h says how)"},
      {"stage_seconds", "object", "", "per stage: wall time in this run"},
      {"stage_seconds.<stage>", "seconds", "s", "wall time of that stage"},
      {"stage_cpu_seconds", "object", "", "per stage: the process's CPU time in this run"},
      {"stage_cpu_seconds.<stage>", "seconds", "s",
       "user + system CPU time of all threads during that stage"},
      {"memory", "object", "", "peak resident memory (reproduce)"},
      {"memory.frame_matrix_bytes", "integer", "bytes",
       "the dataset's frame matrix, frames x 108 floats"},
      {"memory.peak_rss_bytes", "integer", "bytes",
       "the run's peak RSS (VmHWM): its stages and the hand-overs between them"},
      {"memory.peak_over_frame_matrix", "number", "x", "peak_rss_bytes / frame_matrix_bytes"},
      {"memory.stage_reset", "boolean", "",
       "true: each stage's own peak (mark reset per stage); false: the running mark"},
      {"memory.stage_peak_rss_bytes", "object", "", "per stage: peak RSS"},
      {"memory.stage_peak_rss_bytes.<stage>", "integer", "bytes", "peak RSS during that stage"},
      {"memory.ranks", "integer", "",
       "MPI ranks of the run (mpirun only; the peaks above are "
       "then the largest over the ranks)"},
      {"memory.rank_peak_rss_bytes", "array", "bytes", "per rank (index = rank): its peak RSS"},
      {"memory.rank_stage_peak_rss_bytes", "object", "", "per stage: the ranks' peak RSS"},
      {"memory.rank_stage_peak_rss_bytes.<stage>", "array", "bytes",
       "per rank: its peak RSS during that stage"},
      {"communication", "object", "", "the MPI collectives per stage (mpirun only)"},
      {"communication.ranks", "integer", "", "MPI ranks of the run"},
      {"communication.stage_bytes", "object", "", "per stage: bytes rank 0 sent and received"},
      {"communication.stage_bytes.<stage>", "integer", "bytes",
       "in that stage's collectives (the ESN stage's include its inputs' trial steps)"},
      {"communication.stage_seconds", "object", "", "per stage: rank 0's time in collectives"},
      {"communication.stage_seconds.<stage>", "seconds", "s",
       "wall time rank 0 spent in that stage's collectives, waits included"},
  };
}

}  // namespace

const std::vector<ResultsKey>& ResultsKeys() {
  static const std::vector<ResultsKey> keys = [] {
    std::vector<ResultsKey> all;
    for (auto section : {MetaKeys, DatasetKeys, FeaturesKeys, SomKeys, EsnKeys, PredictionKeys,
                         ThroughputKeys}) {
      const std::vector<ResultsKey> keys = section();
      all.insert(all.end(), keys.begin(), keys.end());
    }
    return all;
  }();
  return keys;
}

std::string UtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

nlohmann::json MakeMeta(const RunMeta& run) {
  return {{"git_commit", GitCommit()},       {"seed", run.seed},
          {"threads", run.threads},          {"config", run.config},
          {"machine", MachineDescription()}, {"wall_seconds", run.wall_seconds},
          {"created_utc", UtcTimestamp()}};
}

void WriteResultsJson(const std::filesystem::path& path, nlohmann::json results,
                      const RunMeta& run) {
  NB_THROW_UNLESS(results.is_object(), path.string() << ": results must be a JSON object");
  results["meta"] = MakeMeta(run);
  WriteFileAtomically(path, results.dump(2) + "\n");
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  const std::string text = ReadInputFile(path, "a JSON file");
  return ParseJsonText(text, path.string());
}

namespace {

// Calls `visit(path, value)` for every value matching a documented key pattern.
template <typename Visit>
void ForEachMatch(const nlohmann::json& node, const std::string& pattern, std::size_t pos,
                  const std::string& concrete, Visit&& visit) {
  if (pos >= pattern.size()) {
    visit(concrete, node);
    return;
  }
  std::size_t end = pattern.find('.', pos);
  if (end == std::string::npos) end = pattern.size();
  std::string segment = pattern.substr(pos, end - pos);
  const std::string prefix = concrete.empty() ? "" : concrete + ".";
  const std::size_t next = end + 1;
  if (segment == "<stage>") {
    if (!node.is_object()) return;
    for (const auto& [key, value] : node.items())
      ForEachMatch(value, pattern, next, prefix + key, visit);
    return;
  }
  const bool every = segment.size() > 2 && segment.compare(segment.size() - 2, 2, "[]") == 0;
  if (every) segment.resize(segment.size() - 2);
  if (!node.is_object() || !node.contains(segment)) return;
  const nlohmann::json& child = node[segment];
  if (!every) {
    ForEachMatch(child, pattern, next, prefix + segment, visit);
    return;
  }
  if (!child.is_array()) return;
  for (std::size_t i = 0; i < child.size(); ++i) {
    ForEachMatch(child[i], pattern, next, prefix + segment + "[" + std::to_string(i) + "]", visit);
  }
}

std::string CheckType(const nlohmann::json& value, const std::string& type) {
  if (type == "any") return "";
  if (type == "string") return value.is_string() ? "" : "expected a string";
  if (type == "object") return value.is_object() ? "" : "expected an object";
  if (type == "array") return value.is_array() ? "" : "expected an array";
  if (type == "boolean") return value.is_boolean() ? "" : "expected true or false";
  if (type == "strings") {
    if (!value.is_array()) return "expected an array of strings";
    for (const auto& item : value) {
      if (!item.is_string()) return "expected an array of strings";
    }
    return "";
  }
  if (type == "integer") {
    return value.is_number_integer() || value.is_number_unsigned()
               ? (value.get<double>() >= 0.0 ? "" : "expected a count >= 0")
               : "expected an integer";
  }
  if (!value.is_number()) return "expected a number";
  const double v = value.get<double>();
  if (!std::isfinite(v)) return "expected a finite number";
  if (type == "fraction" && (v < 0.0 || v > 1.0)) return "expected a fraction in [0, 1]";
  if (type == "seconds" && v < 0.0) return "expected seconds >= 0";
  return "";
}

}  // namespace

std::vector<std::string> ValidateResults(const nlohmann::json& results) {
  std::vector<std::string> problems;
  if (!results.is_object()) return {"results: expected a JSON object at the top level"};
  for (const ResultsKey& key : ResultsKeys()) {
    ForEachMatch(results, key.path, 0, "",
                 [&](const std::string& path, const nlohmann::json& value) {
                   const std::string problem = CheckType(value, key.type);
                   if (!problem.empty())
                     problems.push_back(path + ": " + problem + ", got " + value.dump());
                 });
  }
  return problems;
}

namespace {

// Does a documented key pattern occur everywhere it can: in every element of its arrays
// and every member of its "<stage>" objects, none of them empty?
bool PresentEverywhere(const nlohmann::json& node, const std::string& pattern) {
  const std::size_t dot = pattern.find('.');
  std::string head = pattern.substr(0, dot);
  const std::string rest = dot == std::string::npos ? "" : pattern.substr(dot + 1);
  auto descend = [&](const nlohmann::json& child) {
    return rest.empty() || PresentEverywhere(child, rest);
  };
  if (head == "<stage>") {
    if (!node.is_object() || node.empty()) return false;
    for (const auto& [key, value] : node.items()) {
      if (!descend(value)) return false;
    }
    return true;
  }
  const bool every = head.size() > 2 && head.compare(head.size() - 2, 2, "[]") == 0;
  if (every) head.resize(head.size() - 2);
  if (!node.is_object() || !node.contains(head)) return false;
  if (!every) return descend(node[head]);
  if (!node[head].is_array() || node[head].empty()) return false;
  for (const auto& element : node[head]) {
    if (!descend(element)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::string> MissingResultsKeys(const nlohmann::json& results) {
  std::vector<std::string> missing;
  for (const ResultsKey& key : ResultsKeys()) {
    if (!PresentEverywhere(results, key.path)) missing.push_back(key.path);
  }
  return missing;
}

}  // namespace nicobench::report
