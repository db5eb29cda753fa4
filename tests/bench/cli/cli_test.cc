// Runs the real nicobench binary: help, unknown options, subcommand dispatch.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "tests/bench/cli/run_nicobench.h"

namespace {

using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;

TEST(CliTest, HelpListsEverySubcommand) {
  const CommandResult run = RunNicobench("--help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"generate", "features", "som", "esn", "snapshot", "codebook", "bench",
                           "compare", "reproduce", "study", "report"}) {
    EXPECT_NE(run.output.find(name), std::string::npos) << name << " missing in\n" << run.output;
  }
}

TEST(CliTest, EverySubcommandHasHelp) {
  for (const char* name : {"generate", "features", "som", "esn", "snapshot", "codebook", "bench",
                           "compare", "reproduce", "study", "report"}) {
    const CommandResult run = RunNicobench(std::string(name) + " --help");
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.output;
    EXPECT_NE(run.output.find(name), std::string::npos) << run.output;
  }
}

TEST(CliTest, UnknownOptionIsAnErrorWithExitTwo) {
  const CommandResult run = RunNicobench("--no-such-option");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.rfind("error: ", 0), 0u) << run.output;
}

TEST(CliTest, UnknownSubcommandIsAnError) {
  const CommandResult run = RunNicobench("frobnicate");
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

TEST(CliTest, MissingSubcommandIsAnError) {
  const CommandResult run = RunNicobench("");
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

TEST(CliTest, VersionNamesTheCommit) {
  const CommandResult run = RunNicobench("--version");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output.rfind("nicobench ", 0), 0u) << run.output;
}

}  // namespace
