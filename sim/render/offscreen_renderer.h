// Draws a Scene through a Camera into an offscreen OpenGL framebuffer and reads it back.
//
//   EglContext context;
//   OffscreenRenderer renderer(context, {.width = 640, .height = 480});
//   Image image = renderer.Render(scene, camera);
//
// OpenGL 3.3 core: unit meshes (box, sphere, cylinder; a capsule is a cylinder plus two
// spheres) are generated once, the round ones in three tessellations picked per primitive
// by its projected radius, and drawn per primitive with a model matrix; one
// directional light fixed to the camera (upper left, behind the viewer) plus ambient;
// a multisampled colour + depth framebuffer resolved with glBlitFramebuffer for
// anti-aliasing, then glReadPixels and a row flip. Rendering the same scene twice gives
// identical bytes on the same machine and driver.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "sim/render/camera.h"
#include "sim/render/egl_context.h"
#include "sim/render/image.h"
#include "sim/render/scene.h"

namespace nicobench::render {

struct RenderOptions {
  // Image size [pixels]. @pre 1 .. the driver's GL_MAX_RENDERBUFFER_SIZE.
  int width = 640;
  int height = 480;
  // Multisample anti-aliasing samples per pixel; clamped to the driver's GL_MAX_SAMPLES.
  // 1 disables anti-aliasing.
  int samples = 4;
  // Direction towards the light in camera coordinates (x right, y up, z towards the
  // viewer); normalised internally.
  Eigen::Vector3f light_direction_C{-0.45F, 0.65F, 0.6F};
  // Ambient and diffuse weights of the shading; specular adds a small highlight.
  float ambient = 0.38F;
  float diffuse = 0.62F;
  float specular = 0.12F;
};

class OffscreenRenderer {
 public:
  // Creates the shaders, unit meshes and framebuffers in `context` (made current).
  // @pre `context` outlives the renderer; both are used on one thread only.
  // @throws InputError for a size or sample count out of range.
  OffscreenRenderer(EglContext& context, const RenderOptions& options = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const { return options_.width; }
  int height() const { return options_.height; }
  // The sample count actually used (after clamping to GL_MAX_SAMPLES).
  int samples() const { return samples_; }

  // Reallocates the framebuffers for a new size. @throws InputError like the constructor.
  void Resize(int width, int height);

  // Draws and reads back: the finished image, width() x height(), top row first.
  // @throws InputError if the scene is invalid (Scene::Validate).
  Image Render(const Scene& scene, const Camera& camera);

  // The two halves of Render, separately timed by the benchmark: Draw issues the draw
  // calls and resolves the multisample buffer (ending with glFinish); ReadBack copies the
  // resolved pixels into `image` (resized as needed).
  void Draw(const Scene& scene, const Camera& camera);
  void ReadBack(Image* image);

 private:
  struct Gl;
  void AllocateFramebuffers();
  void ReleaseFramebuffers();

  EglContext& context_;
  RenderOptions options_;
  int samples_ = 1;
  std::unique_ptr<Gl> gl_;
};

}  // namespace nicobench::render
