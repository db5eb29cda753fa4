// Edge values at the command-line boundary: each is refused with one line naming the
// option and what was expected, exit 2, before any work; the ranges are the config's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/bench/cli/run_nicobench.h"

namespace {

namespace fs = std::filesystem;
using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;

struct EdgeCase {
  std::string args;
  std::string message;  // the whole first line
};

// Names the ctest entry after the command line, not the bytes of the struct.
void PrintTo(const EdgeCase& edge, std::ostream* out) { *out << edge.args; }

class EdgeValuesTest : public ::testing::TestWithParam<EdgeCase> {};

TEST_P(EdgeValuesTest, IsRefusedWithOneLineAndExitTwo) {
  const EdgeCase& edge = GetParam();
  const CommandResult run = RunNicobench(edge.args);
  EXPECT_EQ(run.exit_code, 2) << edge.args << "\n" << run.output;
  EXPECT_EQ(run.output.substr(0, run.output.find('\n')), edge.message) << edge.args;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
}

const std::string kHelp = " (see 'nicobench --help')";
const std::string kSubcommands =
    "expected a subcommand (generate, features, som, esn, predict, successor, imagine, snapshot, "
    "codebook, "
    "bench, compare, reproduce, study, report; "
    "see 'nicobench --help')";

INSTANTIATE_TEST_SUITE_P(
    Cli, EdgeValuesTest,
    ::testing::Values(
        EdgeCase{"frobnicate", "error: frobnicate: unknown subcommand, " + kSubcommands},
        EdgeCase{"--frobnicate", "error: --frobnicate: unknown option, " + kSubcommands},
        EdgeCase{"generate --trials 0 --out x.h5",
                 "error: --trials: expected an integer in [1, 1000000], got '0'" + kHelp},
        EdgeCase{"generate --trials abc --out x.h5",
                 "error: --trials: expected an integer in [1, 1000000], got 'abc'" + kHelp},
        EdgeCase{"generate --trials 1000000000000 --out x.h5",
                 "error: --trials: expected an integer in [1, 1000000], got '1000000000000'" +
                     kHelp},
        EdgeCase{"generate --seed -1 --out x.h5",
                 "error: --seed: expected an integer in [0, 4611686018427387904], got '-1'" +
                     kHelp},
        EdgeCase{"generate --trials 10 --shard 0/4294967295 --out x.h5",
                 "error: --shard: expected I/K with 0 <= I < K <= 1000000 (e.g. 0/4), got "
                 "'0/4294967295'"},
        EdgeCase{"generate --merge out.h5 a.h5 b.h5 --shard 0/2",
                 "error: --shard excludes --merge" + kHelp},
        EdgeCase{"generate --merge --virtual out.h5 a.h5",
                 "error: --merge: expected paths OUT IN..., got the option '--virtual' among them "
                 "(put options before --merge)"},
        EdgeCase{"features --dataset d.h5 --out o --window 0",
                 "error: --window: expected an integer in [1, 600], got '0'" + kHelp},
        EdgeCase{"features --dataset d.h5 --out o --window -5",
                 "error: --window: expected an integer in [1, 600], got '-5'" + kHelp},
        EdgeCase{"features --dataset d.h5 --out o --window 100000",
                 "error: --window: expected an integer in [1, 600], got '100000'" + kHelp},
        EdgeCase{"features --dataset d.h5 --out o --stride 0",
                 "error: --stride: expected an integer in [1, 600], got '0'" + kHelp},
        EdgeCase{"features --dataset d.h5 --out o --tau 3",
                 "error: --tau: expected a number in (0, 2], got '3'" + kHelp},
        EdgeCase{"som --dataset d.h5 --features f --out o --arm 99999999999x2",
                 "error: --arm: expected an integer in [1, 200], got '99999999999'" + kHelp},
        EdgeCase{"som --dataset d.h5 --features f --out o --arm 65536x65536",
                 "error: --arm: expected an integer in [1, 200], got '65536'" + kHelp},
        EdgeCase{"reproduce --trials 6",
                 "error: --trials: expected an integer in [7, 1000000], got '6'" + kHelp},
        EdgeCase{"study --seeds 0",
                 "error: --seeds: expected an integer in [1, 100], got '0'" + kHelp},
        EdgeCase{"study --seeds 3 --preset small --ablations raw,pca --out o",
                 "error: --ablations: expected all, none or a comma-separated list of combined, "
                 "raw, one_hot, arm_only, hand_only, online, no_bias, got 'pca'"},
        EdgeCase{"study --preset huge", "error: --preset: huge not in {paper,small}" + kHelp}));

class EarlyValidationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nicobench_early_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Runs from dir_ (outside the repository): installed data must still be found.
  CommandResult RunHere(const std::string& args) const {
    return RunNicobench("--help >/dev/null; cd '" + dir_.string() + "' && '" +
                        std::string(NICOBENCH_BINARY) + "' " + args);
  }
  fs::path dir_;
};

TEST_F(EarlyValidationTest, AConfigThatFailsAtTheLastStageFailsBeforeTheFirst) {
  std::ofstream(dir_ / "c.json") << R"({"preset": "small", "snapshots": {"camera": "nope"}})";
  const auto start = std::chrono::steady_clock::now();
  const CommandResult run = RunHere("reproduce --config c.json --out run");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  // The ESN grid (a relative default) was found from here: the camera is the error.
  EXPECT_NE(run.output.find("error: snapshots.camera: expected one of front, "), std::string::npos)
      << run.output;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  EXPECT_FALSE(fs::exists(dir_ / "run"));  // refused before the run directory was made
}

TEST_F(EarlyValidationTest, OutputPathsAreCheckedFirst) {
  std::ofstream(dir_ / "f") << "x";
  CommandResult run = RunHere("reproduce --preset small --out f");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: f: is a regular file, expected a directory"),
            std::string::npos)
      << run.output;
  fs::create_directories(dir_ / "held");
  std::ofstream(dir_ / "held" / ".nicobench.lock") << getppid() << "\n";
  run = RunHere("reproduce --preset small --out held");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: held: in use by another nicobench run (pid " +
                            std::to_string(getppid())),
            std::string::npos)
      << run.output;
}

TEST_F(EarlyValidationTest, ConfigValuesAreOneLineErrorsNamingTheFile) {
  std::ofstream(dir_ / "big.json") << R"({"trials": 1e400})";
  CommandResult run = RunHere("reproduce --config big.json --out run");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.rfind("error: big.json: not valid JSON: number overflow parsing '1e400'", 0),
            0u)
      << run.output;
  EXPECT_EQ(run.output.find("json.exception"), std::string::npos) << run.output;
  run = RunHere("reproduce --config /dev/zero --out run");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: /dev/zero: is a character device, expected a JSON config"),
            std::string::npos)
      << run.output;
  run = RunHere("compare . .");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("error: .: is a directory, expected a JSON file"), std::string::npos)
      << run.output;
}

}  // namespace
