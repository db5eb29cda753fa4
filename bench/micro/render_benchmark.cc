// Offscreen EGL snapshots at 640x480 of a robot-like scene of 40 primitives: the draw
// (with multisample resolve), the pixel readback, the PNG encode, and the whole snapshot
// (all three). llvmpipe renders with its own threads, hence real time; the CPU column
// of draw and snapshot is the whole process's CPU time (all of llvmpipe's threads).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "sim/render/camera.h"
#include "sim/render/egl_context.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/render/png_writer.h"
#include "sim/render/scene.h"

namespace {

using nicobench::render::Camera;
using nicobench::render::EglContext;
using nicobench::render::EglUnavailableError;
using nicobench::render::Image;
using nicobench::render::OffscreenRenderer;
using nicobench::render::Primitive;
using nicobench::render::Rgb;
using nicobench::render::Scene;

Eigen::Isometry3d Pose(double x, double y, double z, double angle_about_x = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(angle_about_x, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X;
}

// Table (top and 4 legs), torso, head, a 6-segment arm of capsules with joint spheres, a
// palm, 16 finger segments, a seat and a shoulder, and one object: 40 primitives.
Scene RobotLikeScene() {
  const Rgb body{0.75F, 0.75F, 0.72F}, arm{0.25F, 0.45F, 0.8F}, hand{0.95F, 0.6F, 0.2F};
  const Rgb table{0.55F, 0.42F, 0.3F}, object{0.85F, 0.15F, 0.15F};
  Scene scene;
  scene.Add(Primitive::Box({0.3, 0.5, 0.02}, Pose(0.45, 0, 0.68), table));
  for (double x : {0.2, 0.7}) {
    for (double y : {-0.45, 0.45})
      scene.Add(Primitive::Box({0.02, 0.02, 0.33}, Pose(x, y, 0.33), table));
  }
  scene.Add(Primitive::Box({0.08, 0.12, 0.2}, Pose(0, 0, 0.6), body));
  scene.Add(Primitive::Sphere(0.08, Pose(0, 0, 0.9), body));
  scene.Add(Primitive::Cylinder(0.03, 0.08, Pose(0, 0, 0.8), body));
  for (int i = 0; i < 6; ++i) {
    const double t = i / 5.0;
    scene.Add(Primitive::Capsule(
        0.025, 0.08, Pose(0.05 + 0.06 * i, -0.15, 0.75 - 0.01 * i, 1.2 + 0.1 * t), arm));
    scene.Add(Primitive::Sphere(0.03, Pose(0.05 + 0.06 * i, -0.15, 0.79 - 0.01 * i), arm));
  }
  scene.Add(Primitive::Box({0.035, 0.01, 0.04}, Pose(0.42, -0.15, 0.72), hand));
  for (int finger = 0; finger < 4; ++finger) {
    for (int segment = 0; segment < 3; ++segment) {
      scene.Add(Primitive::Capsule(
          0.006, 0.012, Pose(0.4 + 0.015 * finger, -0.15, 0.67 - 0.018 * segment), hand));
    }
  }
  for (int segment = 0; segment < 4; ++segment) {
    scene.Add(
        Primitive::Capsule(0.007, 0.015, Pose(0.45, -0.13 + 0.012 * segment, 0.7, 0.8), hand));
  }
  scene.Add(Primitive::Box({0.15, 0.2, 0.2}, Pose(-0.05, 0, 0.2), body));  // seat
  scene.Add(Primitive::Sphere(0.035, Pose(0.03, -0.12, 0.78), body));      // shoulder
  scene.Add(Primitive::Box({0.025, 0.025, 0.025}, Pose(0.42, -0.15, 0.725), object));
  return scene;
}

// One context per process; benchmarks skip with the reason where EGL is absent.
EglContext* Context(benchmark::State& state) {
  static std::unique_ptr<EglContext> context;
  static std::string error;
  if (context == nullptr && error.empty()) {
    try {
      context = std::make_unique<EglContext>();
    } catch (const EglUnavailableError& e) {
      error = e.what();
    }
  }
  if (context == nullptr) state.SkipWithError(error.c_str());
  if (context != nullptr) state.SetLabel(context->renderer());
  return context.get();
}

const Camera& BenchCamera() {
  static const Camera camera =
      nicobench::render::NamedCamera("over-the-shoulder", {0.35, -0.1, 0.72}, 1.3);
  return camera;
}

// Args: samples per pixel, primitives (40: the robot-like scene; 0: an empty scene, the
// fixed cost of clearing and resolving).
void BM_RenderDraw(benchmark::State& state) {
  EglContext* context = Context(state);
  if (context == nullptr) return;
  OffscreenRenderer renderer(
      *context, {.width = 640, .height = 480, .samples = static_cast<int>(state.range(0))});
  const Scene scene = state.range(1) == 0 ? Scene{} : RobotLikeScene();
  renderer.Draw(scene, BenchCamera());  // warm-up: shader compilation, first allocation
  for (auto _ : state) renderer.Draw(scene, BenchCamera());
  state.SetItemsProcessed(state.iterations());
  state.counters["primitives"] = static_cast<double>(scene.primitives.size());
  state.counters["samples"] = renderer.samples();
}
BENCHMARK(BM_RenderDraw)
    ->ArgsProduct({{4, 1}, {40, 0}})
    ->ArgNames({"samples", "primitives"})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_RenderReadBack(benchmark::State& state) {
  EglContext* context = Context(state);
  if (context == nullptr) return;
  OffscreenRenderer renderer(*context, {.width = 640, .height = 480});
  renderer.Draw(RobotLikeScene(), BenchCamera());
  Image image;
  renderer.ReadBack(&image);
  for (auto _ : state) {
    renderer.ReadBack(&image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(image.rgba.size()));
}
BENCHMARK(BM_RenderReadBack)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_PngEncode(benchmark::State& state) {
  EglContext* context = Context(state);
  if (context == nullptr) return;
  OffscreenRenderer renderer(*context, {.width = 640, .height = 480});
  const Image image = renderer.Render(RobotLikeScene(), BenchCamera());
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = nicobench::render::EncodePng(image).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_PngEncode)->UseRealTime()->Unit(benchmark::kMillisecond);

// The whole snapshot: draw, resolve, read back, encode (what `nicobench snapshot` does
// per frame, minus the file write).
void BM_Snapshot(benchmark::State& state) {
  EglContext* context = Context(state);
  if (context == nullptr) return;
  OffscreenRenderer renderer(*context, {.width = 640, .height = 480});
  const Scene scene = RobotLikeScene();
  Image image;
  renderer.Draw(scene, BenchCamera());
  for (auto _ : state) {
    renderer.Draw(scene, BenchCamera());
    renderer.ReadBack(&image);
    benchmark::DoNotOptimize(nicobench::render::EncodePng(image).size());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Snapshot)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
