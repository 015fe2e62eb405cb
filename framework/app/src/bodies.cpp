#include "bodies.hpp"

#include <millsim/app/liner.hpp>
#include <millsim/app/liner_update.hpp>
#include <millsim/app/mill.hpp>
#include <millsim/geometry.hpp>
#include <millsim/io/meshes.hpp>

#include <Eigen/Geometry>
#include <unsupported/Eigen/BVH>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> body_types{"spheres", "lattice", "sphere_file", "mesh", "plane", "mill"};

ParamSpec material_spec() { return ParamSpec::string("material", "name of a material of `materials`"); }

int find_material(const BlockValidator& check, const Params& params, const YAML::Node& block,
                  const std::string& path, const Scene& scene) {
  if (!params.has("material")) return -1;
  const std::string name = params.string("material");
  int index = scene.material_index(name);
  if (index >= 0) return index;
  std::vector<std::string> names;
  for (const auto& m : scene.materials) names.push_back(m.name);
  std::string message = "unknown material '" + name + "'";
  std::string suggestion = closest_match(name, names);
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  check.error(block["material"], join_path(path, "material"), message);
  return -1;
}

const ParamSpecs& motion_specs() {
  static const ParamSpecs specs{
      ParamSpec::vec3("axis", "-", "rotation axis (normalised)").with_default("[0, 1, 0]"),
      ParamSpec::vec3("point", "m", "a point on the rotation axis").with_default("[0, 0, 0]"),
      ParamSpec::number("rpm", "1/min", "rotation speed, right-handed about `axis` (give rpm or omega)")
          .with_default("null"),
      ParamSpec::number("omega", "rad/s", "rotation speed, right-handed about `axis`").with_default("null"),
      ParamSpec::vec3("velocity", "m/s", "constant translation velocity").with_default("[0, 0, 0]")};
  return specs;
}

Kinematics read_motion(const BlockValidator& check, YAML::Node block, const std::string& path) {
  Kinematics motion;
  if (!block.IsDefined() || block.IsNull()) return motion;
  Params params = check.validate(block, path, motion_specs());
  if (params.has("axis")) {
    const Vec3 axis = params.vec3("axis");
    if (axis.norm() > 0.0) motion.axis = axis.normalized();
    else check.error(block["axis"], join_path(path, "axis"), "the rotation axis must not be the zero vector");
  }
  if (params.has("point")) motion.point = params.vec3("point");
  if (params.has("velocity")) motion.velocity = params.vec3("velocity");
  if (params.has("rpm") && params.has("omega"))
    check.error(block["omega"], join_path(path, "omega"), "give either rpm or omega, not both");
  if (params.has("rpm")) motion.omega = params.number("rpm") * 2.0 * std::numbers::pi / 60.0;
  if (params.has("omega")) motion.omega = params.number("omega");
  return motion;
}


/// Reads a list of [x, y, z] items; reports an error per bad item.
std::vector<Vec3> read_vectors(const BlockValidator& check, const YAML::Node& list, const std::string& path) {
  std::vector<Vec3> out;
  if (!check.expect_sequence(list, path)) return out;
  ParamSpecs one{ParamSpec::vec3("item", "m", "")};
  for (std::size_t i = 0; i < list.size(); ++i) {
    YAML::Node wrapper(YAML::NodeType::Map);
    wrapper["item"] = list[i];
    Diagnostics local;
    BlockValidator item_check(check.context(), local);
    Params p = item_check.validate(wrapper, path, one);
    for (const auto& d : local.items())
      check.diagnostics().add(d.where, path + "[" + std::to_string(i) + "]", d.message);
    if (p.has("item")) out.push_back(p.vec3("item"));
  }
  return out;
}

void read_sphere_list(const BlockValidator& check, YAML::Node block, const std::string& path, Scene& scene) {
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

void read_lattice(const BlockValidator& check, YAML::Node block, const std::string& path, Scene& scene) {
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

bool read_inline_mesh(const BlockValidator& check, const Params& params, const std::string& path, Mesh& mesh) {
  if (!params.has("vertices") || !params.has("triangles")) {
    check.error(params.node(params.has("vertices") ? "vertices" : "triangles"), path,
                "an inline mesh needs both 'vertices' and 'triangles'");
    return false;
  }
  mesh.vertices = read_vectors(check, params.node("vertices"), join_path(path, "vertices"));
  const YAML::Node triangles = params.node("triangles");
  const std::string triangles_path = join_path(path, "triangles");
  if (!check.expect_sequence(triangles, triangles_path)) return false;
  const std::size_t errors = check.diagnostics().size();
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const YAML::Node t = triangles[i];
    int index[3] = {-1, -1, -1};
    bool ok = t.IsSequence() && t.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      try {
        index[k] = t[k].as<int>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
      ok = ok && index[k] >= 0 && static_cast<std::size_t>(index[k]) < mesh.vertices.size();
    }
    if (!ok)
      check.error(t, triangles_path + "[" + std::to_string(i) + "]",
                  "expected 3 vertex indices in [0, " + std::to_string(mesh.vertices.size()) + ")");
    else mesh.triangles.emplace_back(index[0], index[1], index[2]);
  }
  if (check.diagnostics().size() != errors) return false;
  mesh.update_facet_geometry();
  return true;
}

/// Radii of a mill's shell: mean (equal-area circle), innermost and outermost point.
struct MillRadii {
  double mean = 0.0, inner = 0.0, outer = 0.0;
};

/// A worn liner from a plate file of the wear study (docs/wear-study.md#files): the plate tiled
/// round the ring; it must span 360 / plates degrees and the liner's axial extent.
Mesh read_plate_liner(const fs::path& file, int plates, double y_low, double y_high) {
  const PlateSurface plate = read_plate_file(file);
  if (std::abs(plate.sector * plates - 2.0 * std::numbers::pi) > 1e-9)
    throw InputError(file.string() + ": the plate spans " + std::to_string(plate.sector * 180.0 / std::numbers::pi) +
                     " deg, but " + std::to_string(plates) + " plates need " + std::to_string(360.0 / plates) + " deg");
  if (std::abs(plate.y_low - y_low) > 1e-9 || std::abs(plate.y_high - y_high) > 1e-9)
    throw InputError(file.string() + ": the plate spans y = " + std::to_string(plate.y_low) + " .. " +
                     std::to_string(plate.y_high) + " m, but the liner spans " + std::to_string(y_low) + " .. " +
                     std::to_string(y_high) + " m");
  return tile_plates(plate, plates);
}

MillRadii radii_of(const Mesh& mesh, double length) {
  MillRadii r{ring_mean_radius(mesh, length), INFINITY, 0.0};
  for (const Vec3& v : mesh.vertices) r.inner = std::min(r.inner, std::hypot(v.x(), v.z())), r.outer = std::max(r.outer, std::hypot(v.x(), v.z()));
  return r;
}

/// A liner mesh from a plate profile file or a plate file (docs/liners.md).
bool read_liner(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& dir, Mesh& mesh,
                MillRadii* radii = nullptr) {
  static const ParamSpecs specs{
      ParamSpec::string("profile", "plate profile CSV (angle_deg,radius_m), relative to the scenario").with_default("null"),
      ParamSpec::string("plate_mesh", "instead of a profile: a plate file (HDF5) of the wear study, tiled to every plate "
                                      "(docs/wear-study.md)").with_default("null"),
      ParamSpec::integer("plates", "plates per ring; the profile must span 360 / plates degrees").at_least(1),
      ParamSpec::number("length", "m", "length along y").positive(),
      ParamSpec::number("y_centre", "m", "y of the liner's middle").with_default("0"),
      ParamSpec::integer("rows", "facet rows along the axis (2 triangles per segment and row)").with_default("1").at_least(1),
      ParamSpec::choice("discretisation", {"as_given", "curvature", "equal", "unstructured"},
                        "profile points as in the file; curvature-refined (tolerance and/or vertex budget); equal "
                        "segments of about `segment` (or `segments` of them); or unstructured triangles of about `size` "
                        "(the 2D mesh, gmsh; `rows` unused)")
          .with_default("as_given"),
      ParamSpec::number("tolerance", "m", "curvature: largest distance of the file's points from the facets")
          .with_default("0.0002").non_negative(),
      ParamSpec::integer("vertices", "curvature: at most this many vertices per plate (0: no limit)").with_default("0").at_least(0),
      ParamSpec::number("segment", "m", "equal: target segment length").with_default("0.015").positive(),
      ParamSpec::integer("segments", "equal: exactly this many segments per plate instead (0: from `segment`)")
          .with_default("0").at_least(0),
      ParamSpec::number("size", "m", "unstructured: target triangle edge length").with_default("0.015").positive()};
  Params p = check.validate(block, path, specs);
  if (p.failed("profile") || p.failed("plate_mesh")) return false;
  if (p.has("profile") == p.has("plate_mesh")) {
    check.error(block, path, "a liner needs exactly one of 'profile' (a plate profile CSV) or 'plate_mesh' (a plate file)");
    return false;
  }
  if (!p.has("plates") || !p.has("length")) return false;
  const int plates = static_cast<int>(p.integer("plates"));
  const double y = p.number("y_centre"), half = 0.5 * p.number("length");
  if (p.has("plate_mesh")) {
    mesh = read_plate_liner(dir / p.string("plate_mesh"), plates, y - half, y + half);
    if (radii) *radii = radii_of(mesh, 2.0 * half);
    return true;
  }
  const ProfileCurve file = read_profile_csv(dir / p.string("profile"));
  const std::string problem = ring_problem(file, plates);
  if (!problem.empty()) {
    check.error(block["plates"], join_path(path, "plates"), p.string("profile") + ": " + problem);
    return false;
  }
  const std::string method = p.string("discretisation");
  if (method == "unstructured") {
    mesh = build_unstructured_liner_mesh(file, {plates, y - half, y + half, 1}, p.number("size"));
  } else {
    const ProfileCurve plate =
        method == "curvature" ? refine_by_curvature(file, p.number("tolerance"), static_cast<int>(p.integer("vertices")))
        : method == "equal"   ? split_equal_segments(file, p.number("segment"), static_cast<int>(p.integer("segments")))
                              : file;
    mesh = build_liner_mesh(plate, {plates, y - half, y + half, static_cast<int>(p.integer("rows"))});
  }
  if (radii) {
    const auto [inner, outer] = std::minmax_element(file.radius.begin(), file.radius.end());
    *radii = {0.5 * mean_diameter(file, plates), *inner, *outer};
  }
  return true;
}

void read_mesh(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& dir,
               Scene& scene) {
  static const ParamSpecs specs{
      ParamSpec::string("type", "mesh"),
      ParamSpec::string("name", "name used in outputs").with_default("null"), material_spec(),
      ParamSpec::string("stl", "STL file (ASCII or binary), relative to the scenario").with_default("null"),
      ParamSpec::number("scale", "-", "factor applied to STL coordinates (0.001 for mm)").with_default("1").positive(),
      ParamSpec::node("cylinder", "generated inner cylinder surface about y: {radius, length, segments, rows}")
          .with_default("null"),
      ParamSpec::node("liner", "liner from a plate profile or plate file: {profile | plate_mesh, plates, length, y_centre, rows, discretisation, "
                               "tolerance, vertices, segment, segments, size}, see docs/liners.md").with_default("null"),
      ParamSpec::node("vertices", "inline vertices [x, y, z], m (with `triangles`)").with_default("null"),
      ParamSpec::node("triangles", "inline triangles [i, j, k], 0-based indices into `vertices`").with_default("null"),
      ParamSpec::node("motion", "prescribed rigid motion: {axis, point, rpm | omega, velocity}").with_default("null"),
      ParamSpec::boolean("no_tangential", "contacts with this mesh get only the normal force").with_default("false")};
  Params params = check.validate(block, path, specs);
  int material = find_material(check, params, block, path, scene);
  const bool has_stl = params.has("stl"), has_cylinder = params.has("cylinder"), has_liner = params.has("liner");
  const bool has_inline = params.has("vertices") || params.has("triangles");
  if (int(has_stl) + int(has_cylinder) + int(has_inline) + int(has_liner) != 1) {
    check.error(block, path, "a mesh needs exactly one of 'stl', 'cylinder', 'liner' or 'vertices' with 'triangles'");
    return;
  }
  Mesh mesh;
  const char* source = has_stl ? "stl" : has_cylinder ? "cylinder" : has_liner ? "liner" : "triangles";
  try {
    if (has_liner) {
      if (!read_liner(check, params.node("liner"), join_path(path, "liner"), dir, mesh)) return;
    } else if (has_inline) {
      if (!read_inline_mesh(check, params, path, mesh)) return;
    } else if (has_stl) {
      mesh = read_stl(dir / params.string("stl"), params.number("scale"));
    } else {
      static const ParamSpecs cylinder_specs{
          ParamSpec::number("radius", "m", "cylinder radius").positive(),
          ParamSpec::number("length", "m", "length along y, centred on y = 0").positive(),
          ParamSpec::integer("segments", "facet columns around the circumference (2 triangles per column and row)").with_default("64").at_least(3),
          ParamSpec::integer("rows", "facet rows along the axis").with_default("1").at_least(1)};
      const std::string cylinder_path = join_path(path, "cylinder");
      Params c = check.validate(params.node("cylinder"), cylinder_path, cylinder_specs);
      if (!c.has("radius") || !c.has("length")) return;
      mesh = make_cylinder(c.number("radius"), c.number("length"), static_cast<int>(c.integer("segments")),
                           static_cast<int>(c.integer("rows")));
    }
  } catch (const InputError& e) {
    check.error(block[source], join_path(path, source), e.what());
    return;
  }
  mesh.name = params.has("name") ? params.string("name") : "mesh" + std::to_string(scene.meshes.size());
  mesh.material = std::max(material, 0);
  mesh.no_tangential = params.boolean("no_tangential");
  mesh.motion = read_motion(check, block["motion"], join_path(path, "motion"));
  scene.meshes.push_back(std::move(mesh));
}

void read_plane(const BlockValidator& check, YAML::Node block, const std::string& path, Scene& scene) {
  static const ParamSpecs specs{
      ParamSpec::string("type", "plane"), ParamSpec::string("name", "name used in outputs").with_default("null"),
      material_spec(), ParamSpec::vec3("point", "m", "a point of the plane"),
      ParamSpec::vec3("normal", "-", "plane normal (normalised); spheres on either side touch it"),
      ParamSpec::node("motion", "prescribed rigid motion: {axis, point, rpm | omega, velocity}").with_default("null"),
      ParamSpec::boolean("no_tangential", "contacts with this plane get only the normal force").with_default("false")};
  Params params = check.validate(block, path, specs);
  int material = find_material(check, params, block, path, scene);
  if (!params.has("point") || !params.has("normal")) return;
  Plane plane;
  plane.name = params.has("name") ? params.string("name") : "plane" + std::to_string(scene.planes.size());
  plane.point = params.vec3("point");
  const Vec3 normal = params.vec3("normal");
  if (!(normal.norm() > 0.0)) {
    check.error(block["normal"], join_path(path, "normal"), "the plane normal must not be the zero vector");
    return;
  }
  plane.normal = normal.normalized();
  plane.material = std::max(material, 0);
  plane.no_tangential = params.boolean("no_tangential");
  plane.motion = read_motion(check, block["motion"], join_path(path, "motion"));
  scene.planes.push_back(plane);
}

/// The shell of a `mill` body: a liner from a profile, or a smooth cylinder of the shell
/// diameter. Returns its radii (all 0 on error).
MillRadii read_mill_shell(const BlockValidator& check, const Params& params, const std::string& path,
                                          const fs::path& dir, Mesh& mesh) {
  const double length = params.number("length"), y = params.number("y_centre");
  if (params.failed("liner") || params.failed("shell_diameter")) return {};
  if (params.has("liner") == params.has("shell_diameter")) {
    check.error(params.node("liner"), path, "a mill needs exactly one of 'liner' (a plate profile) or 'shell_diameter' "
                                            "(a smooth cylinder)");
    return {};
  }
  if (params.has("shell_diameter")) {
    const double radius = 0.5 * params.number("shell_diameter");
    mesh = make_cylinder(radius, length, static_cast<int>(params.integer("cylinder_segments")), 1);
    for (Vec3& v : mesh.vertices) v.y() += y;
    mesh.update_facet_geometry();
    // the polygon's own mean radius, as for a liner
    const int n = static_cast<int>(params.integer("cylinder_segments"));
    const double mean = radius * std::sqrt(n * std::sin(2.0 * std::numbers::pi / n) / (2.0 * std::numbers::pi));
    return {mean, radius * std::cos(std::numbers::pi / n), radius};
  }
  YAML::Node liner = YAML::Clone(params.node("liner"));
  if (!liner.IsMap()) {
    check.error(params.node("liner"), join_path(path, "liner"), "expected a map {profile, plates, rows, discretisation, ...}");
    return {};
  }
  for (const char* key : {"length", "y_centre"})
    if (liner[key].IsDefined())
      check.error(liner[key], join_path(join_path(path, "liner"), key), std::string("the mill's ") + key + " applies; remove it here");
  liner["length"] = length;
  liner["y_centre"] = y;
  MillRadii radii;
  try {
    if (!read_liner(check, liner, join_path(path, "liner"), dir, mesh, &radii)) return {};
  } catch (const InputError& e) {
    check.error(params.node("liner"), join_path(path, "liner"), e.what());
    return {};
  }
  return radii;
}

/// `type: mill`: shell or liner, end walls or a periodic axis, rotation, and the charge on its
/// initial lattice (docs/mills.md#mill-geometry; docs/mills.md). Derived numbers go to scene.derived.
void read_mill(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& dir, Scene& scene) {
  static const ParamSpecs specs{
      ParamSpec::string("type", "mill"), ParamSpec::string("name", "name of the liner mesh; the end walls are <name>_front / <name>_back").with_default("mill"),
      ParamSpec::string("material", "material of the liner and end walls"),
      ParamSpec::number("length", "m", "inner length along y").positive(),
      ParamSpec::number("y_centre", "m", "y of the mill's middle").with_default("0"),
      ParamSpec::node("liner", "plate profile liner: {profile | plate_mesh, plates, rows, discretisation, tolerance, vertices, segment, segments, size}").with_default("null"),
      ParamSpec::number("shell_diameter", "m", "instead of a liner: a smooth cylinder of this diameter").with_default("null").positive(),
      ParamSpec::integer("cylinder_segments", "facets around a smooth cylinder").with_default("96").at_least(3),
      ParamSpec::node("speed", "{rpm: N} or {critical_pct: P} (of sqrt(g / r_mean)); the mill turns negatively about +y"),
      ParamSpec::choice("ends", {"rotating_walls", "frictionless_walls", "periodic"},
                        "rotating_walls: end planes turning with the mill, with friction; frictionless_walls: planes "
                        "without tangential force; periodic: a periodic axis (a slice of a long mill)")
          .with_default("rotating_walls"),
      ParamSpec::node("charge", "{material, ball_diameter, balls | filling_pct with bulk_density, gap, liner_clearance, jitter, seed}")};
  Params params = check.validate(block, path, specs);
  const int material = find_material(check, params, block, path, scene);
  if (material < 0 || !params.has("length") || !params.has("speed") || !params.has("charge")) return;
  Mesh mesh;
  const MillRadii radii = read_mill_shell(check, params, path, dir, mesh);
  const double mean_radius = radii.mean, inner_radius = radii.inner;
  if (!(mean_radius > 0.0)) return;
  const double g = scene.gravity.norm();
  static const ParamSpecs speed_specs{
      ParamSpec::number("rpm", "1/min", "rotation speed").with_default("null").positive(),
      ParamSpec::number("critical_pct", "%", "rotation speed as a percentage of the critical speed").with_default("null").positive()};
  Params speed = check.validate(params.node("speed"), join_path(path, "speed"), speed_specs);
  if (speed.failed("rpm") || speed.failed("critical_pct")) return;
  if (speed.has("rpm") == speed.has("critical_pct")) {
    check.error(params.node("speed"), join_path(path, "speed"), "give exactly one of rpm or critical_pct");
    return;
  }
  const double critical = critical_speed_rpm(mean_radius, g);
  const double rpm = speed.has("rpm") ? speed.number("rpm") : speed.number("critical_pct") / 100.0 * critical;
  Kinematics motion;
  motion.axis = Vec3::UnitY();
  motion.omega = -rpm * 2.0 * std::numbers::pi / 60.0;  // negatively about +y: docs/mills.md#coordinates-and-rotation-sense
  const std::string name = params.string("name");
  const double length = params.number("length"), y = params.number("y_centre");

  static const ParamSpecs charge_specs{
      material_spec(), ParamSpec::number("ball_diameter", "m", "ball diameter").positive(),
      ParamSpec::integer("balls", "number of balls (or give filling_pct and bulk_density)").with_default("null").positive(),
      ParamSpec::number("filling_pct", "%", "filling ratio of pi r_mean^2 L by balls with their interstices").with_default("null").positive(),
      ParamSpec::number("bulk_density", "kg/m^3", "bulk density of the charge (with filling_pct)").with_default("null").positive(),
      ParamSpec::number("gap", "-", "lattice gap between balls, fraction of the radius").with_default("0.1").positive(),
      ParamSpec::number("liner_clearance", "-", "gap to the liner's innermost point, in radii").with_default("4").non_negative(),
      ParamSpec::number("jitter", "-", "seeded uniform offset of each coordinate, fraction of the radius").with_default("0.04").non_negative(),
      ParamSpec::integer("seed", "seed of the offsets").with_default("1").non_negative()};
  const std::string charge_path = join_path(path, "charge");
  Params charge = check.validate(params.node("charge"), charge_path, charge_specs);
  const int ball_material = find_material(check, charge, params.node("charge"), charge_path, scene);
  if (ball_material < 0 || !charge.has("ball_diameter")) return;
  const double ball_radius = 0.5 * charge.number("ball_diameter");
  const double density = scene.materials[ball_material].density;
  long long balls = 0;
  if (charge.failed("balls") || charge.failed("filling_pct") || charge.failed("bulk_density")) return;
  if (charge.has("balls") == (charge.has("filling_pct") || charge.has("bulk_density"))) {
    check.error(params.node("charge"), charge_path, "give either balls or filling_pct with bulk_density");
    return;
  }
  if (charge.has("balls")) {
    balls = charge.integer("balls");
  } else if (!charge.has("filling_pct") || !charge.has("bulk_density")) {
    check.error(params.node("charge"), charge_path, "filling_pct needs bulk_density, and the other way round");
    return;
  } else {
    balls = ball_count(charge.number("filling_pct") / 100.0, mean_radius, length, charge.number("bulk_density"), density,
                       ball_radius);
  }
  LatticeFill fill;
  fill.ball_radius = ball_radius;
  fill.gap = charge.number("gap");
  fill.liner_clearance = charge.number("liner_clearance");
  fill.inner_radius = inner_radius;
  fill.y_low = y - 0.5 * length;
  fill.y_high = y + 0.5 * length;
  fill.count = balls;
  fill.jitter = charge.number("jitter");
  fill.seed = static_cast<std::uint64_t>(charge.integer("seed"));
  std::vector<Vec3> sites;
  try {
    sites = fill_mill_lattice(fill);
  } catch (const InputError& e) {
    check.error(params.node("charge"), charge_path, e.what());
    return;
  }
  for (const Vec3& p : sites) scene.spheres.add(p, ball_radius, density, ball_material);

  mesh.name = name;
  mesh.material = material;
  mesh.motion = motion;
  scene.meshes.push_back(std::move(mesh));
  const std::string ends = params.string("ends");
  if (ends == "periodic") {
    if (scene.periodic.enabled())
      check.error(block["ends"], join_path(path, "ends"), "the scenario's `periodic` block already sets a periodic axis");
    scene.periodic = {1, y - 0.5 * length, y + 0.5 * length};
  } else {
    for (int side = 0; side < 2; ++side) {
      Plane wall;
      wall.name = name + (side == 0 ? "_front" : "_back");
      wall.point = Vec3(0.0, y + (side == 0 ? -0.5 : 0.5) * length, 0.0);
      wall.normal = Vec3(0.0, side == 0 ? 1.0 : -1.0, 0.0);
      wall.material = material;
      wall.no_tangential = ends == "frictionless_walls";
      wall.motion = motion;
      scene.planes.push_back(wall);
    }
  }
  const double pi = std::numbers::pi;
  scene.derived[name + ".mean_diameter_m"] = 2.0 * mean_radius;
  scene.derived[name + ".shell_diameter_m"] = 2.0 * radii.outer;  // the density plot's extent (docs/mills.md#outputs-of-a-mill-run)
  scene.derived[name + ".inner_diameter_m"] = 2.0 * inner_radius;
  scene.derived[name + ".length_m"] = length;
  scene.derived[name + ".y_centre_m"] = y;
  scene.derived[name + ".critical_speed_rpm"] = critical;
  scene.derived[name + ".rpm"] = rpm;
  scene.derived[name + ".critical_pct"] = 100.0 * rpm / critical;
  scene.derived[name + ".balls"] = static_cast<double>(balls);
  if (charge.has("bulk_density"))  // the filling the whole number of balls gives
    scene.derived[name + ".filling_pct"] = 100.0 * balls * 4.0 / 3.0 * pi * std::pow(ball_radius, 3) * density /
                                            charge.number("bulk_density") / (pi * mean_radius * mean_radius * length);
}

}  // namespace

namespace {

using FacetTree = Eigen::KdBVH<double, 3, int>;

Vec3 closest_on_facet(const Mesh& mesh, int f, const Vec3& c) {
  const Eigen::Vector3i& t = mesh.triangles[static_cast<std::size_t>(f)];
  return closest_point_on_triangle(c, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]).point;
}

/// The squared distance from `c` to its closest facet (Eigen's BVMinimize over the facet tree).
struct ClosestFacet {
  using Scalar = double;
  const Mesh& mesh;
  Vec3 c;
  double minimumOnVolume(const Eigen::AlignedBox3d& box) const { return box.squaredExteriorDistance(c); }
  double minimumOnObject(int f) const { return (c - closest_on_facet(mesh, f, c)).squaredNorm(); }
};

/// Sums the normals of every facet as close to `c` as the closest one (an edge or a vertex is
/// shared by several), keeping the closest point (Eigen's BVIntersect over the facet tree).
struct NearestFacets {
  const Mesh& mesh;
  Vec3 c;
  double limit;  // squared distance, the closest one's with a relative margin
  double best = INFINITY;
  Vec3 normal_sum = Vec3::Zero(), nearest = Vec3::Zero();
  bool intersectVolume(const Eigen::AlignedBox3d& box) const { return box.squaredExteriorDistance(c) <= limit; }
  bool intersectObject(int f) {
    const Vec3 p = closest_on_facet(mesh, f, c);
    const double d2 = (c - p).squaredNorm();
    if (d2 > limit) return false;
    normal_sum += mesh.normal[static_cast<std::size_t>(f)];
    if (d2 < best) best = d2, nearest = p;
    return false;  // visit every one
  }
};

/// Whether `c` lies on the side of the mesh its facets face, judged at its closest facets.
bool facing_side(const Mesh& mesh, const FacetTree& tree, const Vec3& c) {
  ClosestFacet closest{mesh, c};
  const double d2 = Eigen::BVMinimize(tree, closest);
  NearestFacets nearest{mesh, c, d2 * (1.0 + 1e-9)};
  Eigen::BVIntersect(tree, nearest);
  return (c - nearest.nearest).dot(nearest.normal_sum) > 0.0;
}

}  // namespace

void check_enclosure(const BlockValidator& check, const YAML::Node& list, const Scene& scene) {
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.motion.omega == 0.0 || mesh.facets() == 0) continue;
    std::vector<Eigen::AlignedBox3d> boxes(mesh.facets());
    std::vector<int> facets(mesh.facets());
    for (std::size_t f = 0; f < mesh.facets(); ++f) {
      facets[f] = static_cast<int>(f);
      for (int k = 0; k < 3; ++k) boxes[f].extend(mesh.vertices[static_cast<std::size_t>(mesh.triangles[f][k])]);
    }
    const FacetTree tree(facets.begin(), facets.end(), boxes.begin(), boxes.end());
    const Eigen::Isometry3d to_mesh = mesh.motion.pose(scene.time).inverse();
    const Spheres& s = scene.spheres;
    std::vector<char> outside(s.size(), 0);
#pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t i = 0; i < s.size(); ++i) outside[i] = facing_side(mesh, tree, to_mesh * s.x[i]) ? 0 : 1;
    const auto count = std::count(outside.begin(), outside.end(), 1);
    if (count == 0) continue;
    const auto first = static_cast<std::size_t>(std::find(outside.begin(), outside.end(), 1) - outside.begin());
    std::ostringstream message;
    message << count << " of " << s.size() << " spheres start outside the turning mesh '" << mesh.name
            << "' (behind its facets), the first sphere " << s.id[first] << " at (" << s.x[first].x() << ", "
            << s.x[first].y() << ", " << s.x[first].z() << ") m: the mesh must enclose the spheres (check the "
            << "spheres' box, the mesh's size and position, and that its facets face the inside)";
    check.error(list, "bodies", message.str());
  }
}

void read_bodies(const BlockValidator& check, YAML::Node list, const fs::path& dir, Scene& scene) {
  if (!list.IsDefined() || list.IsNull()) {
    check.error(list, "bodies", "missing required list of bodies (types: spheres, lattice, sphere_file, mesh, plane, mill)");
    return;
  }
  if (!check.expect_sequence(list, "bodies")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = join_path("bodies", std::to_string(i));
    YAML::Node block = list[i];
    if (!check.expect_map(block, path)) continue;
    const YAML::Node type = block["type"];
    const std::string name = type.IsScalar() ? type.Scalar() : "";
    if (name == "spheres") read_sphere_list(check, block, path, scene);
    else if (name == "lattice") read_lattice(check, block, path, scene);
    else if (name == "sphere_file") read_sphere_file(check, block, path, dir, scene);
    else if (name == "mesh") read_mesh(check, block, path, dir, scene);
    else if (name == "plane") read_plane(check, block, path, scene);
    else if (name == "mill") read_mill(check, block, path, dir, scene);
    else {
      std::string message = type.IsDefined() ? "unknown body type " + describe(type) : "missing required key";
      std::string suggestion = closest_match(name, body_types);
      if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
      message += " (valid types: spheres, lattice, sphere_file, mesh, plane, mill)";
      check.error(type.IsDefined() ? type : block, join_path(path, "type"), message);
    }
  }
}

}  // namespace millsim
