// results.json as C++ types: one struct per section, each listing its keys once (Visit),
// used by the writers (reproduce, bench) and the readers (report.md, the figures drawn from
// results.json). results/README.md documents the keys; ResultsKeys() mirrors that table.
//
// Every field is optional: a writer leaves out what it did not measure, and a reader gets
// what a file holds. Reading is lenient by design: a key that is absent or of the wrong type
// reads as empty, so a report of a partial or hand-edited file shows "-" for that value and
// everything else (ValidateResults in results_document.h is where types are checked).
// Writing a value read from a written file gives the same JSON text.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace nicobench::report {

template <typename T>
using Field = std::optional<T>;

struct MetaSection {
  Field<std::string> git_commit{};
  Field<std::uint64_t> seed{};
  Field<int> threads{};
  Field<nlohmann::json> config{};  // the effective configuration (an object) or a preset name
  Field<std::string> machine{};
  Field<double> wall_seconds{};
  Field<std::string> created_utc{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("git_commit", s.git_commit), v("seed", s.seed), v("threads", s.threads);
    v("config", s.config), v("machine", s.machine), v("wall_seconds", s.wall_seconds);
    v("created_utc", s.created_utc);
  }
};

struct DatasetSection {
  Field<std::int64_t> trials{};
  Field<std::int64_t> frames{};
  Field<int> variables{};
  Field<int> actions{};
  Field<int> phases{};
  Field<double> mean_frames_per_trial{};
  Field<double> generation_seconds{};
  Field<double> frames_per_second{};
  Field<std::map<std::string, std::int64_t>> retries_by_cause{};
  Field<std::string> file{};
  Field<bool> reused{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("trials", s.trials), v("frames", s.frames), v("variables", s.variables);
    v("actions", s.actions), v("phases", s.phases);
    v("mean_frames_per_trial", s.mean_frames_per_trial);
    v("generation_seconds", s.generation_seconds), v("frames_per_second", s.frames_per_second);
    v("retries_by_cause", s.retries_by_cause), v("file", s.file), v("reused", s.reused);
  }
};

struct FeaturesSection {
  Field<int> candidates{};
  Field<int> selected{};
  Field<int> arm{};
  Field<int> hand{};
  Field<int> context{};
  Field<int> clusters{};
  Field<double> tau{};
  Field<std::vector<std::string>> candidate_names{};
  Field<std::vector<std::string>> selected_names{};
  Field<std::vector<std::string>> arm_names{};
  Field<std::vector<std::string>> hand_names{};
  Field<std::string> selection{};  // "cut" or "paper"
  Field<std::vector<std::string>> som_arm_names{};
  Field<std::vector<std::string>> som_hand_names{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("candidates", s.candidates), v("selected", s.selected), v("arm", s.arm);
    v("hand", s.hand), v("context", s.context), v("clusters", s.clusters), v("tau", s.tau);
    v("candidate_names", s.candidate_names), v("selected_names", s.selected_names);
    v("arm_names", s.arm_names), v("hand_names", s.hand_names), v("selection", s.selection);
    v("som_arm_names", s.som_arm_names), v("som_hand_names", s.som_hand_names);
  }
};

struct WindowsSection {
  Field<std::int64_t> per_action{};
  Field<std::int64_t> total{};
  Field<std::int64_t> before_stratification{};
  Field<int> length{};
  Field<int> stride{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("per_action", s.per_action), v("total", s.total);
    v("before_stratification", s.before_stratification), v("length", s.length);
    v("stride", s.stride);
  }
};

// The quality figures of one map (paper Table 1); a grid search entry adds `map`.
struct SomMapSection {
  Field<std::string> map{};  // grid search entries only: "arm" or "hand"
  Field<int> rows{};
  Field<int> cols{};
  Field<double> active{};
  Field<double> phase_purity{};
  Field<double> action_purity{};
  Field<double> grasp_purity{};
  Field<double> quantization_error{};
  Field<double> topographic_error{};
  Field<double> train_seconds{};  // the two trained maps only
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("map", s.map), v("rows", s.rows), v("cols", s.cols), v("active", s.active);
    v("phase_purity", s.phase_purity), v("action_purity", s.action_purity);
    v("grasp_purity", s.grasp_purity), v("quantization_error", s.quantization_error);
    v("topographic_error", s.topographic_error), v("train_seconds", s.train_seconds);
  }
};

struct SomSection {
  Field<SomMapSection> arm{};
  Field<SomMapSection> hand{};
  Field<std::vector<SomMapSection>> grid_search{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("arm", s.arm), v("hand", s.hand), v("grid_search", s.grid_search);
  }
};

struct EsnRunEntry {
  Field<std::string> run{};
  Field<int> N{};
  Field<double> rho{};
  Field<double> alpha{};
  Field<double> lambda{};
  Field<std::string> context{};
  Field<int> dims{};
  Field<std::int64_t> train_steps{};
  Field<std::int64_t> test_steps{};
  Field<double> pra{};
  Field<double> seconds{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("run", s.run), v("N", s.N), v("rho", s.rho), v("alpha", s.alpha), v("lambda", s.lambda);
    v("context", s.context), v("dims", s.dims), v("train_steps", s.train_steps);
    v("test_steps", s.test_steps), v("pra", s.pra), v("seconds", s.seconds);
  }
};

struct EsnSection {
  Field<int> train_trials{};
  Field<int> test_trials{};
  Field<std::vector<EsnRunEntry>> runs{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("train_trials", s.train_trials), v("test_trials", s.test_trials), v("runs", s.runs);
  }
};

struct SingleTrialSection {
  Field<std::int64_t> trial{};
  Field<std::string> action{};
  Field<std::string> run{};
  Field<int> steps{};
  Field<int> evaluated_steps{};
  Field<int> ctx_no_correct{};
  Field<int> ctx_all_correct{};
  Field<double> ctx_no_accuracy{};
  Field<double> ctx_all_accuracy{};
  Field<int> unique_neurons{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("trial", s.trial), v("action", s.action), v("run", s.run), v("steps", s.steps);
    v("evaluated_steps", s.evaluated_steps), v("ctx_no_correct", s.ctx_no_correct);
    v("ctx_all_correct", s.ctx_all_correct), v("ctx_no_accuracy", s.ctx_no_accuracy);
    v("ctx_all_accuracy", s.ctx_all_accuracy), v("unique_neurons", s.unique_neurons);
  }
};

// One method (the model or a baseline) at one horizon of next-primitive prediction.
struct PredictionHorizonEntry {
  Field<int> h{};
  Field<std::string> method{};  // "model", "model_support", "persistence" or "markov"
  Field<std::int64_t> samples{};
  Field<double> arm_top1{};
  Field<double> hand_top1{};
  Field<double> both_top1{};
  Field<double> arm_grid_distance{};
  Field<double> hand_grid_distance{};
  Field<double> rmse{};
  Field<double> phase_accuracy{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("h", s.h), v("method", s.method), v("samples", s.samples), v("arm_top1", s.arm_top1);
    v("hand_top1", s.hand_top1), v("both_top1", s.both_top1);
    v("arm_grid_distance", s.arm_grid_distance), v("hand_grid_distance", s.hand_grid_distance);
    v("rmse", s.rmse), v("phase_accuracy", s.phase_accuracy);
  }
};

// Closed-loop imagination of one run and context, means over the test trials.
struct ImaginationEntry {
  Field<int> trials{};
  Field<double> mean_imagined_steps{};
  Field<double> esn_steps_until_wrong{};
  Field<double> markov_steps_until_wrong{};
  Field<double> esn_in_order_fraction{};
  Field<double> markov_in_order_fraction{};
  // The same readout's closed loop with the support decoder.
  Field<double> esn_support_steps_until_wrong{};
  Field<double> esn_support_in_order_fraction{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("trials", s.trials), v("mean_imagined_steps", s.mean_imagined_steps);
    v("esn_steps_until_wrong", s.esn_steps_until_wrong);
    v("markov_steps_until_wrong", s.markov_steps_until_wrong);
    v("esn_in_order_fraction", s.esn_in_order_fraction);
    v("markov_in_order_fraction", s.markov_in_order_fraction);
    v("esn_support_steps_until_wrong", s.esn_support_steps_until_wrong);
    v("esn_support_in_order_fraction", s.esn_support_in_order_fraction);
  }
};

struct PredictionRunEntry {
  Field<std::string> run{};
  Field<std::string> context{};
  Field<int> N{};
  Field<double> lambda{};
  Field<std::int64_t> train_samples{};
  Field<double> pra{};
  Field<std::vector<PredictionHorizonEntry>> horizons{};
  Field<ImaginationEntry> imagination{};
  Field<double> seconds{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("run", s.run), v("context", s.context), v("N", s.N), v("lambda", s.lambda);
    v("train_samples", s.train_samples), v("pra", s.pra), v("horizons", s.horizons);
    v("imagination", s.imagination), v("seconds", s.seconds);
  }
};

struct PredictionSection {
  Field<int> horizon{};
  Field<int> imagine_prefix{};
  Field<std::vector<PredictionRunEntry>> runs{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("horizon", s.horizon), v("imagine_prefix", s.imagine_prefix), v("runs", s.runs);
  }
};

struct ThroughputEntry {
  Field<std::string> stage{};
  Field<int> threads{};
  Field<std::string> unit{};
  Field<double> value{};  // median of `values`
  Field<int> repetitions{};
  Field<std::vector<double>> values{};   // one rate per timed repetition
  Field<std::vector<double>> seconds{};  // one duration per timed repetition
  Field<double> wall_seconds{};  // the whole measurement: warm-up, repetitions, untimed parts
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("stage", s.stage), v("threads", s.threads), v("unit", s.unit), v("value", s.value);
    v("repetitions", s.repetitions), v("values", s.values), v("seconds", s.seconds);
    v("wall_seconds", s.wall_seconds);
  }
};

// One measured machine peak (bench/pipeline/machine_peaks.h).
struct MachinePeakEntry {
  Field<std::string> kernel{};  // sgemm, dgemm, triad
  Field<int> threads{};
  Field<std::string> unit{};
  Field<double> value{};
  Field<int> size{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("kernel", s.kernel), v("threads", s.threads), v("unit", s.unit), v("value", s.value);
    v("size", s.size);
  }
};

// A throughput figure set against the machine peak that bounds it.
struct PeakFractionEntry {
  Field<std::string> stage{};
  Field<int> threads{};
  Field<std::string> peak{};  // kernel of machine_peaks
  Field<double> value{};      // the stage's rate in the peak's unit / the peak
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("stage", s.stage), v("threads", s.threads), v("peak", s.peak), v("value", s.value);
  }
};

// Under mpirun: the collectives of each stage as rank 0 took part in them (what it sent and
// received, and the seconds it spent in them), for the scaling model of the README's "MPI".
struct CommunicationSection {
  Field<int> ranks{};
  Field<std::map<std::string, std::int64_t>> stage_bytes{};
  Field<std::map<std::string, double>> stage_seconds{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("ranks", s.ranks), v("stage_bytes", s.stage_bytes), v("stage_seconds", s.stage_seconds);
  }
};

// Peak resident memory of the run and of each stage (bench/pipeline/memory_high_water.h).
struct MemorySection {
  Field<std::int64_t> frame_matrix_bytes{};
  Field<std::int64_t> peak_rss_bytes{};
  Field<double> peak_over_frame_matrix{};
  Field<bool> stage_reset{};  // true: each stage's own peak; false: the running mark
  Field<std::map<std::string, std::int64_t>> stage_peak_rss_bytes{};
  // Under mpirun (the fields above are then the largest over the ranks): per rank.
  Field<int> ranks{};
  Field<std::vector<std::int64_t>> rank_peak_rss_bytes{};
  Field<std::map<std::string, std::vector<std::int64_t>>> rank_stage_peak_rss_bytes{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("frame_matrix_bytes", s.frame_matrix_bytes), v("peak_rss_bytes", s.peak_rss_bytes);
    v("peak_over_frame_matrix", s.peak_over_frame_matrix), v("stage_reset", s.stage_reset);
    v("stage_peak_rss_bytes", s.stage_peak_rss_bytes), v("ranks", s.ranks);
    v("rank_peak_rss_bytes", s.rank_peak_rss_bytes);
    v("rank_stage_peak_rss_bytes", s.rank_stage_peak_rss_bytes);
  }
};

// What the throughput stages ran with, read from their inputs.
struct ThroughputConfig {
  struct Windows {
    Field<int> length{};
    Field<int> stride{};
    template <typename Self, typename V>
    static void Visit(Self& s, V&& v) {
      v("length", s.length), v("stride", s.stride);
    }
  };
  struct Grid {
    Field<int> rows{};
    Field<int> cols{};
    template <typename Self, typename V>
    static void Visit(Self& s, V&& v) {
      v("rows", s.rows), v("cols", s.cols);
    }
  };
  struct Som {
    Field<Grid> arm{};
    Field<Grid> hand{};
    Field<int> epochs{};
    template <typename Self, typename V>
    static void Visit(Self& s, V&& v) {
      v("arm", s.arm), v("hand", s.hand), v("epochs", s.epochs);
    }
  };
  struct Esn {
    Field<std::string> run{};
    Field<std::string> context{};
    Field<int> stride{};
    Field<int> warmup_steps{};
    template <typename Self, typename V>
    static void Visit(Self& s, V&& v) {
      v("run", s.run), v("context", s.context), v("stride", s.stride);
      v("warmup_steps", s.warmup_steps);
    }
  };
  struct Ridge {
    Field<std::string> run{};
    Field<int> N{};
    template <typename Self, typename V>
    static void Visit(Self& s, V&& v) {
      v("run", s.run), v("N", s.N);
    }
  };
  // The run's first `trials` trials (bench_slice.h), which every measurement but generate
  // reads.
  struct Slice {
    Field<std::int64_t> trials{};
    Field<std::int64_t> run_trials{};
    Field<std::int64_t> frames{};
    Field<std::int64_t> windows{};  // the run's SOM windows of those trials
    template <typename Self, typename V>
    static void Visit(Self& s, V&& v) {
      v("trials", s.trials), v("run_trials", s.run_trials), v("frames", s.frames);
      v("windows", s.windows);
    }
  };
  Field<double> tau{};
  Field<Windows> windows{};
  Field<Som> som{};
  Field<Esn> esn{};
  Field<Ridge> ridge{};
  Field<Slice> slice{};
  Field<double> setup_seconds{};  // the measurements' inputs, made before them
  Field<double> peaks_seconds{};  // the machine peaks
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("tau", s.tau), v("windows", s.windows), v("som", s.som), v("esn", s.esn);
    v("ridge", s.ridge), v("slice", s.slice), v("setup_seconds", s.setup_seconds);
    v("peaks_seconds", s.peaks_seconds);
  }
};

// The whole document. A section a run did not produce stays empty and is not written.
struct Results {
  Field<MetaSection> meta{};
  Field<DatasetSection> dataset{};
  Field<FeaturesSection> features{};
  Field<WindowsSection> windows{};
  Field<SomSection> som{};
  Field<EsnSection> esn{};
  Field<SingleTrialSection> single_trial{};
  Field<PredictionSection> prediction{};
  Field<std::vector<ThroughputEntry>> throughput{};
  Field<std::map<std::string, double>> scaling{};  // stage -> speed-up at 2 over 1 thread
  Field<ThroughputConfig> throughput_config{};
  Field<std::map<std::string, double>> stage_seconds{};  // stage -> wall time
  Field<std::map<std::string, double>> stage_cpu_seconds{};  // stage -> process CPU time
  Field<std::vector<MachinePeakEntry>> machine_peaks{};
  Field<std::vector<PeakFractionEntry>> peak_fractions{};
  Field<MemorySection> memory{};
  Field<CommunicationSection> communication{};
  template <typename Self, typename V>
  static void Visit(Self& s, V&& v) {
    v("meta", s.meta), v("dataset", s.dataset), v("features", s.features);
    v("windows", s.windows), v("som", s.som), v("esn", s.esn);
    v("single_trial", s.single_trial), v("prediction", s.prediction);
    v("throughput", s.throughput), v("scaling", s.scaling);
    v("throughput_config", s.throughput_config), v("stage_seconds", s.stage_seconds);
    v("stage_cpu_seconds", s.stage_cpu_seconds);
    v("machine_peaks", s.machine_peaks), v("peak_fractions", s.peak_fractions);
    v("memory", s.memory), v("communication", s.communication);
  }
};

// ---- Conversion: the fields that hold a value, in JSON; and back, leniently. ----

namespace schema_internal {

template <typename T>
concept Section = requires(T& t) { T::Visit(t, [](const char*, auto&) {}); };
template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};
template <typename T>
struct IsMap : std::false_type {};
template <typename T>
struct IsMap<std::map<std::string, T>> : std::true_type {};

template <typename T>
nlohmann::json Write(const T& value) {
  if constexpr (Section<T>) {
    nlohmann::json out = nlohmann::json::object();
    T::Visit(value, [&](const char* key, const auto& field) {
      if (field.has_value()) out[key] = Write(*field);
    });
    return out;
  } else if constexpr (IsVector<T>::value) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : value) out.push_back(Write(item));
    return out;
  } else if constexpr (IsMap<T>::value) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, item] : value) out[key] = Write(item);
    return out;
  } else {
    return nlohmann::json(value);
  }
}

// Reads `j` into `out`; false (and `out` untouched) when `j` does not have T's type.
template <typename T>
bool Read(const nlohmann::json& j, T* out) {
  if constexpr (Section<T>) {
    if (!j.is_object()) return false;
    T::Visit(*out, [&](const char* key, auto& field) {
      field.reset();
      const auto it = j.find(key);
      if (it == j.end()) return;
      typename std::remove_reference_t<decltype(field)>::value_type value{};
      if (Read(*it, &value)) field = std::move(value);
    });
    return true;
  } else if constexpr (IsVector<T>::value) {
    if (!j.is_array()) return false;
    T items;
    for (const nlohmann::json& element : j) {
      typename T::value_type item{};
      // An element of another type is kept, empty, when the elements are sections (a row
      // of "-"); a list of plain values with a stray element reads as absent.
      if (!Read(element, &item) && !Section<typename T::value_type>) return false;
      items.push_back(std::move(item));
    }
    *out = std::move(items);
    return true;
  } else if constexpr (IsMap<T>::value) {
    if (!j.is_object()) return false;
    T items;
    for (const auto& [key, element] : j.items()) {
      typename T::mapped_type item{};
      if (Read(element, &item)) items.emplace(key, std::move(item));
    }
    *out = std::move(items);
    return true;
  } else if constexpr (std::is_same_v<T, nlohmann::json>) {
    *out = j;
    return true;
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) return false;
    *out = j.get<std::string>();
    return true;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) return false;
    *out = j.get<bool>();
    return true;
  } else if constexpr (std::is_integral_v<T>) {
    if (!j.is_number_integer()) return false;  // also true for unsigned numbers
    if (std::is_unsigned_v<T> && !j.is_number_unsigned()) return false;
    *out = j.get<T>();
    return true;
  } else {
    static_assert(std::is_floating_point_v<T>);
    if (!j.is_number()) return false;
    *out = j.get<T>();
    return true;
  }
}

}  // namespace schema_internal

// The JSON of `section` (keys of the fields that hold a value). For Results: the document.
template <typename T>
  requires schema_internal::Section<T>
nlohmann::json ToJson(const T& section) {
  return schema_internal::Write(section);
}

// The fields of `j` that have their documented type; the rest stay empty. Never throws.
template <typename T>
  requires schema_internal::Section<T>
T FromJson(const nlohmann::json& j) {
  T section;
  schema_internal::Read(j, &section);
  return section;
}

}  // namespace nicobench::report
