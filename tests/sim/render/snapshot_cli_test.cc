// Runs the real `nicobench snapshot` on a small dataset.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/render/contact_sheet.h"
#include "sim/render/egl_context.h"
#include "sim/render/png_writer.h"
#include "tests/sim/render/synthetic_dataset.h"

namespace nicobench::render {
namespace {

struct CommandResult {
  int exit_code;
  std::string output;
};

CommandResult RunNicobench(const std::string& args, const std::string& env = "") {
  const std::string command = env + " " + std::string(NICOBENCH_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 512> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class SnapshotCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::filesystem::temp_directory_path() /
           ("nicobench_snapshot_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    testing::WriteSyntheticDataset(dir_ / "tiny.h5", {3, 4});  // push (5 phases), tap (5 phases)
    try {
      EglContext probe;
    } catch (const EglUnavailableError& e) {
      no_egl_ = e.what();
    }
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  void RequireEgl() {
    if (!no_egl_.empty()) GTEST_SKIP() << "EGL unavailable: " << no_egl_;
  }
  static std::string Dataset() { return (dir_ / "tiny.h5").string(); }
  static inline std::filesystem::path dir_;
  static inline std::string no_egl_;
};

TEST_F(SnapshotCliTest, WritesTheChosenFramesAndAManifest) {
  RequireEgl();
  const auto out = dir_ / "frames";
  const CommandResult run =
      RunNicobench("snapshot --dataset " + Dataset() +
                   " --trial 1 --frames 0,7 --camera side --size 80x60 --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("wrote 2 PNG files"), std::string::npos) << run.output;
  for (const char* name : {"trial1_side_f0000.png", "trial1_side_f0007.png"}) {
    const Image image = ReadPng(out / name);
    EXPECT_EQ(image.width, 80);
    EXPECT_EQ(image.height, 60);
  }
  std::ifstream manifest_file(out / "snapshot.json");
  const nlohmann::json manifest = nlohmann::json::parse(manifest_file);
  EXPECT_EQ(manifest["frames"], nlohmann::json({0, 7}));
  EXPECT_FALSE(manifest["gl_renderer"].get<std::string>().empty());
  EXPECT_EQ(manifest["camera"]["name"], "side");
}

TEST_F(SnapshotCliTest, SheetHasOnePanelPerPhaseAndAFreeCameraWorks) {
  RequireEgl();
  const auto out = dir_ / "sheet";
  const CommandResult run = RunNicobench(
      "snapshot --dataset " + Dataset() +
      " --trial 0 --sheet --eye 1.2,-0.8,1.2 --look-at 0.2,-0.1,0.6 --size 64x48 --out " +
      out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Image sheet = ReadPng(out / "trial0_free_sheet.png");
  const ContactSheetLayout layout =
      LayoutContactSheet(5, 64, 48, {.title = "t"});  // push: 5 phases
  EXPECT_EQ(sheet.width, layout.width);
  EXPECT_EQ(sheet.height, layout.height);
}

std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST_F(SnapshotCliTest, RasteriserThreadCountDoesNotChangeTheBytes) {
  RequireEgl();
  // llvmpipe splits the image into tiles across LP_NUM_THREADS threads (other drivers
  // ignore the variable): one thread and the default must give the same file.
  const std::string args =
      "snapshot --dataset " + Dataset() + " --trial 0 --frames 6 --size 160x120 --out ";
  ASSERT_EQ(RunNicobench(args + (dir_ / "t1").string(), "LP_NUM_THREADS=1").exit_code, 0);
  ASSERT_EQ(RunNicobench(args + (dir_ / "t2").string(), "LP_NUM_THREADS=2").exit_code, 0);
  const std::string one = ReadBytes(dir_ / "t1" / "trial0_front_f0006.png");
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, ReadBytes(dir_ / "t2" / "trial0_front_f0006.png"));
}

TEST_F(SnapshotCliTest, BadArgumentsGiveOneErrorLineAndExitTwo) {
  const std::string base = "snapshot --dataset " + Dataset() + " --out " + (dir_ / "bad").string();
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {base + " --trial 0 --size 640by480", "--size"},
           {base + " --trial 0 --camera rear", "--camera"},
           {base + " --trial 0 --eye 1,2,3", "--look-at"},
           {base + " --trial 0 --frames 0,99", "--frames"},
           {base + " --trial 5", "--trial"},
           {"snapshot --dataset " + (dir_ / "missing.h5").string() + " --trial 0 --out x",
            "missing.h5"}}) {
    const CommandResult run = RunNicobench(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.output;
    EXPECT_EQ(run.output.rfind("error: ", 0), 0U) << run.output;
    EXPECT_NE(run.output.find(expected), std::string::npos) << run.output;
  }
}

TEST_F(SnapshotCliTest, WithoutEglOneClearErrorLineAndExitTwo) {
  // GLVND finds no EGL vendor library: as on a machine without Mesa's EGL or a GPU driver.
  const CommandResult run = RunNicobench(
      "snapshot --dataset " + Dataset() + " --trial 0 --out " + (dir_ / "none").string(),
      "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.rfind("error: EGL: ", 0), 0U) << run.output;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
}

}  // namespace
}  // namespace nicobench::render
