// A renderer-neutral description of what to draw: solid primitives with world poses and
// colours. World frame W: z up, x forward (from the robot towards the table), y to the
// robot's left; metres.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace nicobench::render {

// Linear RGB colour, components in [0, 1].
struct Rgb {
  float r = 0.0F;
  float g = 0.0F;
  float b = 0.0F;
  bool operator==(const Rgb&) const = default;
};

enum class PrimitiveShape { kBox, kSphere, kCapsule, kCylinder };

// "box", "sphere", "capsule", "cylinder".
const char* ShapeName(PrimitiveShape shape);

// One solid primitive, centred at the origin of its own frame P.
//   kBox:      half_extents (x, y, z) [m]
//   kSphere:   radius [m]
//   kCylinder: radius [m], length [m] = full height along P's z axis (URDF convention)
//   kCapsule:  radius [m], length [m] = length of the cylindrical part along P's z axis,
//              the two hemispherical caps add `radius` at each end (ODE convention, so
//              the total length is length + 2 radius)
struct Primitive {
  PrimitiveShape shape = PrimitiveShape::kBox;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double length = 0.0;
  // Pose of the primitive frame P in the world W.
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Rgb colour;
  // Free text for debugging and tests ("r_upper_arm", "object").
  std::string tag;

  static Primitive Box(const Eigen::Vector3d& half_extents, const Eigen::Isometry3d& X_WP,
                       Rgb colour, std::string tag = {});
  static Primitive Sphere(double radius, const Eigen::Isometry3d& X_WP, Rgb colour,
                          std::string tag = {});
  static Primitive Capsule(double radius, double length, const Eigen::Isometry3d& X_WP, Rgb colour,
                           std::string tag = {});
  static Primitive Cylinder(double radius, double length, const Eigen::Isometry3d& X_WP, Rgb colour,
                            std::string tag = {});

  // The half extents of the primitive's bounding box in its own frame P [m].
  Eigen::Vector3d LocalHalfExtents() const;
};

// Axis-aligned bounds in the world frame; empty() when nothing was added.
struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
  bool empty() const { return (min.array() > max.array()).any(); }
  Eigen::Vector3d centre() const { return 0.5 * (min + max); }
  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

struct Scene {
  std::vector<Primitive> primitives;
  // Colour of every pixel no primitive covers.
  Rgb background{0.88F, 0.90F, 0.93F};

  void Add(Primitive primitive) { primitives.push_back(std::move(primitive)); }
  // World-frame bounding box of all primitives (conservative for rotated primitives).
  Bounds WorldBounds() const;
  // Checks every primitive's dimensions are finite and positive and its colour in [0, 1].
  // @throws InputError naming the primitive (index and tag) and the bad value.
  void Validate() const;
};

}  // namespace nicobench::render
