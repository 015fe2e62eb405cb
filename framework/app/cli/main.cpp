// The `millsim` command line: run, check, timestep, mesh, report, wear, real-wear and plugins
// (docs/architecture.md#where-to-add; README.md). Each subcommand is added by its own function (cli.hpp); this parses, runs the
// chosen one and turns an error into its message and exit code (millsim/app/run/exit_code.hpp).
#include "cli.hpp"

#include <millsim/error.hpp>
#include <millsim/version.hpp>

#include <iostream>

namespace {

using namespace millsim;

/// An error that ended a command, as the user reads it.
void print_error(const std::exception& error) {
  switch (exit_code_of(error)) {
    case ExitCode::input: std::cerr << "millsim: error:\n" << error.what() << "\n"; break;
    case ExitCode::numerical: std::cerr << "millsim: numerical failure: " << error.what() << "\n"; break;
    default: std::cerr << "millsim: " << error.what() << "\n"; break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"millsim - discrete element simulation of tumbling ball mills"};
  app.set_version_flag("--version", std::string("millsim ") + MILLSIM_VERSION);
  app.require_subcommand(1);
  const std::vector<cli::Command> commands{
      cli::add_run_command(app),      cli::add_check_command(app),  cli::add_timestep_command(app),
      cli::add_mesh_command(app),     cli::add_report_command(app), cli::add_wear_command(app),
      cli::add_real_wear_command(app), cli::add_plugins_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return to_int(app.exit(e) == to_int(ExitCode::ok) ? ExitCode::ok : ExitCode::input);
  }
  try {
    for (const cli::Command& command : commands)
      if (*command.app) return to_int(command.action());
  } catch (const std::exception& e) {
    print_error(e);
    return to_int(exit_code_of(e));
  }
  return to_int(ExitCode::other);
}
