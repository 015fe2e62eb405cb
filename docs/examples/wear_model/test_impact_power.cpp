// A test of the tutorial's wear model against a hand computation, built against the installed
// millsim like the plugin (docs/writing-wear-models.md#6-test-it): one ball of known mass touches
// a facet of a flat mesh at a known normal speed; impact_power must put k m |v_n|^n on that
// facet, once (on the step the contact is new), and nothing on the step after.
#define CATCH_CONFIG_MAIN
#include <millsim/params.hpp>
#include <millsim/registry.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#ifndef IMPACT_POWER_LIBRARY
#error "CMakeLists.txt passes the plugin's file as IMPACT_POWER_LIBRARY"
#endif

using namespace millsim;

namespace {

/// A 15 mm steel ball over a flat square of two facets.
Scene ball_over_floor() {
  Scene scene;
  scene.materials.push_back({"steel", 7640.0});
  scene.spheres.add(Vec3(0.1, 0.3, 0.0075), 0.0075, 7640.0, 0);
  Mesh floor;
  floor.name = "floor";
  floor.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  floor.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  floor.update_facet_geometry();
  scene.meshes.push_back(floor);
  return scene;
}

/// The plugin's YAML block, validated against its own parameters (defaults filled in).
Params block(const PluginRegistry& registry, const std::string& yaml) {
  YamlContext context;
  Diagnostics diagnostics;
  Params params = BlockValidator(context, diagnostics)
                      .validate(YAML::Load(yaml), "wear.0", registry.info(PluginKind::wear, "impact_power").params);
  REQUIRE(diagnostics.empty());
  return params;
}

/// The ball on facet 1 (the point (0.1, 0.3) lies in triangle 0-2-3, where y > x), approaching at `v_n`.
ContactList contact_on_facet(double v_n, bool is_new) {
  ContactList c;
  c.add(ContactKind::sphere_facet, 0, 1, 0, Vec3::UnitZ(), 1e-5, Vec3(0.1, 0.3, 0.0));
  c.add_share(1, 1.0);
  c.with_kinematics = true;
  c.prepare_results();
  c.is_new.assign(1, is_new ? 1 : 0);
  c.normal_velocity[0] = v_n;
  return c;
}

}  // namespace

TEST_CASE("impact_power is k m |v_n|^n on a new contact's facet, once") {
  PluginRegistry registry;
  registry.load_library(IMPACT_POWER_LIBRARY);
  const Scene scene = ball_over_floor();
  const Params params = block(registry, "{k: 2.0, exponent: 1.5}");
  auto model = registry.create<WearModel>(PluginKind::wear, "impact_power", PluginArgs{params, scene, ".", "."});
  StepContext step;
  step.dt = 1e-5;
  model->accumulate(scene, contact_on_facet(3.0, true), step);
  step.time += step.dt;
  model->accumulate(scene, contact_on_facet(2.5, false), step);  // the same contact, a step later
  const FacetWear wear = model->facet_wear();
  const double m = 7640.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.0075, 3);  // computed here, not read from the scene
  REQUIRE(wear.value.size() == 1);
  CHECK(wear.value[0][1] == Approx(2.0 * m * std::pow(3.0, 1.5)).epsilon(1e-12));
  CHECK(wear.value[0][0] == 0.0);
  CHECK(wear.unit == "J");
}
