#include "../support.hpp"

#include <millsim/registry.hpp>

#include <catch2/catch.hpp>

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

TEST_CASE("a plugin built for another API version is refused", "[registry]") {
  PluginRegistry registry;
  const std::string message = input_error_of([&] { registry.load_folder(plugin_sets / "version"); });
  CHECK_THAT(message, Contains("plugin API version 0"));
  CHECK_THAT(message, Contains("this millsim has version " + std::to_string(plugin_api_version)));
  CHECK_FALSE(registry.contains(PluginKind::detector, "old_api"));
}

TEST_CASE("a plugin compiled for other CPU flags (Eigen alignment) is refused", "[registry]") {
  PluginRegistry registry;
  const std::string message = input_error_of([&] { registry.load_folder(plugin_sets / "cpu"); });
  CHECK_THAT(message, Contains("compiled for other CPU flags"));
  CHECK_THAT(message, Contains("Eigen alignment 1 bytes, millsim's " + std::to_string(EIGEN_MAX_STATIC_ALIGN_BYTES)));
  CHECK_FALSE(registry.contains(PluginKind::detector, "other_cpu"));
}

TEST_CASE("a library without the registration symbol is refused", "[registry]") {
  PluginRegistry registry;
  const std::string message = input_error_of([&] { registry.load_folder(plugin_sets / "nosymbol"); });
  CHECK_THAT(message, Contains("no registration symbol 'millsim_plugin_info'"));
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
