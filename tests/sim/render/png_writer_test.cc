#include "sim/render/png_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

Image Gradient(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.rgba.data() + (static_cast<std::size_t>(y) * w + x) * 4;
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 11);
      p[2] = static_cast<std::uint8_t>((x + y) * 3);
    }
  }
  return image;
}

std::filesystem::path TempDir() {
  const auto dir =
      std::filesystem::temp_directory_path() / ("nicobench_png_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(PngWriterTest, EncodesAPngThatReadsBackToTheSamePixels) {
  const Image image = Gradient(37, 19);
  const std::string bytes = EncodePng(image);
  ASSERT_GT(bytes.size(), 8U);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const auto path = TempDir() / "gradient.png";
  WritePng(image, path);
  EXPECT_TRUE(ReadPng(path) == image);
  // Nothing but the final file is left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(path.parent_path()))
    ++files;
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(path.parent_path());
}

TEST(PngWriterTest, BytesDependOnlyOnThePixels) {
  const Image image = Gradient(64, 48);
  EXPECT_EQ(EncodePng(image), EncodePng(Gradient(64, 48)));
  Image changed = image;
  changed.rgba[4 * 100] ^= 1;
  EXPECT_NE(EncodePng(image), EncodePng(changed));
}

TEST(PngWriterTest, MissingOrCorruptFilesAreInputErrorsNamingTheFile) {
  const auto dir = TempDir();
  try {
    ReadPng(dir / "missing.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos);
  }
  std::ofstream(dir / "junk.png") << "not a png";
  EXPECT_THROW(ReadPng(dir / "junk.png"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace nicobench::render
