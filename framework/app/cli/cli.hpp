#pragma once
// The `millsim` command line's parts (docs/architecture.md#where-to-add; README.md): one function per subcommand adds it, its
// options and its action to the app; main() parses and runs the one chosen.
#include <millsim/app/run/exit_code.hpp>
#include <millsim/registry.hpp>
#include <millsim/scene.hpp>

#include <CLI/CLI.hpp>

#include <functional>
#include <filesystem>
#include <string>
#include <vector>

namespace millsim::cli {

/// A subcommand and what it does when chosen.
struct Command {
  CLI::App* app;
  std::function<ExitCode()> action;
};

Command add_run_command(CLI::App& app);
Command add_check_command(CLI::App& app);
Command add_timestep_command(CLI::App& app);
Command add_mesh_command(CLI::App& app);
Command add_report_command(CLI::App& app);
Command add_wear_command(CLI::App& app);
Command add_real_wear_command(CLI::App& app);
Command add_plugins_command(CLI::App& app);

// ---- shared by several subcommands ----

/// The scenario file a subcommand takes as its first argument (required unless `optional`).
CLI::Option* add_scenario_argument(CLI::App* command, std::string& file, bool optional = false);
/// `--set a.b.c=value` (repeatable).
CLI::Option* add_set_option(CLI::App* command, std::vector<std::string>& overrides);
/// `--plugin-path FOLDER` (repeatable): plugin folders searched after the default ones.
void add_plugin_path_option(CLI::App* command, std::vector<std::string>& folders);

/// The default plugin folders, then `extra_folders`, loaded into `registry`.
void load_default_plugins(PluginRegistry& registry, const std::vector<std::string>& extra_folders);

/// Runs tools/<folder>/<script> (installed or in the source tree) with Debian's python3, where
/// python3-matplotlib installs (tools/install-deps.sh), before any other on PATH.
void run_plot_script(const std::string& script, const std::string& arguments, const std::string& folder = "wear");

/// Where the documentation is: the installed share/doc/millsim beside this executable, else the
/// source tree's docs/ (a build tree's millsim), else empty.
std::filesystem::path docs_folder();

/// `text` with every "docs/..." reference pointing into the installed documentation folder when
/// this millsim is installed (the source tree's relative paths mean nothing there).
std::string with_doc_paths(const std::string& text);

/// The numbers a scene builder derived (a mill's mean diameter, rpm, balls), one per line.
void print_derived(const Scene& scene);

}  // namespace millsim::cli
