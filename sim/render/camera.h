// Perspective cameras: a few named views of the robot's workspace and a free eye/look-at
// camera. World frame W: z up, x forward (towards the table), y to the robot's left.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace nicobench::render {

struct Camera {
  // Eye position and the point looked at, world frame [m]; `up` is the world direction
  // that appears upwards in the image (need not be orthogonal to the view direction).
  Eigen::Vector3d eye{1.0, 0.0, 0.0};
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Vertical field of view [deg], near and far clip distances [m].
  double vertical_fov_deg = 40.0;
  double near_m = 0.02;
  double far_m = 20.0;

  // A camera at `eye` looking at `target`, up = world z (world x when looking straight
  // up or down). @throws InputError if eye == target or either is not finite.
  static Camera LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

  // The world-to-camera transform (OpenGL convention: camera looks along -z, y up).
  Eigen::Matrix4d ViewMatrix() const;
  // The OpenGL clip-space projection for width / height = aspect.
  Eigen::Matrix4d ProjectionMatrix(double aspect) const;
  // Pixel coordinates of a world point in a width x height image: x to the right, y
  // down, (0, 0) the top-left corner of the top-left pixel; z is the distance along the
  // view axis [m] (negative behind the camera).
  Eigen::Vector3d Project(const Eigen::Vector3d& p_W, int width, int height) const;
};

// The names NamedCamera accepts: "front", "side", "top", "over-the-shoulder".
const std::vector<std::string>& CameraNames();

// A named view aimed at `target` (the workspace centre) from `distance` metres:
//   front              across the table, facing the robot (slightly to its right side)
//   side               from the robot's right (-y), where the right arm works
//   top                from straight above, forward (+x) up in the image
//   over-the-shoulder  behind and above the right shoulder, looking at the table
// @throws InputError for an unknown name, listing the valid ones.
Camera NamedCamera(std::string_view name, const Eigen::Vector3d& target, double distance);

}  // namespace nicobench::render
