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
}
