#pragma once
/// A loaded scenario: the scene, time settings and plugin selections a run is made of (read from
/// YAML by millsim/app/scenario_file.hpp; docs/scenarios.md).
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
  bool spheres_inside_turning_meshes = true;  ///< refuse spheres that start behind a turning mesh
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
  double checkpoint_every = 0.0;       ///< output.checkpoint_every: simulated s between checkpoints, 0: none
  double checkpoint_every_wall = 0.0;  ///< output.checkpoint_every_wall: wall s between checkpoints, 0: none
  std::vector<std::string> overrides;  ///< the `key=value` overrides it was loaded with, in order
  std::optional<SavedState> initial_state;  ///< initial_state: the spheres are already in `scene`
};

}  // namespace millsim
