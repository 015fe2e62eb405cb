// The mesh bodies of a scenario: `mesh` (inline, a file or a liner), `plane`, and a `mill`'s shell
// (docs/scenarios.md#bodies, docs/liners.md).
#include "body_readers.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/scene/plate.hpp>
#include <millsim/geometry.hpp>
#include <millsim/io/meshes.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim {

namespace fs = std::filesystem;

namespace {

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

}  // namespace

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

void read_plane(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& /*dir*/,
                Scene& scene) {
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

}  // namespace millsim
