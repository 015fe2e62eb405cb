#pragma once
/// Loading a YAML scenario into a scene plus plugin selections. See docs/scenarios.md.
#include <millsim/error.hpp>
#include <millsim/export.hpp>
#include <millsim/params.hpp>
#include <millsim/plugin.hpp>
#include <millsim/scene.hpp>
#include <millsim/state.hpp>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace millsim {

class PluginRegistry;

/// A plugin chosen by a scenario block `{type: name, ...parameters}`.
struct MILLSIM_API PluginSelection {
  PluginKind kind = PluginKind::recorder;
  std::string name;
  std::string path;  ///< key path of its block, e.g. "recorders.0"
  Params params;
};

struct MILLSIM_API TimeSettings {
  double dt = 0.0;   ///< s
  double end = 0.0;  ///< s
  bool dt_auto = false;         ///< dt chosen by the time-step advisor
  double energy_budget = 0.01;  ///< artificial energy budget of the advisor
  double impact_speed = 5.0;    ///< m/s, for the advisor's overlap estimate
  std::int64_t steps(double start = 0.0) const;  ///< number of steps from `start` to `end`
};

/// Limits beyond which a run is stopped as numerically invalid (exit code 3).
struct MILLSIM_API FailureChecks {
  double max_overlap = 0.5;      ///< largest overlap, as a fraction of the sphere radius
  double max_step_travel = 0.5;  ///< largest distance moved in one step, as a fraction of the radius
  double max_speed = 0.0;        ///< m/s; 0: ten times the fastest plausible speed of the scene
};

struct MILLSIM_API Scenario {
  std::string name;
  std::filesystem::path file;
  std::filesystem::path dir;  ///< relative paths in the scenario resolve against this
  YamlContext context;
  YAML::Node root;  ///< after --set overrides, with defaults filled in
  Scene scene;
  TimeSettings time;
  FailureChecks checks;
  PluginSelection detector;
  PluginSelection contact_law;
  std::vector<PluginSelection> recorders;
  std::vector<PluginSelection> wear_models;
  std::filesystem::path output_dir;  ///< as the scenario gives it (relative to the working dir)
  bool write_final_state = true;     ///< output.final_state
  std::optional<SavedState> initial_state;  ///< initial_state: the spheres are already in `scene`
};

/// Parses a YAML file; a syntax error becomes an InputError with file:line:col.
MILLSIM_API YAML::Node load_yaml_file(const std::filesystem::path& file);

/// Applies "a.b.c=value" overrides (value parsed as YAML; numeric parts index sequences).
/// Records each overridden path in `context` so messages can point at the command line.
MILLSIM_API void apply_overrides(YAML::Node root, const std::vector<std::string>& overrides,
                                 YamlContext& context);

/// Reads, overrides and validates a scenario, loading plugin folders it lists into `registry`.
/// Throws InputError listing every problem found.
MILLSIM_API Scenario load_scenario(const std::filesystem::path& file,
                                   const std::vector<std::string>& overrides,
                                   PluginRegistry& registry);

/// The same from YAML text (tests, tools); `name` stands in for the file name in messages.
MILLSIM_API Scenario load_scenario_text(const std::string& yaml, const std::string& name,
                                        const std::vector<std::string>& overrides,
                                        PluginRegistry& registry,
                                        const std::filesystem::path& dir = ".");

}  // namespace millsim
