// The nicobench command line: one subcommand per pipeline stage, each in its own
// <name>_command.cc with an Add<Name>Command function registered in subcommands.cc.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace nicobench::cli {

// Shared by all subcommands of one invocation. A subcommand reports bad input by
// throwing InputError (the CLI prints "error: ..." and exits 2); other outcomes
// (for example `compare` finding a regression) set exit_code.
struct CommandContext {
  int exit_code = 0;
};

using AddSubcommandFn = void (*)(CLI::App& app, CommandContext& context);

struct SubcommandEntry {
  const char* name;
  const char* summary;
  // nullptr while the stage is not built yet: the subcommand then says so and exits 2.
  AddSubcommandFn add;
  // The issue that builds it, named in the "not built yet" message.
  int issue;
};

// Every subcommand, in the order `nicobench --help` lists them.
const std::vector<SubcommandEntry>& Subcommands();

// The implemented subcommands (bench/cli/<name>_command.cc).
void AddBenchCommand(CLI::App& app, CommandContext& context);
void AddCompareCommand(CLI::App& app, CommandContext& context);
void AddEsnCommand(CLI::App& app, CommandContext& context);
void AddFeaturesCommand(CLI::App& app, CommandContext& context);
void AddGenerateCommand(CLI::App& app, CommandContext& context);
void AddReproduceCommand(CLI::App& app, CommandContext& context);
void AddSomCommand(CLI::App& app, CommandContext& context);

// nicobench snapshot (bench/cli/snapshot_command.cc, issue 9).
void AddSnapshotCommand(CLI::App& app, CommandContext& context);

// Registers all subcommands on `app`.
void AddSubcommands(CLI::App& app, CommandContext& context);

}  // namespace nicobench::cli
