// Runs the real nicobench binary: help, unknown options, subcommand dispatch.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

CommandResult RunNicobench(const std::string& args) {
  const std::string command = std::string(NICOBENCH_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 512> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST(CliTest, HelpListsEverySubcommand) {
  const CommandResult run = RunNicobench("--help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  for (const char* name :
       {"generate", "features", "som", "esn", "snapshot", "bench", "compare", "reproduce"}) {
    EXPECT_NE(run.output.find(name), std::string::npos) << name << " missing in\n" << run.output;
  }
}

TEST(CliTest, EverySubcommandHasHelp) {
  for (const char* name :
       {"generate", "features", "som", "esn", "snapshot", "bench", "compare", "reproduce"}) {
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
