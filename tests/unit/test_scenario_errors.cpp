#include "../support.hpp"

#include <millsim/scenario.hpp>

#include <catch2/catch.hpp>

#include <regex>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

std::string errors_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  PluginRegistry registry;
  load_plugins(registry);
  return input_error_of([&] { load_scenario_text(yaml, "s.yaml", overrides, registry, source_dir); });
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the minimal scenario is valid", "[scenario-errors]") {
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = load_scenario_text(minimal_scenario, "s.yaml", {}, registry, source_dir);
  CHECK(s.scene.spheres.size() == 2);
  CHECK(s.scene.planes.size() == 1);
  CHECK(s.time.steps() == 100);
  CHECK(s.detector.name == "grid");  // the default
  CHECK(s.root["gravity"].IsDefined());     // defaults appear in the resolved scenario
  CHECK(s.root["contact"]["damping_mass"].as<std::string>() == "lightest_sphere_pair");
}

TEST_CASE("an unknown key names line, column and a suggestion", "[scenario-errors]") {
  const std::string message = errors_of(replace(minimal_scenario, "time: {dt: 1.0e-5,", "time: {dtt: 1.0e-5,"));
  CHECK_THAT(message, Contains("s.yaml:4:8: time.dtt: unknown key; did you mean 'dt'?"));
  CHECK_THAT(message, Contains("time.dt: missing required key"));
}

TEST_CASE("an unknown top-level key is reported", "[scenario-errors]") {
  const std::string message = errors_of(std::string(minimal_scenario) + "recorder: []\n");
  CHECK_THAT(message, Contains("s.yaml:19:1: recorder: unknown key; did you mean 'recorders'?"));
}

TEST_CASE("wrong types name the key and what was expected", "[scenario-errors]") {
  const std::string message = errors_of(replace(minimal_scenario, "dt: 1.0e-5", "dt: fast"));
  CHECK_THAT(message, Contains("s.yaml:4:12: time.dt: expected a number, got 'fast'"));
}

TEST_CASE("units that make no sense are refused", "[scenario-errors]") {
  std::string yaml = replace(minimal_scenario, "radius: 0.0075", "radius: -0.0075");
  yaml = replace(yaml, "dt: 1.0e-5", "dt: 0");
  const std::string message = errors_of(yaml);
  CHECK_THAT(message, Contains("s.yaml:8:13: bodies.0.radius: value -0.0075 is out of range: expected > 0 m"));
  CHECK_THAT(message, Contains("s.yaml:4:12: time.dt: value 0 is out of range: expected > 0 s"));
}

TEST_CASE("non-finite numbers are refused", "[scenario-errors]") {
  const std::string message = errors_of(replace(minimal_scenario, "kn: 1.0e5", "kn: .inf"));
  CHECK_THAT(message, Contains("s.yaml:16:7: contact.kn: expected a finite number, got '.inf'"));
}

TEST_CASE("missing required blocks and keys are reported", "[scenario-errors]") {
  const std::string message = errors_of(replace(minimal_scenario, "  mu: 0.75\n", ""));
  CHECK_THAT(message, Contains("contact.mu: missing required key (number: friction coefficient), or give per-material values"));
  const std::string no_time = errors_of(replace(minimal_scenario, "time: {dt: 1.0e-5, end: 1.0e-3}\n", ""));
  CHECK_THAT(no_time, Contains("time: missing required block"));
}

TEST_CASE("every error of a file is reported in one pass", "[scenario-errors]") {
  std::string yaml = replace(minimal_scenario, "dt: 1.0e-5", "dt: -1");
  yaml = replace(yaml, "material: steel\n    radius", "material: steal\n    radius");
  yaml = replace(yaml, "mu: 0.75", "muu: 0.75");
  yaml = replace(yaml, "type: plane", "type: plain");
  const std::string message = errors_of(yaml);
  CHECK_THAT(message, Contains("time.dt: value -1 is out of range"));
  CHECK_THAT(message, Contains("bodies.0.material: unknown material 'steal'; did you mean 'steel'?"));
  CHECK_THAT(message, Contains("contact.muu: unknown key; did you mean 'mu'?"));
  CHECK_THAT(message, Contains("bodies.1.type: unknown body type 'plain'; did you mean 'plane'?"));
  const auto lines = std::count(message.begin(), message.end(), '\n') + 1;
  CHECK(lines == 5);  // the four above plus the then missing contact.mu
}

TEST_CASE("an unknown plugin in a scenario lists the valid ones", "[scenario-errors]") {
  const std::string message =
      errors_of(replace(minimal_scenario, "type: linear_spring_slider_damper", "type: linear_spring"));
  CHECK_THAT(message, Contains("s.yaml:15:9: contact.type: unknown contact plugin 'linear_spring'; valid names: "
                               "hertz_mindlin, linear_spring_slider_damper"));
}

TEST_CASE("a plugin's own cross-parameter checks run at load time", "[scenario-errors]") {
  const std::string message = errors_of(replace(minimal_scenario, "restitution: 0.8", "restitution: 0.8\n  cn: 1.0"));
  CHECK_THAT(message, Contains("contact.cn: give exactly one of cn (damping coefficient) or restitution"));
}

TEST_CASE("YAML syntax errors give the position", "[scenario-errors]") {
  const std::string message = errors_of("time: {dt: 1\nbodies: [\n");
  CHECK_THAT(message, Contains("s.yaml:"));
  CHECK_THAT(message, Contains("YAML syntax error"));
}

TEST_CASE("a scenario file that does not exist is a clear error", "[scenario-errors]") {
  PluginRegistry registry;
  const std::string message = input_error_of([&] { load_scenario("no/such/file.yaml", {}, registry); });
  CHECK_THAT(message, Contains("no/such/file.yaml: file not found"));
}

TEST_CASE("sphere files report the bad line", "[scenario-errors]") {
  const fs::path dir = scratch_dir("sphere_file");
  write_text(dir / "balls.txt", "# x y z r\n0 0 0.1 0.0075\n0.1 0 0.1 -1\n0 0\n");
  std::string yaml = replace(minimal_scenario, "  - type: spheres\n    material: steel\n    radius: 0.0075\n"
                                               "    positions: [[0, 0, 0.1], [0.02, 0, 0.1]]\n",
                             "  - {type: sphere_file, material: steel, file: balls.txt}\n");
  PluginRegistry registry;
  load_plugins(registry);
  const std::string message = input_error_of([&] { load_scenario_text(yaml, "s.yaml", {}, registry, dir); });
  CHECK_THAT(message, Contains((dir / "balls.txt").string() + ":3:1"));
  CHECK_THAT(message, Contains((dir / "balls.txt").string() + ":4:1"));

  write_text(dir / "balls.txt", "0 0 0.1 0.0075\n0.1, 0, 0.1, 0.0075, 1, 0, 0\n");
  Scenario s = load_scenario_text(yaml, "s.yaml", {}, registry, dir);
  REQUIRE(s.scene.spheres.size() == 2);
  CHECK(s.scene.spheres.v[1] == Vec3(1, 0, 0));
}

TEST_CASE("a lattice fills layers from the bottom and stays contact-free with jitter", "[scenario-errors]") {
  std::string yaml = replace(minimal_scenario, "  - type: spheres\n    material: steel\n    radius: 0.0075\n"
                                               "    positions: [[0, 0, 0.1], [0.02, 0, 0.1]]\n",
                             "  - {type: lattice, material: steel, radius: 0.01, low: [0, 0, 0], high: [0.1, 0.1, 0.1],"
                             " jitter: 0.04, seed: 3}\n");
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = load_scenario_text(yaml, "s.yaml", {}, registry, source_dir);
  const auto& x = s.scene.spheres.x;
  REQUIRE(x.size() == 4 * 4 * 4);
  CHECK(x[0].z() < x.back().z());
  double closest = 1.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) closest = std::min(closest, (x[i] - x[j]).norm());
  CHECK(closest > 0.02);
  CHECK(closest < 0.021);  // jitter moved them
  const std::string message = errors_of(replace(yaml, "jitter: 0.04", "jitter: 0.3"));
  CHECK_THAT(message, Contains("bodies.0.jitter: the jitter must stay below half the gap"));
}

TEST_CASE("the complete example of docs/scenarios.md is a valid scenario", "[scenario-errors]") {
  const std::string doc = read_text(source_dir / "docs" / "scenarios.md");
  const std::string marker = "## A complete example";
  auto start = doc.find("```yaml", doc.find(marker));
  REQUIRE(start != std::string::npos);
  start += 7;
  const std::string yaml = doc.substr(start, doc.find("```", start) - start);
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = load_scenario_text(yaml, "docs/scenarios.md", {}, registry, source_dir);
  CHECK(s.scene.meshes.size() == 1);
  CHECK(s.scene.planes.size() == 2);
  CHECK(s.scene.planes[1].no_tangential);
  CHECK(s.scene.spheres.size() > 1);
}

TEST_CASE("a scenario can add plugin folders of its own", "[scenario-errors]") {
  const std::string yaml = "plugins: {paths: ['" + (plugin_sets / "kinds").string() + "']}\n" + minimal_scenario +
                           "wear: [{type: test_wear}]\n";
  PluginRegistry registry;
  for (const auto& folder : PluginRegistry::default_search_path()) registry.load_folder(folder);
  REQUIRE_FALSE(registry.contains(PluginKind::wear, "test_wear"));
  Scenario s = load_scenario_text(yaml, "s.yaml", {}, registry, source_dir);
  REQUIRE(s.wear_models.size() == 1);
  CHECK(s.wear_models[0].name == "test_wear");
}

TEST_CASE("sphere files in LIGGGHTS data format are read, with clear errors", "[scenario-errors]") {
  const fs::path dir = scratch_dir("liggghts_data");
  write_text(dir / "balls.data", "LIGGGHTS data file\n\n2 atoms\n1 atom types\n\n-1 1 xlo xhi\n\nAtoms\n\n"
                                 "1 1 0.015 7640 0.0 0.1 0.2\n2 1 0.02 8000 0.05 0.1 0.2\n");
  std::string yaml = replace(minimal_scenario, "  - type: spheres\n    material: steel\n    radius: 0.0075\n"
                                               "    positions: [[0, 0, 0.1], [0.02, 0, 0.1]]\n",
                             "  - {type: sphere_file, material: steel, file: balls.data, format: liggghts_data}\n");
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = load_scenario_text(yaml, "s.yaml", {}, registry, dir);
  REQUIRE(s.scene.spheres.size() == 2);
  CHECK(s.scene.spheres.r[1] == 0.01);
  CHECK(s.scene.spheres.m[1] == Approx(4.0 / 3.0 * 3.14159265358979 * 8000 * 1e-6));  // the file's density
  CHECK(s.scene.spheres.x[1] == Vec3(0.05, 0.1, 0.2));

  write_text(dir / "balls.data", "3 atoms\n\nAtoms\n\n1 1 0.015 7640 0.0 0.1 0.2\n2 1 -0.02 8000 0.05 0.1 0.2\n");
  const std::string message = input_error_of([&] { load_scenario_text(yaml, "s.yaml", {}, registry, dir); });
  CHECK_THAT(message, Contains((dir / "balls.data").string() + ":6:1"));
  CHECK_THAT(message, Contains("the header declares 3 atoms, the Atoms section has 1"));
}

TEST_CASE("a value that fails validation is reported as itself, and the block's builder goes on",
          "[scenario-errors]") {
  // Before: a builder asking for such a value stopped the load with "parameter 'jitter' was not
  // declared or has no value", and the value's own error was lost.
  PluginRegistry registry;
  load_plugins(registry);
  const auto drum = source_dir / "scenarios" / "examples" / "drum.yaml";
  const std::string message = input_error_of([&] {
    load_scenario(drum, {"bodies.0.jitter=-1", "bodies.0.seed=-1", "bodies.1.cylinder.rows=0", "output.final_state=maybe"},
                  registry);
  });
  CHECK_THAT(message, Contains("bodies.0.jitter: value -1 is out of range: expected >= 0"));
  CHECK_THAT(message, Contains("bodies.0.seed: value -1 is out of range: expected >= 0"));
  CHECK_THAT(message, Contains("bodies.1.cylinder.rows: value 0 is out of range: expected >= 1"));
  CHECK_THAT(message, Contains("output.final_state: expected true or false, got 'maybe'"));
  CHECK(std::count(message.begin(), message.end(), '\n') + 1 == 4);
  // a required value without a default: the builder stops at it, and its own error is what is reported
  const std::string plates = input_error_of(
      [&] { load_scenario(source_dir / "scenarios" / "lab-mill" / "case1-smoke.yaml", {"bodies.0.liner.plates=0"}, registry); });
  CHECK_THAT(plates, Contains("bodies.0.liner.plates: value 0 is out of range: expected >= 1"));
  CHECK_THAT(plates, !Contains("not declared"));
  CHECK_THAT(plates, !Contains("no valid value"));
  // checks across keys leave out a key that failed: no "give exactly one of rpm or critical_pct"
  // for a negative rpm, nor "give either balls or filling_pct" for a negative filling
  const fs::path smoke = source_dir / "scenarios" / "lab-mill" / "case1-smoke.yaml";
  const std::string speed = input_error_of([&] {
    load_scenario(smoke, {"bodies.0.speed={rpm: -5}", "contact={type: hertz_mindlin, equivalent_kn: -1, restitution: 0.8, mu: 0.75}"},
                  registry);
  });
  CHECK_THAT(speed, Contains("bodies.0.speed.rpm: value -5 is out of range"));
  CHECK_THAT(speed, Contains("contact.equivalent_kn: value -1 is out of range"));
  CHECK_THAT(speed, !Contains("give exactly one"));
  const std::string filling = input_error_of([&] { load_scenario(smoke, {"bodies.0.charge.filling_pct=-1"}, registry); });
  CHECK_THAT(filling, Contains("bodies.0.charge.filling_pct: value -1 is out of range"));
  CHECK_THAT(filling, !Contains("give either"));
}
