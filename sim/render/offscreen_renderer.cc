#include "sim/render/offscreen_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view_projection;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 v_normal_W;
out vec3 v_position_W;
void main() {
  v_normal_W = u_normal_matrix * a_normal;
  v_position_W = (u_model * vec4(a_position, 1.0)).xyz;
  gl_Position = u_model_view_projection * vec4(a_position, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal_W;
in vec3 v_position_W;
uniform vec3 u_colour;
uniform vec3 u_light_W;
uniform vec3 u_eye_W;
uniform vec3 u_weights;  // ambient, diffuse, specular
out vec4 f_colour;
void main() {
  vec3 n = normalize(v_normal_W);
  vec3 v = normalize(u_eye_W - v_position_W);
  // Back faces (seen through open geometry) are shaded as if facing the viewer.
  if (dot(n, v) < 0.0) n = -n;
  float lambert = max(dot(n, u_light_W), 0.0);
  vec3 h = normalize(u_light_W + v);
  float highlight = lambert > 0.0 ? pow(max(dot(n, h), 0.0), 32.0) : 0.0;
  vec3 c = u_colour * (u_weights.x + u_weights.y * lambert) + vec3(u_weights.z * highlight);
  f_colour = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

struct MeshRange {
  GLsizei index_count = 0;
  std::size_t index_offset = 0;  // in indices
};

// Interleaved position + normal vertices and triangle indices of the unit meshes.
struct MeshBuilder {
  std::vector<float> vertices;
  std::vector<GLuint> indices;

  GLuint AddVertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    const GLuint index = static_cast<GLuint>(vertices.size() / 6);
    vertices.insert(vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
    return index;
  }
  void AddTriangle(GLuint a, GLuint b, GLuint c) { indices.insert(indices.end(), {a, b, c}); }

  // Cube [-1, 1]^3 with flat face normals.
  MeshRange Box() {
    MeshRange range{0, indices.size()};
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign = -1; sign <= 1; sign += 2) {
        Eigen::Vector3f n = Eigen::Vector3f::Zero();
        n[axis] = static_cast<float>(sign);
        const Eigen::Vector3f u = Eigen::Vector3f::Unit((axis + 1) % 3);
        const Eigen::Vector3f w = Eigen::Vector3f::Unit((axis + 2) % 3);
        // Counter-clockwise seen from outside: (u x w) = n for sign +1.
        const Eigen::Vector3f a = n + (-u - w), b = n + (u - w), c = n + (u + w), d = n + (-u + w);
        const GLuint ia = AddVertex(a, n), ib = AddVertex(b, n), ic = AddVertex(c, n),
                     id = AddVertex(d, n);
        if (sign > 0) {
          AddTriangle(ia, ib, ic);
          AddTriangle(ia, ic, id);
        } else {
          AddTriangle(ia, ic, ib);
          AddTriangle(ia, id, ic);
        }
      }
    }
    range.index_count = static_cast<GLsizei>(indices.size() - range.index_offset);
    return range;
  }

  // Unit sphere, smooth normals.
  MeshRange Sphere(int stacks, int slices) {
    MeshRange range{0, indices.size()};
    const GLuint first = static_cast<GLuint>(vertices.size() / 6);
    for (int i = 0; i <= stacks; ++i) {
      const double theta = std::numbers::pi * i / stacks;
      for (int j = 0; j <= slices; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / slices;
        const Eigen::Vector3f p(static_cast<float>(std::sin(theta) * std::cos(phi)),
                                static_cast<float>(std::sin(theta) * std::sin(phi)),
                                static_cast<float>(std::cos(theta)));
        AddVertex(p, p);
      }
    }
    const GLuint row = static_cast<GLuint>(slices + 1);
    for (int i = 0; i < stacks; ++i) {
      for (int j = 0; j < slices; ++j) {
        const GLuint a = first + static_cast<GLuint>(i) * row + static_cast<GLuint>(j);
        const GLuint b = a + row;
        AddTriangle(a, b, a + 1);
        AddTriangle(a + 1, b, b + 1);
      }
    }
    range.index_count = static_cast<GLsizei>(indices.size() - range.index_offset);
    return range;
  }

  // Cylinder of radius 1 along z from -0.5 to 0.5 with flat caps.
  MeshRange Cylinder(int slices) {
    MeshRange range{0, indices.size()};
    const GLuint first = static_cast<GLuint>(vertices.size() / 6);
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / slices;
      const Eigen::Vector3f n(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)),
                              0.0F);
      AddVertex(n + Eigen::Vector3f(0, 0, -0.5F), n);
      AddVertex(n + Eigen::Vector3f(0, 0, 0.5F), n);
    }
    for (int j = 0; j < slices; ++j) {
      const GLuint a = first + 2 * static_cast<GLuint>(j);
      AddTriangle(a, a + 2, a + 1);
      AddTriangle(a + 1, a + 2, a + 3);
    }
    for (int sign = -1; sign <= 1; sign += 2) {
      const Eigen::Vector3f n(0, 0, static_cast<float>(sign));
      const GLuint centre = AddVertex(0.5F * n, n);
      for (int j = 0; j <= slices; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / slices;
        AddVertex(
            Eigen::Vector3f(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)),
                            0.5F * static_cast<float>(sign)),
            n);
      }
      for (int j = 0; j < slices; ++j) {
        const GLuint a = centre + 1 + static_cast<GLuint>(j);
        if (sign > 0) {
          AddTriangle(centre, a, a + 1);
        } else {
          AddTriangle(centre, a + 1, a);
        }
      }
    }
    range.index_count = static_cast<GLsizei>(indices.size() - range.index_offset);
    return range;
  }
};

GLuint CompileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw InternalError(std::string("render: shader compilation failed: ") + log);
  }
  return shader;
}

// Round meshes come in three tessellations, chosen per primitive by its projected radius:
// below kLodRadiusPx[0] pixels the coarsest, below kLodRadiusPx[1] the middle one. The
// silhouette then deviates from a true circle by at most about 0.3 pixel, while a scene
// of small finger capsules costs a fraction of the triangles (llvmpipe's time is mostly
// per triangle here).
constexpr std::array<int, 3> kLodSlices = {12, 20, 36};
constexpr std::array<double, 2> kLodRadiusPx = {8.0, 30.0};

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

}  // namespace

struct OffscreenRenderer::Gl {
  GLuint program = 0;
  GLint u_mvp = -1, u_model = -1, u_normal_matrix = -1, u_colour = -1, u_light = -1, u_eye = -1,
        u_weights = -1;
  GLuint vao = 0, vbo = 0, ebo = 0;
  MeshRange box;
  // Levels of detail, coarse to fine (see kLodRadiusPx).
  std::array<MeshRange, 3> sphere, cylinder;
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_colour = 0;
  std::vector<std::uint8_t> readback;
};

OffscreenRenderer::OffscreenRenderer(EglContext& context, const RenderOptions& options)
    : context_(context), options_(options), gl_(std::make_unique<Gl>()) {
  context_.MakeCurrent();
  NB_THROW_UNLESS(options.samples >= 1, "render samples: expected >= 1, got " << options.samples);
  samples_ = std::min(options.samples, context_.max_samples());

  const GLuint vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  gl_->program = glCreateProgram();
  glAttachShader(gl_->program, vs);
  glAttachShader(gl_->program, fs);
  glLinkProgram(gl_->program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = GL_FALSE;
  glGetProgramiv(gl_->program, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(gl_->program, sizeof(log), nullptr, log);
    throw InternalError(std::string("render: shader link failed: ") + log);
  }
  gl_->u_mvp = glGetUniformLocation(gl_->program, "u_model_view_projection");
  gl_->u_model = glGetUniformLocation(gl_->program, "u_model");
  gl_->u_normal_matrix = glGetUniformLocation(gl_->program, "u_normal_matrix");
  gl_->u_colour = glGetUniformLocation(gl_->program, "u_colour");
  gl_->u_light = glGetUniformLocation(gl_->program, "u_light_W");
  gl_->u_eye = glGetUniformLocation(gl_->program, "u_eye_W");
  gl_->u_weights = glGetUniformLocation(gl_->program, "u_weights");

  MeshBuilder meshes;
  gl_->box = meshes.Box();
  for (std::size_t lod = 0; lod < kLodSlices.size(); ++lod) {
    gl_->sphere[lod] = meshes.Sphere(kLodSlices[lod] / 2, kLodSlices[lod]);
    gl_->cylinder[lod] = meshes.Cylinder(kLodSlices[lod]);
  }
  glGenVertexArrays(1, &gl_->vao);
  glBindVertexArray(gl_->vao);
  glGenBuffers(1, &gl_->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gl_->vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(meshes.vertices.size() * sizeof(float)),
               meshes.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &gl_->ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gl_->ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(meshes.indices.size() * sizeof(GLuint)),
               meshes.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);

  AllocateFramebuffers();
  NB_DEMAND(glGetError() == GL_NO_ERROR);
}

OffscreenRenderer::~OffscreenRenderer() {
  context_.MakeCurrent();
  ReleaseFramebuffers();
  glDeleteBuffers(1, &gl_->ebo);
  glDeleteBuffers(1, &gl_->vbo);
  glDeleteVertexArrays(1, &gl_->vao);
  glDeleteProgram(gl_->program);
}

void OffscreenRenderer::AllocateFramebuffers() {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  NB_THROW_UNLESS(options_.width >= 1 && options_.height >= 1 && options_.width <= max_size &&
                      options_.height <= max_size,
                  "size: expected width and height in 1.."
                      << max_size << " pixels, got " << options_.width << "x" << options_.height);
  const GLsizei w = options_.width;
  const GLsizei h = options_.height;
  const GLsizei samples = samples_ > 1 ? samples_ : 0;

  glGenFramebuffers(1, &gl_->msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->msaa_fbo);
  glGenRenderbuffers(1, &gl_->msaa_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->msaa_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                            gl_->msaa_colour);
  glGenRenderbuffers(1, &gl_->msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->msaa_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw InternalError("render: multisample framebuffer incomplete (" + std::to_string(samples) +
                        " samples)");
  }

  glGenFramebuffers(1, &gl_->resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->resolve_fbo);
  glGenRenderbuffers(1, &gl_->resolve_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->resolve_colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                            gl_->resolve_colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw InternalError("render: resolve framebuffer incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void OffscreenRenderer::ReleaseFramebuffers() {
  glDeleteFramebuffers(1, &gl_->msaa_fbo);
  glDeleteFramebuffers(1, &gl_->resolve_fbo);
  glDeleteRenderbuffers(1, &gl_->msaa_colour);
  glDeleteRenderbuffers(1, &gl_->msaa_depth);
  glDeleteRenderbuffers(1, &gl_->resolve_colour);
  gl_->msaa_fbo = gl_->resolve_fbo = gl_->msaa_colour = gl_->msaa_depth = gl_->resolve_colour = 0;
}

void OffscreenRenderer::Resize(int width, int height) {
  if (width == options_.width && height == options_.height) return;
  context_.MakeCurrent();
  const RenderOptions previous = options_;
  options_.width = width;
  options_.height = height;
  ReleaseFramebuffers();
  try {
    AllocateFramebuffers();
  } catch (...) {
    options_ = previous;
    ReleaseFramebuffers();
    AllocateFramebuffers();
    throw;
  }
}

void OffscreenRenderer::Draw(const Scene& scene, const Camera& camera) {
  scene.Validate();
  context_.MakeCurrent();
  const int w = options_.width;
  const int h = options_.height;

  glBindFramebuffer(GL_FRAMEBUFFER, gl_->msaa_fbo);
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  if (samples_ > 1) glEnable(GL_MULTISAMPLE);
  glClearColor(scene.background.r, scene.background.g, scene.background.b, 1.0F);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  glUseProgram(gl_->program);
  glBindVertexArray(gl_->vao);
  const Eigen::Matrix4d view = camera.ViewMatrix();
  const Eigen::Matrix4d view_projection =
      camera.ProjectionMatrix(static_cast<double>(w) / static_cast<double>(h)) * view;
  // The light is fixed to the camera: rotate its camera-frame direction into the world.
  const Eigen::Vector3f light_W =
      (view.topLeftCorner<3, 3>().transpose() * options_.light_direction_C.cast<double>())
          .normalized()
          .cast<float>();
  const Eigen::Vector3f eye_W = camera.eye.cast<float>();
  glUniform3fv(gl_->u_light, 1, light_W.data());
  glUniform3fv(gl_->u_eye, 1, eye_W.data());
  glUniform3f(gl_->u_weights, options_.ambient, options_.diffuse, options_.specular);

  // Level of detail from the projected radius of a round primitive at world point p_W.
  const double focal_px =
      0.5 * h / std::tan(0.5 * camera.vertical_fov_deg * std::numbers::pi / 180.0);
  auto lod = [&](double radius, const Eigen::Vector3d& p_W) -> std::size_t {
    const double depth = std::max(-(view * p_W.homogeneous()).z(), camera.near_m);
    const double radius_px = radius * focal_px / depth;
    if (radius_px < kLodRadiusPx[0]) return 0;
    return radius_px < kLodRadiusPx[1] ? 1 : 2;
  };

  // Draws one unit mesh with world transform X_WP * diag(scale).
  auto draw = [&](const MeshRange& mesh, const Eigen::Isometry3d& X_WP,
                  const Eigen::Vector3d& scale, const Rgb& colour) {
    Eigen::Matrix4d model = X_WP.matrix();
    model.topLeftCorner<3, 3>() = X_WP.linear() * scale.asDiagonal();
    // Normals transform with the inverse transpose: R S^-1 for a rotation R and scale S.
    const Eigen::Matrix3f normal_matrix =
        (X_WP.linear() * scale.cwiseInverse().asDiagonal()).cast<float>();
    const Eigen::Matrix4f mvp = ToFloat(view_projection * model);
    const Eigen::Matrix4f model_f = ToFloat(model);
    glUniformMatrix4fv(gl_->u_mvp, 1, GL_FALSE, mvp.data());
    glUniformMatrix4fv(gl_->u_model, 1, GL_FALSE, model_f.data());
    glUniformMatrix3fv(gl_->u_normal_matrix, 1, GL_FALSE, normal_matrix.data());
    glUniform3f(gl_->u_colour, colour.r, colour.g, colour.b);
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(mesh.index_offset * sizeof(GLuint)));
  };

  for (const Primitive& p : scene.primitives) {
    switch (p.shape) {
      case PrimitiveShape::kBox:
        draw(gl_->box, p.X_WP, p.half_extents, p.colour);
        break;
      case PrimitiveShape::kSphere:
        draw(gl_->sphere[lod(p.radius, p.X_WP.translation())], p.X_WP,
             Eigen::Vector3d::Constant(p.radius), p.colour);
        break;
      case PrimitiveShape::kCylinder:
        draw(gl_->cylinder[lod(p.radius, p.X_WP.translation())], p.X_WP,
             {p.radius, p.radius, p.length}, p.colour);
        break;
      case PrimitiveShape::kCapsule: {
        const std::size_t level = lod(p.radius, p.X_WP.translation());
        if (p.length > 0.0)
          draw(gl_->cylinder[level], p.X_WP, {p.radius, p.radius, p.length}, p.colour);
        for (int sign = -1; sign <= 1; sign += 2) {
          const Eigen::Isometry3d X_WC =
              p.X_WP * Eigen::Translation3d(0.0, 0.0, 0.5 * sign * p.length);
          draw(gl_->sphere[level], X_WC, Eigen::Vector3d::Constant(p.radius), p.colour);
        }
        break;
      }
    }
  }
  glBindVertexArray(0);

  // Resolve the samples into the single-sample buffer that ReadBack reads.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl_->resolve_fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glFinish();
  NB_DEMAND(glGetError() == GL_NO_ERROR);
}

void OffscreenRenderer::ReadBack(Image* image) {
  NB_DEMAND(image != nullptr);
  context_.MakeCurrent();
  const int w = options_.width;
  const int h = options_.height;
  const std::size_t row_bytes = static_cast<std::size_t>(w) * 4;
  gl_->readback.resize(row_bytes * static_cast<std::size_t>(h));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, gl_->readback.data());
  NB_DEMAND(glGetError() == GL_NO_ERROR);
  // OpenGL's row 0 is the bottom; images are stored top row first.
  image->width = w;
  image->height = h;
  image->rgba.resize(row_bytes * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    std::memcpy(image->rgba.data() + static_cast<std::size_t>(y) * row_bytes,
                gl_->readback.data() + static_cast<std::size_t>(h - 1 - y) * row_bytes, row_bytes);
  }
}

Image OffscreenRenderer::Render(const Scene& scene, const Camera& camera) {
  Draw(scene, camera);
  Image image;
  ReadBack(&image);
  return image;
}

}  // namespace nicobench::render
