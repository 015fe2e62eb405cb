// What several subcommands share: the scenario argument, --set, --plugin-path, the plugin
// folders, the plot scripts and the scene's derived numbers.
#include "cli.hpp"

#include <millsim/app/sweep/shell.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <regex>

namespace millsim::cli {

namespace fs = std::filesystem;

CLI::Option* add_scenario_argument(CLI::App* command, std::string& file, bool optional) {
  CLI::Option* option = command->add_option("scenario", file, "scenario YAML file")->check(CLI::ExistingFile);
  return optional ? option : option->required();
}

CLI::Option* add_set_option(CLI::App* command, std::vector<std::string>& overrides) {
  return command->add_option("--set", overrides, "override a scenario key: a.b.c=value (repeatable)");
}

void add_plugin_path_option(CLI::App* command, std::vector<std::string>& folders) {
  command->add_option("--plugin-path", folders, "extra plugin folder (repeatable)");
}

void load_default_plugins(PluginRegistry& registry, const std::vector<std::string>& extra_folders) {
  for (const auto& folder : PluginRegistry::default_search_path()) registry.load_folder(folder);
  for (const auto& folder : extra_folders) registry.load_folder(folder);
}

void run_plot_script(const std::string& script, const std::string& arguments, const std::string& folder) {
  std::error_code error;
  const fs::path exe = fs::canonical("/proc/self/exe", error);
  fs::path found;
  for (const fs::path& candidate : {exe.parent_path().parent_path() / "share/millsim/tools" / script,
                                    fs::path(MILLSIM_SOURCE_DIR) / "tools" / folder / script})
    if (found.empty() && fs::exists(candidate)) found = candidate;
  if (found.empty()) {
    std::cout << "note: " << script << " not found: no plots\n";
    return;
  }
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " + shell_quote(found.string()) + " " + arguments;
  if (std::system(command.c_str()) != 0)
    std::cout << "note: the plots failed (they need python3 with matplotlib, numpy and yaml, which tools/install-deps.sh installs); "
                 "the tables are written\n";
}

namespace {

/// This executable's share/doc/millsim, where an install puts the docs.
fs::path installed_docs() {
  std::error_code error;
  const fs::path exe = fs::canonical("/proc/self/exe", error);
  return error ? fs::path() : exe.parent_path().parent_path() / "share" / "doc" / "millsim";
}

}  // namespace

fs::path docs_folder() {
  if (const fs::path installed = installed_docs(); fs::exists(installed / "scenarios.md")) return installed;
  if (const fs::path source = fs::path(MILLSIM_SOURCE_DIR) / "docs"; fs::exists(source / "scenarios.md")) return source;
  return {};
}

std::string with_doc_paths(const std::string& text) {
  const fs::path installed = installed_docs();
  if (!fs::exists(installed / "scenarios.md")) return text;
  static const std::regex reference(R"((^|[\s(`'"])docs/)");
  return std::regex_replace(text, reference, "$1" + installed.string() + "/");
}

void print_derived(const Scene& scene) {
  for (const auto& [key, value] : scene.derived) std::cout << "  " << key << " = " << value << "\n";
}

}  // namespace millsim::cli
