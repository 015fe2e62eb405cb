// The `mill` body of a scenario (docs/mills.md#mill-geometry): a shell or liner, its speed, end
// walls or a periodic axis, and the charge on its initial lattice; what it is goes to
// scene.derived as MillFacts.
#include "body_readers.hpp"

#include <millsim/app/scene/mill.hpp>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

const ParamSpecs& mill_specs() {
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
      ParamSpec::node("charge", "{material, ball_diameter, balls | filling_pct with bulk_density; or sizes: [{diameter, mass_pct | count}], "
                                "mass | filling_pct with bulk_density; gap, liner_clearance, jitter, seed}"),
      ParamSpec::boolean("plausibility_checks", "refuse a shell radius above 10 m or below a ball's radius, and a speed "
                                                "outside 10-100 % of critical (almost surely a unit mistake; "
                                                "docs/mills.md#plausibility-checks); false: allow them")
          .with_default("true")};
  return specs;
}

/// The `speed` block: rpm, or critical_pct of the critical speed at the mean radius; none after
/// reporting an error.
std::optional<double> read_mill_rpm(const BlockValidator& check, const Params& params, const std::string& path,
                                    double critical) {
  static const ParamSpecs speed_specs{
      ParamSpec::number("rpm", "1/min", "rotation speed").with_default("null").positive(),
      ParamSpec::number("critical_pct", "%", "rotation speed as a percentage of the critical speed").with_default("null").positive()};
  Params speed = check.validate(params.node("speed"), join_path(path, "speed"), speed_specs);
  if (speed.failed("rpm") || speed.failed("critical_pct")) return {};
  if (speed.has("rpm") == speed.has("critical_pct")) {
    check.error(params.node("speed"), join_path(path, "speed"), "give exactly one of rpm or critical_pct");
    return {};
  }
  return speed.has("rpm") ? speed.number("rpm") : speed.number("critical_pct") / 100.0 * critical;
}

/// The mill's ends: a periodic axis over its length, or two end walls turning with it.
void add_mill_ends(const BlockValidator& check, YAML::Node block, const std::string& path, const Mesh& mesh,
                   const std::string& ends, double length, double y, Scene& scene) {
  if (ends == "periodic") {
    if (scene.periodic.enabled())
      check.error(block["ends"], join_path(path, "ends"), "the scenario's `periodic` block already sets a periodic axis");
    scene.periodic = {1, y - 0.5 * length, y + 0.5 * length};
    return;
  }
  for (int side = 0; side < 2; ++side) {
    Plane wall;
    wall.name = mesh.name + (side == 0 ? "_front" : "_back");
    wall.point = Vec3(0.0, y + (side == 0 ? -0.5 : 0.5) * length, 0.0);
    wall.normal = Vec3(0.0, side == 0 ? 1.0 : -1.0, 0.0);
    wall.material = mesh.material;
    wall.no_tangential = ends == "frictionless_walls";
    wall.motion = mesh.motion;
    scene.planes.push_back(wall);
  }
}

/// The largest ball diameter the charge block gives as a positive number (ball_diameter, or the
/// sizes' diameters), else 0 (its own check reports it).
double given_ball_diameter(const YAML::Node& block) {
  const YAML::Node charge = block["charge"];  // a const node's operator[]: an invalid node when missing
  if (!charge.IsDefined() || !charge.IsMap()) return 0.0;
  auto positive = [](const YAML::Node& given) {
    double diameter = 0.0;
    if (given.IsDefined() && given.IsScalar()) YAML::convert<double>::decode(given, diameter);
    return std::isfinite(diameter) && diameter > 0.0 ? diameter : 0.0;
  };
  double largest = positive(charge["ball_diameter"]);
  const YAML::Node sizes = charge["sizes"];
  if (sizes.IsDefined() && sizes.IsSequence())
    for (const YAML::Node& size : sizes)
      if (size.IsMap()) largest = std::max(largest, positive(size["diameter"]));
  return largest;
}

/// Values that are almost surely a unit mistake (a profile in mm where m are expected gave a
/// 5.5 km mill at 2388 % of critical): refused unless the body says plausibility_checks: false.
void check_plausible(const BlockValidator& check, const Params& params, const YAML::Node& block, const std::string& path,
                     const MillRadii& radii, double rpm, double critical) {
  if (!params.boolean("plausibility_checks")) return;
  const std::string allow = "; if that is meant, set " + join_path(path, "plausibility_checks") + ": false";
  const char* shell_key = block["liner"] && !block["liner"].IsNull() ? "liner" : "shell_diameter";
  auto number = [](double value) {
    std::ostringstream out;
    out << std::setprecision(4) << value;
    return out.str();
  };
  if (radii.outer > 10.0)
    check.error(block[shell_key], join_path(path, shell_key), "the mill's shell radius is " + number(radii.outer) +
                " m, above 10 m: no tumbling mill is that large (a profile in millimetres where metres are expected?)" + allow);
  if (const double ball = given_ball_diameter(block); ball > 0.0 && radii.inner < 0.5 * ball)
    check.error(block[shell_key], join_path(path, shell_key), "the liner's innermost radius " + number(radii.inner) +
                " m is below a ball's radius (" + number(0.5 * ball) + " m): the profile and the ball diameter are in "
                "different units?" + allow);
  const double pct = 100.0 * rpm / critical;
  if (pct > 100.0 || pct < 10.0)
    check.error(block["speed"], join_path(path, "speed"), "the mill turns at " + number(pct) + " % of its critical speed (" +
                number(critical) + " rpm at the mean diameter " + number(2.0 * radii.mean) +
                " m): a tumbling mill turns at 10-100 %" + allow);
}

}  // namespace

/// `type: mill`: shell or liner, end walls or a periodic axis, rotation, and the charge on its
/// initial lattice (docs/mills.md#mill-geometry). Its facts go to scene.derived.
void read_mill(const BlockValidator& check, YAML::Node block, const std::string& path, const fs::path& dir, Scene& scene) {
  Params params = check.validate(block, path, mill_specs());
  const int material = find_material(check, params, block, path, scene);
  if (material < 0 || !params.has("length") || !params.has("speed") || !params.has("charge")) return;
  Mesh mesh;
  const MillRadii radii = read_mill_shell(check, params, path, dir, mesh);
  if (!(radii.mean > 0.0)) return;
  const double critical = critical_speed_rpm(radii.mean, scene.gravity.norm());
  const std::optional<double> rpm = read_mill_rpm(check, params, path, critical);
  if (!rpm) return;
  check_plausible(check, params, block, path, radii, *rpm, critical);
  MillFacts facts;
  facts.name = params.string("name");
  facts.length_m = params.number("length");
  facts.y_centre_m = params.number("y_centre");
  const ChargeSpace space{radii.mean, radii.inner, facts.length_m, facts.y_centre_m};
  if (!add_mill_charge(check, params, path, space, scene, facts)) return;
  mesh.name = facts.name;
  mesh.material = material;
  Kinematics motion;
  motion.axis = Vec3::UnitY();
  motion.omega = -*rpm * 2.0 * std::numbers::pi / 60.0;  // negatively about +y: docs/mills.md#coordinates-and-rotation-sense
  mesh.motion = motion;
  add_mill_ends(check, block, path, mesh, params.string("ends"), facts.length_m, facts.y_centre_m, scene);
  scene.meshes.push_back(std::move(mesh));
  facts.mean_diameter_m = 2.0 * radii.mean;
  facts.shell_diameter_m = 2.0 * radii.outer;  // the density plot's extent (docs/mills.md#outputs-of-a-mill-run)
  facts.inner_diameter_m = 2.0 * radii.inner;
  facts.critical_speed_rpm = critical;
  facts.rpm = *rpm;
  facts.critical_pct = 100.0 * *rpm / critical;
  facts.write_to(scene.derived);
}

}  // namespace millsim
