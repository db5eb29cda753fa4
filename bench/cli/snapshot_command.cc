// nicobench snapshot: offscreen EGL snapshots of logged trial frames.
//
//   nicobench snapshot --dataset data/nico.h5 --trial 12 --frames phase-starts --camera side --out
//   snaps nicobench snapshot --dataset data/nico.h5 --trial 12 --sheet --out snaps
//
// Each chosen frame's logged state (arm and finger joint angles, object pose) is restored
// and rendered to DIR/trial<K>_<camera>_f<FFFF>.png; --sheet instead writes the trial's
// phase-start frames as one labelled contact sheet, DIR/trial<K>_<camera>_sheet.png.
// DIR/snapshot.json records the renderer (GL_RENDERER), camera, size and files.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/cli/field_options.h"
#include "bench/cli/subcommand.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/progress.h"
#include "datasets/dataset_io.h"
#include "sim/render/frame_state.h"
#include "sim/render/png_writer.h"
#include "sim/render/trial_snapshots.h"

namespace nicobench::cli {
namespace {

struct SnapshotArgs {
  std::string dataset;
  std::int64_t trial = -1;
  std::string frames = "phase-starts";
  std::string camera = "front";
  std::string eye;
  std::string look_at;
  std::string size = "640x480";
  int samples = 4;
  bool sheet = false;
  std::string out;
};

// "640x480" -> (640, 480).
std::pair<int, int> ParseSize(const std::string& text) {
  int width = 0;
  int height = 0;
  char x = 0;
  char rest = 0;
  const int n = std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest);
  NB_THROW_UNLESS(
      n == 3 && (x == 'x' || x == 'X') && width >= 16 && height >= 16 && width <= 8192 &&
          height <= 8192,
      "--size: expected WIDTHxHEIGHT with each in 16..8192 pixels (for example 640x480), got '"
          << text << "'");
  return {width, height};
}

// "0.4,-0.1,0.8" -> a point [m].
Eigen::Vector3d ParsePoint(const std::string& option, const std::string& text) {
  double v[3] = {0, 0, 0};
  char rest = 0;
  const int n = std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &rest);
  NB_THROW_UNLESS(
      n == 3, option << ": expected X,Y,Z in metres (world frame, for example 0.3,-0.1,0.6), got '"
                     << text << "'");
  return {v[0], v[1], v[2]};
}

std::string FrameFileName(std::int64_t trial, const std::string& camera, int frame) {
  char name[128];
  std::snprintf(name, sizeof(name), "trial%lld_%s_f%04d.png", static_cast<long long>(trial),
                camera.c_str(), frame);
  return name;
}

void RunSnapshot(const SnapshotArgs& args) {
  // Everything the user typed is checked before EGL is touched.
  const auto [width, height] = ParseSize(args.size);
  NB_THROW_UNLESS(args.samples >= 1 && args.samples <= 16,
                  "--samples: expected 1..16, got " << args.samples);
  NB_THROW_UNLESS(args.eye.empty() == args.look_at.empty(),
                  "--eye and --look-at: expected both or neither, got only "
                      << (args.eye.empty() ? "--look-at" : "--eye"));
  const sim::RobotModel& model = sim::DefaultRobotModel();
  render::Camera camera;
  std::string camera_name = args.camera;
  if (!args.eye.empty()) {
    camera = render::Camera::LookAt(ParsePoint("--eye", args.eye),
                                    ParsePoint("--look-at", args.look_at));
    camera_name = "free";
  } else {
    camera = render::WorkspaceCamera(model, args.camera);
  }
  NB_THROW_UNLESS(std::filesystem::is_regular_file(args.dataset),
                  "--dataset: expected an existing dataset file, got '" << args.dataset << "'");
  const Dataset dataset = ReadDataset(args.dataset);
  const std::int64_t position = render::FindTrial(dataset, args.trial, args.dataset);
  const std::vector<std::int32_t> phases = render::TrialPhases(dataset, position);
  const std::vector<int> frames = render::SelectFrames(args.frames, phases);
  render::TrialObject(dataset, position);  // an unknown object name fails here, before rendering

  const auto start = std::chrono::steady_clock::now();
  render::EglContext context;
  render::TrialSnapshots snapshots(context, model,
                                   {.width = width, .height = height, .samples = args.samples});
  const std::filesystem::path out(args.out);
  std::vector<std::string> files;
  if (args.sheet) {
    const std::string name =
        "trial" + std::to_string(args.trial) + "_" + camera_name + "_sheet.png";
    render::WritePng(snapshots.ContactSheet(dataset, position, camera, camera_name), out / name);
    files.push_back(name);
  } else {
    Progress progress("snapshot", static_cast<std::int64_t>(frames.size()), "frames");
    for (const int frame : frames) {
      const std::string name = FrameFileName(args.trial, camera_name, frame);
      render::WritePng(snapshots.RenderFrame(dataset, position, frame, camera), out / name);
      files.push_back(name);
      progress.Advance();
    }
    progress.Finish();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json manifest = {
      {"dataset", args.dataset},
      {"trial", args.trial},
      {"frames",
       args.sheet ? nlohmann::json(render::PhaseStartFrames(phases)) : nlohmann::json(frames)},
      {"sheet", args.sheet},
      {"camera",
       {{"name", camera_name},
        {"eye", {camera.eye.x(), camera.eye.y(), camera.eye.z()}},
        {"look_at", {camera.target.x(), camera.target.y(), camera.target.z()}},
        {"vertical_fov_deg", camera.vertical_fov_deg}}},
      {"width", width},
      {"height", height},
      {"samples", snapshots.renderer().samples()},
      {"gl_renderer", context.renderer()},
      {"gl_version", context.gl_version()},
      {"egl_platform", context.platform_name()},
      {"seconds", seconds},
      {"git_commit", GitCommit()},
      {"files", files},
  };
  WriteFileAtomically(out / "snapshot.json", manifest.dump(2) + "\n");
  std::ostringstream line;
  line.precision(3);
  line << "snapshot: wrote " << files.size() << " PNG file" << (files.size() == 1 ? "" : "s")
       << " to " << out.string() << " in " << seconds << " s (" << context.renderer() << ", EGL "
       << context.platform_name() << ")\n";
  std::cout << line.str();
}

}  // namespace

void AddSnapshotCommand(CLI::App& app, CommandContext& context) {
  (void)context;
  auto args = std::make_shared<SnapshotArgs>();
  CLI::App* sub =
      app.add_subcommand("snapshot", "render offscreen EGL snapshots of logged trial frames");
  sub->add_option("--dataset", args->dataset, "dataset file (HDF5) written by 'nicobench generate'")
      ->required();
  sub->add_option("--trial", args->trial, "trial index (the dataset's trial numbering)")
      ->required();
  sub->add_option("--frames", args->frames,
                  "which frames: all | phase-starts | a comma-separated list of frame numbers "
                  "within the trial")
      ->capture_default_str();
  std::string names;
  for (const std::string& n : render::CameraNames()) names += (names.empty() ? "" : " | ") + n;
  sub->add_option("--camera", args->camera, "named camera: " + names)->capture_default_str();
  sub->add_option("--eye", args->eye,
                  "free camera: eye position X,Y,Z [m, world frame] (with --look-at)");
  sub->add_option("--look-at", args->look_at,
                  "free camera: point looked at X,Y,Z [m, world frame] (with --eye)");
  sub->add_option("--size", args->size, "image size WIDTHxHEIGHT in pixels")->capture_default_str();
  sub->add_option("--samples", args->samples,
                  "multisample anti-aliasing samples per pixel (1 = off)")
      ->capture_default_str();
  sub->add_flag("--sheet", args->sheet,
                "write one labelled contact sheet of the trial's phase-start frames");
  sub->add_option("--out", args->out, "output directory")->required();
  sub->callback([args] {
    WithFieldOptions(
        {{"trial", "--trial"}, {"frames", "--frames"}, {"camera", "--camera"}, {"size", "--size"}},
        [&] { RunSnapshot(*args); });
  });
}

}  // namespace nicobench::cli
