#include <millsim/app/scene/bodies.hpp>

#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/files/state_file.hpp>
#include <millsim/app/scene/timestep.hpp>
#include <millsim/wear_kit.hpp>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;


namespace {

YAML::Node child_map(YAML::Node root, const std::string& key) {
  if (!root[key].IsDefined() || root[key].IsNull()) root[key] = YAML::Node(YAML::NodeType::Map);
  return root[key];
}

const std::vector<std::string> top_level_keys{"scenario", "description", "plugins", "materials", "gravity",
                                              "periodic", "time", "checks", "bodies", "detector", "contact",
                                              "recorders", "wear", "output", "initial_state"};

/// What the plugins' checks against the scene find once the scene itself failed (a liner that
/// could not be read leaves no mesh): consequences of that error, counted and not listed.
struct FollowOns {
  bool scene_failed = false;
  std::size_t count = 0;
};

/// Validates a plugin block `{type: name, ...}` against the selected plugin's own schema.
std::optional<PluginSelection> read_plugin_block(const BlockValidator& check, YAML::Node block,
                                                 const std::string& path, PluginKind kind,
                                                 const PluginRegistry& registry, const Scene& scene,
                                                 FollowOns& follow_ons, const std::string& default_type = "") {
  if (!block.IsDefined() || block.IsNull()) {
    if (default_type.empty()) {
      check.error(block, path, "missing required block (a " + std::string(to_string(kind)) +
                                   " plugin: {type: <name>, ...})");
      return std::nullopt;
    }
    block = YAML::Node(YAML::NodeType::Map);
  }
  if (!check.expect_map(block, path)) return std::nullopt;
  if (!block["type"].IsDefined()) {
    if (default_type.empty()) {
      check.error(block, join_path(path, "type"),
                  "missing required key (the " + std::string(to_string(kind)) + " plugin to use; valid: " +
                      [&] {
                        std::string names;
                        for (const auto& n : registry.names(kind)) names += (names.empty() ? "" : ", ") + n;
                        return names;
                      }() + ")");
      return std::nullopt;
    }
    block["type"] = default_type;
  }
  const YAML::Node type = block["type"];
  if (!type.IsScalar()) {
    check.error(type, join_path(path, "type"), "expected a plugin name, got " + describe(type));
    return std::nullopt;
  }
  const std::string name = type.Scalar();
  if (!registry.contains(kind, name)) {
    std::string message;
    try {
      registry.info(kind, name);
    } catch (const InputError& e) {
      message = e.what();
    }
    std::string suggestion = closest_match(name, registry.names(kind));
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    check.error(type, join_path(path, "type"), message);
    return std::nullopt;
  }
  PluginSelection selection;
  selection.kind = kind;
  selection.name = name;
  selection.path = path;
  const PluginInfo& info = registry.info(kind, name);
  const std::size_t before = check.diagnostics().size();
  selection.params = check.validate(block, path, info.params, {"type"});
  // Runs also after schema errors, so that all problems show at once; but a value that failed
  // the schema is its default in the params, or absent (a check that asks for it stops there), so
  // what the plugin says about that key is dropped (it would judge a value the user did not write).
  if (info.check != nullptr) {
    std::set<std::string> failed;
    for (std::size_t k = before; k < check.diagnostics().size(); ++k) failed.insert(check.diagnostics().items()[k].key);
    Diagnostics own;
    try {
      info.check(selection.params, scene, own);
    } catch (const InvalidParameterError&) {  // the failed value's own error is reported; the other blocks go on
    }
    for (const Diagnostic& d : own.items()) {
      if (failed.count(d.key)) continue;
      if (follow_ons.scene_failed) ++follow_ons.count;
      else check.diagnostics().add(d.where, d.key, d.message);
    }
  }
  return selection;
}

void read_plugin_list(const BlockValidator& check, YAML::Node list, const std::string& path, PluginKind kind,
                      const PluginRegistry& registry, const Scene& scene, FollowOns& follow_ons,
                      std::vector<PluginSelection>& out) {
  if (!list.IsDefined() || list.IsNull()) return;
  if (!check.expect_sequence(list, path)) return;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (auto selection = read_plugin_block(check, list[i], join_path(path, std::to_string(i)), kind, registry, scene, follow_ons))
      out.push_back(std::move(*selection));
}

/// The detector, contact law, recorders and wear models; after a scene that failed, what their
/// checks against it find is one line ("N further problems follow from it").
void read_plugin_blocks(const BlockValidator& check, YAML::Node root, const PluginRegistry& registry, Scenario& scenario,
                        bool scene_failed);

void read_materials(const BlockValidator& check, YAML::Node block, Scene& scene) {
  if (!block.IsDefined() || block.IsNull()) {
    check.error(block, "materials", "missing required block (a map: material name -> {density: kg/m^3})");
    return;
  }
  if (!check.expect_map(block, "materials")) return;
  static const ParamSpecs specs{ParamSpec::number("density", "kg/m^3", "mass density").positive()};
  for (auto item : block) {
    const std::string name = item.first.Scalar();
    Params params = check.validate(item.second, join_path("materials", name), specs);
    scene.materials.push_back({name, params.has("density") ? params.number("density") : 1.0});
  }
}

void read_periodic(const BlockValidator& check, YAML::Node block, Scene& scene) {
  if (!block.IsDefined() || block.IsNull()) return;
  static const ParamSpecs specs{
      ParamSpec::choice("axis", {"x", "y", "z"}, "periodic coordinate axis"),
      ParamSpec::number("low", "m", "lower bound of the periodic interval"),
      ParamSpec::number("high", "m", "upper bound of the periodic interval (> low)")};
  Params params = check.validate(block, "periodic", specs);
  if (!params.has("axis") || !params.has("low") || !params.has("high")) return;
  scene.periodic.axis = params.string("axis")[0] - 'x';
  scene.periodic.low = params.number("low");
  scene.periodic.high = params.number("high");
  if (!(scene.periodic.high > scene.periodic.low))
    check.error(block["high"], "periodic.high", "expected a value greater than periodic.low");
}

void read_time(const BlockValidator& check, YAML::Node block, TimeSettings& time) {
  static const ParamSpecs specs{
      ParamSpec::number("dt", "s", "time step, or 'auto' for the time-step advisor's choice").positive(),
      ParamSpec::number("end", "s", "simulated time at which the run stops").positive(),
      ParamSpec::number("energy_budget", "-", "with dt: auto, the artificial energy fraction allowed (docs/physics.md#time-integration-and-time-step-rules)")
          .with_default("0.01").positive().below(1),
      ParamSpec::number("impact_speed", "m/s", "impact speed for the advisor's maximum-overlap estimate")
          .with_default("5").positive()};
  if (!block.IsDefined() || block.IsNull()) {
    check.error(block, "time", "missing required block {dt: <s>, end: <s>}");
    return;
  }
  time.dt_auto = scalar_at(block, "dt") == "auto";
  ParamSpecs active = specs;
  if (time.dt_auto) active[0] = ParamSpec::string("dt", "auto: chosen by the time-step advisor");
  Params params = check.validate(block, "time", active);
  if (params.has("dt") && !time.dt_auto) time.dt = params.number("dt");
  if (params.has("end")) time.end = params.number("end");
  if (params.has("energy_budget")) time.energy_budget = params.number("energy_budget");
  if (params.has("impact_speed")) time.impact_speed = params.number("impact_speed");
  if (!time.dt_auto && time.dt > 0.0 && time.end > 0.0 && time.dt > time.end)
    check.error(block["dt"], "time.dt", "the time step is longer than the run (time.end)");
}

/// A saved state replaces the spheres' state; its contacts' history is kept for the simulation.
/// A file named in the scenario resolves against the scenario's folder, one given with --set
/// against the working directory (where runs/ is).
void read_initial_state(const BlockValidator& check, YAML::Node root, Scenario& scenario) {
  YAML::Node block = root["initial_state"];
  if (!block.IsDefined() || block.IsNull()) return;
  static const ParamSpecs specs{
      ParamSpec::string("file", "state file (HDF5) written by a run, e.g. runs/<scenario>/final_state.h5"),
      ParamSpec::choice("contact_history", {"keep", "drop"},
                        "keep: contacts continue with their tangential springs (the same contact law); drop: "
                        "they start afresh (another law)")
          .with_default("keep"),
      ParamSpec::choice("plugin_state", {"keep", "drop"},
                        "keep: wear models and recorders continue their sums from the state; drop: they start afresh "
                        "(e.g. a new recording on a worn liner)")
          .with_default("keep")};
  Params params = check.validate(block, "initial_state", specs);
  if (!params.has("file")) return;
  const bool from_command_line = check.context().overrides.count("initial_state.file") ||
                                 check.context().overrides.count("initial_state");
  const fs::path file = from_command_line ? fs::path(params.string("file")) : scenario.dir / params.string("file");
  try {
    SavedState state = read_state(file, scenario.scene);
    state.keep_contact_history = params.string("contact_history") == "keep";
    state.keep_plugin_states = params.string("plugin_state") == "keep";
    scenario.initial_state = std::move(state);
  } catch (const InputError& e) {
    check.error(block["file"], "initial_state.file", e.what());
    return;
  }
  if (scenario.time.end > 0.0 && scenario.time.end <= scenario.scene.time)
    check.error(root["time"]["end"], "time.end",
                "the run ends at " + std::to_string(scenario.time.end) + " s, not after the state's time " +
                    std::to_string(scenario.scene.time) + " s (time.end is the simulated time, not a duration)");
}

void read_checks(const BlockValidator& check, YAML::Node block, FailureChecks& checks) {
  static const ParamSpecs specs{
      ParamSpec::number("max_overlap", "-", "stop when an overlap exceeds this fraction of the sphere radius")
          .with_default("0.5").positive(),
      ParamSpec::number("max_step_travel", "-",
                        "stop when a sphere moves more than this fraction of its radius in one step (contacts "
                        "could be missed)")
          .with_default("0.5").positive(),
      ParamSpec::number("max_speed", "m/s",
                        "stop when a sphere is faster (energy growing without bound); default: ten times the "
                        "fastest plausible speed (initial speeds, boundary speeds, free fall across the scene)")
          .with_default("null").positive(),
      ParamSpec::boolean("spheres_inside_turning_meshes",
                         "refuse a scene whose spheres start behind the facets of a turning mesh (outside a mill's "
                         "liner or a drum's shell); false for deliberate scenes such as detector tests")
          .with_default("true")};
  Params params = check.validate(block, "checks", specs);
  checks.spheres_inside_turning_meshes = params.boolean("spheres_inside_turning_meshes");
  if (params.has("max_speed")) checks.max_speed = params.number("max_speed");
  if (params.has("max_overlap")) checks.max_overlap = params.number("max_overlap");
  if (params.has("max_step_travel")) checks.max_step_travel = params.number("max_step_travel");
}

/// A wear model with wear_kit's `record_from` must start recording before the run ends.
void check_recording_windows(const BlockValidator& check, const Scenario& scenario) {
  for (const PluginSelection& wear : scenario.wear_models) {
    if (!wear.params.has("record_from") || !(scenario.time.end > 0.0)) continue;
    double start = 0.0;
    try {
      start = recording_start(wear.params, scenario.scene);
    } catch (const InputError&) {
      continue;  // the model's own check has reported it
    }
    if (start >= scenario.time.end) {
      std::ostringstream message;
      message << "recording starts at " << start << " s, not before time.end (" << scenario.time.end
              << " s): nothing would be recorded";
      check.diagnostics().add(wear.params.location("record_from"), join_path(wear.params.path(), "record_from"),
                              message.str());
    }
  }
}

Scenario read_scenario_blocks(YAML::Node root, Scenario scenario, PluginRegistry& registry, Diagnostics& diagnostics) {
  BlockValidator check(scenario.context, diagnostics);
  if (!root.IsMap()) {
    check.error(root, "", "a scenario must be a map of keys, got " + describe(root));
    diagnostics.throw_if_any();
  }
  check.reject_unknown_keys(root, "", top_level_keys);

  static const ParamSpecs head{
      ParamSpec::string("scenario", "scenario name (used in outputs)").with_default("null"),
      ParamSpec::string("description", "free text").with_default("null"),
      ParamSpec::vec3("gravity", "m/s^2", "gravitational acceleration").with_default("[0, 0, -9.81]")};
  // Validate the head keys only; every other block is checked below by its own schema.
  YAML::Node head_view(YAML::NodeType::Map);
  for (const auto& key : {"scenario", "description", "gravity"})
    if (root[key].IsDefined()) head_view[key] = root[key];
  Diagnostics head_diagnostics;
  BlockValidator head_check(scenario.context, head_diagnostics);
  Params head_params = head_check.validate(head_view, "", head);
  for (const auto& d : head_diagnostics.items()) diagnostics.add(d.where, d.key, d.message);
  if (!root["gravity"].IsDefined()) root["gravity"] = head_view["gravity"];
  if (head_params.has("scenario")) scenario.name = head_params.string("scenario");
  if (head_params.has("gravity")) scenario.scene.gravity = head_params.vec3("gravity");

  static const ParamSpecs plugin_specs{
      ParamSpec::node("paths", "folders with plugin libraries, relative to the scenario file").with_default("[]")};
  Params plugins = check.validate(child_map(root, "plugins"), "plugins", plugin_specs);
  if (plugins.has("paths")) {
    YAML::Node paths = plugins.node("paths");
    if (check.expect_sequence(paths, "plugins.paths"))
      for (const auto& path : paths) registry.load_folder(scenario.dir / path.as<std::string>());
  }

  read_materials(check, root["materials"], scenario.scene);
  read_periodic(check, root["periodic"], scenario.scene);
  read_time(check, root["time"], scenario.time);
  read_checks(check, child_map(root, "checks"), scenario.checks);
  const bool scene_failed = !read_bodies(check, root["bodies"], scenario.dir, scenario.scene);
  if (check.diagnostics().empty() && scenario.checks.spheres_inside_turning_meshes)
    check_enclosure(check, root["bodies"], scenario.scene);
  if (check.diagnostics().empty()) read_initial_state(check, root, scenario);

  read_plugin_blocks(check, root, registry, scenario, scene_failed);

  static const ParamSpecs output_specs{
      ParamSpec::string("dir", "output folder, relative to the working directory (default runs/<scenario>)")
          .with_default("null"),
      ParamSpec::boolean("final_state", "write final_state.h5 at the end, to continue the run with initial_state")
          .with_default("true"),
      ParamSpec::number("checkpoint_every", "s", "simulated time between checkpoints (checkpoints/, the last two kept; "
                                                 "`millsim run --resume RUN` goes on from the newest; 0: none)")
          .at_least(0.0)
          .with_default("0"),
      ParamSpec::number("checkpoint_every_wall", "s", "wall time between checkpoints, besides checkpoint_every (0: none)")
          .at_least(0.0)
          .with_default("600")};
  Params output = check.validate(child_map(root, "output"), "output", output_specs);
  scenario.output_dir = output.has("dir") ? fs::path(output.string("dir")) : fs::path("runs") / scenario.name;
  scenario.write_final_state = output.boolean("final_state");
  scenario.checkpoint_every = output.number("checkpoint_every");
  scenario.checkpoint_every_wall = output.number("checkpoint_every_wall");

  diagnostics.throw_if_any();
  scenario.root = root;
  return scenario;
}

void read_plugin_blocks(const BlockValidator& check, YAML::Node root, const PluginRegistry& registry, Scenario& scenario,
                        bool scene_failed) {
  const Scene& scene = scenario.scene;
  FollowOns follow_ons{scene_failed};
  if (auto d = read_plugin_block(check, child_map(root, "detector"), "detector", PluginKind::detector, registry, scene,
                                 follow_ons, "grid"))
    scenario.detector = *d;
  if (auto law = read_plugin_block(check, root["contact"], "contact", PluginKind::contact, registry, scene, follow_ons))
    scenario.contact_law = *law;
  read_plugin_list(check, root["recorders"], "recorders", PluginKind::recorder, registry, scene, follow_ons, scenario.recorders);
  read_plugin_list(check, root["wear"], "wear", PluginKind::wear, registry, scene, follow_ons, scenario.wear_models);
  if (!scene_failed) check_recording_windows(check, scenario);
  if (follow_ons.count > 0)
    check.diagnostics().add({scenario.context.file, 0, 0}, "bodies",
                            std::to_string(follow_ons.count) + " further problem" + (follow_ons.count == 1 ? "" : "s") +
                                " of the plugins' checks against the scene follow from the error above (the scene could "
                                "not be built); they are not listed");
}

Scenario read_scenario(YAML::Node root, Scenario scenario, PluginRegistry& registry) {
  Diagnostics diagnostics;
  return reporting_diagnostics(diagnostics, [&] {
    return read_scenario_blocks(std::move(root), std::move(scenario), registry, diagnostics);
  });
}

}  // namespace

Scenario load_scenario(const fs::path& file, const std::vector<std::string>& overrides, PluginRegistry& registry,
                       const std::vector<std::string>& override_sources) {
  YAML::Node root = load_yaml_file(file);
  Scenario scenario;
  scenario.file = file;
  scenario.dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  scenario.name = file.stem().string();
  scenario.context.file = file.string();
  scenario.overrides = overrides;
  apply_overrides(root, overrides, scenario.context, override_sources);
  scenario = read_scenario(root, std::move(scenario), registry);
  resolve_auto_timestep(scenario, registry);
  return scenario;
}

Scenario load_scenario_text(const std::string& yaml, const std::string& name,
                            const std::vector<std::string>& overrides, PluginRegistry& registry,
                            const fs::path& dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
    check_yaml_limits(root, name);
  } catch (const YAML::ParserException& e) {
    throw InputError(
        std::vector<Diagnostic>{{{name, e.mark.line + 1, e.mark.column + 1}, "", "YAML syntax error: " + e.msg}});
  }
  Scenario scenario;
  scenario.dir = dir;
  scenario.name = fs::path(name).stem().string();
  scenario.context.file = name;
  apply_overrides(root, overrides, scenario.context);
  scenario = read_scenario(root, std::move(scenario), registry);
  resolve_auto_timestep(scenario, registry);
  return scenario;
}

}  // namespace millsim
