#pragma once
/// Saved state of a run (HDF5): what is needed to continue it exactly - every sphere's position,
/// velocities, radius, mass and material, the time, and each contact's identity, normal and
/// history columns. Geometry, materials and plugins come from the scenario. See docs/state.md.
#include <millsim/contacts.hpp>
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <string>

namespace millsim {

inline constexpr std::int64_t state_format_version = 2;  // 2: /spheres/id (rows in the run's memory order)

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
  std::filesystem::path file;
  bool keep_contact_history = true;
};

MILLSIM_API void write_state(const std::filesystem::path& file, const Scene& scene, const ContactList& contacts,
                             const StateHeader& header);

/// Reads a state file into `scene`, replacing its spheres' state. The file must hold as many
/// spheres as the scene and name only materials the scene has; throws InputError otherwise.
MILLSIM_API SavedState read_state(const std::filesystem::path& file, Scene& scene);

}  // namespace millsim
