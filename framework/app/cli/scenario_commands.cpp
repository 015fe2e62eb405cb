// The subcommands that read a scenario (or a study or sweep file) without running it: check,
// timestep, mesh; and plugins, which lists what a scenario can name.
#include "cli.hpp"

#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/scene/timestep.hpp>
#include <millsim/app/study/wear_study.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/error.hpp>
#include <millsim/io/meshes.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

namespace millsim::cli {

namespace {

struct ScenarioArguments {
  std::string scenario;
  std::vector<std::string> overrides, plugin_folders;
};

ExitCode check_sweep(const ScenarioArguments& a, PluginRegistry& registry) {
  const Sweep sweep = read_sweep(a.scenario, a.overrides, registry);
  std::vector<std::string> notes;
  validate_variants(sweep, registry, &notes);
  std::cout << a.scenario << ": ok (sweep " << sweep.name << ", " << sweep.variants.size() << " variants, every one valid)\n";
  for (const SweepVariant& v : sweep.variants) std::cout << "  " << v.name << "\n";
  for (const std::string& note : notes) std::cout << "  note: " << note << "\n";
  return ExitCode::ok;
}

ExitCode check(const ScenarioArguments& a) {
  PluginRegistry registry;
  load_default_plugins(registry, a.plugin_folders);
  switch (input_kind(a.scenario)) {
    case InputKind::sweep: return check_sweep(a, registry);
    case InputKind::wear_study: {
      const WearStudy study = read_wear_study(a.scenario, a.overrides, registry);
      std::cout << a.scenario << ": ok (wear study " << study.name << ", " << study.steps.size() - 1 << " steps from "
                << study.steps.front() << " to " << study.steps.back() << " h)\n";
      return ExitCode::ok;
    }
    case InputKind::scenario: break;
  }
  Scenario scenario = load_scenario(a.scenario, a.overrides, registry);
  std::cout << a.scenario << ": ok (" << scenario.scene.spheres.size() << " spheres, "
            << scenario.scene.facet_count() << " facets, " << scenario.scene.planes.size() << " planes, "
            << scenario.time.steps(scenario.scene.time) << " steps of " << scenario.time.dt << " s)\n";
  print_derived(scenario.scene);
  return ExitCode::ok;
}

/// The scenario argument, --set and --plugin-path of a subcommand that reads a scenario.
void add_scenario_options(CLI::App* command, ScenarioArguments& a) {
  add_scenario_argument(command, a.scenario);
  add_set_option(command, a.overrides);
  add_plugin_path_option(command, a.plugin_folders);
}

struct TimestepArguments : ScenarioArguments {
  double energy_budget = 0.0;  // 0: the scenario's
  double impact_speed = 0.0;   // 0: the scenario's
};

ExitCode timestep(const TimestepArguments& a) {
  PluginRegistry registry;
  load_default_plugins(registry, a.plugin_folders);
  Scenario scenario = load_scenario(a.scenario, a.overrides, registry);
  const double budget = a.energy_budget > 0.0 ? a.energy_budget : scenario.time.energy_budget;
  const double speed = a.impact_speed > 0.0 ? a.impact_speed : scenario.time.impact_speed;
  const TimestepAdvice advice = advise_timestep(scenario, registry, budget, speed);
  print_advice(std::cout, advice);
  if (!scenario.time.dt_auto)
    std::cout << "the scenario's dt " << scenario.time.dt << " s is " << scenario.time.dt / advice.dt
              << " x the recommended dt\n";
  return ExitCode::ok;
}

struct MeshArguments : ScenarioArguments {
  std::string mesh_name, output_file;
};

/// Writes a scenario's mesh (a built liner, say) to STL or VTK for CAD tools and ParaView.
ExitCode mesh(const MeshArguments& a) {
  PluginRegistry registry;
  load_default_plugins(registry, a.plugin_folders);
  Scenario scenario = load_scenario(a.scenario, a.overrides, registry);
  const auto& meshes = scenario.scene.meshes;
  std::string names;
  for (const Mesh& m : meshes) names += (names.empty() ? "" : ", ") + m.name;
  if (meshes.empty()) throw InputError(a.scenario + ": the scenario has no mesh");
  const Mesh* chosen = a.mesh_name.empty() && meshes.size() == 1 ? &meshes.front() : nullptr;
  for (const Mesh& m : meshes)
    if (m.name == a.mesh_name) chosen = &m;
  if (chosen == nullptr)
    throw InputError(a.mesh_name.empty() ? "the scenario has several meshes: choose one with --name (" + names + ")"
                                         : "no mesh named '" + a.mesh_name + "' (the scenario has: " + names + ")");
  const std::filesystem::path file = a.output_file;
  if (file.extension() == ".stl") write_stl(*chosen, file);
  else if (file.extension() == ".vtp") write_vtp(*chosen, file);
  else throw InputError(a.output_file + ": the file name must end in .stl or .vtp");
  std::cout << "wrote mesh '" << chosen->name << "' (" << chosen->facets() << " facets, its own frame) to " << a.output_file
            << "\n";
  return ExitCode::ok;
}

struct PluginsArguments {
  std::string kind;
  bool markdown = false;
  std::vector<std::string> plugin_folders;
};

ExitCode plugins(const PluginsArguments& a) {
  PluginRegistry registry;
  load_default_plugins(registry, a.plugin_folders);
  std::vector<PluginKind> kinds = all_plugin_kinds();
  if (!a.kind.empty()) {
    auto kind = plugin_kind_from_string(a.kind);
    if (!kind && (kind = plugin_kind_from_old_spelling(a.kind)))
      std::cerr << "note: plugin kind '" << a.kind << "' is now called '" << to_string(*kind) << "'\n";
    if (!kind) {
      std::string valid;
      for (auto k : all_plugin_kinds()) valid += (valid.empty() ? "" : ", ") + std::string(to_string(k));
      throw InputError("--kind " + a.kind + ": unknown plugin kind; valid kinds: " + valid);
    }
    kinds = {*kind};
  }
  print_plugins(std::cout, registry, kinds, a.markdown);
  return ExitCode::ok;
}

}  // namespace

Command add_check_command(CLI::App& app) {
  auto a = std::make_shared<ScenarioArguments>();
  auto* command = app.add_subcommand("check", "validate a scenario without running it (exit 0 if valid, 2 if not)");
  add_scenario_options(command, *a);
  return {command, [a] { return check(*a); }};
}

Command add_timestep_command(CLI::App& app) {
  auto a = std::make_shared<TimestepArguments>();
  auto* command = app.add_subcommand("timestep", "advise a time step for a scenario's materials and contact law");
  add_scenario_options(command, *a);
  command->add_option("--energy-budget", a->energy_budget, "artificial energy fraction allowed (default: "
                                                           "the scenario's time.energy_budget, 0.01)")
      ->check(CLI::Range(1e-9, 0.999));
  command->add_option("--impact-speed", a->impact_speed, "impact speed for the overlap estimate, m/s (default 5)")
      ->check(CLI::PositiveNumber);
  return {command, [a] { return timestep(*a); }};
}

Command add_mesh_command(CLI::App& app) {
  auto a = std::make_shared<MeshArguments>();
  auto* command = app.add_subcommand("mesh", "write a scenario's mesh (a built liner) to STL or VTK (.vtp, with plate, "
                                             "segment, row and area per facet)");
  add_scenario_options(command, *a);
  command->add_option("-o,--output", a->output_file, "output file, .stl or .vtp")->required();
  command->add_option("--name", a->mesh_name, "which mesh (needed when the scenario has several)");
  return {command, [a] { return mesh(*a); }};
}

Command add_plugins_command(CLI::App& app) {
  auto a = std::make_shared<PluginsArguments>();
  auto* command = app.add_subcommand("plugins", "list the available plugins and their parameters");
  command->add_option("--kind", a->kind, "only this kind: detector, contact, wear, smoother, recorder");
  command->add_flag("--markdown", a->markdown, "print the reference in Markdown (docs/plugins.md)");
  add_plugin_path_option(command, a->plugin_folders);
  return {command, [a] { return plugins(*a); }};
}

}  // namespace millsim::cli
