#include "sim/render/camera.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

TEST(CameraTest, TargetProjectsToTheImageCentre) {
  const Camera camera = Camera::LookAt({2.0, -1.0, 1.5}, {0.3, 0.1, 0.7});
  const Eigen::Vector3d p = camera.Project({0.3, 0.1, 0.7}, 640, 480);
  EXPECT_NEAR(p.x(), 320.0, 1e-9);
  EXPECT_NEAR(p.y(), 240.0, 1e-9);
  EXPECT_NEAR(p.z(), (Eigen::Vector3d(2.0, -1.0, 1.5) - Eigen::Vector3d(0.3, 0.1, 0.7)).norm(),
              1e-9);
}

TEST(CameraTest, ImageAxesFollowTheWorld) {
  // Looking along +x from the origin: world +y (left) is image left, world +z is image up.
  const Camera camera = Camera::LookAt({0, 0, 0}, {1, 0, 0});
  const Eigen::Vector3d left = camera.Project({1.0, 0.1, 0.0}, 100, 100);
  const Eigen::Vector3d up = camera.Project({1.0, 0.0, 0.1}, 100, 100);
  EXPECT_LT(left.x(), 50.0);
  EXPECT_NEAR(left.y(), 50.0, 1e-9);
  EXPECT_LT(up.y(), 50.0);
  // The vertical field of view: a point at the top edge of a 40 degree view.
  const double edge = std::tan(20.0 * M_PI / 180.0);
  EXPECT_NEAR(camera.Project({1.0, 0.0, edge}, 100, 100).y(), 0.0, 1e-9);
  EXPECT_NEAR(camera.Project({1.0, -edge, 0.0}, 100, 100).x(), 100.0, 1e-9);  // square image
}

TEST(CameraTest, TopViewPutsForwardUpInTheImage) {
  const Camera top = NamedCamera("top", {0.4, 0.0, 0.8}, 1.5);
  EXPECT_NEAR(top.eye.z(), 2.3, 1e-9);
  const Eigen::Vector3d ahead = top.Project({0.6, 0.0, 0.8}, 200, 100);
  EXPECT_LT(ahead.y(), 50.0);
  EXPECT_NEAR(ahead.x(), 100.0, 1e-6);
}

TEST(CameraTest, EveryNamedCameraLooksAtTheTargetFromTheDistance) {
  const Eigen::Vector3d target(0.35, -0.1, 0.75);
  for (const std::string& name : CameraNames()) {
    const Camera camera = NamedCamera(name, target, 1.2);
    EXPECT_NEAR((camera.eye - target).norm(), 1.2, 1e-9) << name;
    const Eigen::Vector3d centre = camera.Project(target, 64, 48);
    EXPECT_NEAR(centre.x(), 32.0, 1e-6) << name;
    EXPECT_NEAR(centre.y(), 24.0, 1e-6) << name;
  }
}

TEST(CameraTest, BadNamesAndPointsAreInputErrors) {
  try {
    NamedCamera("rear", Eigen::Vector3d::Zero(), 1.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("camera: expected"), std::string::npos) << what;
    EXPECT_NE(what.find("over-the-shoulder"), std::string::npos) << what;
    EXPECT_NE(what.find("rear"), std::string::npos) << what;
  }
  EXPECT_THROW(Camera::LookAt({1, 1, 1}, {1, 1, 1}), InputError);
  EXPECT_THROW(NamedCamera("top", Eigen::Vector3d::Zero(), -1.0), InputError);
}

}  // namespace
}  // namespace nicobench::render
