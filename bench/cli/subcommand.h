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

// The subcommands (bench/cli/<name>_command.cc).
void AddBenchCommand(CLI::App& app, CommandContext& context);
void AddCodebookCommand(CLI::App& app, CommandContext& context);
void AddCompareCommand(CLI::App& app, CommandContext& context);
void AddEsnCommand(CLI::App& app, CommandContext& context);
void AddFeaturesCommand(CLI::App& app, CommandContext& context);
void AddGenerateCommand(CLI::App& app, CommandContext& context);
void AddImagineCommand(CLI::App& app, CommandContext& context);
void AddPredictCommand(CLI::App& app, CommandContext& context);
void AddReportCommand(CLI::App& app, CommandContext& context);
void AddReproduceCommand(CLI::App& app, CommandContext& context);
void AddSnapshotCommand(CLI::App& app, CommandContext& context);
void AddSomCommand(CLI::App& app, CommandContext& context);
void AddStudyCommand(CLI::App& app, CommandContext& context);
void AddSuccessorCommand(CLI::App& app, CommandContext& context);

// Registers all subcommands on `app`, in the order `nicobench --help` lists them.
void AddSubcommands(CLI::App& app, CommandContext& context);

}  // namespace nicobench::cli
