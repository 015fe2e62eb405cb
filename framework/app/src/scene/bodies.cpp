// The `bodies` list of a scenario (docs/scenarios.md#bodies): one reader per body type (named
// once, in body_types), the material and motion keys they share, and the check that turning
// meshes enclose the spheres.
#include <millsim/app/scene/bodies.hpp>

#include "body_readers.hpp"

#include <millsim/geometry.hpp>

#include <Eigen/Geometry>
#include <unsupported/Eigen/BVH>

#include <algorithm>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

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

namespace {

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

}  // namespace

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

namespace {

/// Every body type and its reader: the one place a type is named.
const std::vector<std::pair<std::string, BodyReader>> body_types{
    {"spheres", read_sphere_list}, {"lattice", read_lattice}, {"sphere_file", read_sphere_file},
    {"mesh", read_mesh},           {"plane", read_plane},     {"mill", read_mill}};

std::vector<std::string> body_type_names() {
  std::vector<std::string> names;
  for (const auto& [name, reader] : body_types) names.push_back(name);
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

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

bool read_bodies(const BlockValidator& check, YAML::Node list, const fs::path& dir, Scene& scene) {
  const std::vector<std::string> names = body_type_names();
  if (!list.IsDefined() || list.IsNull()) {
    check.error(list, "bodies", "missing required list of bodies (types: " + listed(names) + ")");
    return false;
  }
  if (!check.expect_sequence(list, "bodies")) return false;
  bool all_built = true;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = join_path("bodies", std::to_string(i));
    YAML::Node block = list[i];
    if (!check.expect_map(block, path)) {
      all_built = false;
      continue;
    }
    const YAML::Node type = block["type"];
    const std::string name = type.IsScalar() ? type.Scalar() : "";
    const auto known = std::find_if(body_types.begin(), body_types.end(), [&](const auto& t) { return t.first == name; });
    if (known != body_types.end()) {
      const std::size_t before = scene.spheres.size() + scene.meshes.size() + scene.planes.size();
      const std::size_t errors = check.diagnostics().size();
      known->second(check, block, path, dir, scene);
      // a body with an error that added nothing failed (one with an implausible value is still built)
      if (check.diagnostics().size() > errors && scene.spheres.size() + scene.meshes.size() + scene.planes.size() == before)
        all_built = false;
      continue;
    }
    all_built = false;
    std::string message = type.IsDefined() ? "unknown body type " + describe(type) : "missing required key";
    std::string suggestion = closest_match(name, names);
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    message += " (valid types: " + listed(names) + ")";
    check.error(type.IsDefined() ? type : block, join_path(path, "type"), message);
  }
  return all_built;
}

}  // namespace millsim
