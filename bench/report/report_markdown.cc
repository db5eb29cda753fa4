#include "bench/report/report_markdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "bench/report/figures_charts.h"
#include "bench/report/json_path.h"
#include "bench/report/palette.h"
#include "bench/report/paper_values.h"
#include "core/common/check.h"
#include "core/common/output_file.h"

namespace nicobench::report {
namespace {

using nlohmann::json;

// How a value is printed and how a difference is expressed.
enum class Kind {
  kPercent,  // fraction shown as "73.9 %", difference in percentage points
  kCount,    // integer with thousands separators, difference as a count and a percentage
  kNumber,   // plain number, 3 significant digits
  kSeconds,  // "12.3 s"
  kText,
};

const json* Lookup(const json& root, const std::string& path) {
  try {
    return FindJsonPath(root, path);
  } catch (const InputError&) {
    return nullptr;  // ambiguous: treat as absent rather than crash the report
  }
}

bool IsNumber(const json* value) { return value != nullptr && value->is_number(); }

std::string Grouped(long long v) {
  const std::string digits = std::to_string(v < 0 ? -v : v);
  std::string out;
  if (v < 0) out.push_back('-');
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

std::string Format(const json* value, Kind kind) {
  if (value == nullptr || value->is_null()) return "-";
  char buffer[64];
  if (kind == Kind::kText || !value->is_number()) {
    if (value->is_string()) return value->get<std::string>();
    return value->dump();
  }
  const double v = value->get<double>();
  switch (kind) {
    case Kind::kPercent:
      std::snprintf(buffer, sizeof(buffer), "%.1f %%", 100.0 * v);
      return buffer;
    case Kind::kCount:
      if (value->is_number_integer() || value->is_number_unsigned())
        return Grouped(value->get<long long>());
      std::snprintf(buffer, sizeof(buffer), "%.1f", v);
      return buffer;
    case Kind::kSeconds:
      std::snprintf(buffer, sizeof(buffer), v < 10.0 ? "%.3f s" : "%.1f s", v);
      return buffer;
    default:
      // Large rates read better as grouped integers than in exponent form.
      if (std::abs(v) >= 1e3 && std::abs(v) < 1e15) return Grouped(std::llround(v));
      std::snprintf(buffer, sizeof(buffer), "%.4g", v);
      return buffer;
  }
}

std::string Difference(const json* paper, const json* ours, Kind kind) {
  if (!IsNumber(paper) || !IsNumber(ours)) return "-";
  const double p = paper->get<double>();
  const double o = ours->get<double>();
  char buffer[64];
  if (kind == Kind::kPercent) {
    const double points = 100.0 * (o - p);
    // A change that rounds to zero prints as +0.0, never -0.0.
    std::snprintf(buffer, sizeof(buffer), "%+.1f pp", std::abs(points) < 0.05 ? 0.0 : points);
  } else if (p != 0.0) {
    std::snprintf(buffer, sizeof(buffer), "%+.4g (%+.1f %%)", o - p, 100.0 * (o - p) / std::abs(p));
  } else {
    std::snprintf(buffer, sizeof(buffer), "%+.4g", o - p);
  }
  return buffer;
}

class Writer {
 public:
  Writer(const json& results, const std::filesystem::path& figures_dir, std::string link)
      : results_(results), figures_dir_(figures_dir), link_(std::move(link)) {}

  std::string Render() {
    Header();
    Dataset();
    Features();
    Som();
    Esn();
    SingleTrial();
    Throughput();
    StageSeconds();
    return out_.str();
  }

 private:
  const json* Ours(const std::string& path) const { return Lookup(results_, path); }
  const json* PaperValue(const std::string& path) const { return Lookup(PaperAsResults(), path); }
  bool Ran(const char* section) const {
    return results_.is_object() && results_.contains(section) && !results_[section].is_null();
  }

  void NotRun(const char* stage) {
    out_ << "_not run_ (no `" << stage << "` section in results.json)\n\n";
  }

  void ComparisonHeader() {
    out_ << "| quantity | paper | ours | difference |\n|---|---:|---:|---:|\n";
  }
  void ComparisonRow(const std::string& label, const std::string& path, Kind kind,
                     const std::string& paper_path = "") {
    const json* paper = PaperValue(paper_path.empty() ? path : paper_path);
    const json* ours = Ours(path);
    out_ << "| " << label << " | " << Format(paper, kind) << " | " << Format(ours, kind) << " | "
         << Difference(paper, ours, kind) << " |\n";
  }
  void OursRow(const std::string& label, const std::string& path, Kind kind) {
    out_ << "| " << label << " | - | " << Format(Ours(path), kind) << " | - |\n";
  }

  void Figures(const char* section) {
    for (const ReportFigure& figure : ReportFigures()) {
      if (std::string(figure.section) != section) continue;
      const std::string link = (link_.empty() ? figures_dir_.string() : link_) + "/" + figure.file;
      if (std::filesystem::exists(figures_dir_ / figure.file)) {
        out_ << "![" << figure.caption << "](" << link << ")\n\n*" << figure.caption << "*\n\n";
      } else {
        out_ << "*" << figure.caption << "*: not rendered (`" << link << "` missing)\n\n";
      }
    }
  }

  void Header() {
    out_ << "# nicobench report\n\n"
         << "Regenerated from `results.json`. The paper is Gregor & Farkas, \"Motion Primitive "
            "Discovery in a Humanoid Robot via Self-Organising Maps for Phase Recognition\"; its "
            "numbers are set beside ours (percentages as %, differences in percentage points, "
            "pp).\n\n";
    if (!Ran("meta")) {
      out_ << "_no `meta` section: run provenance unknown_\n\n";
      return;
    }
    out_ << "| run | |\n|---|---|\n";
    const std::pair<const char*, const char*> rows[] = {{"commit", "meta.git_commit"},
                                                        {"seed", "meta.seed"},
                                                        {"threads", "meta.threads"},
                                                        {"machine", "meta.machine"},
                                                        {"created (UTC)", "meta.created_utc"}};
    for (const auto& [label, path] : rows)
      out_ << "| " << label << " | " << Format(Ours(path), Kind::kText) << " |\n";
    out_ << "| wall time | " << Format(Ours("meta.wall_seconds"), Kind::kSeconds) << " |\n";
    if (const json* config = Ours("meta.config"); config != nullptr && !config->is_null()) {
      out_ << "| config | `" << (config->is_string() ? config->get<std::string>() : config->dump())
           << "` |\n";
    }
    out_ << "\n";
  }

  void Dataset() {
    out_ << "## Dataset\n\n";
    if (!Ran("dataset")) return NotRun("dataset");
    ComparisonHeader();
    ComparisonRow("trials", "dataset.trials", Kind::kCount);
    ComparisonRow("frames", "dataset.frames", Kind::kCount);
    ComparisonRow("mean frames per trial", "dataset.mean_frames_per_trial", Kind::kCount);
    ComparisonRow("variables per frame", "dataset.variables", Kind::kCount);
    ComparisonRow("actions", "dataset.actions", Kind::kCount);
    ComparisonRow("phase labels", "dataset.phases", Kind::kCount);
    OursRow("generation time", "dataset.generation_seconds", Kind::kSeconds);
    OursRow("simulated frames per second", "dataset.frames_per_second", Kind::kNumber);
    out_ << "\n";
    const json* retries = Ours("dataset.retries_by_cause");
    if (retries != nullptr && retries->is_object() && !retries->empty()) {
      out_ << "Retried trials by cause: ";
      bool first = true;
      for (const auto& [cause, count] : retries->items()) {
        out_ << (first ? "" : ", ") << cause << " " << Format(&count, Kind::kCount);
        first = false;
      }
      out_ << ".\n\n";
    } else if (retries != nullptr) {
      out_ << "No trial needed a retry.\n\n";
    }
  }

  void Features() {
    out_ << "## Feature selection and windows\n\n";
    if (!Ran("features") && !Ran("windows")) return NotRun("features");
    ComparisonHeader();
    ComparisonRow("candidate features (after Stage-1 exclusion)", "features.candidates",
                  Kind::kCount);
    ComparisonRow("cut height tau", "features.tau", Kind::kNumber);
    ComparisonRow("features kept by our cut", "features.selected", Kind::kCount);
    ComparisonRow("arm features kept by our cut", "features.arm", Kind::kCount);
    ComparisonRow("hand features kept by our cut", "features.hand", Kind::kCount);
    ComparisonRow("windows per action", "windows.per_action", Kind::kCount);
    ComparisonRow("windows in total", "windows.total", Kind::kCount);
    out_ << "\n";
    if (const json* selection = Ours("features.selection"); selection && selection->is_string()) {
      out_ << "The SOMs and ESNs use the `" << selection->get<std::string>()
           << "` selection (`cut`: our cut at tau; `paper`: the paper's 22 features, "
              "datasets/FORMAT.md).\n\n";
    }
    for (const auto& [label, path] :
         {std::pair<const char*, const char*>{"Arm features kept by our cut", "features.arm_names"},
          {"Hand features kept by our cut", "features.hand_names"},
          {"A-SOM input", "features.som_arm_names"},
          {"H-SOM input", "features.som_hand_names"}}) {
      const json* names = Ours(path);
      if (names == nullptr || !names->is_array()) continue;
      out_ << label << ": ";
      for (std::size_t i = 0; i < names->size(); ++i)
        out_ << (i ? ", " : "") << "`" << Format(&(*names)[i], Kind::kText) << "`";
      out_ << ".\n\n";
    }
    Figures("features");
  }

  void Som() {
    out_ << "## Self-Organising Maps (paper Table 1)\n\n";
    if (!Ran("som")) return NotRun("som");
    out_ << "| SOM | quantity | paper | ours | difference |\n|---|---|---:|---:|---:|\n";
    for (const char* map : {"arm", "hand"}) {
      const std::string base = std::string("som.") + map + ".";
      const char* name = std::string(map) == "arm" ? "A-SOM" : "H-SOM";
      auto grid = [](const json* rows, const json* cols) {
        return IsNumber(rows) && IsNumber(cols)
                   ? Format(rows, Kind::kCount) + " x " + Format(cols, Kind::kCount)
                   : std::string("-");
      };
      out_ << "| " << name << " | grid | "
           << grid(PaperValue(base + "rows"), PaperValue(base + "cols")) << " | "
           << grid(Ours(base + "rows"), Ours(base + "cols")) << " | |\n";
      const std::pair<const char*, const char*> metrics[] = {{"active neurons", "active"},
                                                             {"phase purity", "phase_purity"},
                                                             {"action purity", "action_purity"},
                                                             {"grasp purity", "grasp_purity"}};
      for (const auto& [label, key] : metrics) {
        const json* paper = PaperValue(base + key);
        const json* ours = Ours(base + key);
        out_ << "| " << name << " | " << label << " | " << Format(paper, Kind::kPercent) << " | "
             << Format(ours, Kind::kPercent) << " | " << Difference(paper, ours, Kind::kPercent)
             << " |\n";
      }
      out_ << "| " << name << " | quantization error | - | "
           << Format(Ours(base + "quantization_error"), Kind::kNumber) << " | |\n";
      out_ << "| " << name << " | topographic error | - | "
           << Format(Ours(base + "topographic_error"), Kind::kPercent) << " | |\n";
      out_ << "| " << name << " | training time | - | "
           << Format(Ours(base + "train_seconds"), Kind::kSeconds) << " | |\n";
    }
    out_ << "\n";
    const json* search = Ours("som.grid_search");
    if (search != nullptr && search->is_array() && !search->empty()) {
      out_ << "Grid search:\n\n| map | grid | active | phase | action | grasp | QE | TE "
              "|\n|---|---|---:|---:|---:|---:|---:|---:|\n";
      for (const json& entry : *search) {
        auto field = [&](const char* key) {
          return entry.is_object() && entry.contains(key) ? &entry[key] : nullptr;
        };
        out_ << "| " << Format(field("map"), Kind::kText) << " | "
             << Format(field("rows"), Kind::kCount) << " x " << Format(field("cols"), Kind::kCount)
             << " | " << Format(field("active"), Kind::kPercent) << " | "
             << Format(field("phase_purity"), Kind::kPercent) << " | "
             << Format(field("action_purity"), Kind::kPercent) << " | "
             << Format(field("grasp_purity"), Kind::kPercent) << " | "
             << Format(field("quantization_error"), Kind::kNumber) << " | "
             << Format(field("topographic_error"), Kind::kPercent) << " |\n";
      }
      out_ << "\n";
    }
    Figures("som");
  }

  std::string RunPath(const std::string& run, const char* context, const char* key) const {
    return "esn.runs[run=" + run + ",context=" + context + "]." + key;
  }

  void Esn() {
    out_ << "## Phase recognition with the ESN (paper Tables 2 and 3)\n\n";
    if (!Ran("esn")) return NotRun("esn");
    ComparisonHeader();
    ComparisonRow("training trials", "esn.train_trials", Kind::kCount);
    ComparisonRow("test trials", "esn.test_trials", Kind::kCount);
    ComparisonRow("training steps after warm-up", RunPath("R5", esn::kContextNames[0], "train_steps"),
                  Kind::kCount);
    out_ << "\nTable 2: PRA of R5 (N = 300, rho = 0.99, alpha = 0.50, lambda = 1e-4) per "
            "context.\n\n"
         << "| config | dims | paper PRA | our PRA | difference | paper gain | our gain |\n"
         << "|---|---:|---:|---:|---:|---:|---:|\n";
    const json* paper_base = PaperValue(RunPath("R5", esn::kContextNames[0], "pra"));
    const json* ours_base = Ours(RunPath("R5", esn::kContextNames[0], "pra"));
    for (std::size_t c = 0; c < esn::kContextNames.size(); ++c) {
      const json* paper = PaperValue(RunPath("R5", esn::kContextNames[c], "pra"));
      const json* ours = Ours(RunPath("R5", esn::kContextNames[c], "pra"));
      out_ << "| " << esn::kContextNames[c] << " | " << kContextDims[c] << "D | "
           << Format(paper, Kind::kPercent) << " | " << Format(ours, Kind::kPercent) << " | "
           << Difference(paper, ours, Kind::kPercent) << " | "
           << (c == 0 ? "-" : Difference(paper_base, paper, Kind::kPercent)) << " | "
           << (c == 0 ? "-" : Difference(ours_base, ours, Kind::kPercent)) << " |\n";
    }
    out_ << "\nTable 3: PRA per reservoir configuration, paper / ours (difference in pp).\n\n"
         << "| run | N | rho | alpha | lambda | ctx-no | ctx-act | ctx-dst | ctx-all |\n"
         << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const PaperEsnRun& run : Paper().esn_runs) {
      char head[160];
      std::snprintf(head, sizeof(head), "| %s | %d | %.2f | %.2f | %.0e |", run.run, run.n, run.rho,
                    run.alpha, run.lambda);
      out_ << head;
      for (const char* context : esn::kContextNames) {
        const json* paper = PaperValue(RunPath(run.run, context, "pra"));
        const json* ours = Ours(RunPath(run.run, context, "pra"));
        out_ << " " << Format(paper, Kind::kPercent) << " / " << Format(ours, Kind::kPercent);
        if (IsNumber(ours)) out_ << " (" << Difference(paper, ours, Kind::kPercent) << ")";
        out_ << " |";
      }
      out_ << "\n";
    }
    const json* runs = Ours("esn.runs");
    if (runs != nullptr && runs->is_array() && !runs->empty()) {
      out_ << "\nAll our runs:\n\n| run | N | rho | alpha | lambda | context | dims | train steps "
              "| test steps | PRA | time |\n"
           << "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
      for (const json& run : *runs) {
        auto field = [&](const char* key) {
          return run.is_object() && run.contains(key) ? &run[key] : nullptr;
        };
        out_ << "| " << Format(field("run"), Kind::kText) << " | "
             << Format(field("N"), Kind::kCount) << " | " << Format(field("rho"), Kind::kNumber)
             << " | " << Format(field("alpha"), Kind::kNumber) << " | "
             << Format(field("lambda"), Kind::kNumber) << " | "
             << Format(field("context"), Kind::kText) << " | "
             << Format(field("dims"), Kind::kCount) << " | "
             << Format(field("train_steps"), Kind::kCount) << " | "
             << Format(field("test_steps"), Kind::kCount) << " | "
             << Format(field("pra"), Kind::kPercent) << " | "
             << Format(field("seconds"), Kind::kSeconds) << " |\n";
      }
    }
    out_ << "\n";
    Figures("esn");
  }

  void SingleTrial() {
    out_ << "## Single-trial analysis (paper Figs. 4 and 5)\n\n";
    if (!Ran("single_trial")) return NotRun("single_trial");
    ComparisonHeader();
    out_ << "| trial index | - | " << Format(Ours("single_trial.trial"), Kind::kCount)
         << " | - |\n";
    out_ << "| action | " << Format(PaperValue("single_trial.action"), Kind::kText) << " | "
         << Format(Ours("single_trial.action"), Kind::kText) << " | |\n";
    ComparisonRow("timesteps on the A-SOM", "single_trial.steps", Kind::kCount);
    ComparisonRow("unique A-SOM neurons visited", "single_trial.unique_neurons", Kind::kCount);
    ComparisonRow("steps scored", "single_trial.evaluated_steps", Kind::kCount);
    ComparisonRow("ctx-no correct steps", "single_trial.ctx_no_correct", Kind::kCount);
    ComparisonRow("ctx-no accuracy", "single_trial.ctx_no_accuracy", Kind::kPercent);
    ComparisonRow("ctx-all correct steps", "single_trial.ctx_all_correct", Kind::kCount);
    ComparisonRow("ctx-all accuracy", "single_trial.ctx_all_accuracy", Kind::kPercent);
    out_ << "\n";
    Figures("single_trial");
  }

  void Throughput() {
    out_ << "## Throughput and scaling\n\n";
    const json* entries = Ours("throughput");
    if (entries == nullptr || !entries->is_array() || entries->empty()) return NotRun("throughput");
    // Columns: the thread counts measured, in the order they were measured.
    std::vector<std::string> stages;
    std::vector<int> thread_list;
    std::map<std::string, std::map<int, const json*>> by_stage;
    for (const json& entry : *entries) {
      if (!entry.is_object() || !entry.contains("stage") || !entry["stage"].is_string()) continue;
      const std::string stage = entry["stage"].get<std::string>();
      if (!by_stage.count(stage)) stages.push_back(stage);
      const int threads = entry.contains("threads") && entry["threads"].is_number_integer()
                              ? entry["threads"].get<int>()
                              : 0;
      if (std::find(thread_list.begin(), thread_list.end(), threads) == thread_list.end()) {
        thread_list.push_back(threads);
      }
      by_stage[stage][threads] = &entry;
    }
    out_ << "Medians over repetitions; compare only runs on the same machine.\n\n| stage | unit |";
    for (const int t : thread_list) out_ << " " << t << (t == 1 ? " thread |" : " threads |");
    out_ << " speed-up | repetitions |\n|---|---|";
    for (std::size_t i = 0; i < thread_list.size(); ++i) out_ << "---:|";
    out_ << "---:|---:|\n";
    for (const std::string& stage : stages) {
      const std::map<int, const json*>& measured = by_stage[stage];
      auto field = [&](int threads, const char* key) -> const json* {
        const auto it = measured.find(threads);
        return it != measured.end() && it->second->contains(key) ? &(*it->second)[key] : nullptr;
      };
      const json& first = *measured.begin()->second;
      out_ << "| " << stage << " | "
           << Format(first.contains("unit") ? &first["unit"] : nullptr, Kind::kText) << " |";
      for (const int t : thread_list)
        out_ << " " << Format(field(t, "value"), Kind::kNumber) << " |";
      const json* speedup = Ours("scaling." + stage);
      const std::string speedup_text = Format(speedup, Kind::kNumber);
      out_ << " " << (speedup_text == "-" ? speedup_text : speedup_text + "x") << " | "
           << Format(first.contains("repetitions") ? &first["repetitions"] : nullptr, Kind::kCount)
           << " |\n";
    }
    out_ << "\n";
    Figures("throughput");
  }

  void StageSeconds() {
    out_ << "## Stage times\n\n";
    const json* stages = Ours("stage_seconds");
    if (stages == nullptr || !stages->is_object() || stages->empty())
      return NotRun("stage_seconds");
    out_ << "| stage | wall time |\n|---|---:|\n";
    double total = 0.0;
    for (const auto& [stage, seconds] : stages->items()) {
      out_ << "| " << stage << " | " << Format(&seconds, Kind::kSeconds) << " |\n";
      if (seconds.is_number()) total += seconds.get<double>();
    }
    const json total_json = total;
    out_ << "| **sum** | " << Format(&total_json, Kind::kSeconds) << " |\n\n";
  }

  const json& results_;
  std::filesystem::path figures_dir_;
  std::string link_;
  std::ostringstream out_;
};

}  // namespace

const std::vector<ReportFigure>& ReportFigures() {
  static const std::vector<ReportFigure> figures = {
      {"features", "dendrogram.png", "Ward dendrogram of the 57 candidate features, cut at tau"},
      {"som", "a_som_phase.png", "A-SOM dominant phase per neuron (paper Fig. 2)"},
      {"som", "h_som_grasp.png", "H-SOM dominant grasp per neuron with purity (paper Fig. 3)"},
      {"som", "a_som_umatrix.png", "A-SOM U-matrix"},
      {"som", "h_som_umatrix.png", "H-SOM U-matrix"},
      {"som", "som_training.png", "Quantization and topographic error per epoch"},
      {"esn", "esn_pra.png", "PRA per reservoir configuration and context, ours and the paper's"},
      {"single_trial", "bmu_trajectory.png",
       "Single-trial BMU trajectory on the A-SOM (paper Fig. 4)"},
      {"single_trial", "phase_timeline.png",
       "Phase recognition timeline of the traced trial (paper Fig. 5)"},
      {"throughput", "scaling.png", "Speed-up at 2 threads over 1 thread per stage"},
  };
  return figures;
}

std::string RenderReportMarkdown(const json& results, const std::filesystem::path& figures_dir,
                                 const std::string& figures_link) {
  return Writer(results, figures_dir, figures_link).Render();
}

std::vector<std::filesystem::path> RenderResultsFigures(const json& results,
                                                        const std::filesystem::path& figures_dir) {
  std::vector<std::filesystem::path> written;
  // PRA per run (groups) and context: ours and, where the paper has the run, the paper's.
  const json* runs = Lookup(results, "esn.runs");
  if (runs != nullptr && runs->is_array() && !runs->empty()) {
    std::vector<std::string> run_names;
    for (const json& run : *runs) {
      if (!run.is_object() || !run.contains("run") || !run["run"].is_string()) continue;
      const std::string name = run["run"].get<std::string>();
      if (std::find(run_names.begin(), run_names.end(), name) == run_names.end())
        run_names.push_back(name);
    }
    BarChartFigure chart;
    chart.title = "Phase recognition accuracy per run and context";
    chart.y_label = "PRA (%)";
    chart.groups = run_names;
    chart.y_max = 100.0;
    chart.value_labels = run_names.size() <= 5;
    double lowest = 100.0;
    for (const char* const& context : esn::kContextNames) {
      for (int source = 0; source < 2; ++source) {
        const json& doc = source == 0 ? results : PaperAsResults();
        std::vector<double> values;
        bool any = false;
        for (const std::string& run : run_names) {
          const json* pra = Lookup(doc, "esn.runs[run=" + run + ",context=" + context + "].pra");
          values.push_back(IsNumber(pra) ? 100.0 * pra->get<double>() : 0.0);
          any = any || IsNumber(pra);
        }
        if (!any) continue;
        chart.series_names.push_back(std::string(context) + (source == 0 ? " ours" : " paper"));
        chart.values.push_back(values);
        // Tableau pairs: ours in the strong colour, the paper's in its light partner.
        const int c = static_cast<int>(&context - &esn::kContextNames[0]);
        chart.series_colors.push_back(PhasePalette()[2 * c + source]);
        for (double v : values) {
          if (v > 0.0) lowest = std::min(lowest, v);
        }
      }
    }
    if (!chart.values.empty()) {
      // Start the axis below the lowest bar so differences of tenths of a point show.
      chart.y_min = std::max(0.0, std::floor((lowest - 5.0) / 10.0) * 10.0);
      chart.width = 1100;
      DrawBarChart(chart, figures_dir / "esn_pra.png");
      written.push_back(figures_dir / "esn_pra.png");
    }
  }
  const json* scaling = Lookup(results, "scaling");
  if (scaling != nullptr && scaling->is_object() && !scaling->empty()) {
    BarChartFigure chart;
    chart.title = "Speed-up at 2 threads over 1 thread";
    chart.y_label = "throughput ratio";
    chart.series_names = {"1 thread", "2 threads"};
    chart.values = {{}, {}};
    chart.value_decimals = 2;
    for (const auto& [stage, value] : scaling->items()) {
      if (!value.is_number()) continue;
      chart.groups.push_back(stage);
      chart.values[0].push_back(1.0);
      chart.values[1].push_back(value.get<double>());
    }
    if (!chart.groups.empty()) {
      DrawBarChart(chart, figures_dir / "scaling.png");
      written.push_back(figures_dir / "scaling.png");
    }
  }
  return written;
}

std::filesystem::path WriteReportMarkdown(const json& results,
                                          const std::filesystem::path& out_dir) {
  const std::filesystem::path path = out_dir / "report.md";
  WriteFileAtomically(path, RenderReportMarkdown(results, out_dir / "figures", "figures"));
  return path;
}

}  // namespace nicobench::report
