// A headless OpenGL context through EGL: no window system, no display server, no GPU
// required. On this machine Mesa's llvmpipe provides OpenGL 4.5 core; on a machine with
// a GPU the same code gets the GPU's driver through the same EGL platforms.
//
//   EglContext context;                 // @throws EglUnavailableError
//   std::cout << context.renderer();    // "llvmpipe (LLVM 15.0.6, 256 bits)"
//   OffscreenRenderer renderer(context, 640, 480);
//
// Platform order: Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA), then the
// EGL device platform (EGL_PLATFORM_DEVICE_EXT, hardware devices before software ones).
// `eglGetDisplay(EGL_DEFAULT_DISPLAY)` is deliberately not used: Mesa's default platform
// is X11 and fails without a display. The environment variable NICOBENCH_EGL_PLATFORM
// (`surfaceless` or `device`) restricts the search to one platform, for testing.
#pragma once

#include <memory>
#include <string>

#include "core/common/check.h"

namespace nicobench::render {

// No usable EGL display or OpenGL 3.3 core context on this machine. Derives from
// InputError because it is a property of the environment the user runs in, not a bug:
// the CLI prints one "error: ..." line and exits 2.
class EglUnavailableError : public InputError {
 public:
  using InputError::InputError;
};

// Which EGL platform the display was opened on.
enum class EglPlatform { kSurfaceless, kDevice };

// RAII owner of an EGL display, an OpenGL 3.3+ core context and its current binding.
// The context is made current on the constructing thread (surfaceless: no default
// framebuffer, so render into a framebuffer object). OpenGL contexts are per thread:
// use the context and everything rendered with it on that thread only.
class EglContext {
 public:
  // Opens a display, binds the desktop OpenGL API, creates a 3.3+ core context and makes
  // it current. @throws EglUnavailableError with one line saying which step failed.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes this context current on the calling thread again (after another was current).
  // @throws EglUnavailableError if EGL refuses.
  void MakeCurrent();

  EglPlatform platform() const { return platform_; }
  // "surfaceless" or "device".
  std::string platform_name() const;
  // GL_RENDERER, GL_VENDOR and GL_VERSION of the context, for logs and result files.
  const std::string& renderer() const { return renderer_; }
  const std::string& vendor() const { return vendor_; }
  const std::string& gl_version() const { return gl_version_; }
  // EGL_VENDOR and EGL_VERSION of the display.
  const std::string& egl_vendor() const { return egl_vendor_; }
  const std::string& egl_version() const { return egl_version_; }
  // Largest multisample count for renderbuffers (GL_MAX_SAMPLES).
  int max_samples() const { return max_samples_; }

 private:
  struct Handles;
  std::unique_ptr<Handles> handles_;
  EglPlatform platform_ = EglPlatform::kSurfaceless;
  std::string renderer_;
  std::string vendor_;
  std::string gl_version_;
  std::string egl_vendor_;
  std::string egl_version_;
  int max_samples_ = 1;
};

}  // namespace nicobench::render
