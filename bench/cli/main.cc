// nicobench: the command-line entry point. Errors in user input end with one line
// "error: <file or option>: <what was expected>" and exit code 2.
#include <CLI/CLI.hpp>

#include <iostream>

#include "bench/cli/subcommand.h"
#include "core/common/build_info.h"
#include "core/common/check.h"

int main(int argc, char** argv) {
  CLI::App app{
      "nicobench: a benchmark suite that rebuilds, headless and end to end, SOM + ESN motion\n"
      "phase recognition on a simulated NICO humanoid (Gregor & Farkas).\n"
      "Run 'nicobench SUBCOMMAND --help' for the options of each subcommand."};
  app.name("nicobench");
  app.require_subcommand(1);
  app.set_version_flag("--version", "nicobench " + nicobench::GitCommit());

  nicobench::cli::CommandContext context;
  nicobench::cli::AddSubcommands(app, context);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see 'nicobench --help')\n";
    return 2;
  } catch (const nicobench::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const nicobench::InternalError& e) {
    std::cerr << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return context.exit_code;
}
