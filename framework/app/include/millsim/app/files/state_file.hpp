#pragma once
/// The state file (HDF5, docs/state.md): a run's spheres, time and contacts, to continue it.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>
#include <millsim/simulation.hpp>
#include <millsim/state.hpp>

#include <filesystem>

namespace millsim {

/// Writes the scene's spheres and the state's header, contacts and plugin states.
MILLSIM_API void write_state(const std::filesystem::path& file, const Scene& scene, const SavedState& state);

/// Reads a state file into `scene`, replacing its spheres' state. The file must hold as many
/// spheres as the scene and name only materials the scene has; throws InputError otherwise.
MILLSIM_API SavedState read_state(const std::filesystem::path& file, Scene& scene);

/// Writes the state that continues `simulation` exactly.
MILLSIM_API void write_state_file(const std::filesystem::path& file, const Simulation& simulation);

/// Goes back (or forward) to a state saved from this scene: spheres, time and contacts.
MILLSIM_API void read_state_file(const std::filesystem::path& file, Simulation& simulation);

}  // namespace millsim
