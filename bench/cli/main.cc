// nicobench: the command-line entry point. Errors in user input end with one line
// "error: <file or option>: <what was expected>" and exit code 2.
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

#include "bench/cli/subcommand.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/interrupt_cleanup.h"
#include "core/distributed/communicator.h"

int main(int argc, char** argv) {
  // Ctrl-C, kill and a closed terminal remove temporary files and end workers.
  nicobench::InstallInterruptHandlers();
  // Under mpirun or srun: MPI starts here, before any worker process forks. A rank that
  // fails ends the whole job (Abort), so that no rank waits for it forever.
  const nicobench::Communicator& world = nicobench::Communicator::World();
  const auto fail = [&world](const std::string& message, int code) {
    if (world.distributed()) world.Abort(message, code);
    std::cerr << "error: " << message << "\n";
    return code;
  };
  CLI::App app{
      "nicobench: a benchmark suite that rebuilds, headless and end to end, SOM + ESN motion\n"
      "phase recognition on a simulated NICO humanoid (Gregor & Farkas).\n"
      "Run 'nicobench SUBCOMMAND --help' for the options of each subcommand."};
  app.name("nicobench");
  app.require_subcommand(1);
  app.set_version_flag("--version", "nicobench " + nicobench::GitCommit());

  nicobench::cli::CommandContext context;
  nicobench::cli::AddSubcommands(app, context);

  // Before CLI11, whose message for both would be "A subcommand is required".
  if (argc >= 2) {
    const std::string first = argv[1];
    std::string names;
    bool known = first == "--help" || first == "-h" || first == "--version";
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || first == sub->get_name();
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "error: " << first << ": "
                << (first.rfind('-', 0) == 0 ? "unknown option" : "unknown subcommand")
                << ", expected a subcommand (" << names << "; see 'nicobench --help')\n";
      return 2;
    }
  }

  // The subcommands that divide their work over ranks; any other under mpirun would run K
  // times over and write the same files at once.
  if (world.distributed() && argc >= 2) {
    const std::string first = argv[1];
    if (first != "generate" && first != "features" && first != "som" && first != "esn" &&
        first != "reproduce" && first != "study" && first.rfind('-', 0) != 0) {
      return fail(first + ": expected a single process: under mpirun only 'generate', "
                          "'features', 'som', 'esn', 'reproduce' and 'study' divide their work "
                          "over ranks so far (README, \"MPI\")",
                  2);
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see 'nicobench --help')", 2);
  } catch (const nicobench::InputError& e) {
    return fail(e.what(), 2);
  } catch (const nicobench::InternalError& e) {
    if (world.distributed()) world.Abort(e.what(), 3);
    std::cerr << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
  return context.exit_code;
}
