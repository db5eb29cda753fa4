#include "sim/render/trial_snapshots.h"

#include <cstdio>
#include <sstream>

#include "core/common/check.h"
#include "datasets/labels.h"
#include "datasets/schema.h"
#include "sim/render/frame_state.h"
#include "sim/render/png_writer.h"

namespace nicobench::render {
namespace {

void CheckPosition(const Dataset& dataset, std::int64_t trial_position) {
  NB_THROW_UNLESS(trial_position >= 0 && trial_position < dataset.header.trial_count(),
                  "trial position: expected 0.." << dataset.header.trial_count() - 1 << ", got "
                                                 << trial_position);
}

std::string NameOr(const std::vector<std::string>& names, std::int64_t index) {
  if (index >= 0 && index < static_cast<std::int64_t>(names.size()))
    return names[static_cast<std::size_t>(index)];
  std::ostringstream out;
  out << '#' << index;
  return out.str();
}

}  // namespace

std::int64_t FindTrial(const Dataset& dataset, std::int64_t trial_index,
                       const std::string& dataset_name) {
  const std::vector<TrialRecord>& trials = dataset.header.trials;
  NB_THROW_UNLESS(!trials.empty(), dataset_name << ": expected at least one trial, got none");
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i].index == trial_index) return static_cast<std::int64_t>(i);
  }
  NB_THROW_UNLESS(false, "trial: expected a trial index of "
                             << dataset_name << " (" << trials.front().index << ".."
                             << trials.back().index << "), got " << trial_index);
  return -1;
}

const sim::ObjectSpec& TrialObject(const Dataset& dataset, std::int64_t trial_position) {
  CheckPosition(dataset, trial_position);
  const std::int32_t object =
      dataset.header.trials[static_cast<std::size_t>(trial_position)].object;
  NB_THROW_UNLESS(
      object >= 0 && object < static_cast<std::int32_t>(dataset.header.object_names.size()),
      "trial " << trial_position << ": object: expected an index into object_names, got "
               << object);
  return sim::ObjectByName(dataset.header.object_names[static_cast<std::size_t>(object)]);
}

std::vector<std::int32_t> TrialPhases(const Dataset& dataset, std::int64_t trial_position) {
  CheckPosition(dataset, trial_position);
  const TrialRecord& trial = dataset.header.trials[static_cast<std::size_t>(trial_position)];
  std::vector<std::int32_t> phases(static_cast<std::size_t>(trial.length));
  for (std::int64_t k = 0; k < trial.length; ++k)
    phases[static_cast<std::size_t>(k)] = dataset.phases[trial.start + k];
  return phases;
}

TrialSnapshots::TrialSnapshots(EglContext& context, const sim::RobotModel& model,
                               const RenderOptions& options)
    : model_(model), renderer_(context, options) {}

Image TrialSnapshots::RenderFrame(const Dataset& dataset, std::int64_t trial_position, int frame,
                                  const Camera& camera) {
  CheckPosition(dataset, trial_position);
  const TrialRecord& trial = dataset.header.trials[static_cast<std::size_t>(trial_position)];
  NB_THROW_UNLESS(frame >= 0 && frame < trial.length, "frame: expected 0.."
                                                          << trial.length - 1 << " within trial "
                                                          << trial.index << ", got " << frame);
  const float* row = dataset.frames.data() + (trial.start + frame) * kColumnCount;
  const RobotState state = StateFromFrame(std::span<const float>(row, kColumnCount),
                                          &TrialObject(dataset, trial_position));
  return renderer_.Render(BuildRobotScene(model_, state), camera);
}

std::string TrialSnapshots::SheetTitle(const Dataset& dataset, std::int64_t trial_position,
                                       const std::string& camera_name) {
  CheckPosition(dataset, trial_position);
  const TrialRecord& trial = dataset.header.trials[static_cast<std::size_t>(trial_position)];
  std::ostringstream out;
  out << "trial " << trial.index << ": " << NameOr(dataset.header.action_names, trial.action) << " "
      << NameOr(dataset.header.object_names, trial.object) << " ("
      << NameOr(dataset.header.grasp_names, trial.grasp) << " grasp), camera " << camera_name;
  return out.str();
}

Image TrialSnapshots::ContactSheet(const Dataset& dataset, std::int64_t trial_position,
                                   const Camera& camera, const std::string& camera_name) {
  const std::vector<std::int32_t> phases = TrialPhases(dataset, trial_position);
  NB_THROW_UNLESS(!phases.empty(),
                  "trial position " << trial_position << ": expected frames, got none");
  const TrialRecord& trial = dataset.header.trials[static_cast<std::size_t>(trial_position)];
  std::vector<ContactSheetPanel> panels;
  for (const int frame : PhaseStartFrames(phases)) {
    const double time = dataset.frames(trial.start + frame, col::kTime);
    char label[160];
    std::snprintf(
        label, sizeof(label), "%s  f%d  %.2f s",
        NameOr(dataset.header.phase_names, phases[static_cast<std::size_t>(frame)]).c_str(), frame,
        time);
    panels.push_back({RenderFrame(dataset, trial_position, frame, camera), label});
  }
  return ComposeContactSheet(panels, {.title = SheetTitle(dataset, trial_position, camera_name)});
}

std::vector<std::filesystem::path> WriteActionContactSheets(const Dataset& dataset,
                                                            const std::filesystem::path& out_dir,
                                                            const std::string& camera_name,
                                                            const RenderOptions& options) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const Camera camera = WorkspaceCamera(model, camera_name);
  EglContext context;
  TrialSnapshots snapshots(context, model, options);
  std::vector<std::filesystem::path> written;
  const std::int32_t actions = static_cast<std::int32_t>(dataset.header.action_names.size());
  for (std::int32_t action = 0; action < actions; ++action) {
    for (std::int64_t t = 0; t < dataset.header.trial_count(); ++t) {
      if (dataset.header.trials[static_cast<std::size_t>(t)].action != action) continue;
      const auto path =
          out_dir /
          ("sheet_" + dataset.header.action_names[static_cast<std::size_t>(action)] + ".png");
      WritePng(snapshots.ContactSheet(dataset, t, camera, camera_name), path);
      written.push_back(path);
      break;
    }
  }
  return written;
}

}  // namespace nicobench::render
