#include <iostream>

#include "bench/cli/subcommand.h"

namespace nicobench::cli {

const std::vector<SubcommandEntry>& Subcommands() {
  static const std::vector<SubcommandEntry> entries = {
      {"generate", "simulate trials of the 7 actions and write the HDF5 dataset",
       AddGenerateCommand, 4},
      {"features", "correlation, Ward clustering and feature selection on a dataset",
       AddFeaturesCommand, 5},
      {"som", "train the arm and hand Self-Organising Maps", AddSomCommand, 6},
      {"esn", "train and evaluate the Echo State Network phase recognisers", AddEsnCommand, 7},
      {"snapshot", "render offscreen EGL snapshots of logged trial frames", AddSnapshotCommand, 9},
      {"bench", "time every stage at 1 and 2 threads and report speed-ups", AddBenchCommand, 8},
      {"compare", "compare results.json with a baseline; exit 1 on a regression", AddCompareCommand,
       8},
      {"reproduce", "run the whole paper end to end and write results and report",
       AddReproduceCommand, 8},
  };
  return entries;
}

void AddSubcommands(CLI::App& app, CommandContext& context) {
  for (const SubcommandEntry& entry : Subcommands()) {
    if (entry.add != nullptr) {
      entry.add(app, context);
      continue;
    }
    CLI::App* sub = app.add_subcommand(entry.name, std::string(entry.summary) + " (not built yet)");
    sub->allow_extras();
    const std::string name = entry.name;
    const int issue = entry.issue;
    sub->callback([name, issue, &context] {
      std::cerr << "nicobench " << name << ": not built yet (issue " << issue << ")\n";
      context.exit_code = 2;
    });
  }
}

}  // namespace nicobench::cli
