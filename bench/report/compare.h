// Regression compare of a results.json against a baseline (results/baseline*.json).
//
// A baseline lists metrics by path (see json_path.h), each with its baseline value and,
// optionally, a direction and tolerance. A metric regresses when it moves against its
// direction by more than tolerance = max(absolute, relative x |baseline|); a metric
// missing from the results also fails. Metrics without their own tolerance get the
// documented defaults (DefaultRule, results/README.md). Non-numeric values (names,
// strings) must be equal.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace nicobench::report {

enum class Direction {
  kHigherIsBetter,  // "higher": only a drop beyond tolerance regresses
  kLowerIsBetter,   // "lower": only a rise beyond tolerance regresses
  kBoth,            // "both": any change beyond tolerance regresses
};

const char* DirectionName(Direction direction);

struct Tolerance {
  double absolute = 0.0;
  double relative = 0.0;
  // max(absolute, relative x |baseline|).
  double For(double baseline) const;
};

struct ToleranceRule {
  Direction direction = Direction::kBoth;
  Tolerance tolerance;
};

// The default direction and tolerance of a metric, from its leaf name and value:
//   pra, *_accuracy, *_purity, active          higher, absolute 0.005 (0.5 pp)
//   quantization_error                         lower,  relative 0.05
//   topographic_error                          lower,  absolute 0.01
//   *seconds, stage_seconds.*, stage_cpu_seconds.*  lower, max(1 s, relative 0.5)
//   frames_per_second, throughput[...].value   higher, relative 0.30
//   scaling.*                                  higher, absolute 0.25
//   any other integer                          both,   exact
//   any other number                           both,   max(1e-9, relative 1e-6)
ToleranceRule DefaultRule(const std::string& path, const nlohmann::json& baseline_value);

struct BaselineMetric {
  std::string path;
  nlohmann::json value;  // null: not measured yet (reported, never fails)
  ToleranceRule rule;
  bool default_rule = true;  // false when the baseline gave direction or tolerance
};

struct Baseline {
  std::string description;
  std::vector<BaselineMetric> metrics;
  nlohmann::json document;  // the whole file, kept for UpdateBaseline
};

// Parses a baseline document. `file` names it in errors.
// @throws InputError naming the file and field that is malformed.
Baseline ParseBaseline(const nlohmann::json& document, const std::string& file);
// Reads and parses a baseline file. @throws InputError if unreadable or malformed.
Baseline ReadBaseline(const std::filesystem::path& path);

enum class Verdict { kOk, kImproved, kRegressed, kMissing, kUnset };
const char* VerdictName(Verdict verdict);

struct MetricComparison {
  std::string path;
  nlohmann::json baseline;
  nlohmann::json current;   // null when missing
  double difference = 0.0;  // current - baseline, numeric metrics only
  double tolerance = 0.0;
  Direction direction = Direction::kBoth;
  bool numeric = false;
  Verdict verdict = Verdict::kOk;
};

struct Comparison {
  std::vector<MetricComparison> metrics;
  // True when any metric regressed or is missing (exit code 1).
  bool Failed() const;
  int Count(Verdict verdict) const;
};

// Compares every baseline metric with the value at its path in `results`.
// @throws InputError if a path is ambiguous in `results`.
Comparison CompareResults(const Baseline& baseline, const nlohmann::json& results);

// The table printed by `nicobench compare`: metric, baseline, current, difference,
// tolerance, verdict; then a summary line.
std::string FormatComparison(const Comparison& comparison);
// The same as a Markdown table, for a pull request.
std::string FormatComparisonMarkdown(const Comparison& comparison);

// The baseline document with every metric's value replaced by the one in `results` and
// `source` describing `results` (its meta and `results_name`). Tolerances are kept.
// @throws InputError if a metric is missing in results.
nlohmann::json UpdateBaseline(const Baseline& baseline, const nlohmann::json& results,
                              const std::string& results_name);

// The metric paths a default baseline tracks (accuracy and data-shape metrics; the
// paper's headline numbers).
const std::vector<std::string>& DefaultBaselinePaths();

// The paths a baseline of `results` tracks: DefaultBaselinePaths(), and for every reported
// accuracy figure present in `results`, its path: the PRA of every ESN run and context
// (esn.runs[run=R,context=C].pra), the single-trial figures, both maps' Table 1 rows, and
// for R5 and R9 the prediction readout's two decoders (model, model_support) at every
// horizon (top-1 of both maps, phase accuracy, grid distances) and their imagination
// summaries (steps until the first wrong phase, phase sequence in order).
std::vector<std::string> BaselinePathsOf(const nlohmann::json& results);

// True for a baseline document ("format": "nicobench-baseline" or a `metrics` list), false
// for a results.json.
bool IsBaselineDocument(const nlohmann::json& document);

// `results` as a baseline: BaselinePathsOf(results) with its values and the default rules,
// so that one run can be compared against another.
// @throws InputError naming `file` when results is not a JSON object.
Baseline BaselineFromResults(const nlohmann::json& results, const std::string& file);

// A new baseline document tracking `paths` (default rules, values null).
nlohmann::json MakeBaselineTemplate(const std::vector<std::string>& paths,
                                    const std::string& description);

}  // namespace nicobench::report
