#include "sim/render/camera.h"

#include <cmath>
#include <numbers>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

Eigen::Vector3d UpFor(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  // Looking (nearly) straight down or up: world z cannot be "up", take forward x.
  if (std::abs(forward.z()) > 0.999) return Eigen::Vector3d::UnitX();
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

Camera Camera::LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  NB_THROW_UNLESS(eye.allFinite() && target.allFinite(),
                  "camera: eye and look-at: expected finite coordinates, got eye ("
                      << eye.transpose() << "), look-at (" << target.transpose() << ")");
  NB_THROW_UNLESS(
      (target - eye).norm() > 1e-6,
      "camera: eye and look-at: expected distinct points, got both at (" << eye.transpose() << ")");
  Camera camera;
  camera.eye = eye;
  camera.target = target;
  camera.up = UpFor(eye, target);
  return camera;
}

Eigen::Matrix4d Camera::ViewMatrix() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Eigen::Vector3d::UnitX());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  return view;
}

Eigen::Matrix4d Camera::ProjectionMatrix(double aspect) const {
  const double t = 1.0 / std::tan(0.5 * vertical_fov_deg * std::numbers::pi / 180.0);
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = t / aspect;
  projection(1, 1) = t;
  projection(2, 2) = (far_m + near_m) / (near_m - far_m);
  projection(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  projection(3, 2) = -1.0;
  return projection;
}

Eigen::Vector3d Camera::Project(const Eigen::Vector3d& p_W, int width, int height) const {
  const Eigen::Vector4d p_C = ViewMatrix() * p_W.homogeneous();
  const Eigen::Vector4d clip =
      ProjectionMatrix(static_cast<double>(width) / static_cast<double>(height)) * p_C;
  const double ndc_x = clip.x() / clip.w();
  const double ndc_y = clip.y() / clip.w();
  return {0.5 * (ndc_x + 1.0) * width, 0.5 * (1.0 - ndc_y) * height, -p_C.z()};
}

const std::vector<std::string>& CameraNames() {
  static const std::vector<std::string> names = {"front", "side", "top", "over-the-shoulder"};
  return names;
}

Camera NamedCamera(std::string_view name, const Eigen::Vector3d& target, double distance) {
  NB_THROW_UNLESS(std::isfinite(distance) && distance > 0.0,
                  "camera distance: expected > 0 m, got " << distance);
  Eigen::Vector3d direction;
  if (name == "front") {
    direction = {1.0, -0.35, 0.55};
  } else if (name == "side") {
    direction = {0.15, -1.0, 0.4};
  } else if (name == "top") {
    direction = {0.0, 0.0, 1.0};
  } else if (name == "over-the-shoulder") {
    direction = {-0.6, -0.75, 0.75};
  } else {
    std::string valid;
    for (const std::string& n : CameraNames()) valid += (valid.empty() ? "" : ", ") + n;
    NB_THROW_UNLESS(false, "camera: expected one of " << valid << ", got '" << name << "'");
  }
  return Camera::LookAt(target + distance * direction.normalized(), target);
}

}  // namespace nicobench::render
