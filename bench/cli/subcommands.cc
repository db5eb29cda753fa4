#include "bench/cli/subcommand.h"

namespace nicobench::cli {

void AddSubcommands(CLI::App& app, CommandContext& context) {
  for (const AddSubcommandFn add :
       {AddGenerateCommand, AddFeaturesCommand, AddSomCommand, AddEsnCommand, AddPredictCommand,
        AddSuccessorCommand, AddImagineCommand, AddSnapshotCommand, AddCodebookCommand,
        AddBenchCommand, AddCompareCommand, AddReproduceCommand, AddStudyCommand,
        AddReportCommand}) {
    add(app, context);
  }
}

}  // namespace nicobench::cli
