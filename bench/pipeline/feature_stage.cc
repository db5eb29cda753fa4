#include "bench/pipeline/feature_stage.h"

#include "datasets/paper_features.h"

#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "bench/pipeline/config_reader.h"
#include "bench/pipeline/stopwatch.h"
#include "bench/report/figures_dendrogram.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/input_file.h"
#include "core/common/output_file.h"
#include "datasets/schema.h"

namespace nicobench::pipeline {
namespace {

constexpr const char* kFormat = "nicobench.features";
constexpr int kVersion = 1;
constexpr const char* kRepresentativeRule =
    "in each flat cluster, the member with the highest mean |r| to the other members; "
    "ties: lowest candidate index; constant candidates are never chosen";

features::FeatureSide CoreSide(FeatureSide side) {
  switch (side) {
    case FeatureSide::kArm:
      return features::FeatureSide::kArm;
    case FeatureSide::kHand:
      return features::FeatureSide::kHand;
    case FeatureSide::kContext:
    case FeatureSide::kNone:
      break;
  }
  return features::FeatureSide::kContext;
}

std::vector<int> ColumnsOf(const FeatureAnalysis& analysis, const std::vector<int>& candidates) {
  std::vector<int> columns;
  for (int c : candidates) columns.push_back(analysis.candidate_columns[c]);
  return columns;
}

nlohmann::json MatrixRows(const MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json VectorJson(const VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

std::vector<std::string> NamesOf(const std::vector<int>& columns) {
  std::vector<std::string> names;
  for (int c : columns) names.push_back(Columns()[c].name);
  return names;
}

// One selected set ("arm" or "hand") from the "selected" object, checked against the schema.
void ReadSet(ConfigNode& selected, const std::string& key, std::vector<std::string>& names,
             std::vector<int>& columns) {
  const std::string names_path = selected.KeyPath(key);
  const std::string columns_key = key + "_columns";
  const std::string columns_path = selected.KeyPath(columns_key);
  NB_THROW_UNLESS(selected.Has(key), selected.source() << ": " << names_path << ": missing");
  NB_THROW_UNLESS(selected.Has(columns_key), selected.source()
                                                 << ": " << columns_path << ": missing");
  const nlohmann::json& name_list = selected.Raw(key);
  const nlohmann::json& column_list = selected.Raw(columns_key);
  NB_THROW_UNLESS(name_list.is_array() && !name_list.empty(),
                  selected.source()
                      << ": " << names_path << ": expected a non-empty array of column names");
  NB_THROW_UNLESS(column_list.is_array() && column_list.size() == name_list.size(),
                  selected.source() << ": " << columns_path << ": expected " << name_list.size()
                                    << " column indices");
  for (std::size_t i = 0; i < name_list.size(); ++i) {
    NB_THROW_UNLESS(name_list[i].is_string(),
                    selected.source() << ": " << names_path << "[" << i << "]: expected a string");
    NB_THROW_UNLESS(column_list[i].is_number_integer(), selected.source()
                                                            << ": " << columns_path << "[" << i
                                                            << "]: expected an integer");
    const std::string name = name_list[i].get<std::string>();
    const int column = column_list[i].get<int>();
    int expected = -1;
    for (int c = 0; c < kColumnCount; ++c) {
      if (Columns()[c].name == name) expected = c;
    }
    NB_THROW_UNLESS(expected >= 0, selected.source() << ": " << names_path << "[" << i
                                                     << "]: expected a dataset column name, got '"
                                                     << name << "'");
    NB_THROW_UNLESS(column == expected, selected.source()
                                            << ": " << columns_path << "[" << i
                                            << "]: expected the column index of '" << name << "' ("
                                            << expected << "), got " << column);
    NB_THROW_UNLESS(Columns()[column].stage1_candidate(),
                    selected.source() << ": " << names_path << "[" << i << "]: '" << name
                                      << "' is excluded by Stage 1");
    names.push_back(name);
    columns.push_back(column);
  }
}

}  // namespace

std::vector<int> FeatureAnalysis::ArmColumns() const { return ColumnsOf(*this, selection.arm); }
std::vector<int> FeatureAnalysis::HandColumns() const { return ColumnsOf(*this, selection.hand); }
std::vector<int> FeatureAnalysis::ContextColumns() const {
  return ColumnsOf(*this, selection.context);
}

FeatureAnalysis FeatureCandidates(const Parallelism& parallelism) {
  FeatureAnalysis analysis;
  analysis.threads = parallelism.num_threads();
  analysis.candidate_columns = Stage1Candidates();
  for (int column : analysis.candidate_columns) {
    const ColumnInfo& info = Columns()[column];
    analysis.candidate_names.push_back(info.name);
    analysis.candidate_sides.push_back(CoreSide(SideOf(info.group)));
  }
  return analysis;
}

void ClusterAndSelect(FeatureAnalysis* analysis, double tau) {
  const auto start = StageClock::now();
  analysis->linkage =
      features::WardLinkage(features::CorrelationDistance(analysis->correlation.r));
  analysis->linkage_seconds = SecondsSince(start);
  analysis->leaf_order = features::LeafOrder(analysis->linkage);
  analysis->selection = features::SelectFeatures(
      analysis->linkage, features::AbsoluteCorrelation(analysis->correlation.r),
      analysis->candidate_sides, tau, analysis->correlation.constant);
}

FeatureAnalysis AnalyseFeatures(ConstRef<MatrixXf> frames, double tau,
                                const Parallelism& parallelism) {
  NB_THROW_UNLESS(frames.rows() == kColumnCount, "features: frames: expected " << kColumnCount
                                                                               << " variables, got "
                                                                               << frames.rows());
  FeatureAnalysis analysis = FeatureCandidates(parallelism);
  const auto start = StageClock::now();
  analysis.correlation =
      features::PearsonCorrelation(frames, analysis.candidate_columns, parallelism);
  analysis.correlation_seconds = SecondsSince(start);
  ClusterAndSelect(&analysis, tau);
  return analysis;
}

FeatureSets FeatureSetsOf(const FeatureAnalysis& analysis) {
  FeatureSets sets;
  sets.tau = analysis.selection.tau;
  sets.arm_columns = analysis.ArmColumns();
  sets.hand_columns = analysis.HandColumns();
  for (int i : analysis.selection.arm) sets.arm_names.push_back(analysis.candidate_names[i]);
  for (int i : analysis.selection.hand) sets.hand_names.push_back(analysis.candidate_names[i]);
  return sets;
}

windowing::Windows WindowTrials(ConstRef<MatrixXf> frames, std::span<const std::int32_t> phases,
                                std::int64_t first_row, std::span<const TrialRecord> trials,
                                std::int32_t first_trial, const FeatureSets& sets,
                                const windowing::WindowParams& params,
                                const Parallelism& parallelism) {
  NB_THROW_UNLESS(!sets.arm_columns.empty(), "som inputs: arm features: expected at least 1");
  NB_THROW_UNLESS(!sets.hand_columns.empty(), "som inputs: hand features: expected at least 1");
  std::vector<int> rows = sets.arm_columns;
  rows.insert(rows.end(), sets.hand_columns.begin(), sets.hand_columns.end());

  const auto n_frames = static_cast<std::size_t>(frames.cols());
  std::vector<std::int64_t> starts, lengths;
  std::vector<std::int32_t> action(n_frames), grasp(n_frames);
  for (const TrialRecord& trial : trials) {
    const std::int64_t start = trial.start - first_row;
    starts.push_back(start);
    lengths.push_back(trial.length);
    NB_THROW_UNLESS(start >= 0 && start + trial.length <= static_cast<std::int64_t>(n_frames),
                    "som inputs: trial " << trial.index << ": frames outside the dataset");
    std::fill(action.begin() + start, action.begin() + start + trial.length, trial.action);
    std::fill(grasp.begin() + start, grasp.begin() + start + trial.length, trial.grasp);
  }
  windowing::Windows windows = windowing::MakeWindows(frames, rows, {starts, lengths},
                                                      {phases, action, grasp}, params, parallelism);
  for (std::int32_t& t : windows.trial) t += first_trial;
  return windows;
}

SomInputs SomInputsFromWindows(windowing::Windows all, const FeatureSets& sets,
                               const windowing::WindowParams& params, std::uint64_t seed) {
  NB_THROW_UNLESS(all.size() > 0, "som inputs: expected at least one trial of "
                                      << params.width << " frames or more, got none");
  SomInputs inputs;
  inputs.windows_before_stratification = all.size();
  for (std::int32_t a : all.action) {
    if (static_cast<std::size_t>(a) >= inputs.windows_per_action.size()) {
      inputs.windows_per_action.resize(static_cast<std::size_t>(a) + 1, 0);
    }
    ++inputs.windows_per_action[a];
  }
  const std::vector<Eigen::Index> kept = windowing::StratifyByAction(all.action, seed);
  inputs.windows = windowing::SelectWindows(all, kept);
  inputs.stratified_per_action.assign(inputs.windows_per_action.size(), 0);
  for (std::int32_t a : inputs.windows.action) ++inputs.stratified_per_action[a];
  StandardizeSomInputs(sets, &inputs);
  return inputs;
}

void StandardizeSomInputs(const FeatureSets& sets, SomInputs* inputs) {
  const auto n_arm = static_cast<Eigen::Index>(sets.arm_columns.size());
  const auto n_hand = static_cast<Eigen::Index>(sets.hand_columns.size());
  const WholeSequence whole(inputs->windows.size());
  const SequenceShare& share = inputs->share ? *inputs->share : whole;
  const MatrixXf& features = inputs->windows.features;
  inputs->arm_standardizer =
      windowing::Standardizer::Fit(features.topRows(n_arm), sets.arm_names, share);
  inputs->hand_standardizer =
      windowing::Standardizer::Fit(features.bottomRows(n_hand), sets.hand_names, share);
  inputs->arm = inputs->arm_standardizer->Transform(features.topRows(n_arm));
  inputs->hand = inputs->hand_standardizer->Transform(features.bottomRows(n_hand));
}

SomInputs PrepareSomInputs(const Dataset& dataset, const FeatureSets& sets,
                           const windowing::WindowParams& params, std::uint64_t seed,
                           const Parallelism& parallelism) {
  static_assert(std::is_same_v<Eigen::VectorXi::Scalar, std::int32_t>);
  const std::span<const std::int32_t> phase(dataset.phases.data(),
                                            static_cast<std::size_t>(dataset.phases.size()));
  return SomInputsFromWindows(WindowTrials(dataset.FrameColumns(), phase, 0, dataset.header.trials,
                                           0, sets, params, parallelism),
                              sets, params, seed);
}

nlohmann::json FeatureAnalysisToJson(const FeatureAnalysis& analysis, const std::string& dataset,
                                     const DatasetHeader& header, const SomInputs* som_inputs,
                                     const windowing::WindowParams& params, std::uint64_t seed) {
  const features::FeatureSelection& s = analysis.selection;
  nlohmann::json doc;
  doc["format"] = kFormat;
  doc["version"] = kVersion;
  doc["dataset"] = dataset;
  doc["frames"] = analysis.correlation.frames;
  doc["trials"] = header.trial_count();
  doc["threads"] = analysis.threads;
  doc["git_commit"] = GitCommit();
  doc["tau"] = s.tau;
  doc["seconds"] = {{"correlation", analysis.correlation_seconds},
                    {"linkage", analysis.linkage_seconds}};

  nlohmann::json candidates = nlohmann::json::array();
  for (std::size_t i = 0; i < analysis.candidate_columns.size(); ++i) {
    const ColumnInfo& info = Columns()[analysis.candidate_columns[i]];
    candidates.push_back({{"index", i},
                          {"column", analysis.candidate_columns[i]},
                          {"name", info.name},
                          {"group", std::string(ColumnGroupName(info.group))},
                          {"side", features::FeatureSideName(analysis.candidate_sides[i])},
                          {"mean", analysis.correlation.mean(static_cast<Eigen::Index>(i))},
                          {"std", analysis.correlation.stddev(static_cast<Eigen::Index>(i))},
                          {"constant", static_cast<bool>(analysis.correlation.constant[i])},
                          {"cluster", s.cluster_of[i]}});
  }
  doc["candidates"] = std::move(candidates);
  doc["R"] = MatrixRows(features::AbsoluteCorrelation(analysis.correlation.r));
  doc["r_signed"] = MatrixRows(analysis.correlation.r);
  doc["Z"] = MatrixRows(analysis.linkage.z);
  doc["leaf_order"] = analysis.leaf_order;

  nlohmann::json clusters = nlohmann::json::array();
  for (std::size_t c = 0; c < s.clusters.size(); ++c) {
    nlohmann::json rep =
        s.representative[c] >= 0 ? nlohmann::json(s.representative[c]) : nlohmann::json();
    clusters.push_back({{"members", s.clusters[c]}, {"representative", rep}});
  }
  doc["clusters"] = std::move(clusters);
  doc["representative_rule"] = kRepresentativeRule;

  const std::vector<int> arm = analysis.ArmColumns(), hand = analysis.HandColumns(),
                         context = analysis.ContextColumns();
  doc["selected"] = {{"arm", NamesOf(arm)}, {"hand", NamesOf(hand)}, {"context", NamesOf(context)},
                     {"arm_columns", arm},  {"hand_columns", hand},  {"context_columns", context}};
  doc["counts"] = {{"candidates", analysis.candidate_columns.size()},
                   {"clusters", s.clusters.size()},
                   {"selected", s.selected.size()},
                   {"arm", arm.size()},
                   {"hand", hand.size()},
                   {"context", context.size()}};

  if (som_inputs != nullptr) {
    doc["windowing"] = {{"width", params.width},
                        {"stride", params.stride},
                        {"seed", seed},
                        {"windows", som_inputs->windows_before_stratification},
                        {"windows_per_action", som_inputs->windows_per_action},
                        {"stratified_per_action", som_inputs->stratified_per_action},
                        {"stratified_windows", som_inputs->total_windows()},
                        {"arm",
                         {{"mean", VectorJson(som_inputs->arm_standardizer->mean())},
                          {"std", VectorJson(som_inputs->arm_standardizer->stddev())}}},
                        {"hand",
                         {{"mean", VectorJson(som_inputs->hand_standardizer->mean())},
                          {"std", VectorJson(som_inputs->hand_standardizer->stddev())}}}};
  }
  return doc;
}

void WriteFeaturesJson(const nlohmann::json& document, const std::filesystem::path& path) {
  WriteFileAtomically(path, document.dump(1) + "\n");
}

FeatureSets ParseFeatureSets(const std::string& text, const std::string& source) {
  ConfigNode root = ConfigNode::Parse(text, source);
  const std::string format = root.String("format", "");
  NB_THROW_UNLESS(format == kFormat,
                  source << ": format: expected \"" << kFormat << "\", got \"" << format << "\"");
  const long long version = root.Int("version", 0, 0, 1000000);
  NB_THROW_UNLESS(version == kVersion,
                  source << ": version: expected " << kVersion << ", got " << version);
  NB_THROW_UNLESS(root.Has("tau"), source << ": tau: missing");
  FeatureSets sets;
  sets.tau = root.Double("tau", 0.0, 0.0, 1e9);
  NB_THROW_UNLESS(root.Has("selected"), source << ": selected: missing");
  ConfigNode selected = root.Object("selected");
  ReadSet(selected, "arm", sets.arm_names, sets.arm_columns);
  ReadSet(selected, "hand", sets.hand_names, sets.hand_columns);
  return sets;
}

FeatureSets ReadFeatureSets(const std::filesystem::path& path) {
  return ParseFeatureSets(ReadInputFile(path, "a features.json"), path.string());
}

FeatureSets PaperFeatureSets(double tau) {
  FeatureSets sets;
  sets.tau = tau;
  sets.arm_columns = PaperArmColumns();
  sets.hand_columns = PaperHandColumns();
  for (int c : sets.arm_columns) sets.arm_names.push_back(Columns()[c].name);
  for (int c : sets.hand_columns) sets.hand_names.push_back(Columns()[c].name);
  return sets;
}

FeatureArtifacts FeatureStage::Run(const Dataset& dataset, const FeatureStageConfig& config,
                                   const Parallelism& parallelism) const {
  FeatureArtifacts out;
  out.config = config;
  out.analysis = AnalyseFeatures(dataset.FrameColumns(), config.tau, parallelism);
  out.sets = config.selection == FeatureSelectionMode::kPaper ? PaperFeatureSets(config.tau)
                                                              : FeatureSetsOf(out.analysis);
  out.som_inputs = PrepareSomInputs(dataset, out.sets, config.windows, config.seed, parallelism);
  return out;
}

void FeatureArtifacts::Write(const std::filesystem::path& dir, const std::string& dataset,
                             const DatasetHeader& header) const {
  nlohmann::json doc =
      FeatureAnalysisToJson(analysis, dataset, header, &som_inputs, config.windows, config.seed);
  if (config.selection == FeatureSelectionMode::kPaper) {
    doc["selection"] = FeatureSelectionModeName(config.selection);
    doc["cut_selected"] = doc["selected"];
    doc["selected"]["arm"] = sets.arm_names;
    doc["selected"]["hand"] = sets.hand_names;
    doc["selected"]["arm_columns"] = sets.arm_columns;
    doc["selected"]["hand_columns"] = sets.hand_columns;
  }
  WriteFeaturesJson(doc, dir / "features.json");
}

void DrawFeatureDendrogram(const nlohmann::json& doc, const std::filesystem::path& png_path) {
  report::DendrogramFigure figure;
  try {
    const nlohmann::json& z = doc.at("Z");
    figure.linkage.resize(static_cast<Eigen::Index>(z.size()), 4);
    for (std::size_t i = 0; i < z.size(); ++i) {
      for (int j = 0; j < 4; ++j) figure.linkage(i, j) = z.at(i).at(j).get<double>();
    }
    figure.tau = doc.at("tau").get<double>();
    std::set<std::string> kept;
    for (const char* side : {"arm", "hand", "context"}) {
      for (const auto& name : doc.at("selected").at(side)) kept.insert(name.get<std::string>());
    }
    for (const nlohmann::json& c : doc.at("candidates")) {
      figure.leaf_labels.push_back(c.at("name").get<std::string>());
      figure.leaf_clusters.push_back(c.at("cluster").get<int>());
      figure.selected.push_back(kept.count(figure.leaf_labels.back()) > 0);
    }
    figure.title = "Feature dendrogram: Ward on 1 - |r|, " + std::to_string(kept.size()) + " of " +
                   std::to_string(figure.leaf_labels.size()) + " kept at tau";
  } catch (const nlohmann::json::exception& e) {
    NB_THROW_UNLESS(false, "features.json: expected Z, tau, selected and candidates: " << e.what());
  }
  report::DrawDendrogram(figure, png_path);
}

}  // namespace nicobench::pipeline
