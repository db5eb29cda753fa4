#include "bench/report/report_markdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "bench/report/figures_charts.h"
#include "bench/report/palette.h"
#include "bench/report/paper_values.h"
#include "bench/report/results_schema.h"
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

// A field as JSON (null when empty), so that one formatter serves every field type.
template <typename T>
json Value(const Field<T>& field) {
  return field.has_value() ? json(*field) : json();
}

// `field` of `section`, or null.
template <typename S, typename T>
json Value(const Field<S>& section, Field<T> S::*field) {
  return section.has_value() ? Value((*section).*field) : json();
}

// The one entry of `runs` with this run and context; nullptr when there is none or several.
const EsnRunEntry* FindRun(const Results& results, const std::string& run,
                           const std::string& context) {
  if (!results.esn || !results.esn->runs) return nullptr;
  const EsnRunEntry* found = nullptr;
  for (const EsnRunEntry& entry : *results.esn->runs) {
    if (entry.run != run || entry.context != context) continue;
    if (found != nullptr) return nullptr;  // ambiguous: treat as absent
    found = &entry;
  }
  return found;
}

json RunValue(const Results& results, const std::string& run, const std::string& context,
              Field<double> EsnRunEntry::*field) {
  const EsnRunEntry* entry = FindRun(results, run, context);
  return entry != nullptr ? Value(entry->*field) : json();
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
      if (std::abs(v) < 1e15 && v == std::floor(v)) return Grouped(std::llround(v));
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
  Writer(Results results, const std::filesystem::path& figures_dir, std::string link)
      : ours_(std::move(results)), figures_dir_(figures_dir), link_(std::move(link)) {}

  std::string Render() {
    Header();
    Dataset();
    Features();
    Som();
    Esn();
    SingleTrial();
    Prediction();
    Throughput();
    StageSeconds();
    return out_.str();
  }

 private:
  void NotRun(const char* stage) {
    out_ << "_not run_ (no `" << stage << "` section in results.json)\n\n";
  }

  void ComparisonHeader() {
    out_ << "| quantity | paper | ours | difference |\n|---|---:|---:|---:|\n";
  }
  void ComparisonRow(const std::string& label, const json& paper, const json& ours, Kind kind) {
    out_ << "| " << label << " | " << Format(&paper, kind) << " | " << Format(&ours, kind)
         << " | " << Difference(&paper, &ours, kind) << " |\n";
  }
  // The row of one field of a section, paper beside ours.
  template <typename S, typename T>
  void ComparisonRow(const std::string& label, Field<S> Results::*section, Field<T> S::*field,
                     Kind kind) {
    ComparisonRow(label, Value(PaperResults().*section, field), Value(ours_.*section, field), kind);
  }
  void OursRow(const std::string& label, const json& ours, Kind kind) {
    out_ << "| " << label << " | - | " << Format(&ours, kind) << " | - |\n";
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
    if (!ours_.meta) {
      out_ << "_no `meta` section: run provenance unknown_\n\n";
      return;
    }
    const MetaSection& meta = *ours_.meta;
    out_ << "| run | |\n|---|---|\n";
    const std::pair<const char*, json> rows[] = {{"commit", Value(meta.git_commit)},
                                                 {"seed", Value(meta.seed)},
                                                 {"threads", Value(meta.threads)},
                                                 {"machine", Value(meta.machine)},
                                                 {"created (UTC)", Value(meta.created_utc)}};
    for (const auto& [label, value] : rows)
      out_ << "| " << label << " | " << Format(&value, Kind::kText) << " |\n";
    const json wall = Value(meta.wall_seconds);
    out_ << "| wall time | " << Format(&wall, Kind::kSeconds) << " |\n";
    if (meta.config.has_value() && !meta.config->is_null()) {
      const json& config = *meta.config;
      out_ << "| config | `" << (config.is_string() ? config.get<std::string>() : config.dump())
           << "` |\n";
    }
    out_ << "\n";
  }

  void Dataset() {
    out_ << "## Dataset\n\n";
    if (!ours_.dataset) return NotRun("dataset");
    using S = DatasetSection;
    constexpr auto kSection = &Results::dataset;
    ComparisonHeader();
    ComparisonRow("trials", kSection, &S::trials, Kind::kCount);
    ComparisonRow("frames", kSection, &S::frames, Kind::kCount);
    ComparisonRow("mean frames per trial", kSection, &S::mean_frames_per_trial, Kind::kCount);
    ComparisonRow("variables per frame", kSection, &S::variables, Kind::kCount);
    ComparisonRow("actions", kSection, &S::actions, Kind::kCount);
    ComparisonRow("phase labels", kSection, &S::phases, Kind::kCount);
    OursRow("generation time", Value(ours_.dataset->generation_seconds), Kind::kSeconds);
    OursRow("simulated frames per second", Value(ours_.dataset->frames_per_second),
            Kind::kNumber);
    out_ << "\n";
    const auto& retries = ours_.dataset->retries_by_cause;
    if (retries.has_value() && !retries->empty()) {
      out_ << "Retried trials by cause: ";
      bool first = true;
      for (const auto& [cause, count] : *retries) {
        const json value = count;
        out_ << (first ? "" : ", ") << cause << " " << Format(&value, Kind::kCount);
        first = false;
      }
      out_ << ".\n\n";
    } else if (retries.has_value()) {
      out_ << "No trial needed a retry.\n\n";
    }
  }

  void Features() {
    out_ << "## Feature selection and windows\n\n";
    if (!ours_.features && !ours_.windows) return NotRun("features");
    using F = FeaturesSection;
    using W = WindowsSection;
    ComparisonHeader();
    ComparisonRow("candidate features (after Stage-1 exclusion)", &Results::features,
                  &F::candidates, Kind::kCount);
    ComparisonRow("cut height tau", &Results::features, &F::tau, Kind::kNumber);
    ComparisonRow("features kept by our cut", &Results::features, &F::selected, Kind::kCount);
    ComparisonRow("arm features kept by our cut", &Results::features, &F::arm, Kind::kCount);
    ComparisonRow("hand features kept by our cut", &Results::features, &F::hand, Kind::kCount);
    ComparisonRow("windows per action", &Results::windows, &W::per_action, Kind::kCount);
    ComparisonRow("windows in total", &Results::windows, &W::total, Kind::kCount);
    out_ << "\n";
    if (!ours_.features) return Figures("features");
    const FeaturesSection& features = *ours_.features;
    if (features.selection.has_value()) {
      out_ << "The SOMs and ESNs use the `" << *features.selection
           << "` selection (`cut`: our cut at tau; `paper`: the paper's 22 features, "
              "datasets/FORMAT.md).\n\n";
    }
    for (const auto& [label, names] :
         {std::pair<const char*, const Field<std::vector<std::string>>*>{
              "Arm features kept by our cut", &features.arm_names},
          {"Hand features kept by our cut", &features.hand_names},
          {"A-SOM input", &features.som_arm_names},
          {"H-SOM input", &features.som_hand_names}}) {
      if (!names->has_value()) continue;
      out_ << label << ": ";
      for (std::size_t i = 0; i < (*names)->size(); ++i)
        out_ << (i ? ", " : "") << "`" << (**names)[i] << "`";
      out_ << ".\n\n";
    }
    Figures("features");
  }

  void Som() {
    out_ << "## Self-Organising Maps (paper Table 1)\n\n";
    if (!ours_.som) return NotRun("som");
    out_ << "| SOM | quantity | paper | ours | difference |\n|---|---|---:|---:|---:|\n";
    const Field<SomMapSection> SomSection::*maps[] = {&SomSection::arm, &SomSection::hand};
    for (const auto map : maps) {
      const char* name = map == &SomSection::arm ? "A-SOM" : "H-SOM";
      const Field<SomMapSection>& paper = (*PaperResults().som).*map;
      const Field<SomMapSection>& ours = (*ours_.som).*map;
      auto grid = [](const Field<SomMapSection>& m) {
        const json rows = Value(m, &SomMapSection::rows);
        const json cols = Value(m, &SomMapSection::cols);
        return IsNumber(&rows) && IsNumber(&cols)
                   ? Format(&rows, Kind::kCount) + " x " + Format(&cols, Kind::kCount)
                   : std::string("-");
      };
      out_ << "| " << name << " | grid | " << grid(paper) << " | " << grid(ours) << " | |\n";
      const std::pair<const char*, Field<double> SomMapSection::*> metrics[] = {
          {"active neurons", &SomMapSection::active},
          {"phase purity", &SomMapSection::phase_purity},
          {"action purity", &SomMapSection::action_purity},
          {"grasp purity", &SomMapSection::grasp_purity}};
      for (const auto& [label, field] : metrics) {
        const json p = Value(paper, field);
        const json o = Value(ours, field);
        out_ << "| " << name << " | " << label << " | " << Format(&p, Kind::kPercent) << " | "
             << Format(&o, Kind::kPercent) << " | " << Difference(&p, &o, Kind::kPercent)
             << " |\n";
      }
      const json qe = Value(ours, &SomMapSection::quantization_error);
      const json te = Value(ours, &SomMapSection::topographic_error);
      const json seconds = Value(ours, &SomMapSection::train_seconds);
      out_ << "| " << name << " | quantization error | - | " << Format(&qe, Kind::kNumber)
           << " | |\n";
      out_ << "| " << name << " | topographic error | - | " << Format(&te, Kind::kPercent)
           << " | |\n";
      out_ << "| " << name << " | training time | - | " << Format(&seconds, Kind::kSeconds)
           << " | |\n";
    }
    out_ << "\n";
    const auto& search = ours_.som->grid_search;
    if (search.has_value() && !search->empty()) {
      out_ << "Grid search:\n\n| map | grid | active | phase | action | grasp | QE | TE "
              "|\n|---|---|---:|---:|---:|---:|---:|---:|\n";
      for (const SomMapSection& entry : *search) {
        const json cells[] = {Value(entry.map),           Value(entry.rows),
                              Value(entry.cols),          Value(entry.active),
                              Value(entry.phase_purity),  Value(entry.action_purity),
                              Value(entry.grasp_purity),  Value(entry.quantization_error),
                              Value(entry.topographic_error)};
        out_ << "| " << Format(&cells[0], Kind::kText) << " | " << Format(&cells[1], Kind::kCount)
             << " x " << Format(&cells[2], Kind::kCount) << " | "
             << Format(&cells[3], Kind::kPercent) << " | " << Format(&cells[4], Kind::kPercent)
             << " | " << Format(&cells[5], Kind::kPercent) << " | "
             << Format(&cells[6], Kind::kPercent) << " | " << Format(&cells[7], Kind::kNumber)
             << " | " << Format(&cells[8], Kind::kPercent) << " |\n";
      }
      out_ << "\n";
    }
    Figures("som");
  }

  void Esn() {
    out_ << "## Phase recognition with the ESN (paper Tables 2 and 3)\n\n";
    if (!ours_.esn) return NotRun("esn");
    const std::string base = esn::kContextNames[0];
    ComparisonHeader();
    ComparisonRow("training trials", &Results::esn, &EsnSection::train_trials, Kind::kCount);
    ComparisonRow("test trials", &Results::esn, &EsnSection::test_trials, Kind::kCount);
    auto train_steps = [&](const Results& results) {
      const EsnRunEntry* entry = FindRun(results, "R5", base);
      return entry != nullptr ? Value(entry->train_steps) : json();
    };
    ComparisonRow("training steps after warm-up", train_steps(PaperResults()), train_steps(ours_),
                  Kind::kCount);
    out_ << "\nTable 2: PRA of R5 (N = 300, rho = 0.99, alpha = 0.50, lambda = 1e-4) per "
            "context.\n\n"
         << "| config | dims | paper PRA | our PRA | difference | paper gain | our gain |\n"
         << "|---|---:|---:|---:|---:|---:|---:|\n";
    const json paper_base = RunValue(PaperResults(), "R5", base, &EsnRunEntry::pra);
    const json ours_base = RunValue(ours_, "R5", base, &EsnRunEntry::pra);
    for (std::size_t c = 0; c < esn::kContextNames.size(); ++c) {
      const json paper = RunValue(PaperResults(), "R5", esn::kContextNames[c], &EsnRunEntry::pra);
      const json ours = RunValue(ours_, "R5", esn::kContextNames[c], &EsnRunEntry::pra);
      out_ << "| " << esn::kContextNames[c] << " | " << kContextDims[c] << "D | "
           << Format(&paper, Kind::kPercent) << " | " << Format(&ours, Kind::kPercent) << " | "
           << Difference(&paper, &ours, Kind::kPercent) << " | "
           << (c == 0 ? "-" : Difference(&paper_base, &paper, Kind::kPercent)) << " | "
           << (c == 0 ? "-" : Difference(&ours_base, &ours, Kind::kPercent)) << " |\n";
    }
    out_ << "\nTable 3: PRA per reservoir configuration, paper / ours (difference in pp).\n\n"
         << "| run | N | rho | alpha | lambda | ctx-no | ctx-act | ctx-dst | ctx-all |\n"
         << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const PaperEsnRun& run : report::Paper().esn_runs) {
      char head[160];
      std::snprintf(head, sizeof(head), "| %s | %d | %.2f | %.2f | %.0e |", run.run, run.n, run.rho,
                    run.alpha, run.lambda);
      out_ << head;
      for (const char* context : esn::kContextNames) {
        const json paper = RunValue(PaperResults(), run.run, context, &EsnRunEntry::pra);
        const json ours = RunValue(ours_, run.run, context, &EsnRunEntry::pra);
        out_ << " " << Format(&paper, Kind::kPercent) << " / " << Format(&ours, Kind::kPercent);
        if (IsNumber(&ours)) out_ << " (" << Difference(&paper, &ours, Kind::kPercent) << ")";
        out_ << " |";
      }
      out_ << "\n";
    }
    const auto& runs = ours_.esn->runs;
    if (runs.has_value() && !runs->empty()) {
      out_ << "\nAll our runs:\n\n| run | N | rho | alpha | lambda | context | dims | train steps "
              "| test steps | PRA | time |\n"
           << "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
      for (const EsnRunEntry& run : *runs) {
        const std::pair<json, Kind> cells[] = {
            {Value(run.run), Kind::kText},           {Value(run.N), Kind::kCount},
            {Value(run.rho), Kind::kNumber},         {Value(run.alpha), Kind::kNumber},
            {Value(run.lambda), Kind::kNumber},      {Value(run.context), Kind::kText},
            {Value(run.dims), Kind::kCount},         {Value(run.train_steps), Kind::kCount},
            {Value(run.test_steps), Kind::kCount},   {Value(run.pra), Kind::kPercent},
            {Value(run.seconds), Kind::kSeconds}};
        out_ << "|";
        for (const auto& [value, kind] : cells) out_ << " " << Format(&value, kind) << " |";
        out_ << "\n";
      }
    }
    out_ << "\n";
    Figures("esn");
  }

  void SingleTrial() {
    out_ << "## Single-trial analysis (paper Figs. 4 and 5)\n\n";
    if (!ours_.single_trial) return NotRun("single_trial");
    using S = SingleTrialSection;
    constexpr auto kSection = &Results::single_trial;
    ComparisonHeader();
    const json trial = Value(ours_.single_trial->trial);
    out_ << "| trial index | - | " << Format(&trial, Kind::kCount) << " | - |\n";
    const json paper_action = Value(PaperResults().single_trial, &S::action);
    const json ours_action = Value(ours_.single_trial->action);
    out_ << "| action | " << Format(&paper_action, Kind::kText) << " | "
         << Format(&ours_action, Kind::kText) << " | |\n";
    ComparisonRow("timesteps on the A-SOM", kSection, &S::steps, Kind::kCount);
    ComparisonRow("unique A-SOM neurons visited", kSection, &S::unique_neurons, Kind::kCount);
    ComparisonRow("steps scored", kSection, &S::evaluated_steps, Kind::kCount);
    ComparisonRow("ctx-no correct steps", kSection, &S::ctx_no_correct, Kind::kCount);
    ComparisonRow("ctx-no accuracy", kSection, &S::ctx_no_accuracy, Kind::kPercent);
    ComparisonRow("ctx-all correct steps", kSection, &S::ctx_all_correct, Kind::kCount);
    ComparisonRow("ctx-all accuracy", kSection, &S::ctx_all_accuracy, Kind::kPercent);
    out_ << "\n";
    Figures("single_trial");
  }

  // The entry of `method` at horizon h, or nullptr.
  static const PredictionHorizonEntry* FindHorizon(const PredictionRunEntry& run, int h,
                                                   const std::string& method) {
    if (!run.horizons) return nullptr;
    for (const PredictionHorizonEntry& e : *run.horizons) {
      if (e.h == h && e.method == method) return &e;
    }
    return nullptr;
  }

  void Prediction() {
    out_ << "## Next-primitive prediction and imagination (the paper's future work)\n\n";
    if (!ours_.prediction || !ours_.prediction->runs) return NotRun("prediction");
    const PredictionSection& p = *ours_.prediction;
    const json horizon = Value(p.horizon);
    out_ << "A ridge readout of the reservoir state (and the current input) predicts both "
            "maps' BMU weight vectors at t+1..t+"
         << Format(&horizon, Kind::kCount)
         << " (steps of the ESN stride); the predicted BMU is the nearest neuron. Beside it: "
            "persistence (BMU(t+h) = BMU(t)) and a first-order Markov chain of BMU transitions "
            "counted on the training trials. \"support\" is the same readout's vector snapped "
            "instead to the nearest of the neurons that chain reaches from the current BMU in h "
            "steps (plus the current BMU). Top-1 is the share of test steps whose predicted "
            "BMU is the true one; phase is the predicted BMUs' dominant phase against the true "
            "phase at t+h.\n\n";
    const std::vector<std::string> methods = {"model", "model_support", "persistence", "markov"};
    for (const char* shown : {"R5", "R9"}) {
      for (const PredictionRunEntry& run : *p.runs) {
        if (run.run != shown || !run.horizons) continue;
        const json n = Value(run.N);
        out_ << "**" << shown << " " << run.context.value_or("?")
             << "** (N = " << Format(&n, Kind::kCount) << ")\n\n"
             << "| h | A-SOM top-1 | support | persistence | Markov | H-SOM top-1 | support | "
                "persistence | Markov | phase | support | persistence | Markov | RMSE (z) |\n"
             << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        for (int h = 1; h <= p.horizon.value_or(0); ++h) {
          out_ << "| " << h << " |";
          for (Field<double> PredictionHorizonEntry::*field :
               {&PredictionHorizonEntry::arm_top1, &PredictionHorizonEntry::hand_top1,
                &PredictionHorizonEntry::phase_accuracy}) {
            for (const std::string& method : methods) {
              const PredictionHorizonEntry* e = FindHorizon(run, h, method);
              const json v = e != nullptr ? Value(e->*field) : json();
              out_ << " " << Format(&v, Kind::kPercent) << " |";
            }
          }
          const PredictionHorizonEntry* e = FindHorizon(run, h, "model");
          const json rmse = e != nullptr ? Value(e->rmse) : json();
          out_ << " " << Format(&rmse, Kind::kNumber) << " |\n";
        }
        out_ << "\n";
      }
    }
    const json prefix = Value(p.imagine_prefix);
    out_ << "Imagination: from the warm-up plus " << Format(&prefix, Kind::kCount)
         << " observed steps of each test trial the ESN runs closed-loop (its predicted BMU "
            "vectors fed back, the context held) to the trial's end, once decoded to the "
            "nearest neurons (ESN) and once with the support decoder (support: the nearest of "
            "the neurons the chain reaches in one step from the BMUs fed back last); a greedy "
            "Markov rollout from the same prefix beside them. Means over the test trials.\n\n"
         << "| run | context | trials | imagined steps | steps until the first wrong phase, ESN "
            "| support | Markov | true phase sequence in order, ESN | support | Markov |\n"
         << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const PredictionRunEntry& run : *p.runs) {
      if (!run.imagination) continue;
      const ImaginationEntry& im = *run.imagination;
      const json trials = Value(im.trials), steps = Value(im.mean_imagined_steps),
                 esn_wrong = Value(im.esn_steps_until_wrong),
                 markov_wrong = Value(im.markov_steps_until_wrong),
                 esn_order = Value(im.esn_in_order_fraction),
                 markov_order = Value(im.markov_in_order_fraction),
                 support_wrong = Value(im.esn_support_steps_until_wrong),
                 support_order = Value(im.esn_support_in_order_fraction);
      out_ << "| " << run.run.value_or("?") << " | " << run.context.value_or("?") << " | "
           << Format(&trials, Kind::kCount) << " | " << Format(&steps, Kind::kNumber) << " | "
           << Format(&esn_wrong, Kind::kNumber) << " | " << Format(&support_wrong, Kind::kNumber)
           << " | " << Format(&markov_wrong, Kind::kNumber) << " | "
           << Format(&esn_order, Kind::kPercent) << " | " << Format(&support_order, Kind::kPercent)
           << " | " << Format(&markov_order, Kind::kPercent) << " |\n";
    }
    out_ << "\n";
    if (ours_.stage_seconds && ours_.stage_seconds->count("prediction") &&
        ours_.stage_seconds->count("esn") && ours_.stage_seconds->at("esn") > 0.0) {
      const double pred = ours_.stage_seconds->at("prediction");
      const double esn = ours_.stage_seconds->at("esn");
      char line[256];
      std::snprintf(line, sizeof line,
                    "Cost: the prediction stage took %.1f s, %.0f %% of the ESN stage's %.1f s "
                    "(wall time; the ESN stage's training pass also gathers the prediction "
                    "readout's sums).\n\n",
                    pred, 100.0 * pred / esn, esn);
      out_ << line;
    }
  }

  void Throughput() {
    out_ << "## Throughput and scaling\n\n";
    if (!ours_.throughput || ours_.throughput->empty()) return NotRun("throughput");
    // Columns: the thread counts measured, in the order they were measured.
    std::vector<std::string> stages;
    std::vector<int> thread_list;
    std::map<std::string, std::map<int, const ThroughputEntry*>> by_stage;
    for (const ThroughputEntry& entry : *ours_.throughput) {
      if (!entry.stage) continue;
      const std::string& stage = *entry.stage;
      if (!by_stage.count(stage)) stages.push_back(stage);
      const int threads = entry.threads.value_or(0);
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
      const std::map<int, const ThroughputEntry*>& measured = by_stage[stage];
      const ThroughputEntry& first = *measured.begin()->second;
      const json unit = Value(first.unit);
      out_ << "| " << stage << " | " << Format(&unit, Kind::kText) << " |";
      for (const int t : thread_list) {
        const auto it = measured.find(t);
        const json value = it != measured.end() ? Value(it->second->value) : json();
        out_ << " " << Format(&value, Kind::kNumber) << " |";
      }
      json speedup;
      if (ours_.scaling && ours_.scaling->count(stage)) speedup = ours_.scaling->at(stage);
      const std::string speedup_text = Format(&speedup, Kind::kNumber);
      const json repetitions = Value(first.repetitions);
      out_ << " " << (speedup_text == "-" ? speedup_text : speedup_text + "x") << " | "
           << Format(&repetitions, Kind::kCount) << " |\n";
    }
    out_ << "\n";
    if (ours_.throughput_config && ours_.throughput_config->slice) {
      const ThroughputConfig::Slice& slice = *ours_.throughput_config->slice;
      const json trials = Value(slice.trials), run = Value(slice.run_trials),
                 frames = Value(slice.frames), windows = Value(slice.windows);
      out_ << "Every stage but generate ran on the run's first " << Format(&trials, Kind::kCount)
           << " of " << Format(&run, Kind::kCount) << " trials (" << Format(&frames, Kind::kCount)
           << " frames, " << Format(&windows, Kind::kCount) << " SOM windows).\n\n";
    }
    Figures("throughput");
  }

  void StageSeconds() {
    out_ << "## Stage times\n\n";
    if (!ours_.stage_seconds || ours_.stage_seconds->empty()) return NotRun("stage_seconds");
    // CPU time beside the wall time: on a shared machine the wall time also carries the load.
    const bool cpu = ours_.stage_cpu_seconds && !ours_.stage_cpu_seconds->empty();
    out_ << (cpu ? "| stage | wall time | CPU time |\n|---|---:|---:|\n"
                 : "| stage | wall time |\n|---|---:|\n");
    double total = 0.0, total_cpu = 0.0;
    for (const auto& [stage, seconds] : *ours_.stage_seconds) {
      const json value = seconds;
      out_ << "| " << stage << " | " << Format(&value, Kind::kSeconds);
      if (cpu) {
        const auto it = ours_.stage_cpu_seconds->find(stage);
        const json cpu_value = it != ours_.stage_cpu_seconds->end() ? json(it->second) : json();
        if (it != ours_.stage_cpu_seconds->end()) total_cpu += it->second;
        out_ << " | " << Format(&cpu_value, Kind::kSeconds);
      }
      out_ << " |\n";
      total += seconds;
    }
    const json total_json = total, total_cpu_json = total_cpu;
    out_ << "| **sum** | " << Format(&total_json, Kind::kSeconds);
    if (cpu) out_ << " | " << Format(&total_cpu_json, Kind::kSeconds);
    out_ << " |\n\n";
  }

  const Results ours_;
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
  return Writer(FromJson<Results>(results), figures_dir, figures_link).Render();
}

std::vector<std::filesystem::path> RenderResultsFigures(const json& document,
                                                        const std::filesystem::path& figures_dir) {
  const Results results = FromJson<Results>(document);
  std::vector<std::filesystem::path> written;
  // PRA per run (groups) and context: ours and, where the paper has the run, the paper's.
  if (results.esn && results.esn->runs && !results.esn->runs->empty()) {
    std::vector<std::string> run_names;
    for (const EsnRunEntry& run : *results.esn->runs) {
      if (!run.run) continue;
      if (std::find(run_names.begin(), run_names.end(), *run.run) == run_names.end())
        run_names.push_back(*run.run);
    }
    BarChartFigure chart;
    chart.title = "Phase recognition accuracy per run and context";
    chart.y_label = "PRA (%)";
    chart.groups = run_names;
    chart.y_max = 100.0;
    chart.value_labels = run_names.size() <= 5;
    double lowest = 100.0;
    for (std::size_t c = 0; c < esn::kContextNames.size(); ++c) {
      const char* context = esn::kContextNames[c];
      for (int source = 0; source < 2; ++source) {
        const Results& doc = source == 0 ? results : PaperResults();
        std::vector<double> values;
        bool any = false;
        for (const std::string& run : run_names) {
          const json pra = RunValue(doc, run, context, &EsnRunEntry::pra);
          values.push_back(IsNumber(&pra) ? 100.0 * pra.get<double>() : 0.0);
          any = any || IsNumber(&pra);
        }
        if (!any) continue;
        chart.series_names.push_back(std::string(context) + (source == 0 ? " ours" : " paper"));
        chart.values.push_back(values);
        // Tableau pairs: ours in the strong colour, the paper's in its light partner.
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
  if (results.scaling && !results.scaling->empty()) {
    BarChartFigure chart;
    chart.title = "Speed-up at 2 threads over 1 thread";
    chart.y_label = "throughput ratio";
    chart.series_names = {"1 thread", "2 threads"};
    chart.values = {{}, {}};
    chart.value_decimals = 2;
    for (const auto& [stage, value] : *results.scaling) {
      chart.groups.push_back(stage);
      chart.values[0].push_back(1.0);
      chart.values[1].push_back(value);
    }
    DrawBarChart(chart, figures_dir / "scaling.png");
    written.push_back(figures_dir / "scaling.png");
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
