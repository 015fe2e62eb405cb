#pragma once
// Helpers shared by the test executables.
#include <millsim/registry.hpp>
#include <millsim/app/run/run.hpp>
#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/files/state_file.hpp>
#include <millsim/scenario.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace test_support {

namespace fs = std::filesystem;

inline const fs::path source_dir{MILLSIM_SOURCE_DIR};
inline const fs::path binary_dir{MILLSIM_BINARY_DIR};
inline const fs::path plugin_sets{MILLSIM_TEST_PLUGIN_SETS};
inline const std::string cli{MILLSIM_CLI};
/// A path in single quotes, for a shell command line.
inline std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command, returning its exit code and combined output.
inline CommandResult run(const std::string& command) {
  CommandResult result;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe.release());
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

/// A fresh folder under the test build folder, named after the test.
inline fs::path scratch_dir(const std::string& name) {
  fs::path dir = binary_dir / "tests" / "scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A registry with the project's plugins and the well-formed test plugins.
inline void load_plugins(millsim::PluginRegistry& registry) {
  for (const auto& folder : millsim::PluginRegistry::default_search_path()) registry.load_folder(folder);
  registry.load_folder(plugin_sets / "kinds");
}

/// The message of the InputError that `f` throws ("" if none).
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const millsim::InputError& e) {
    return e.what();
  }
  return "";
}

/// A small valid scenario other tests modify; keep it in sync with docs/scenarios.md.
inline const char* minimal_scenario = R"(scenario: minimal
materials:
  steel: {density: 7640}
time: {dt: 1.0e-5, end: 1.0e-3}
bodies:
  - type: spheres
    material: steel
    radius: 0.0075
    positions: [[0, 0, 0.1], [0.02, 0, 0.1]]
  - type: plane
    material: steel
    point: [0, 0, 0]
    normal: [0, 0, 1]
contact:
  type: linear_spring_slider_damper
  kn: 1.0e5
  restitution: 0.8
  mu: 0.75
)";

}  // namespace test_support
