#include "sim/render/scene.h"

#include <cmath>

#include "core/common/check.h"

namespace nicobench::render {

const char* ShapeName(PrimitiveShape shape) {
  switch (shape) {
    case PrimitiveShape::kBox:
      return "box";
    case PrimitiveShape::kSphere:
      return "sphere";
    case PrimitiveShape::kCapsule:
      return "capsule";
    case PrimitiveShape::kCylinder:
      return "cylinder";
  }
  return "unknown";
}

Primitive Primitive::Box(const Eigen::Vector3d& half_extents, const Eigen::Isometry3d& X_WP,
                         Rgb colour, std::string tag) {
  Primitive p;
  p.shape = PrimitiveShape::kBox;
  p.half_extents = half_extents;
  p.X_WP = X_WP;
  p.colour = colour;
  p.tag = std::move(tag);
  return p;
}

Primitive Primitive::Sphere(double radius, const Eigen::Isometry3d& X_WP, Rgb colour,
                            std::string tag) {
  Primitive p;
  p.shape = PrimitiveShape::kSphere;
  p.radius = radius;
  p.X_WP = X_WP;
  p.colour = colour;
  p.tag = std::move(tag);
  return p;
}

Primitive Primitive::Capsule(double radius, double length, const Eigen::Isometry3d& X_WP,
                             Rgb colour, std::string tag) {
  Primitive p;
  p.shape = PrimitiveShape::kCapsule;
  p.radius = radius;
  p.length = length;
  p.X_WP = X_WP;
  p.colour = colour;
  p.tag = std::move(tag);
  return p;
}

Primitive Primitive::Cylinder(double radius, double length, const Eigen::Isometry3d& X_WP,
                              Rgb colour, std::string tag) {
  Primitive p = Capsule(radius, length, X_WP, colour, std::move(tag));
  p.shape = PrimitiveShape::kCylinder;
  return p;
}

Eigen::Vector3d Primitive::LocalHalfExtents() const {
  switch (shape) {
    case PrimitiveShape::kBox:
      return half_extents;
    case PrimitiveShape::kSphere:
      return Eigen::Vector3d::Constant(radius);
    case PrimitiveShape::kCapsule:
      return {radius, radius, 0.5 * length + radius};
    case PrimitiveShape::kCylinder:
      return {radius, radius, 0.5 * length};
  }
  return Eigen::Vector3d::Zero();
}

Bounds Scene::WorldBounds() const {
  Bounds bounds;
  for (const Primitive& p : primitives) {
    const Eigen::Vector3d h = p.LocalHalfExtents();
    // |R| h bounds the rotated box's half extents.
    const Eigen::Vector3d world_half = p.X_WP.linear().cwiseAbs() * h;
    bounds.Extend(p.X_WP.translation() - world_half);
    bounds.Extend(p.X_WP.translation() + world_half);
  }
  return bounds;
}

void Scene::Validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto unit = [](float v) { return std::isfinite(v) && v >= 0.0F && v <= 1.0F; };
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& p = primitives[i];
    const std::string name = "scene primitive " + std::to_string(i) + " (" + ShapeName(p.shape) +
                             (p.tag.empty() ? "" : " '" + p.tag + "'") + ")";
    switch (p.shape) {
      case PrimitiveShape::kBox:
        NB_THROW_UNLESS(positive(p.half_extents.x()) && positive(p.half_extents.y()) &&
                            positive(p.half_extents.z()),
                        name << ": half_extents: expected > 0, got " << p.half_extents.transpose());
        break;
      case PrimitiveShape::kSphere:
        NB_THROW_UNLESS(positive(p.radius), name << ": radius: expected > 0, got " << p.radius);
        break;
      case PrimitiveShape::kCapsule:
        NB_THROW_UNLESS(positive(p.radius), name << ": radius: expected > 0, got " << p.radius);
        NB_THROW_UNLESS(std::isfinite(p.length) && p.length >= 0.0,
                        name << ": length: expected >= 0, got " << p.length);
        break;
      case PrimitiveShape::kCylinder:
        NB_THROW_UNLESS(positive(p.radius), name << ": radius: expected > 0, got " << p.radius);
        NB_THROW_UNLESS(positive(p.length), name << ": length: expected > 0, got " << p.length);
        break;
    }
    NB_THROW_UNLESS(p.X_WP.matrix().allFinite(),
                    name << ": pose: expected finite, got non-finite values");
    NB_THROW_UNLESS(unit(p.colour.r) && unit(p.colour.g) && unit(p.colour.b),
                    name << ": colour: expected components in [0, 1], got (" << p.colour.r << ", "
                         << p.colour.g << ", " << p.colour.b << ")");
  }
}

}  // namespace nicobench::render
