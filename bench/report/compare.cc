#include "bench/report/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bench/report/json_path.h"
#include "bench/report/results_document.h"
#include "core/common/check.h"

namespace nicobench::report {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::string FormatValue(const nlohmann::json& value) {
  if (value.is_null()) return "-";
  if (value.is_number_integer() || value.is_number_unsigned()) return value.dump();
  if (value.is_number_float()) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.6g", value.get<double>());
    return buffer;
  }
  std::string text = value.is_string() ? value.get<std::string>() : value.dump();
  if (text.size() > 28) text = text.substr(0, 25) + "...";
  return text;
}

std::string FormatNumber(double value, bool sign) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), sign ? "%+.6g" : "%.6g", value);
  return buffer;
}

Direction ParseDirection(const nlohmann::json& value, const std::string& where) {
  NB_THROW_UNLESS(value.is_string(),
                  where << ": expected \"higher\", \"lower\" or \"both\", got " << value.dump());
  const std::string text = value.get<std::string>();
  if (text == "higher") return Direction::kHigherIsBetter;
  if (text == "lower") return Direction::kLowerIsBetter;
  if (text == "both") return Direction::kBoth;
  NB_THROW_UNLESS(false,
                  where << ": expected \"higher\", \"lower\" or \"both\", got \"" << text << "\"");
  return Direction::kBoth;
}

double ParseTolerance(const nlohmann::json& value, const std::string& where) {
  NB_THROW_UNLESS(
      value.is_number() && std::isfinite(value.get<double>()) && value.get<double>() >= 0.0,
      where << ": expected a number >= 0, got " << value.dump());
  return value.get<double>();
}

}  // namespace

const char* DirectionName(Direction direction) {
  switch (direction) {
    case Direction::kHigherIsBetter:
      return "higher";
    case Direction::kLowerIsBetter:
      return "lower";
    case Direction::kBoth:
      return "both";
  }
  return "both";
}

double Tolerance::For(double baseline) const {
  return std::max(absolute, relative * std::abs(baseline));
}

ToleranceRule DefaultRule(const std::string& path, const nlohmann::json& baseline_value) {
  const std::string leaf = JsonPathLeafName(path);
  if (leaf == "pra" || EndsWith(leaf, "_accuracy") || EndsWith(leaf, "_purity") ||
      EndsWith(leaf, "_top1") || leaf == "active") {
    return {Direction::kHigherIsBetter, {0.005, 0.0}};
  }
  // The imagination's share of the true phase sequence visited in order, a fraction as the
  // accuracies; its steps until the first wrong phase, a mean over the test trials.
  if (EndsWith(leaf, "_in_order_fraction")) return {Direction::kHigherIsBetter, {0.005, 0.0}};
  if (EndsWith(leaf, "_steps_until_wrong")) return {Direction::kHigherIsBetter, {0.05, 0.0}};
  if (EndsWith(leaf, "_grid_distance")) return {Direction::kLowerIsBetter, {0.02, 0.0}};
  if (leaf == "quantization_error") return {Direction::kLowerIsBetter, {0.0, 0.05}};
  if (leaf == "topographic_error") return {Direction::kLowerIsBetter, {0.01, 0.0}};
  if (EndsWith(leaf, "seconds") || StartsWith(path, "stage_seconds") ||
      StartsWith(path, "stage_cpu_seconds")) {
    return {Direction::kLowerIsBetter, {1.0, 0.5}};
  }
  if (leaf == "frames_per_second" || (StartsWith(path, "throughput") && leaf == "value")) {
    return {Direction::kHigherIsBetter, {0.0, 0.30}};
  }
  if (StartsWith(path, "scaling.") || StartsWith(path, "/scaling/"))
    return {Direction::kHigherIsBetter, {0.25, 0.0}};
  if (baseline_value.is_number_integer() || baseline_value.is_number_unsigned())
    return {Direction::kBoth, {0.0, 0.0}};
  return {Direction::kBoth, {1e-9, 1e-6}};
}

Baseline ParseBaseline(const nlohmann::json& document, const std::string& file) {
  NB_THROW_UNLESS(document.is_object(), file << ": expected a JSON object at the top level");
  if (document.contains("format")) {
    NB_THROW_UNLESS(
        document["format"] == "nicobench-baseline",
        file << ": format: expected \"nicobench-baseline\", got " << document["format"].dump());
  }
  if (document.contains("format_version")) {
    NB_THROW_UNLESS(document["format_version"] == 1, file << ": format_version: expected 1, got "
                                                          << document["format_version"].dump());
  }
  NB_THROW_UNLESS(document.contains("metrics") && document["metrics"].is_array(),
                  file << ": metrics: expected an array of {path, value, ...} objects");
  Baseline baseline;
  baseline.document = document;
  if (document.contains("description") && document["description"].is_string()) {
    baseline.description = document["description"].get<std::string>();
  }
  const nlohmann::json& metrics = document["metrics"];
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const std::string where = file + ": metrics[" + std::to_string(i) + "]";
    const nlohmann::json& m = metrics[i];
    NB_THROW_UNLESS(m.is_object(), where << ": expected an object, got " << m.dump());
    for (const auto& [key, _] : m.items()) {
      NB_THROW_UNLESS(key == "path" || key == "value" || key == "direction" || key == "absolute" ||
                          key == "relative" || key == "note",
                      where << ": unknown field \"" << key
                            << "\" (expected path, value, direction, absolute, relative, note)");
    }
    NB_THROW_UNLESS(m.contains("path") && m["path"].is_string(),
                    where << ".path: expected a string");
    BaselineMetric metric;
    metric.path = m["path"].get<std::string>();
    try {
      ValidateJsonPath(metric.path);
    } catch (const InputError& e) {
      NB_THROW_UNLESS(false, where << ".path: " << e.what());
    }
    NB_THROW_UNLESS(m.contains("value"),
                    where << ".value: expected the baseline value (null if not measured yet)");
    metric.value = m["value"];
    metric.rule = DefaultRule(metric.path, metric.value);
    if (m.contains("direction")) {
      metric.rule.direction = ParseDirection(m["direction"], where + ".direction");
      metric.default_rule = false;
    }
    if (m.contains("absolute") || m.contains("relative")) {
      metric.rule.tolerance = {
          m.contains("absolute") ? ParseTolerance(m["absolute"], where + ".absolute") : 0.0,
          m.contains("relative") ? ParseTolerance(m["relative"], where + ".relative") : 0.0};
      metric.default_rule = false;
    }
    for (const BaselineMetric& other : baseline.metrics) {
      NB_THROW_UNLESS(other.path != metric.path,
                      where << ".path: \"" << metric.path << "\" is listed twice");
    }
    baseline.metrics.push_back(std::move(metric));
  }
  return baseline;
}

Baseline ReadBaseline(const std::filesystem::path& path) {
  return ParseBaseline(ReadJsonFile(path), path.string());
}

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kImproved:
      return "improved";
    case Verdict::kRegressed:
      return "REGRESSED";
    case Verdict::kMissing:
      return "MISSING";
    case Verdict::kUnset:
      return "no baseline";
  }
  return "?";
}

bool Comparison::Failed() const {
  return Count(Verdict::kRegressed) > 0 || Count(Verdict::kMissing) > 0;
}

int Comparison::Count(Verdict verdict) const {
  return static_cast<int>(
      std::count_if(metrics.begin(), metrics.end(),
                    [verdict](const MetricComparison& m) { return m.verdict == verdict; }));
}

Comparison CompareResults(const Baseline& baseline, const nlohmann::json& results) {
  Comparison comparison;
  for (const BaselineMetric& metric : baseline.metrics) {
    MetricComparison row;
    row.path = metric.path;
    row.baseline = metric.value;
    row.direction = metric.rule.direction;
    const nlohmann::json* current = FindJsonPath(results, metric.path);
    if (current != nullptr) row.current = *current;
    if (current == nullptr || current->is_null()) {
      row.verdict = Verdict::kMissing;
    } else if (metric.value.is_null()) {
      row.verdict = Verdict::kUnset;
    } else if (metric.value.is_number() && current->is_number()) {
      const double base = metric.value.get<double>();
      const double now = current->get<double>();
      row.numeric = true;
      row.difference = now - base;
      row.tolerance = metric.rule.tolerance.For(base);
      // Signed change towards "better": positive is an improvement.
      const bool both = metric.rule.direction == Direction::kBoth;
      const double gain =
          metric.rule.direction == Direction::kLowerIsBetter ? -row.difference : row.difference;
      if (both) {
        row.verdict = std::abs(row.difference) > row.tolerance || !std::isfinite(now)
                          ? Verdict::kRegressed
                          : Verdict::kOk;
      } else if (!(gain >= -row.tolerance)) {  // NaN regresses too
        row.verdict = Verdict::kRegressed;
      } else {
        row.verdict = gain > row.tolerance ? Verdict::kImproved : Verdict::kOk;
      }
    } else {
      // Names, strings, lists, or a type change: must be equal.
      row.verdict = *current == metric.value ? Verdict::kOk : Verdict::kRegressed;
    }
    comparison.metrics.push_back(std::move(row));
  }
  return comparison;
}

std::string FormatComparison(const Comparison& comparison) {
  const std::vector<std::string> header = {"metric",     "baseline",  "current",
                                           "difference", "tolerance", "verdict"};
  std::vector<std::vector<std::string>> rows;
  for (const MetricComparison& m : comparison.metrics) {
    std::string tolerance = "-";
    if (m.numeric) {
      const char* arrow = m.direction == Direction::kHigherIsBetter  ? " (higher)"
                          : m.direction == Direction::kLowerIsBetter ? " (lower)"
                                                                     : " (both)";
      tolerance = FormatNumber(m.tolerance, false) + arrow;
    } else if (!m.baseline.is_null() && !m.current.is_null()) {
      tolerance = "equal";
    }
    rows.push_back({m.path, FormatValue(m.baseline), FormatValue(m.current),
                    m.numeric ? FormatNumber(m.difference, true) : "-", tolerance,
                    VerdictName(m.verdict)});
  }
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  std::ostringstream out;
  auto print_row = [&](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      out << row[c];
      if (c + 1 < row.size()) out << std::string(width[c] - row[c].size() + 2, ' ');
    }
    out << "\n";
  };
  print_row(header);
  std::vector<std::string> rule;
  for (std::size_t w : width) rule.push_back(std::string(w, '-'));
  print_row(rule);
  for (const auto& row : rows) print_row(row);
  out << "\n"
      << comparison.metrics.size() << " metrics: " << comparison.Count(Verdict::kOk) << " ok, "
      << comparison.Count(Verdict::kImproved) << " improved, "
      << comparison.Count(Verdict::kRegressed) << " regressed, "
      << comparison.Count(Verdict::kMissing) << " missing, " << comparison.Count(Verdict::kUnset)
      << " without baseline value\n"
      << (comparison.Count(Verdict::kUnset) > 0
              ? "note: metrics without a baseline value are not checked; record them with "
                "'nicobench compare --update BASELINE RESULTS'\n"
              : "")
      << (comparison.Failed() ? "FAIL: regression against the baseline\n" : "PASS\n");
  return out.str();
}

std::string FormatComparisonMarkdown(const Comparison& comparison) {
  std::ostringstream out;
  out << "| metric | baseline | current | difference | tolerance | verdict |\n"
      << "|---|---:|---:|---:|---:|---|\n";
  for (const MetricComparison& m : comparison.metrics) {
    std::string tolerance = "-";
    if (m.numeric) {
      tolerance = FormatNumber(m.tolerance, false) + " (" + DirectionName(m.direction) + ")";
    } else if (!m.baseline.is_null() && !m.current.is_null()) {
      tolerance = "equal";
    }
    const bool bad = m.verdict == Verdict::kRegressed || m.verdict == Verdict::kMissing;
    out << "| `" << m.path << "` | " << FormatValue(m.baseline) << " | " << FormatValue(m.current)
        << " | " << (m.numeric ? FormatNumber(m.difference, true) : "-") << " | " << tolerance
        << " | " << (bad ? "**" : "") << VerdictName(m.verdict) << (bad ? "**" : "") << " |\n";
  }
  out << "\n"
      << comparison.metrics.size() << " metrics: " << comparison.Count(Verdict::kOk) << " ok, "
      << comparison.Count(Verdict::kImproved) << " improved, "
      << comparison.Count(Verdict::kRegressed) << " regressed, "
      << comparison.Count(Verdict::kMissing) << " missing. "
      << (comparison.Failed() ? "**FAIL**" : "**PASS**") << "\n";
  return out.str();
}

nlohmann::json UpdateBaseline(const Baseline& baseline, const nlohmann::json& results,
                              const std::string& results_name) {
  nlohmann::json document = baseline.document;
  document["format"] = "nicobench-baseline";
  document["format_version"] = 1;
  for (std::size_t i = 0; i < baseline.metrics.size(); ++i) {
    const nlohmann::json* current = FindJsonPath(results, baseline.metrics[i].path);
    NB_THROW_UNLESS(current != nullptr && !current->is_null(),
                    results_name << ": " << baseline.metrics[i].path
                                 << ": expected a value to record in the baseline, found none");
    document["metrics"][i]["value"] = *current;
  }
  nlohmann::json source = nlohmann::json::object();
  source["results"] = results_name;
  source["updated_utc"] = UtcTimestamp();
  if (results.contains("meta") && results["meta"].is_object()) {
    for (const char* key : {"git_commit", "seed", "threads", "config", "machine", "created_utc"}) {
      if (results["meta"].contains(key)) source[key] = results["meta"][key];
    }
  }
  document["source"] = source;
  return document;
}

const std::vector<std::string>& DefaultBaselinePaths() {
  static const std::vector<std::string> paths = {
      "dataset.trials",
      "dataset.frames",
      "dataset.variables",
      "dataset.phases",
      "features.candidates",
      "features.selected",
      "features.arm",
      "features.hand",
      "features.selected_names",
      "windows.per_action",
      "windows.total",
      "som.arm.active",
      "som.arm.phase_purity",
      "som.arm.action_purity",
      "som.arm.grasp_purity",
      "som.arm.quantization_error",
      "som.arm.topographic_error",
      "som.hand.active",
      "som.hand.phase_purity",
      "som.hand.action_purity",
      "som.hand.grasp_purity",
      "som.hand.quantization_error",
      "som.hand.topographic_error",
      "esn.train_trials",
      "esn.test_trials",
      "esn.runs[run=R5,context=ctx-no].pra",
      "esn.runs[run=R5,context=ctx-act].pra",
      "esn.runs[run=R5,context=ctx-dst].pra",
      "esn.runs[run=R5,context=ctx-all].pra",
      "esn.runs[run=R5,context=ctx-no].train_steps",
      "single_trial.ctx_no_accuracy",
      "single_trial.ctx_all_accuracy",
  };
  return paths;
}

std::vector<std::string> BaselinePathsOf(const nlohmann::json& results) {
  std::vector<std::string> paths;
  const auto add = [&paths](const std::string& path) {
    if (std::find(paths.begin(), paths.end(), path) == paths.end()) paths.push_back(path);
  };
  for (const std::string& path : DefaultBaselinePaths()) add(path);
  for (const char* map : {"arm", "hand"}) {
    for (const char* leaf : {"rows", "cols"}) add(std::string("som.") + map + "." + leaf);
  }
  const nlohmann::json* runs = results.is_object() ? FindJsonPath(results, "esn.runs") : nullptr;
  if (runs != nullptr && runs->is_array()) {
    for (const nlohmann::json& run : *runs) {
      if (!run.is_object() || !run.contains("run") || !run.contains("context")) continue;
      add("esn.runs[run=" + run["run"].get<std::string>() +
          ",context=" + run["context"].get<std::string>() + "].pra");
    }
  }
  // Prediction, R5 and R9 (the runs report.md tabulates): both decoders of the readout
  // (model, model_support) at every horizon, their top-1 on both maps, phase accuracy and
  // grid distances; the imagination's summary of each decoder's closed loop.
  const nlohmann::json* predicted =
      results.is_object() ? FindJsonPath(results, "prediction.runs") : nullptr;
  if (predicted != nullptr && predicted->is_array()) {
    for (const nlohmann::json& run : *predicted) {
      if (!run.is_object() || !run.contains("run") || !run.contains("context") ||
          !run["run"].is_string() || !run["context"].is_string() ||
          (run["run"] != "R5" && run["run"] != "R9")) {
        continue;
      }
      const std::string selector = "prediction.runs[run=" + run["run"].get<std::string>() +
                                   ",context=" + run["context"].get<std::string>() + "].";
      if (run.contains("horizons") && run["horizons"].is_array()) {
        for (const char* method : {"model", "model_support"}) {
          for (const nlohmann::json& entry : run["horizons"]) {
            if (!entry.is_object() || entry.value("method", "") != method || !entry.contains("h") ||
                !entry["h"].is_number_integer()) {
              continue;
            }
            const std::string prefix = selector +
                                       "horizons[h=" + std::to_string(entry["h"].get<int>()) +
                                       ",method=" + method + "].";
            for (const char* leaf : {"arm_top1", "hand_top1", "phase_accuracy", "arm_grid_distance",
                                     "hand_grid_distance"}) {
              add(prefix + leaf);
            }
          }
        }
      }
      for (const char* leaf : {"esn_steps_until_wrong", "esn_in_order_fraction",
                               "esn_support_steps_until_wrong", "esn_support_in_order_fraction"}) {
        add(selector + "imagination." + leaf);
      }
    }
  }
  for (const char* leaf : {"trial", "action", "run", "evaluated_steps", "ctx_no_correct",
                           "ctx_all_correct", "unique_neurons"}) {
    add(std::string("single_trial.") + leaf);
  }
  // Only what `results` holds: a run against another compares what both reported.
  std::vector<std::string> present;
  for (const std::string& path : paths) {
    const nlohmann::json* value = results.is_object() ? FindJsonPath(results, path) : nullptr;
    if (value != nullptr && !value->is_null()) present.push_back(path);
  }
  return present;
}

bool IsBaselineDocument(const nlohmann::json& document) {
  // A baseline may leave out its format tag; a results.json never has `metrics`.
  return document.is_object() &&
         (document.contains("metrics") || document.value("format", "") == "nicobench-baseline");
}

Baseline BaselineFromResults(const nlohmann::json& results, const std::string& file) {
  NB_THROW_UNLESS(results.is_object(), file << ": expected a JSON object at the top level");
  nlohmann::json document = MakeBaselineTemplate(BaselinePathsOf(results), "run " + file);
  for (nlohmann::json& metric : document["metrics"]) {
    metric["value"] = *FindJsonPath(results, metric["path"].get<std::string>());
  }
  return ParseBaseline(document, file);
}

nlohmann::json MakeBaselineTemplate(const std::vector<std::string>& paths,
                                    const std::string& description) {
  nlohmann::json document = {{"format", "nicobench-baseline"},
                             {"format_version", 1},
                             {"description", description},
                             {"source", nullptr},
                             {"metrics", nlohmann::json::array()}};
  for (const std::string& path : paths) {
    ValidateJsonPath(path);
    document["metrics"].push_back({{"path", path}, {"value", nullptr}});
  }
  return document;
}

}  // namespace nicobench::report
