// Reading and validating a wear study file (docs/wear-study.md#the-study-file): its `study:`
// block, the wear constant (given, calibrated, or from another study), the calibration profiles,
// the smoother's block against its plugin, and what the study needs of its scenario's mill.
#include "study_kit.hpp"

#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/scene/mill.hpp>
#include <millsim/error.hpp>
#include <millsim/io/csv.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;
using study::hours_text;
using study::positive_constant;

namespace {

/// What the study needs of its scenario's mill: the mill with a plate liner (by the facts it
/// derived and its liner mesh), the body's place in the list (its overrides' path), and the
/// scenario's wear models.
StudyMill study_mill(const Scenario& scenario) {
  StudyMill facts;
  for (const MillFacts& mill : MillFacts::read_from(scenario.scene.derived))
    for (const Mesh& mesh : scenario.scene.meshes)
      if (mesh.name == mill.name && !mesh.plate.empty() && mesh.plate.front() >= 0) {
        facts.mesh_name = mill.name;
        facts.plates = *std::max_element(mesh.plate.begin(), mesh.plate.end()) + 1;
        facts.period_s = 2.0 * std::numbers::pi / std::abs(mesh.motion.omega);
        facts.density = scenario.scene.materials.at(static_cast<std::size_t>(mesh.material)).density;
      }
  // a mill without a periodic axis has end walls <name>_front and <name>_back (mill_body.cpp)
  facts.periodic = std::none_of(scenario.scene.planes.begin(), scenario.scene.planes.end(),
                                [&](const Plane& plane) { return plane.name == facts.mesh_name + "_front"; });
  const YAML::Node bodies = scenario.root["bodies"];
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (bodies[b]["type"].as<std::string>("") == "mill" && bodies[b]["name"].as<std::string>("mill") == facts.mesh_name)
      facts.body = static_cast<int>(b);
  for (const YAML::Node& w : scenario.root["wear"]) facts.wear_models.push_back(w["type"].as<std::string>(""));
  return facts;
}

/// The smoother block's parameters, validated against its plugin's (errors into `check`'s diagnostics).
Params smoother_params(const BlockValidator& check, const YAML::Node& where, const YAML::Node& smoother,
                       const PluginRegistry& registry) {
  if (!scalar_at(smoother, "type")) {
    std::string types;
    for (const std::string& name : registry.names(PluginKind::smoother)) types += (types.empty() ? "" : ", ") + name;
    check.error(where, "study.smoother", "expected a map with a `type` (" + types + ")");
    return {};
  }
  try {
    YAML::Node params = YAML::Clone(smoother);
    params.remove("type");
    const PluginInfo& info = registry.info(PluginKind::smoother, smoother["type"].as<std::string>());
    const std::size_t before = check.diagnostics().size();
    Params validated = check.validate(params, "study.smoother", info.params);
    if (info.check != nullptr && check.diagnostics().size() == before) {  // across keys, once each key is right
      static const Scene no_scene;
      info.check(validated, no_scene, check.diagnostics());
    }
    return validated;
  } catch (const InputError& e) {
    check.error(where["type"], "study.smoother.type", e.what());
    return {};
  }
}

/// K from a calibrated study's calibration.csv: the model's hour-weighted K ("all") or one interval's.
}  // namespace

study::CalibratedConstant study::calibrated_constant(const fs::path& folder, const std::string& model, const std::string& interval) {
  const fs::path file = folder / "calibration.csv";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": no such file (run the calibrated study first)");
  std::string line;
  std::getline(in, line);
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() < 4 || cells[0] != model) continue;
    const bool match = interval == "all" ? cells[1] == "all"
                                         : cells[1] != "all" && std::abs(parse_csv_number(cells[1], file, line_number, "from_h") -
                                                                         std::strtod(interval.c_str(), nullptr)) < 1e-9;
    if (!match) continue;
    // calibrate() writes nan for an interval no ball wore; a file before K_unit was in m^2/N
    return {positive_constant(cells[3], file, line_number, "K", model + "'s K for interval " + interval,
                              ": that interval calibrated no K"),
            cells.size() > 6 ? cells[6] : std::string("m^2/N")};
  }
  throw InputError(file.string() + ": no K for model " + model + " and interval " + interval);
}

namespace {

void read_wear_constant(const BlockValidator& check, const YAML::Node& where, const YAML::Node& value, WearStudy& study) {
  if (value.IsMap()) {
    static const ParamSpecs specs{
        ParamSpec::string("from_study", "a study file with `wear_constant: calibrate` (relative to this one); run first "
                                        "as far as its calibration when its folder has none"),
        ParamSpec::string("interval", "`all` (the hour-weighted K) or the hours an interval starts at").with_default("all"),
        ParamSpec::number("scale", "-", "factor on that K").with_default("1").positive()};
    const Params p = check.validate(value, "study.wear_constant", specs);
    if (!p.has("from_study")) return;
    study.calibrate = false;
    study.constant_from = study.dir / p.string("from_study");
    study.constant_interval = p.string("interval");
    study.constant_scale = p.number("scale");
    char* end = nullptr;
    std::strtod(study.constant_interval.c_str(), &end);
    if (study.constant_interval != "all" && (end == study.constant_interval.c_str() || *end != '\0'))
      check.error(value["interval"], "study.wear_constant.interval", "expected `all` or the hours an interval starts at, got '" +
                                                                         study.constant_interval + "'");
    if (!fs::exists(study.constant_from)) {
      check.error(value["from_study"], "study.wear_constant.from_study", study.constant_from.string() + ": no such study file");
      return;
    }
    // the source must calibrate (and so names no source itself: no loop)
    const YAML::Node source = load_yaml_file(study.constant_from)["study"];
    if (!source.IsMap() || source["wear_constant"].as<std::string>("calibrate") != "calibrate")
      check.error(value["from_study"], "study.wear_constant.from_study",
                  study.constant_from.string() + " is not a study with `wear_constant: calibrate`");
    return;
  }
  const std::string k = value.IsScalar() ? value.Scalar() : "";
  study.calibrate = k == "calibrate";
  if (study.calibrate) return;
  char* end = nullptr;
  study.wear_constant = std::strtod(k.c_str(), &end);
  if (end == k.c_str() || *end != '\0' || !(study.wear_constant > 0.0) || !std::isfinite(study.wear_constant))
    check.error(where, "study.wear_constant", "expected a positive number (m^3 per unit of the model's value: m^2/N for an energy), 'calibrate' or {from_study: FILE}, got '" +
                                                  describe(value) + "'");
}

const ParamSpecs& study_specs() {
  static const ParamSpecs specs{
      ParamSpec::choice("type", {"wear", "sweep"}, "the kind of study: wear, the multi-step liner-wear study (sweep: docs/sweeps.md)"),
      ParamSpec::string("name", "study name (output folder runs/<name>)"),
      ParamSpec::string("scenario", "the mill scenario (balls, contact law, wear models), relative to the study file"),
      ParamSpec::node("set", "overrides of the scenario's keys, [\"a.b=value\", ...]").with_default("[]"),
      ParamSpec::string("wear_model", "the scenario's wear model (its type) whose rates move the liner, or `best`: the "
                                      "calibration's best model (with wear_constant: calibrate)"),
      ParamSpec::node("wear_constant", "K in m^3 per unit of the model's value (m^2/N for an energy); `calibrate` (from the measured profiles first); or {from_study: FOLDER, "
                                       "interval: all | <from hours>, scale: 1}: a calibrated study's K").with_default("calibrate"),
      ParamSpec::node("calibration", "{profiles: {hours: plate profile CSV, ...}, segments: 35}: measured liners (intervals "
                                     "are consecutive hours, the first must be the first step's); segments: equal segments "
                                     "per plate of the real wear on a 2D mesh (a 1D mesh uses its own)").with_default("null"),
      ParamSpec::node("smoother", "{type: none | relaxation | thin_plate_spline, ...its parameters}").with_default("{type: none}"),
      ParamSpec::number_list("steps", "h", "operating hours of the liners the DEM runs on, rising; the last is the end"),
      ParamSpec::number_list("outputs", "h", "hours at which profiles are written (between the first and last step)").with_default("[]"),
      ParamSpec::string("measured", "measured profiles CSV for the report (x_mm, <h>h_avg or <h>h_max and _min)").with_default("null"),
      ParamSpec::number("shell_radius", "m", "the shell radius: the datum of heights and of the measured profiles").positive(),
      ParamSpec::boolean("bands", "also run the study at K - and + its band's half-width (the larger of K's standard error and the spread between the calibration's intervals) and report the band").with_default("false"),
      ParamSpec::number("first_rotations", "-", "rotations from rest before recording (first step)").with_default("2").non_negative(),
      ParamSpec::number("settle_rotations", "-", "rotations on a new liner before recording (later steps)").with_default("1").non_negative(),
      ParamSpec::number("record_rotations", "-", "recorded rotations per step").with_default("3").positive(),
      ParamSpec::number("life_limit_mm", "mm", "smallest plate height above the shell the liner may reach").with_default("0").non_negative()};
  return specs;
}

/// The steps, outputs and measured file of the `study:` block.
void read_study_hours(const BlockValidator& check, const YAML::Node& block, const Params& p, WearStudy& study) {
  study.steps = p.numbers("steps");
  study.outputs = p.numbers("outputs");
  if (study.steps.size() < 2) check.error(block["steps"], "study.steps", "expected at least two hours (a start and an end)");
  for (std::size_t i = 1; i < study.steps.size(); ++i)
    if (!(study.steps[i] > study.steps[i - 1])) check.error(block["steps"], "study.steps", "the hours must rise");
  for (double h : study.outputs)
    if (study.steps.size() >= 2 && (h <= study.steps.front() || h > study.steps.back()))
      check.error(block["outputs"], "study.outputs", "output hour " + hours_text(h) + " lies outside the steps' (" +
                                                        hours_text(study.steps.front()) + ", " + hours_text(study.steps.back()) + "]");
  if (p.has("measured")) {
    study.measured = study.dir / p.string("measured");
    if (!fs::exists(study.measured)) check.error(block["measured"], "study.measured", study.measured.string() + ": no such file");
  }
}

/// `calibration: {profiles: {hours: CSV, ...}, segments}` when K is calibrated.
void read_calibration(const BlockValidator& check, const YAML::Node& block, const Params& p, WearStudy& study) {
  const YAML::Node calibration = p.has("calibration") ? p.node("calibration") : YAML::Node();
  if (!study.calibrate) return;
  if (!calibration.IsMap() || !calibration["profiles"].IsDefined() || !calibration["profiles"].IsMap() ||
      calibration["profiles"].size() < 2) {
    check.error(block["calibration"], "study.calibration",
                "wear_constant: calibrate needs calibration: {profiles: {hours: profile CSV, ...}} with two or more profiles");
    return;
  }
  for (const auto& entry : calibration["profiles"]) {
    const double hours = entry.first.as<double>(NAN);
    const fs::path profile = study.dir / entry.second.as<std::string>("");
    if (!std::isfinite(hours)) check.error(entry.first, "study.calibration.profiles", "expected hours as keys");
    else if (!fs::exists(profile)) check.error(entry.second, "study.calibration.profiles." + entry.first.as<std::string>(),
                                               profile.string() + ": no such file");
    else study.calibration_profiles[hours] = profile;
  }
  if (calibration["segments"].IsDefined()) {
    const int segments = calibration["segments"].as<int>(0);
    if (segments < 1) check.error(calibration["segments"], "study.calibration.segments", "expected a whole number >= 1");
    else study.calibration_segments = segments;
  }
  if (!study.steps.empty() && !study.calibration_profiles.empty() &&
      study.calibration_profiles.begin()->first != study.steps.front())
    check.error(block["calibration"], "study.calibration.profiles",
                "the first calibration profile must be the first step's liner (" + hours_text(study.steps.front()) + ")");
}

/// The study's `set:` list, each item with where it was written: its line in the study file, or
/// the line of the sweep or command line that set it (a bad value is reported there).
void read_scenario_overrides(const BlockValidator& check, const YAML::Node& block, const YAML::Node& set, WearStudy& study) {
  const YamlContext& context = check.context();
  const YAML::Node written = block["set"];
  if (!set.IsSequence()) {
    check.error(written, "study.set", "expected a list of \"key=value\" overrides of the scenario, got " + describe(set));
    return;
  }
  for (std::size_t i = 0; i < set.size(); ++i) {
    const YAML::Node item = written.IsDefined() && written.IsSequence() && i < written.size() ? written[i] : written;
    if (!set[i].IsScalar()) {
      check.error(item, "study.set." + std::to_string(i), "expected \"key=value\", got " + describe(set[i]));
      continue;
    }
    study.scenario_overrides.push_back(set[i].Scalar());
    SourceLocation at = context.locate(item, "study.set." + std::to_string(i));
    if (at.line == 0 && at.file == context.file) at = context.locate(written, "study.set");
    study.scenario_override_sources.push_back(at.str() + " (study.set)");
  }
}

/// The scenario's mill as the study needs it, and its wear model; throws InputError otherwise.
StudyMill check_study_scenario(const WearStudy& study, PluginRegistry& registry) {
  Scenario scenario = load_scenario(study.scenario, study.scenario_overrides, registry, study.scenario_override_sources);
  const StudyMill facts = study_mill(scenario);
  if (facts.body < 0) throw InputError(study.scenario.string() + ": the study needs a `mill` body with a `liner`");
  const YAML::Node critical = scenario.root["bodies"][facts.body]["speed"]["critical_pct"];
  if (critical.IsDefined() && !critical.IsNull())
    throw InputError(study.scenario.string() + ": bodies." + std::to_string(facts.body) +
                     ".speed: give the study's mill its speed in rpm (a critical_pct speed would change with the worn "
                     "liner's diameter from step to step)");
  if (study.model == best_wear_model) {
    if (facts.wear_models.empty())
      throw InputError(study.file.string() + ": study.wear_model: best picks among the scenario's wear models, and its `wear` list is empty");
  } else if (std::find(facts.wear_models.begin(), facts.wear_models.end(), study.model) == facts.wear_models.end())
    throw InputError(study.file.string() + ": study.wear_model: the scenario has no wear model '" + study.model + "' in its `wear` list");
  return facts;
}

WearStudy read_wear_study_file(const fs::path& file, const std::vector<std::string>& overrides, PluginRegistry& registry,
                               const std::vector<std::string>& override_sources, Diagnostics& diagnostics) {
  YAML::Node root = load_yaml_file(file);
  YamlContext context{file.string(), {}};
  apply_overrides(root, overrides, context, override_sources);
  BlockValidator check(context, diagnostics);
  WearStudy study;
  study.file = file;
  study.dir = fs::absolute(file).parent_path();
  if (!check.expect_map(root, "")) diagnostics.throw_if_any();
  check.reject_unknown_keys(root, "", {"study"});
  const YAML::Node block = root["study"];
  if (!check.expect_map(block, "study")) diagnostics.throw_if_any();
  const Params p = check.validate(block, "study", study_specs());
  diagnostics.throw_if_any();
  if (p.string("type") != "wear") throw InputError(file.string() + ": a " + p.string("type") + " study, not a wear study");
  study.name = p.string("name");
  study.scenario = study.dir / p.string("scenario");
  read_scenario_overrides(check, block, p.node("set"), study);
  study.model = p.string("wear_model");
  read_wear_constant(check, block["wear_constant"], p.node("wear_constant"), study);
  if (study.model == best_wear_model && !study.calibrate)
    check.error(block["wear_model"], "study.wear_model",
                "best takes the model the calibration ranks first, so it needs wear_constant: calibrate (this study's K "
                "is given or taken from another study)");
  read_study_hours(check, block, p, study);
  study.shell_radius = p.number("shell_radius");
  study.first_rotations = p.number("first_rotations");
  study.settle_rotations = p.number("settle_rotations");
  study.record_rotations = p.number("record_rotations");
  study.life_limit_mm = p.number("life_limit_mm");
  study.bands = p.boolean("bands");
  if (study.bands && !study.calibrate && study.constant_from.empty())
    check.error(block["bands"], "study.bands",
                "the band comes from a calibration (K's standard error and the spread between intervals): give "
                "wear_constant: calibrate or {from_study: ...}, not a number");
  study.smoother = p.node("smoother");
  smoother_params(check, block["smoother"], study.smoother, registry);
  read_calibration(check, block, p, study);
  diagnostics.throw_if_any();
  if (!study.constant_from.empty()) read_wear_study(study.constant_from, {}, registry);  // valid as a whole
  study.mill = check_study_scenario(study, registry);
  study.resolved = root;
  return study;
}

}  // namespace

bool is_study_file(const fs::path& file) { return input_kind(file) != InputKind::scenario; }

WearStudy read_wear_study(const fs::path& file, const std::vector<std::string>& overrides, PluginRegistry& registry,
                          const std::vector<std::string>& override_sources) {
  Diagnostics diagnostics;
  return reporting_diagnostics(diagnostics,
                               [&] { return read_wear_study_file(file, overrides, registry, override_sources, diagnostics); });
}

PluginPtr<Smoother> study::make_smoother(const WearStudy& study, const PluginRegistry& registry, const fs::path& out) {
  static const Scene no_scene;
  YamlContext context{study.file.string(), {}};
  Diagnostics diagnostics;
  const Params params = smoother_params(BlockValidator(context, diagnostics), study.smoother, study.smoother, registry);
  diagnostics.throw_if_any();
  return registry.create<Smoother>(PluginKind::smoother, study.smoother["type"].as<std::string>(),
                                   PluginArgs{params, no_scene, study.dir, out});
}


}  // namespace millsim
