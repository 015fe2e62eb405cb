#pragma once
// What the body readers of a scenario's `bodies` list share (docs/scenarios.md#bodies): the
// material and motion keys, and one reader per body type, all of one signature so that
// bodies.cpp's table names each type once.
#include <millsim/params.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

ParamSpec material_spec();
/// The index of the material `params` names, or -1 after reporting an unknown one.
int find_material(const BlockValidator& check, const Params& params, const YAML::Node& block,
                  const std::string& path, const Scene& scene);
/// A body's `motion` block (rest when absent).
Kinematics read_motion(const BlockValidator& check, YAML::Node block, const std::string& path);
/// Reads a list of [x, y, z] items; reports an error per bad item.
std::vector<Vec3> read_vectors(const BlockValidator& check, const YAML::Node& list, const std::string& path);

/// Radii of a mill's shell: mean (equal-area circle), innermost and outermost point.
struct MillRadii {
  double mean = 0.0, inner = 0.0, outer = 0.0;
};
/// The shell of a `mill` body: a liner from a profile, or a smooth cylinder of the shell
/// diameter. Returns its radii (all 0 on error).
MillRadii read_mill_shell(const BlockValidator& check, const Params& params, const std::string& path,
                          const std::filesystem::path& dir, Mesh& mesh);

/// Where a mill's charge goes: the shell's mean and innermost radius, the mill's length and middle.
struct ChargeSpace {
  double mean_radius, inner_radius, length, y;
};
struct MillFacts;
/// The `charge` block of a mill (mill_charge.cpp): its balls on the initial lattice, added to
/// `scene`; fills `facts`' balls and filling; false after reporting an error.
bool add_mill_charge(const BlockValidator& check, const Params& params, const std::string& path,
                     const ChargeSpace& space, Scene& scene, MillFacts& facts);

/// A body block read into `scene`; `dir` is the scenario's folder (relative file names).
using BodyReader = void (*)(const BlockValidator& check, YAML::Node block, const std::string& path,
                            const std::filesystem::path& dir, Scene& scene);
void read_sphere_list(const BlockValidator&, YAML::Node, const std::string&, const std::filesystem::path&, Scene&);
void read_lattice(const BlockValidator&, YAML::Node, const std::string&, const std::filesystem::path&, Scene&);
void read_sphere_file(const BlockValidator&, YAML::Node, const std::string&, const std::filesystem::path&, Scene&);
void read_mesh(const BlockValidator&, YAML::Node, const std::string&, const std::filesystem::path&, Scene&);
void read_plane(const BlockValidator&, YAML::Node, const std::string&, const std::filesystem::path&, Scene&);
void read_mill(const BlockValidator&, YAML::Node, const std::string&, const std::filesystem::path&, Scene&);

}  // namespace millsim
