#include "../support.hpp"

#include <millsim/registry.hpp>

#include <catch2/catch.hpp>

#include <iostream>
#include <sstream>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

PluginArgs args_for(const Params& params, const Scene& scene) {
  return PluginArgs{params, scene, source_dir, scratch_dir("registry")};
}

Params validated(const ParamSpecs& specs) {
  static YamlContext context;
  Diagnostics diagnostics;
  BlockValidator check(context, diagnostics);
  Params params = check.validate(YAML::Node(YAML::NodeType::Map), "block", specs);
  REQUIRE(diagnostics.empty());
  return params;
}

}  // namespace

TEST_CASE("a plugin of every kind loads by name and has the right interface", "[registry]") {
  PluginRegistry registry;
  load_plugins(registry);
  Scene scene;
  for (PluginKind kind : all_plugin_kinds()) CHECK_FALSE(registry.names(kind).empty());

  auto detector = registry.create<Detector>(
      PluginKind::detector, "brute_force",
      args_for(validated(registry.info(PluginKind::detector, "brute_force").params), scene));
  CHECK(detector != nullptr);
  const auto& law_info = registry.info(PluginKind::contact, "linear_spring_slider_damper");
  YamlContext context;
  Diagnostics diagnostics;
  Params law_params = BlockValidator(context, diagnostics)
                          .validate(YAML::Load("{kn: 1.0e5, cn: 1.0, mu: 0.5}"), "contact", law_info.params);
  REQUIRE(diagnostics.empty());
  CHECK(registry.create<ContactLaw>(PluginKind::contact, "linear_spring_slider_damper",
                                    args_for(law_params, scene)) != nullptr);
  Params recorder_params = BlockValidator(context, diagnostics)
                               .validate(YAML::Load("{interval: 0.1}"), "recorders.0",
                                         registry.info(PluginKind::recorder, "sphere_csv").params);
  CHECK(registry.create<Recorder>(PluginKind::recorder, "sphere_csv", args_for(recorder_params, scene)) != nullptr);
  CHECK(registry.create<WearModel>(PluginKind::wear, "test_wear", args_for(validated({}), scene)) != nullptr);

  auto smoother_specs = registry.info(PluginKind::smoother, "test_smoother").params;
  auto smoother = registry.create<Smoother>(PluginKind::smoother, "test_smoother",
                                            args_for(validated(smoother_specs), scene));
  PlateSurface plate;
  plate.vertices = {Vec3::Zero()};
  smoother->smooth(plate);
  CHECK(plate.vertices[0].z() == Approx(0.001));
}

TEST_CASE("an unknown plugin name lists the valid names", "[registry]") {
  PluginRegistry registry;
  load_plugins(registry);
  const std::string message = input_error_of([&] { registry.info(PluginKind::detector, "grdi"); });
  CHECK_THAT(message, Contains("unknown detector plugin 'grdi'"));
  CHECK_THAT(message, Contains("valid names: brute_force"));
}

TEST_CASE("two libraries registering the same name are refused", "[registry]") {
  PluginRegistry registry;
  const std::string message = input_error_of([&] { registry.load_folder(plugin_sets / "duplicate"); });
  CHECK_THAT(message, Contains("duplicate detector plugin 'twin'"));
  CHECK_THAT(message, Contains("millsim_plugin_test_test_duplicate_a.so"));
  CHECK_THAT(message, Contains("millsim_plugin_test_test_duplicate_b.so"));
}

namespace {

/// Loads `folder` into a registry with the built-in plugins, capturing stderr's warnings.
std::string load_capturing_warnings(PluginRegistry& registry, const fs::path& folder) {
  load_plugins(registry);
  std::ostringstream captured;
  std::streambuf* const terminal = std::cerr.rdbuf(captured.rdbuf());
  registry.load_folder(folder);
  std::cerr.rdbuf(terminal);
  return captured.str();
}

}  // namespace

TEST_CASE("a plugin built for another API version is skipped with its reason, given again when it is asked for",
          "[registry]") {
  PluginRegistry registry;
  const std::string warning = load_capturing_warnings(registry, plugin_sets / "version");
  CHECK_THAT(warning, Contains("millsim: warning: skipped plugin library") && Contains("plugin API version 0"));
  REQUIRE(registry.skipped().size() == 1);
  CHECK_THAT(registry.skipped()[0].reason, Contains("this millsim has version " + std::to_string(plugin_api_version)));
  CHECK_FALSE(registry.contains(PluginKind::detector, "old_api"));
  CHECK(registry.contains(PluginKind::detector, "brute_force"));  // the others load: a run that needs none of it goes on
  const std::string asked = input_error_of([&] { registry.info(PluginKind::detector, "old_api"); });
  CHECK_THAT(asked, Contains("unknown detector plugin 'old_api'") && Contains("skipped plugin library") &&
                        Contains("millsim_plugin_test_test_old_api.so was built for plugin API version 0"));
  CHECK_THROWS_AS(registry.load_library(registry.skipped()[0].path), PluginError);  // one library named: an error
}

TEST_CASE("a plugin compiled for other CPU flags (Eigen alignment) is skipped with its reason", "[registry]") {
  PluginRegistry registry;
  const std::string warning = load_capturing_warnings(registry, plugin_sets / "cpu");
  CHECK_THAT(warning, Contains("compiled for other CPU flags"));
  CHECK_THAT(warning, Contains("Eigen alignment 1 bytes, millsim's " + std::to_string(EIGEN_MAX_STATIC_ALIGN_BYTES)));
  CHECK_FALSE(registry.contains(PluginKind::detector, "other_cpu"));
}

TEST_CASE("a plugin compiled without optimisation is reported once, when a run selects it", "[registry]") {
  PluginRegistry registry;
  registry.load_folder(plugin_sets / "unoptimised");
  registry.load_folder(plugin_sets / "kinds");
  CHECK_FALSE(registry.info(PluginKind::wear, "test_unoptimised").optimised);
  // built with this test's own flags (a sanitizer build may not optimise)
  CHECK(registry.info(PluginKind::wear, "test_wear").optimised == MILLSIM_PLUGIN_OPTIMISED);
  Scene scene;
  std::ostringstream captured;
  std::streambuf* const terminal = std::cerr.rdbuf(captured.rdbuf());
  for (int k = 0; k < 2; ++k) registry.create<WearModel>(PluginKind::wear, "test_unoptimised", args_for(validated({}), scene));
  std::cerr.rdbuf(terminal);
  const std::string said = captured.str();
  INFO(said);
  CHECK_THAT(said, Contains("'test_unoptimised'") && Contains("compiled without optimisation") && Contains("CMAKE_BUILD_TYPE=Release"));
  std::size_t times = 0;
  for (std::size_t at = said.find("without optimisation"); at != std::string::npos; at = said.find("without optimisation", at + 1)) ++times;
  CHECK(times == 1);
}

TEST_CASE("a library without the registration symbol, or no library at all, is skipped with its reason", "[registry]") {
  PluginRegistry registry;
  CHECK_THAT(load_capturing_warnings(registry, plugin_sets / "nosymbol"), Contains("no registration symbol 'millsim_plugin_info'"));
  const fs::path broken = scratch_dir("registry_broken");
  write_text(broken / "millsim_plugin_wear_broken.so", "not a library");  // "Bad file descriptor" broke every run
  PluginRegistry other;
  CHECK_THAT(load_capturing_warnings(other, broken), Contains("millsim_plugin_wear_broken.so: cannot load it"));
  CHECK(other.contains(PluginKind::wear, "archard"));
}

TEST_CASE("a plugin object outlives the registry that created it", "[registry]") {
  Scene scene;
  Params params = validated({});
  PluginPtr<WearModel> wear;
  {
    PluginRegistry registry;
    load_plugins(registry);
    wear = registry.create<WearModel>(PluginKind::wear, "test_wear", args_for(params, scene));
  }
  // The library must still be loaded: calling into it would crash otherwise.
  ContactList contacts;
  contacts.add(ContactKind::sphere_plane, 0, 0, -1, Vec3::UnitZ(), 1e-4, Vec3::Zero());
  wear->accumulate(scene, contacts, StepContext{});
  CHECK(wear->facet_wear().recorded == 1.0);
  wear.reset();
}

TEST_CASE("a plugin is found only under its own kind", "[registry]") {
  PluginRegistry registry;
  load_plugins(registry);
  Scene scene;
  // The registry keys plugins by kind, so a wear model is not found as a detector.
  CHECK_THROWS_AS(registry.create<Detector>(PluginKind::detector, "test_wear", args_for(validated({}), scene)),
                  InputError);
}
