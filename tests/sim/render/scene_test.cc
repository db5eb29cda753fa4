#include "sim/render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

TEST(SceneTest, BoundsOfAnAxisAlignedBoxAndASphere) {
  Scene scene;
  EXPECT_TRUE(scene.WorldBounds().empty());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  scene.Add(Primitive::Box({0.1, 0.2, 0.3}, X, {1, 0, 0}));
  X.translation() = Eigen::Vector3d(-1.0, 0.0, 0.0);
  scene.Add(Primitive::Sphere(0.5, X, {0, 1, 0}));
  const Bounds b = scene.WorldBounds();
  EXPECT_NEAR(b.min.x(), -1.5, 1e-12);
  EXPECT_NEAR(b.max.x(), 1.1, 1e-12);
  EXPECT_NEAR(b.min.y(), -0.5, 1e-12);
  EXPECT_NEAR(b.max.y(), 2.2, 1e-12);
  EXPECT_NEAR(b.max.z(), 3.3, 1e-12);
}

TEST(SceneTest, CapsuleExtendsByItsCapsAndRotatesWithItsPose) {
  // A capsule along world x after a 90 degree rotation about y.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Scene scene;
  scene.Add(Primitive::Capsule(0.1, 1.0, X, {0, 0, 1}));
  const Bounds b = scene.WorldBounds();
  EXPECT_NEAR(b.max.x(), 0.6, 1e-9);
  EXPECT_NEAR(b.max.z(), 0.1, 1e-9);
  Scene cylinder;
  cylinder.Add(Primitive::Cylinder(0.1, 1.0, X, {0, 0, 1}));
  EXPECT_NEAR(cylinder.WorldBounds().max.x(), 0.5, 1e-9);
}

TEST(SceneTest, ValidateNamesTheBadPrimitiveAndValue) {
  Scene scene;
  scene.Add(Primitive::Sphere(0.1, Eigen::Isometry3d::Identity(), {0.5F, 0.5F, 0.5F}, "ok"));
  scene.Add(
      Primitive::Box({0.1, -0.2, 0.1}, Eigen::Isometry3d::Identity(), {0.5F, 0.5F, 0.5F}, "table"));
  try {
    scene.Validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("primitive 1"), std::string::npos) << what;
    EXPECT_NE(what.find("table"), std::string::npos) << what;
    EXPECT_NE(what.find("half_extents"), std::string::npos) << what;
  }
  Scene colour;
  colour.Add(Primitive::Sphere(0.1, Eigen::Isometry3d::Identity(), {1.5F, 0.0F, 0.0F}));
  EXPECT_THROW(colour.Validate(), InputError);
  Scene pose;
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  pose.Add(Primitive::Capsule(0.1, 0.2, nan, {0, 0, 0}));
  EXPECT_THROW(pose.Validate(), InputError);
}

}  // namespace
}  // namespace nicobench::render
