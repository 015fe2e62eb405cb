// The sphere bodies of a scenario: `spheres` (a list), `lattice` (a box filled on a lattice) and
// `sphere_file` (xyzr lines or a LIGGGHTS data file) (docs/scenarios.md#bodies).
#include "body_readers.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

/// One sphere per line, "x y z r [vx vy vz]" (spaces or commas, '#' comments).
void read_xyzr_lines(const BlockValidator& check, std::ifstream& in, const fs::path& file, const std::string& path,
                     int material, Scene& scene) {
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream fields(line);
    std::vector<double> values;
    for (double value; fields >> value;) values.push_back(value);
    if (values.empty() && (fields.eof() || line.find_first_not_of(" \t\r") == std::string::npos)) continue;
    const bool ok = fields.eof() && (values.size() == 4 || values.size() == 7) && values[3] > 0.0;
    if (!ok) {
      check.diagnostics().add({file.string(), number, 1}, join_path(path, "file"),
                              "expected 'x y z r' or 'x y z r vx vy vz' with r > 0");
      continue;
    }
    Vec3 v = values.size() == 7 ? Vec3(values[4], values[5], values[6]) : Vec3::Zero();
    scene.spheres.add({values[0], values[1], values[2]}, values[3], scene.materials[material].density, material, v);
  }
}

/// A LIGGGHTS/LAMMPS data file of atom_style sphere: the "Atoms" section, one line
/// "id type diameter density x y z" per sphere; the file's density gives the mass.
void read_liggghts_data(const BlockValidator& check, std::ifstream& in, const fs::path& file, const std::string& path,
                        int material, Scene& scene) {
  std::string line;
  int number = 0;
  bool in_atoms = false;
  long long declared = -1, read = 0;
  while (std::getline(in, line)) {
    ++number;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string first, second;
    words >> first >> second;
    if (first.empty()) continue;
    if (!in_atoms) {
      if (second == "atoms") declared = std::atoll(first.c_str());
      if (first == "Atoms") in_atoms = true;
      continue;
    }
    std::istringstream fields(line);
    double id = 0, type = 0, diameter = 0, density = 0, x = 0, y = 0, z = 0;
    if (!(fields >> id >> type >> diameter >> density >> x >> y >> z) || !(diameter > 0.0) || !(density > 0.0)) {
      if (std::isalpha(static_cast<unsigned char>(first[0]))) break;  // the next section
      check.diagnostics().add({file.string(), number, 1}, join_path(path, "file"),
                              "expected 'id type diameter density x y z' (atom_style sphere) with positive sizes");
      continue;
    }
    scene.spheres.add({x, y, z}, 0.5 * diameter, density, material);
    ++read;
  }
  if (!in_atoms) check.diagnostics().add({file.string(), 0, 0}, join_path(path, "file"), "no 'Atoms' section found");
  else if (declared >= 0 && declared != read)
    check.diagnostics().add({file.string(), 0, 0}, join_path(path, "file"),
                            "the header declares " + std::to_string(declared) + " atoms, the Atoms section has " +
                                std::to_string(read));
}

}  // namespace

void read_sphere_list(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& /*dir*/,
                      Scene& scene) {
  static const ParamSpecs specs{
      ParamSpec::string("type", "spheres"), material_spec(),
      ParamSpec::number("radius", "m", "radius of every sphere of the list").positive(),
      ParamSpec::node("positions", "list of centres [x, y, z], m"),
      ParamSpec::node("velocities", "list of initial velocities [vx, vy, vz], m/s (same length)").with_default("null"),
      ParamSpec::node("angular_velocities", "list of initial angular velocities, rad/s").with_default("null")};
  Params params = check.validate(block, path, specs);
  int material = find_material(check, params, block, path, scene);
  if (!params.has("positions")) return;
  std::vector<Vec3> x = read_vectors(check, params.node("positions"), join_path(path, "positions"));
  auto optional_list = [&](const char* key) {
    std::vector<Vec3> values;
    if (!params.has(key)) return std::vector<Vec3>(x.size(), Vec3::Zero());
    values = read_vectors(check, params.node(key), join_path(path, key));
    if (values.size() != x.size()) {
      check.error(params.node(key), join_path(path, key),
                  "expected " + std::to_string(x.size()) + " items (one per position), got " +
                      std::to_string(values.size()));
      values.assign(x.size(), Vec3::Zero());
    }
    return values;
  };
  std::vector<Vec3> v = optional_list("velocities");
  std::vector<Vec3> w = optional_list("angular_velocities");
  if (material < 0 || !params.has("radius")) return;
  for (std::size_t i = 0; i < x.size(); ++i)
    scene.spheres.add(x[i], params.number("radius"), scene.materials[material].density, material, v[i], w[i]);
}

void read_lattice(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& /*dir*/,
                  Scene& scene) {
  static const ParamSpecs specs{
      ParamSpec::string("type", "lattice"), material_spec(),
      ParamSpec::number("radius", "m", "sphere radius").positive(),
      ParamSpec::vec3("low", "m", "lower corner of the box; sites keep half a spacing from its faces"),
      ParamSpec::vec3("high", "m", "upper corner of the box"),
      ParamSpec::number("spacing", "m", "distance between lattice sites (default 2.1 radius)").with_default("null"),
      ParamSpec::number("jitter", "-", "random offset of each coordinate, as a fraction of the radius")
          .with_default("0").non_negative(),
      ParamSpec::integer("seed", "seed of the jitter's random numbers").with_default("1").non_negative(),
      ParamSpec::integer("count", "stop after this many spheres (default: fill the box)").with_default("null").positive(),
      ParamSpec::number("cylinder_radius", "m", "keep only sites whose sphere (plus half a spacing) lies inside this cylinder about the y axis")
          .with_default("null").positive(),
      ParamSpec::vec3("velocity", "m/s", "initial velocity of every sphere").with_default("[0, 0, 0]")};
  Params params = check.validate(block, path, specs);
  int material = find_material(check, params, block, path, scene);
  if (material < 0 || !params.has("radius") || !params.has("low") || !params.has("high")) return;
  const double r = params.number("radius");
  const double spacing = params.has("spacing") ? params.number("spacing") : 2.1 * r;
  if (!(spacing > 0.0)) {
    check.error(block["spacing"], join_path(path, "spacing"), "expected a spacing > 0");
    return;
  }
  const Vec3 low = params.vec3("low"), high = params.vec3("high");
  const double jitter = params.number("jitter") * r;
  if (jitter >= 0.5 * (spacing - 2.0 * r) && jitter > 0.0)
    check.error(block["jitter"], join_path(path, "jitter"),
                "the jitter must stay below half the gap between spheres, or they start in contact");
  const long long limit = params.has("count") ? params.integer("count") : -1;
  std::mt19937_64 random(static_cast<std::uint64_t>(params.integer("seed")));
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  long long added = 0;
  // Horizontal layers from the bottom up (z outermost), as a mill is filled. Sites keep half a
  // spacing from the box faces, so jittered spheres stay inside the box.
  const double half = 0.5 * spacing, tolerance = 1e-9 * spacing;
  for (double z = low.z() + half; z <= high.z() - half + tolerance; z += spacing)
    for (double y = low.y() + half; y <= high.y() - half + tolerance; y += spacing)
      for (double x = low.x() + half; x <= high.x() - half + tolerance; x += spacing) {
        if (limit >= 0 && added >= limit) return;
        if (params.has("cylinder_radius") && std::hypot(x, z) + half > params.number("cylinder_radius")) continue;
        Vec3 p(x, y, z);
        if (jitter > 0.0) p += Vec3(offset(random), offset(random), offset(random));
        scene.spheres.add(p, r, scene.materials[material].density, material, params.vec3("velocity"));
        ++added;
      }
  if (limit > added)  // fewer spheres than asked for would be a silently different scene
    check.error(block["count"], join_path(path, "count"),
                std::to_string(limit) + " spheres requested, but the box" +
                    (params.has("cylinder_radius") ? std::string(" (inside cylinder_radius)") : std::string()) +
                    " holds only " + std::to_string(added) + " lattice sites " + std::to_string(spacing) +
                    " m apart: enlarge the box, or lower the count or the spacing");
}

void read_sphere_file(const BlockValidator& check, YAML::Node block, const std::string& path,
                      const fs::path& dir, Scene& scene) {
  static const ParamSpecs specs{
      ParamSpec::string("type", "sphere_file"), material_spec(),
      ParamSpec::string("file", "sphere file, relative to the scenario"),
      ParamSpec::choice("format", {"xyzr", "liggghts_data"},
                        "xyzr: one sphere per line, x y z r [vx vy vz] (m, m/s), spaces or commas, '#' comments; "
                        "liggghts_data: a LIGGGHTS data file (atom_style sphere: id type diameter density x y z), "
                        "masses from its densities")
          .with_default("xyzr")};
  Params params = check.validate(block, path, specs);
  int material = find_material(check, params, block, path, scene);
  if (!params.has("file") || material < 0) return;
  const fs::path file = dir / params.string("file");
  try {
    require_readable_file(file, "sphere file");
  } catch (const InputError& e) {
    check.error(block["file"], join_path(path, "file"), e.what());
    return;
  }
  std::ifstream in(file);
  if (params.string("format") == "liggghts_data") read_liggghts_data(check, in, file, path, material, scene);
  else read_xyzr_lines(check, in, file, path, material, scene);
}

}  // namespace millsim
