#include "sim/render/robot_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/control/hand_synergy.h"
#include "sim/model/kinematics.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/world/world.h"
#include "tests/sim/render/egl_test_fixture.h"

namespace nicobench::render {
namespace {

using Pixel = std::array<std::uint8_t, 3>;

Eigen::Vector3d Chroma(const Pixel& p) {
  const Eigen::Vector3d v(p[0], p[1], p[2]);
  return v / (v.sum() + 1e-9);
}
Eigen::Vector3d Chroma(const Rgb& c) { return Eigen::Vector3d(c.r, c.g, c.b) / (c.r + c.g + c.b); }

RobotState ObjectOnTable(const sim::ObjectSpec& object) {
  const sim::PlacementRegion& region = sim::ObjectRegion();
  RobotState state;
  state.object = &object;
  state.X_WO.translation() =
      Eigen::Vector3d(0.5 * (region.x_min + region.x_max), 0.5 * (region.y_min + region.y_max),
                      sim::Table().top_height_m + object.rest_height_m);
  return state;
}

// Reaching forward over the table with a closed hand.
RobotState Reaching(const sim::ObjectSpec& object) {
  RobotState state = ObjectOnTable(object);
  state.q_arm << 0.3, 0.9, 0.0, -1.2, 0.0, 0.2;
  state.q_finger = sim::FingerTargets(sim::SynergyFor(sim::HandConfiguration::kPower));
  return state;
}

TEST(RobotSceneTest, HasEveryRobotPrimitiveTheTableAndTheObject) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const sim::ObjectSpec& object = sim::ObjectByName("irregular_dumbbell");
  const Scene scene = BuildRobotScene(model, ObjectOnTable(object));
  std::size_t robot_primitives = 0;
  for (const sim::Link& link : model.links()) robot_primitives += link.collisions.size();
  EXPECT_EQ(scene.primitives.size(), robot_primitives + 1 + 4 + object.primitives.size());
  std::size_t object_count = 0, table_count = 0;
  for (const Primitive& p : scene.primitives) {
    object_count += p.tag == object.name ? 1 : 0;
    table_count += p.tag == "table" ? 1 : 0;
  }
  EXPECT_EQ(object_count, object.primitives.size());
  EXPECT_EQ(table_count, 1U);
  EXPECT_NO_THROW(scene.Validate());
  RobotSceneOptions no_legs;
  no_legs.table_legs = false;
  EXPECT_EQ(BuildRobotScene(model, ObjectOnTable(object), no_legs).primitives.size(),
            scene.primitives.size() - 4);
  EXPECT_EQ(BuildRobotScene(model, RobotState{}).primitives.size(), robot_primitives + 5);
}

TEST(RobotSceneTest, GroupsHaveDistinctColoursAndPrimitivesFollowKinematics) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const RobotState state = Reaching(sim::ObjectByName("cube_medium"));
  const Scene scene = BuildRobotScene(model, state);
  const RobotSceneColours colours;
  const std::vector<Eigen::Isometry3d> X_WL = sim::LinkPoses(model, state.q_arm, state.q_finger);
  std::size_t i = 0;
  std::set<std::tuple<float, float, float>> robot_colours;
  for (int l = 0; l < model.num_links(); ++l) {
    const sim::Link& link = model.links()[static_cast<std::size_t>(l)];
    for (const sim::CollisionPrimitive& c : link.collisions) {
      const Primitive& p = scene.primitives[i++];
      EXPECT_EQ(p.tag, link.name);
      EXPECT_TRUE(p.X_WP.isApprox(X_WL[static_cast<std::size_t>(l)] * c.X_LG, 1e-12)) << link.name;
      const Rgb expected = link.colour == sim::ColourGroup::kArm    ? colours.arm
                           : link.colour == sim::ColourGroup::kHand ? colours.hand
                                                                    : colours.body;
      EXPECT_EQ(p.colour, expected) << link.name;
      robot_colours.insert({p.colour.r, p.colour.g, p.colour.b});
    }
  }
  EXPECT_EQ(robot_colours.size(), 3U);  // body, arm, hand all present
  const std::vector<Rgb> all = {colours.body, colours.arm, colours.hand, colours.object,
                                colours.table};
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = a + 1; b < all.size(); ++b)
      EXPECT_GT((Chroma(all[a]) - Chroma(all[b])).norm(), 0.05);
  }
}

TEST(RobotSceneTest, WorkspaceCamerasSeeTheShoulderAndTheRegion) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const sim::PlacementRegion& region = sim::ObjectRegion();
  for (const std::string& name : CameraNames()) {
    const Camera camera = WorkspaceCamera(model, name);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(region.x_min, region.y_min, sim::Table().top_height_m),
          Eigen::Vector3d(region.x_max, region.y_max, sim::Table().top_height_m),
          Eigen::Vector3d(0.027, -0.05, 0.75)}) {
      const Eigen::Vector3d pixel = camera.Project(p, 640, 480);
      EXPECT_GT(pixel.z(), 0.0) << name;
      EXPECT_TRUE(pixel.x() > 0 && pixel.x() < 640 && pixel.y() > 0 && pixel.y() < 480)
          << name << " loses " << p.transpose();
    }
  }
  EXPECT_THROW(WorkspaceCamera(model, "nope"), InputError);
}

using RobotSceneRenderTest = EglTest;

TEST_F(RobotSceneRenderTest, ObjectAndHandShowWhereTheyProject) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  OffscreenRenderer renderer(context(), {.width = 320, .height = 240});
  const RobotSceneColours colours;
  const RobotState state = Reaching(sim::ObjectByName("sphere_large"));
  const Scene scene = BuildRobotScene(model, state);

  const Camera front = WorkspaceCamera(model, "front");
  const Image image = renderer.Render(scene, front);
  const Eigen::Vector3d object = front.Project(state.X_WO.translation(), 320, 240);
  EXPECT_LT((Chroma(image.At(static_cast<int>(object.x()), static_cast<int>(object.y()))) -
             Chroma(colours.object))
                .norm(),
            0.05);
  const Pixel background{static_cast<std::uint8_t>(std::lround(scene.background.r * 255)),
                         static_cast<std::uint8_t>(std::lround(scene.background.g * 255)),
                         static_cast<std::uint8_t>(std::lround(scene.background.b * 255))};
  EXPECT_EQ(image.At(0, 0), background);
  EXPECT_EQ(image.At(319, 0), background);

  // The palm from the side: the hand's colour.
  const Camera side = WorkspaceCamera(model, "side");
  const Image side_image = renderer.Render(scene, side);
  const Eigen::Vector3d palm = side.Project(
      sim::TcpPose(model, state.q_arm, state.q_finger, sim::Tcp::kPalm).translation(), 320, 240);
  EXPECT_LT((Chroma(side_image.At(static_cast<int>(palm.x()), static_cast<int>(palm.y()))) -
             Chroma(colours.hand))
                .norm(),
            0.05);
}

}  // namespace
}  // namespace nicobench::render
