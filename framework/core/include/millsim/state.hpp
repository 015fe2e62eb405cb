#pragma once
/// Saved state of a run: what is needed to continue it exactly besides the spheres (the scene's):
/// the time and each contact's identity, normal and history columns. Geometry, materials and
/// plugins come from the scenario. The file format (HDF5) is the application's
/// (millsim/app/state_file.hpp); see docs/state.md.
#include <millsim/contacts.hpp>
#include <millsim/plugin.hpp>
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <map>
#include <string>

namespace millsim {

inline constexpr std::int64_t state_format_version = 3;  // 3: /plugins (and /energy_work in checkpoints); 2: /spheres/id (rows in the run's memory order)

struct MILLSIM_API StateHeader {
  std::string scenario;
  double time = 0.0;
  std::int64_t step = 0;
  double dt = 0.0;
  bool staggered = false;  ///< velocities are at t - dt/2 (leapfrog), not at t
  double time_origin = 0.0;  ///< the saved run's clock: time = time_origin + (step - step_origin) dt
  std::int64_t step_origin = 0;
};

/// What a state file gives back: the header and the contacts of the last force evaluation
/// (identity, normal, history; the detector finds geometry again).
struct MILLSIM_API SavedState {
  StateHeader header;
  ContactList contacts;
  /// The plugins' saved states (Plugin::save_state), by plugin key: "<scenario block path>.<name>",
  /// e.g. "wear.0.<name>", "recorders.2.<name>".
  std::map<std::string, PluginState> plugins;
  std::filesystem::path file;
  bool keep_contact_history = true;
  bool keep_plugin_states = true;  ///< false: plugins start afresh (a wear study's next step)
  /// A checkpoint's extras (Simulation::saved_state(true)): the energy integrals (EnergyLedger
  /// work then mesh_work, 5 values each); the recorders' states are among `plugins`.
  std::vector<double> energy_work;
  /// A checkpoint's states of the application's own outputs (e.g. "wear_output": the wear
  /// file's rotation snapshots), by key, as plugin states are.
  std::map<std::string, PluginState> app;
  /// The run resumes in the folder that wrote this checkpoint: recorders take their states and
  /// continue their files, the energy integrals go on. Otherwise recorders start afresh.
  bool resume = false;
};

}  // namespace millsim
