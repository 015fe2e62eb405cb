#pragma once
// Reading the `bodies` list of a scenario (internal to the kernel).
#include <millsim/params.hpp>
#include <millsim/scene.hpp>

#include <filesystem>

namespace millsim {

void read_bodies(const BlockValidator& check, YAML::Node list, const std::filesystem::path& dir, Scene& scene);

}  // namespace millsim
