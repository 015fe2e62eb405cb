#pragma once
// Reading the `bodies` list of a scenario (internal to the kernel).
#include <millsim/params.hpp>
#include <millsim/scene.hpp>

#include <filesystem>

namespace millsim {

/// Returns whether every body was built (one with an error that added nothing was not: what
/// needs the scene, such as a wear model's mesh, then follows from that error).
bool read_bodies(const BlockValidator& check, YAML::Node list, const std::filesystem::path& dir, Scene& scene);

/// A turning mesh (a mill's liner, a drum's shell) must enclose the spheres: none may start on
/// the back of its facets (`checks.spheres_inside_turning_meshes`).
void check_enclosure(const BlockValidator& check, const YAML::Node& list, const Scene& scene);

}  // namespace millsim
