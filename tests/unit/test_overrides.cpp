#include "../support.hpp"

#include <millsim/scenario.hpp>

#include <catch2/catch.hpp>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

Scenario load_with(const std::vector<std::string>& overrides) {
  PluginRegistry registry;
  load_plugins(registry);
  return load_scenario_text(minimal_scenario, "s.yaml", overrides, registry, source_dir);
}

}  // namespace

TEST_CASE("overrides with --set change scalars, list items and adds keys", "[overrides]") {
  Scenario s = load_with({"time.dt=2e-5", "bodies.0.radius=0.005", "contact.kt=5e4", "gravity=[0, 0, -1]"});
  CHECK(s.time.dt == 2e-5);
  CHECK(s.scene.spheres.r[0] == 0.005);
  CHECK(s.root["contact"]["kt"].as<double>() == 5e4);
  CHECK(s.scene.gravity == Vec3(0, 0, -1));
}

TEST_CASE("overrides with --set create missing blocks", "[overrides]") {
  Scenario s = load_with({"output.dir=elsewhere", "detector.type=brute_force"});
  CHECK(s.output_dir == fs::path("elsewhere"));
}

TEST_CASE("an invalid --set value is reported as coming from the command line", "[overrides]") {
  PluginRegistry registry;
  load_plugins(registry);
  const std::string message = input_error_of(
      [&] { load_scenario_text(minimal_scenario, "s.yaml", {"time.dt=-1"}, registry, source_dir); });
  CHECK_THAT(message, Contains("command line --set time.dt=-1: time.dt: value -1 is out of range"));
  const std::string unknown = input_error_of(
      [&] { load_scenario_text(minimal_scenario, "s.yaml", {"time.dtt=1"}, registry, source_dir); });
  CHECK_THAT(unknown, Contains("--set time.dtt=1: time.dtt: unknown key; did you mean 'dt'?"));
}

TEST_CASE("malformed --set arguments are refused", "[overrides]") {
  CHECK_THAT(input_error_of([] { load_with({"time.dt"}); }), Contains("expected key.path=value"));
  CHECK_THAT(input_error_of([] { load_with({"bodies.7.radius=1"}); }), Contains("is not an index of the list"));
  CHECK_THAT(input_error_of([] { load_with({"time..dt=1"}); }), Contains("empty key"));
  CHECK_THAT(input_error_of([] { load_with({"scenario.x=1"}); }), Contains("inside a value, not a map"));
  // found by tests/fuzz: an index past 64 bits threw std::out_of_range; a trailing dot was dropped
  CHECK_THAT(input_error_of([] { load_with({"bodies.99999999999999999999999.radius=1"}); }),
             Contains("is not an index of the list"));
  CHECK_THAT(input_error_of([] { load_with({"time.=1"}); }), Contains("empty key"));
}

TEST_CASE("a '*' in an override stands for every item of a list", "[overrides]") {
  const std::string recorders = "recorders=[{type: energy_csv}, {type: sphere_csv, interval: 0.5}, {type: energy_csv, file: b.csv}]";
  Scenario s = load_with({recorders, "recorders.*.interval=1.5e-4", "bodies.*.material=steel"});
  REQUIRE(s.recorders.size() == 3);
  for (const PluginSelection& r : s.recorders) CHECK(r.params.number("interval") == 1.5e-4);
  // each item's message points at the override that set it
  const std::string message = input_error_of([&] { load_with({"bodies.*.material=nowhere"}); });
  CHECK_THAT(message, Contains("--set bodies.*.material=nowhere") && Contains("bodies.1.material"));
  CHECK_THAT(input_error_of([] { load_with({"time.*.dt=1"}); }), Contains("'*' stands for every item of a list, and 'time' is not a list"));
  CHECK_THAT(input_error_of([] { load_with({"recorders=[]", "recorders.*.interval=1"}); }), Contains("'recorders' is empty"));
  CHECK_THAT(input_error_of([] { load_with({"*.x=1"}); }), Contains("the scenario's top level is not a list"));
}

TEST_CASE("integers in any YAML number form are read as the validator accepted them", "[overrides]") {
  // found by tests/fuzz: 099 and 1e3 passed the integer check, then YAML's own conversion threw
  PluginRegistry registry;
  load_plugins(registry);
  const std::string lattice = R"(scenario: lattice
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 1.0e-3}
bodies:
  - {type: lattice, material: steel, radius: 0.005, low: [0, 0, 0], high: [0.2, 0.2, 0.2], count: 8}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.8, mu: 0.75}
)";
  CHECK(load_scenario_text(lattice, "l.yaml", {"bodies.0.count=099"}, registry).scene.spheres.size() == 99);
  CHECK(load_scenario_text(lattice, "l.yaml", {"bodies.0.count=1e2"}, registry).scene.spheres.size() == 100);
  CHECK_THAT(input_error_of([&] { load_scenario_text(lattice, "l.yaml", {"bodies.0.count=1e30"}, registry); }),
             Contains("expected an integer between -2147483648 and 2147483647"));
  // the edge of int's range, where every integer parameter is read (a cylinder's segments: 1e10 was
  // cast to int after validation)
  CHECK(load_scenario_text(lattice, "l.yaml", {"bodies.0.seed=2147483647"}, registry).scene.spheres.size() == 8);
  CHECK_THAT(input_error_of([&] { load_scenario_text(lattice, "l.yaml", {"bodies.0.seed=2147483648"}, registry); }),
             Contains("bodies.0.seed: expected an integer between -2147483648 and 2147483647, got '2147483648'"));
}

TEST_CASE("YAML nested too deep or expanding past a million nodes is refused before it is walked", "[overrides]") {
  PluginRegistry registry;
  load_plugins(registry);
  const std::string deep = std::string(200, '[') + std::string(200, ']');
  CHECK_THAT(input_error_of([&] { load_scenario_text("description: " + deep + "\n", "d.yaml", {}, registry); }),
             Contains("d.yaml: YAML nested more than 64 levels deep"));
  // nine levels of nine aliases each: 9^9 nodes once expanded, a few hundred bytes of text
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    const std::string previous = "*a" + std::to_string(level - 1);
    laughs += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) laughs += previous + (k < 8 ? ", " : "]\n");
  }
  CHECK_THAT(input_error_of([&] { load_scenario_text(laughs, "l.yaml", {}, registry); }),
             Contains("more than 1000000 nodes once its aliases are expanded"));
  CHECK_THAT(input_error_of([] { load_with({"contact.mu=" + std::string(100, '[') + std::string(100, ']')}); }),
             Contains("--set contact.mu: YAML nested more than 64 levels deep"));
}
