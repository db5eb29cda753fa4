#include "sim/render/offscreen_renderer.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>

#include "sim/render/png_writer.h"
#include "tests/sim/render/egl_test_fixture.h"

namespace nicobench::render {
namespace {

using Pixel = std::array<std::uint8_t, 3>;

Pixel ToPixel(const Rgb& c) {
  auto u8 = [](float v) { return static_cast<std::uint8_t>(std::lround(v * 255.0F)); };
  return {u8(c.r), u8(c.g), u8(c.b)};
}

bool Near(const Pixel& a, const Pixel& b, int tolerance) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(int{a[i]} - int{b[i]}) > tolerance) return false;
  }
  return true;
}

// Chromaticity (r, g, b) / (r + g + b): independent of the shading's brightness.
Eigen::Vector3d Chroma(double r, double g, double b) {
  return Eigen::Vector3d(r, g, b) / (r + g + b);
}
Eigen::Vector3d Chroma(const Pixel& p) { return Chroma(p[0], p[1], p[2]); }
Eigen::Vector3d Chroma(const Rgb& c) { return Chroma(c.r, c.g, c.b); }

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

const Rgb kObjectColour{0.85F, 0.15F, 0.1F};
const Rgb kTableColour{0.55F, 0.45F, 0.35F};
const Rgb kArmColour{0.2F, 0.4F, 0.8F};

// A table top, an object standing on it, and a capsule "arm" to its side.
Scene KnownScene() {
  Scene scene;
  scene.Add(Primitive::Box({0.3, 0.4, 0.02}, At(0.4, 0.0, 0.7), kTableColour, "table"));
  scene.Add(Primitive::Sphere(0.05, At(0.4, 0.0, 0.77), kObjectColour, "object"));
  scene.Add(Primitive::Capsule(0.03, 0.2, At(0.3, -0.2, 0.9), kArmColour, "arm"));
  return scene;
}

Camera KnownCamera() { return Camera::LookAt({1.3, -0.4, 1.2}, {0.4, 0.0, 0.77}); }

using OffscreenRendererTest = EglTest;

TEST_F(OffscreenRendererTest, ObjectColourAtItsProjectedCentreAndBackgroundInTheCorners) {
  OffscreenRenderer renderer(context(), {.width = 320, .height = 240});
  const Scene scene = KnownScene();
  const Camera camera = KnownCamera();
  const Image image = renderer.Render(scene, camera);

  const Eigen::Vector3d centre = camera.Project(scene.primitives[1].X_WP.translation(), 320, 240);
  const Pixel at_centre = image.At(static_cast<int>(centre.x()), static_cast<int>(centre.y()));
  EXPECT_LT((Chroma(at_centre) - Chroma(kObjectColour)).norm(), 0.04)
      << "pixel " << int{at_centre[0]} << "," << int{at_centre[1]} << "," << int{at_centre[2]};
  EXPECT_GT(at_centre[0], 100);  // lit, not in shadow

  // The table shows beside the object (below it in the image), the arm where it projects.
  const Eigen::Vector3d table = camera.Project({0.4, 0.25, 0.72}, 320, 240);
  EXPECT_LT((Chroma(image.At(static_cast<int>(table.x()), static_cast<int>(table.y()))) -
             Chroma(kTableColour))
                .norm(),
            0.04);
  const Eigen::Vector3d arm = camera.Project({0.3, -0.2, 0.9}, 320, 240);
  EXPECT_LT(
      (Chroma(image.At(static_cast<int>(arm.x()), static_cast<int>(arm.y()))) - Chroma(kArmColour))
          .norm(),
      0.04);

  const Pixel background = ToPixel(scene.background);
  for (auto [x, y] : {std::pair{0, 0}, {319, 0}, {0, 239}, {319, 239}}) {
    EXPECT_TRUE(Near(image.At(x, y), background, 1)) << "corner " << x << "," << y;
  }
}

TEST_F(OffscreenRendererTest, ImageHasTheRequestedSizeAndResizes) {
  OffscreenRenderer renderer(context(), {.width = 123, .height = 45});
  Image image = renderer.Render(KnownScene(), KnownCamera());
  EXPECT_EQ(image.width, 123);
  EXPECT_EQ(image.height, 45);
  EXPECT_EQ(image.rgba.size(), 123U * 45U * 4U);
  renderer.Resize(64, 200);
  image = renderer.Render(KnownScene(), KnownCamera());
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 200);
  EXPECT_THROW(renderer.Resize(0, 10), InputError);
  // A failed resize keeps the previous size usable.
  EXPECT_EQ(renderer.Render(KnownScene(), KnownCamera()).width, 64);
  EXPECT_THROW(OffscreenRenderer(context(), {.width = 1 << 20, .height = 10}), InputError);
}

TEST_F(OffscreenRendererTest, SameStateRendersToIdenticalBytesTwice) {
  OffscreenRenderer renderer(context(), {.width = 200, .height = 150});
  const Image first = renderer.Render(KnownScene(), KnownCamera());
  // Something else in between, so no state leaks from one frame to the next.
  Scene other = KnownScene();
  other.primitives[1].X_WP = At(0.2, 0.1, 0.8);
  const Image different = renderer.Render(other, KnownCamera());
  const Image second = renderer.Render(KnownScene(), KnownCamera());
  EXPECT_TRUE(first == second);
  EXPECT_FALSE(first == different);
  EXPECT_EQ(EncodePng(first), EncodePng(second));
  // A second renderer (fresh buffers) gives the same bytes too.
  OffscreenRenderer again(context(), {.width = 200, .height = 150});
  EXPECT_TRUE(again.Render(KnownScene(), KnownCamera()) == first);
}

TEST_F(OffscreenRendererTest, DepthTestHidesWhatIsBehind) {
  OffscreenRenderer renderer(context(), {.width = 100, .height = 100});
  Scene scene;
  scene.Add(Primitive::Sphere(0.2, At(0, 0, 0), kObjectColour));
  scene.Add(Primitive::Box({0.05, 0.05, 0.05}, At(0.5, 0, 0), kArmColour));  // nearer the eye
  const Camera camera = Camera::LookAt({2, 0, 0}, {0, 0, 0});
  const Image image = renderer.Render(scene, camera);
  EXPECT_LT((Chroma(image.At(50, 50)) - Chroma(kArmColour)).norm(), 0.04);
  // Drawn in the other order, the same picture.
  std::swap(scene.primitives[0], scene.primitives[1]);
  EXPECT_TRUE(renderer.Render(scene, camera) == image);
}

// Flat colours (ambient only) make the coverage of each pixel readable.
RenderOptions Flat(int samples) {
  RenderOptions options{.width = 120, .height = 120, .samples = samples};
  options.ambient = 1.0F;
  options.diffuse = 0.0F;
  options.specular = 0.0F;
  return options;
}

TEST_F(OffscreenRendererTest, CapsuleAndCylinderLengthsMatchTheirDefinitions) {
  OffscreenRenderer renderer(context(), Flat(1));
  // Both along world y, seen from +x: image x runs along -y.
  Eigen::Isometry3d X = At(0, 0, 0);
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Camera camera = Camera::LookAt({3, 0, 0}, {0, 0, 0});
  const Pixel background = ToPixel(Scene{}.background);
  for (const bool capsule : {true, false}) {
    Scene scene;
    scene.Add(capsule ? Primitive::Capsule(0.1, 0.6, X, kArmColour)
                      : Primitive::Cylinder(0.1, 0.6, X, kArmColour));
    const Image image = renderer.Render(scene, camera);
    const double half = capsule ? 0.4 : 0.3;  // capsule: length / 2 + radius
    const Eigen::Vector3d inside = camera.Project({0.0, half - 0.02, 0.0}, 120, 120);
    const Eigen::Vector3d outside = camera.Project({0.0, half + 0.02, 0.0}, 120, 120);
    EXPECT_TRUE(Near(image.At(static_cast<int>(inside.x()), 60), ToPixel(kArmColour), 1))
        << capsule;
    EXPECT_TRUE(Near(image.At(static_cast<int>(outside.x()), 60), background, 1)) << capsule;
  }
}

TEST_F(OffscreenRendererTest, MultisamplingBlendsTheSilhouette) {
  Scene scene;
  scene.Add(Primitive::Sphere(0.3, At(0, 0, 0), kObjectColour));
  const Camera camera = Camera::LookAt({2, 0.1, 0.2}, {0, 0, 0});
  const Pixel object = ToPixel(kObjectColour);
  const Pixel background = ToPixel(scene.background);
  auto mixed_pixels = [&](const Image& image) {
    int mixed = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const Pixel p = image.At(x, y);
        if (!Near(p, object, 1) && !Near(p, background, 1)) ++mixed;
      }
    }
    return mixed;
  };
  OffscreenRenderer aliased(context(), Flat(1));
  EXPECT_EQ(mixed_pixels(aliased.Render(scene, camera)), 0);
  OffscreenRenderer smooth(context(), Flat(4));
  if (smooth.samples() < 2) GTEST_SKIP() << "driver offers no multisampling";
  EXPECT_GT(mixed_pixels(smooth.Render(scene, camera)), 40);
}

TEST_F(OffscreenRendererTest, InvalidSceneIsAnInputError) {
  OffscreenRenderer renderer(context(), {.width = 16, .height = 16});
  Scene scene;
  scene.Add(Primitive::Sphere(-1.0, At(0, 0, 0), kObjectColour));
  EXPECT_THROW(renderer.Render(scene, KnownCamera()), InputError);
}

}  // namespace
}  // namespace nicobench::render
