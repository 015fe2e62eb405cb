// Per-facet wear sums (FacetTally, docs/physics.md#wear-measures): an edge or vertex contact's
// value split over its facets conserves the total; sums survive a restart; record_from.
#include "physics_support.hpp"

#include <millsim/wear_kit.hpp>

#include <catch2/catch.hpp>

using namespace physics;
using Catch::Matchers::Contains;

namespace {

/// A sphere resting 0.1 mm deep on the floor z = 0 made of `triangles` around the origin.
Scenario resting_on(const std::string& vertices, const std::string& triangles, const Vec3& centre) {
  return scenario(test_plugins_block() + R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: 1.0e-6, end: 1.0}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[)" + num(centre.x()) + ", " + num(centre.y()) + ", " +
                  num(centre.z()) + R"(]]}
  - {type: mesh, name: floor, material: steel, vertices: )" + vertices + ", triangles: " + triangles + R"(}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, cn: 1, mu: 0.5}
wear: [{type: test_wear}]
)");
}

}  // namespace

TEST_CASE("an edge or vertex contact's wear split over its facets conserves the total", "[physics][wear]") {
  // a square of two triangles with the diagonal from (-1, -1) to (1, 1) (scaled), and a fan of
  // four triangles around the origin
  const std::string square = "[[-0.05, -0.05, 0], [0.05, -0.05, 0], [0.05, 0.05, 0], [-0.05, 0.05, 0]]";
  const std::string fan = "[[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [-0.05, 0, 0], [0, -0.05, 0]]";
  struct Case {
    std::string name, vertices, triangles;
    Vec3 centre;
    std::size_t facets;
  };
  for (const Case& k : {Case{"face", square, "[[0, 1, 2], [0, 2, 3]]", Vec3(0.02, -0.01, 0.0074), 1},
                        Case{"edge", square, "[[0, 1, 2], [0, 2, 3]]", Vec3(0.01, 0.01, 0.0074), 2},
                        Case{"vertex", fan, "[[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]", Vec3(0, 0, 0.0074), 4}}) {
    INFO(k.name);
    Scenario s = resting_on(k.vertices, k.triangles, k.centre);
    Simulation sim(s, registry(), test_support::scratch_dir("facet_tally"));
    sim.step();
    const ContactList& c = sim.contacts();
    REQUIRE(c.size() == 1);
    REQUIRE(c.share_end(0) - c.share_begin[0] == k.facets);
    FacetTally tally(sim.scene());
    tally.add(c, 0, 3.0);
    CHECK(tally.total() == Approx(3.0).epsilon(1e-15));
    std::size_t touched = 0;
    for (std::size_t f = 0; f < tally.value()[0].size(); ++f) {
      if (tally.contacts()[0][f] == 0.0) continue;
      ++touched;
      CHECK(tally.value()[0][f] == Approx(3.0 / k.facets).epsilon(1e-15));
      CHECK(tally.new_contacts()[0][f] == 1.0);
    }
    CHECK(touched == k.facets);
  }
}

TEST_CASE("facet sums go through save_state and restore_state, and refuse another liner", "[physics][wear]") {
  Scenario s = resting_on("[[-0.05, -0.05, 0], [0.05, -0.05, 0], [0.05, 0.05, 0], [-0.05, 0.05, 0]]",
                          "[[0, 1, 2], [0, 2, 3]]", Vec3(0.01, 0.01, 0.0074));
  Simulation sim(s, registry(), test_support::scratch_dir("facet_tally_state"));
  sim.step();
  FacetTally tally(sim.scene());
  tally.add(sim.contacts(), 0, 2.0);
  tally.add_recorded_time(1e-6);
  FacetTally again(sim.scene());
  again.restore_state(tally.save_state());
  CHECK(again.value() == tally.value());
  CHECK(again.contacts() == tally.contacts());
  CHECK(again.recorded() == 1e-6);
  PluginState other = tally.save_state();
  other["value_0"].push_back(0.0);  // a liner with another facet count
  CHECK_THROWS_WITH(again.restore_state(other), Contains("do not fit this scene's meshes"));
}

TEST_CASE("record_from: seconds, or rotations of the turning mesh", "[physics][wear]") {
  const ParamSpecs specs{record_from_spec()};
  auto params = [&](const std::string& yaml) {
    YamlContext context;
    context.file = "w.yaml";
    Diagnostics diagnostics;
    BlockValidator check(context, diagnostics);
    Params p = check.validate(YAML::Load(yaml), "wear.0", specs);
    diagnostics.throw_if_any();
    return p;
  };
  Scenario drum = load_scenario(test_support::source_dir / "scenarios" / "examples" / "drum.yaml", {}, registry());
  CHECK(recording_start(params("{record_from: 0.25}"), drum.scene) == 0.25);
  CHECK(recording_start(params("{}"), drum.scene) == 0.0);
  CHECK(recording_start(params("{record_from: {rotations: 2}}"), drum.scene) == Approx(2 * 60.0 / 40.0));  // 40 rpm
  Scenario still = resting_on("[[-0.05, -0.05, 0], [0.05, -0.05, 0], [0.05, 0.05, 0]]", "[[0, 1, 2]]", Vec3(0, 0, 0.0074));
  CHECK_THROWS_WITH(recording_start(params("{record_from: {rotations: 1}}"), still.scene), Contains("needs a turning mesh"));
  CHECK_THROWS_WITH(recording_start(params("{record_from: -1}"), drum.scene),
                    Contains("wear.0.record_from") && Contains("expected seconds >= 0 or {rotations: N}"));
  CHECK_THROWS_WITH(recording_start(params("{record_from: {turns: 2}}"), drum.scene), Contains("got a map {turns: 2}"));
}
