// Runs the real nicobench binary and interrupts it: SIGINT and SIGTERM mid-generate and
// mid-reproduce leave no temporary file (and no stale results.json) and exit 130 / 143;
// a damaged cached dataset is set aside and regenerated; outputs and inputs that are not
// regular files are refused with what they are.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/bench/cli/run_nicobench.h"

namespace {

namespace fs = std::filesystem;
using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;

class InterruptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nicobench_interrupt_cli_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Starts nicobench with `args` (stdout and stderr to /dev/null); returns its pid.
  static pid_t Start(const std::vector<std::string>& args) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      std::vector<char*> argv = {const_cast<char*>(NICOBENCH_BINARY)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(NICOBENCH_BINARY, argv.data());
      ::_exit(127);
    }
    return pid;
  }

  // Waits until a hidden temporary file appears in `dir` (the run is mid-write).
  bool WaitForTemporary(std::chrono::seconds limit) const { return WaitForTemporary(dir_, limit); }
  static bool WaitForTemporary(const fs::path& dir, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      std::error_code ignored;
      for (const auto& entry : fs::directory_iterator(dir, ignored)) {
        if (entry.path().filename().string().find(".tmp-") != std::string::npos) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  std::vector<std::string> Leftovers() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }

  // Files under `dir` (recursively) whose name holds `part`.
  static std::vector<std::string> FilesNamed(const fs::path& dir, const std::string& part) {
    std::vector<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.find(part) != std::string::npos) names.push_back(entry.path().string());
    }
    return names;
  }

  // A finished small run in dir_/run, then a rerun with another seed interrupted while it
  // writes its dataset: the old results.json and report.md are gone (they would describe
  // the old seed), and nothing temporary or locked is left.
  void InterruptReproduce(int signal_number) {
    const fs::path run = dir_ / "run";
    const std::string common = "reproduce --preset small --no-snapshots --no-reuse --threads 2 ";
    const CommandResult first =
        RunNicobench(common + "--trials 35 --seed 424201 --out " + run.string());
    ASSERT_EQ(first.exit_code, 0) << first.output;
    ASSERT_TRUE(fs::exists(run / "results.json"));
    const pid_t pid = Start({"reproduce", "--preset", "small", "--no-snapshots", "--no-reuse",
                             "--threads", "2", "--trials", "400", "--seed", "424202", "--out",
                             run.string()});
    ASSERT_TRUE(WaitForTemporary(run, std::chrono::seconds(60)));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, signal_number);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal_number);
    EXPECT_FALSE(fs::exists(run / "results.json"));
    EXPECT_FALSE(fs::exists(run / "report.md"));
    EXPECT_FALSE(fs::exists(run / ".nicobench.lock"));
    const std::vector<std::string> temporaries = FilesNamed(run, ".tmp-");
    EXPECT_TRUE(temporaries.empty()) << temporaries.front();
  }

  void InterruptGenerate(int signal_number) {
    const pid_t pid = Start({"generate", "--trials", "200", "--threads", "2", "--out",
                             (dir_ / "x.h5").string()});
    ASSERT_TRUE(WaitForTemporary(std::chrono::seconds(60)));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // workers are running
    ::kill(pid, signal_number);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal_number);
    EXPECT_TRUE(Leftovers().empty()) << Leftovers().front();
  }

  fs::path dir_;
};

TEST_F(InterruptTest, SigintMidGenerateLeavesNoTemporaryFileAndExits130) {
  InterruptGenerate(SIGINT);
}

TEST_F(InterruptTest, SigtermMidGenerateLeavesNoTemporaryFileAndExits143) {
  InterruptGenerate(SIGTERM);
}

TEST_F(InterruptTest, SigintMidReproduceLeavesNoTemporaryFileAndNoStaleResults) {
  InterruptReproduce(SIGINT);
}

TEST_F(InterruptTest, SigtermMidReproduceLeavesNoTemporaryFileAndNoStaleResults) {
  InterruptReproduce(SIGTERM);
}

TEST_F(InterruptTest, ADamagedCachedDatasetIsSetAsideAndRegenerated) {
  // A seed no other test uses: its cache files are this test's own, and a run of it that was
  // stopped before its clean-up (a timeout) or a build of other simulator code left some.
  const std::string args = "reproduce --preset small --no-snapshots --threads 2 --trials 35 "
                           "--seed 424203 --out ";
  for (const std::string& stale : FilesNamed("datasets/generated", "dataset-35-s424203-")) {
    fs::remove(stale);
  }
  CommandResult run = RunNicobench(args + (dir_ / "a").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::vector<std::string> cached = FilesNamed("datasets/generated", "dataset-35-s424203-");
  // reproduce caches only what a clean git checkout of sim/, datasets/ and core/common/ made.
  if (cached.empty()) GTEST_SKIP() << "dataset cache off: source tree modified or not a git checkout";
  ASSERT_EQ(cached.size(), 1u);
  const fs::path cache = cached.front();
  fs::resize_file(cache, fs::file_size(cache) / 2);
  run = RunNicobench(args + (dir_ / "b").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("cached dataset cannot be read"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(cache.string() + ".broken"));
  run = RunNicobench(args + (dir_ / "c").string());  // the regenerated cache is reused
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output.find("cached dataset cannot be read"), std::string::npos) << run.output;
  fs::remove(cache);
  fs::remove(cache.string() + ".broken");
}

TEST_F(InterruptTest, BenchRefusesAFileAsOutputDirectoryBeforeAnyWork) {
  const fs::path file = dir_ / "taken";
  { std::ofstream(file) << "x"; }
  const CommandResult run =
      RunNicobench("bench --dataset " + file.string() + " --out " + file.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: --out: is a regular file, expected a directory"),
            std::string::npos)
      << run.output;
}

TEST_F(InterruptTest, ADeviceAsOutputIsRefusedAndLeftAlone) {
  const CommandResult run = RunNicobench("generate --trials 7 --out /dev/full");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: /dev/full: is a character device, expected a regular file"),
            std::string::npos)
      << run.output;
  struct stat info {};
  ASSERT_EQ(::stat("/dev/full", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

TEST_F(InterruptTest, ADirectoryAsOutputFileIsRefusedBeforeAnyWork) {
  const auto start = std::chrono::steady_clock::now();
  const CommandResult run = RunNicobench("generate --trials 200 --out " + dir_.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: " + dir_.string() + ": is a directory, expected a regular "
                            "file to write"),
            std::string::npos)
      << run.output;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST_F(InterruptTest, AFifoOrADirectoryAsDatasetIsCalledWhatItIs) {
  const fs::path fifo = dir_ / "pipe.h5";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  CommandResult run = RunNicobench("features --out " + (dir_ / "out").string() + " --dataset " + fifo.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(": is a FIFO, expected an HDF5 file"), std::string::npos)
      << run.output;
  run = RunNicobench("features --out " + (dir_ / "out").string() + " --dataset " + dir_.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(": is a directory, expected an HDF5 file"), std::string::npos)
      << run.output;
  run = RunNicobench("features --out " + (dir_ / "out").string() + " --dataset /dev/zero");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(": is a character device, expected an HDF5 file"), std::string::npos)
      << run.output;
}

}  // namespace
