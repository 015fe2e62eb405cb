// The `millsim` command line: run, check, timestep, mesh, report, wear, real-wear and plugins
// (docs/architecture.md#where-to-add; README.md). Each subcommand is added by its own function (cli.hpp); this parses, runs the
// chosen one and turns an error into its message and exit code (millsim/app/run/exit_code.hpp).
#include "cli.hpp"

#include <millsim/error.hpp>
#include <millsim/version.hpp>

#include <filesystem>
#include <iostream>

namespace {

using namespace millsim;

/// An error that ended a command, as the user reads it.
void print_error(const std::exception& error) {
  const std::string what = cli::with_doc_paths(error.what());
  switch (exit_code_of(error)) {
    case ExitCode::input: std::cerr << "millsim: error:\n" << what << "\n"; break;
    case ExitCode::numerical: std::cerr << "millsim: numerical failure: " << what << "\n"; break;
    default: std::cerr << "millsim: " << what << "\n"; break;
  }
}

/// What `millsim --help` adds below the subcommands: the inputs `run` takes, where plugins are
/// found, and where the documentation is.
std::string help_footer() {
  const std::filesystem::path docs = cli::docs_folder();
  return "\n`millsim run FILE` runs a scenario, a wear study or a sweep (a file with a `study:` block of type wear or "
         "sweep);\n`millsim SUBCOMMAND --help` gives a subcommand's options.\nPlugins: millsim's own, then the folders of "
         "MILLSIM_PLUGIN_PATH (colon-separated), --plugin-path DIR,\nand a scenario's `plugins: {paths: [...]}`.\n"
         "Documentation: " +
         (docs.empty() ? std::string("docs/ of the source tree") : docs.string()) +
         " (README.md there or in the source tree; scenarios.md, wear-study.md, sweeps.md, writing-plugins.md)";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"millsim - discrete element simulation of tumbling ball mills"};
  app.set_version_flag("--version", std::string("millsim ") + MILLSIM_VERSION);
  app.require_subcommand(1);
  app.footer(help_footer());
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
