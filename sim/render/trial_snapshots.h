// Snapshots of logged trials: restore a dataset frame, render it, compose a trial's
// phase-start frames into a labelled contact sheet, and one sheet per action for
// `nicobench reproduce`.
//
//   EglContext context;
//   TrialSnapshots snapshots(context, DefaultRobotModel(), {.width = 640, .height = 480});
//   Image frame = snapshots.RenderFrame(dataset, trial_position, 42, camera);
//   Image sheet = snapshots.ContactSheet(dataset, trial_position, camera);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "datasets/dataset_io.h"
#include "sim/render/camera.h"
#include "sim/render/contact_sheet.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/render/robot_scene.h"

namespace nicobench::render {

// Position in dataset.header.trials of the trial whose TrialRecord::index is
// `trial_index`. @throws InputError naming the file's trial index range if absent.
std::int64_t FindTrial(const Dataset& dataset, std::int64_t trial_index,
                       const std::string& dataset_name);

// The trial's object in the simulator's catalogue (sim::AllObjects()), looked up by the
// name the file's object_names give the trial. @throws InputError if the name is unknown.
const sim::ObjectSpec& TrialObject(const Dataset& dataset, std::int64_t trial_position);

// The phase labels of one trial (its slice of dataset.phases).
std::vector<std::int32_t> TrialPhases(const Dataset& dataset, std::int64_t trial_position);

class TrialSnapshots {
 public:
  // @pre `context` and `model` outlive this object; one thread only (EGL).
  TrialSnapshots(EglContext& context, const sim::RobotModel& model,
                 const RenderOptions& options = {});

  // Renders frame `frame` (0-based within the trial) of the trial at `trial_position`.
  // @throws InputError if the position or frame is out of range, or the row is unusable.
  Image RenderFrame(const Dataset& dataset, std::int64_t trial_position, int frame,
                    const Camera& camera);

  // The trial's phase-start frames as one sheet: one panel per phase, labelled
  // "<phase name>  f<frame>  <time> s", titled with trial, action, object and grasp.
  Image ContactSheet(const Dataset& dataset, std::int64_t trial_position, const Camera& camera,
                     const std::string& camera_name);

  // The sheet's title line for a trial: "trial 12: pick cube_small (power), camera front".
  static std::string SheetTitle(const Dataset& dataset, std::int64_t trial_position,
                                const std::string& camera_name);

  OffscreenRenderer& renderer() { return renderer_; }

 private:
  const sim::RobotModel& model_;
  OffscreenRenderer renderer_;
};

// For each action present in the dataset, the contact sheet of its first trial, written
// to out_dir/sheet_<action>.png (atomically). Returns the files written, in action order.
// @throws EglUnavailableError without EGL, InputError for unusable data or paths.
std::vector<std::filesystem::path> WriteActionContactSheets(
    const Dataset& dataset, const std::filesystem::path& out_dir,
    const std::string& camera_name = "front",
    const RenderOptions& options = {.width = 400, .height = 300});

}  // namespace nicobench::render
