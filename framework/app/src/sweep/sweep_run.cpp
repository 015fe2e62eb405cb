// Running a sweep: validation of every variant, the continued base run, one variant in this
// process (with its fingerprint) and its record; the pool that runs them is sweep_pool.cpp.
#include <millsim/atomic_file.hpp>
#include <millsim/app/run/provenance.hpp>
#include <millsim/app/run/run.hpp>
#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/app/study/wear_study.hpp>
#include <millsim/error.hpp>
#include <millsim/version.hpp>

#include <millsim/app/files/json.hpp>
#include <millsim/app/run/progress_duration.hpp>
#include <millsim/app/run/stop_signals.hpp>
#include "sweep_internal.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace millsim {

namespace fs = std::filesystem;

namespace sweep_detail {

std::ostream& sink(const SweepOptions& options) {
  static std::ostringstream nowhere;
  return options.log ? *options.log : nowhere;
}

void write_variant_record(const fs::path& dir, const SweepVariant& v, const VariantFingerprint& fingerprint, const Outcome& o,
                          double wall_s, int threads) {
  std::ostringstream json;
  const char* status = o.running                              ? "running"
                       : o.exit_code == ExitCode::ok          ? "ok"
                       : o.exit_code == ExitCode::interrupted ? "interrupted"
                                                              : "failed";
  json << "{\n  \"name\": " << json_string(v.name) << ",\n  \"status\": " << json_string(status)
       << ",\n  \"exit_code\": " << (o.running ? "null" : std::to_string(to_int(o.exit_code))) << ",\n  \"message\": " << json_string(o.message)
       << ",\n  \"fingerprint\": " << json_string(fingerprint.hex) << ",\n  \"libraries\": " << libraries_json(fingerprint.libraries)
       << ",\n  \"wall_s\": " << json_number(wall_s)
       << ",\n  \"threads\": " << threads << ",\n  \"millsim_version\": " << json_string(MILLSIM_VERSION) << ",\n  \"values\": {";
  for (std::size_t k = 0; k < v.values.size(); ++k) {
    YAML::Emitter value;
    value << YAML::Flow << v.values[k].second;
    json << (k ? ", " : "") << json_string(v.values[k].first) << ": " << json_string(value.c_str());
  }
  json << "}\n}\n";
  fs::create_directories(dir);
  write_text_atomically(dir / "variant.json", json.str());
}

/// The record a variant's folder holds, or the one the pool set aside before starting it again.
YAML::Node previous_record(const fs::path& dir) {
  for (const char* name : {"variant.json", "variant.previous.json"})
    if (fs::exists(dir / name)) try {
        return YAML::LoadFile((dir / name).string());
      } catch (const YAML::Exception&) {
      }
  return {};
}

}  // namespace sweep_detail

using namespace sweep_detail;

namespace {

const SweepVariant& find_variant(const Sweep& sweep, const std::string& name) {
  for (const SweepVariant& v : sweep.variants)
    if (v.name == name) return v;
  std::string names;
  for (const SweepVariant& v : sweep.variants) names += (names.empty() ? "" : ", ") + v.name;
  throw InputError(sweep.file.string() + ": no variant '" + name + "' (the sweep has: " + names + ")");
}

/// Every file a resolved YAML tree names (a scalar that is the path of a file, as given or
/// relative to `dir`), in the tree's order.
void named_files(const YAML::Node& node, const fs::path& dir, std::vector<fs::path>& files) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text.empty() || text.size() > 4096 || text.find('\n') != std::string::npos) return;
    std::error_code error;
    const fs::path candidate = fs::path(text).is_absolute() ? fs::path(text) : dir / text;
    if (fs::is_regular_file(candidate, error)) files.push_back(fs::absolute(candidate));
  } else if (node.IsSequence()) {
    for (const YAML::Node& item : node) named_files(item, dir, files);
  } else if (node.IsMap()) {
    for (const auto& entry : node) named_files(entry.second, dir, files);
  }
}

std::string emitted(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

/// Loads a variant as it will run (a scenario, or a wear study and its scenario), calling
/// `tree(root, dir)` with every resolved YAML tree it reads; returns the libraries that compute it.
template <class Visit>
std::vector<LibraryHash> load_variant(const Sweep& sweep, const VariantInputs& in, PluginRegistry& registry, Visit&& tree) {
  if (!sweep.base_is_study) {
    const Scenario scenario = load_scenario(sweep.base, in.overrides, registry, in.sources);
    tree(scenario.root, scenario.dir);
    return scenario_libraries(scenario, registry);
  }
  const WearStudy study = read_wear_study(sweep.base, in.overrides, registry, in.sources);
  tree(study.resolved, study.dir);
  const Scenario scenario = load_scenario(study.scenario, study.scenario_overrides, registry, study.scenario_override_sources);
  tree(scenario.root, scenario.dir);
  return study_libraries(study, scenario, registry);
}

/// The tree without the keys that cannot change a run's results (when checkpoints are written,
/// whether a scene is refused), so that adding them keeps finished variants valid.
YAML::Node result_relevant(const YAML::Node& root) {
  YAML::Node copy = YAML::Clone(root);
  const YAML::Node& read = copy;
  if (!read.IsMap()) return copy;
  if (read["output"] && read["output"].IsMap())
    for (const char* key : {"checkpoint_every", "checkpoint_every_wall"}) copy["output"].remove(key);
  if (read["checks"] && read["checks"].IsMap()) copy["checks"].remove("spheres_inside_turning_meshes");
  return copy;
}

void add_tree(Fingerprint& f, const YAML::Node& root, const fs::path& dir) {
  f.add(emitted(result_relevant(root)));
  std::vector<fs::path> files;
  named_files(root, dir, files);
  for (const fs::path& file : files) f.add_file(file);
}

/// The variant's inputs as it would read them now and the libraries that would compute it.
VariantFingerprint fingerprint_of(const Sweep& sweep, const VariantInputs& in, PluginRegistry& registry) {
  Fingerprint f;
  f.add(MILLSIM_VERSION);
  VariantFingerprint out;
  out.libraries = load_variant(sweep, in, registry, [&](const YAML::Node& root, const fs::path& dir) { add_tree(f, root, dir); });
  add_libraries(f, out.libraries);
  out.hex = f.hex();
  return out;
}

enum class BaseRun { missing, changed, current };

struct ContinuedRun {
  fs::path dir;             ///< the continued scenario's output folder
  std::string fingerprint;  ///< of the scenario as it reads now
  BaseRun status = BaseRun::missing;
  std::string why;          ///< when changed: which library, or its inputs
};

/// The continued scenario's run against the scenario as it reads now: the fingerprint its folder
/// records (inputs.fingerprint, written when a sweep ran it or first took it over) or, for a run
/// made outside a sweep, its scenario.resolved.yaml against the scenario's resolution now.
ContinuedRun continued_run(const SweepContinuation& c, PluginRegistry& registry) {
  const Scenario scenario = load_scenario(c.scenario, {}, registry);
  Fingerprint f;
  f.add(MILLSIM_VERSION);
  add_tree(f, scenario.root, scenario.dir);
  add_libraries(f, scenario_libraries(scenario, registry));
  ContinuedRun run{scenario.output_dir, f.hex(), BaseRun::missing, ""};
  if (!run_ok(run.dir) || !fs::exists(run.dir / "final_state.h5")) return run;
  const fs::path record = run.dir / "inputs.fingerprint";
  const std::vector<std::string> changes = libraries_changed_since(scenario, registry, run.dir);
  run.why = changes.empty() ? "its inputs have changed" : library_change_text(changes);
  if (fs::exists(record)) {
    run.status = read_text_file(record) == run.fingerprint + "\n" ? BaseRun::current : BaseRun::changed;
    return run;
  }
  const bool same = resolves_as_before(scenario, run.dir) && changes.empty();  // a run made outside a sweep
  run.status = same ? BaseRun::current : BaseRun::changed;
  if (same) write_text_atomically(record, run.fingerprint + "\n");
  return run;
}

/// Why a variant that ran before runs again: the libraries that changed, or its inputs.
std::string why_again(const YAML::Node& previous, const VariantFingerprint& now) {
  const std::vector<std::string> changes = library_changes(previous["libraries"], now.libraries);
  return changes.empty() ? std::string("its inputs have changed since it ran")
                         : library_change_text(changes);
}

/// A variant that finished with this fingerprint before.
bool variant_done(const Sweep& sweep, const fs::path& dir, const std::string& fingerprint) {
  const fs::path record = dir / "variant.json";
  if (!fs::exists(record)) return false;
  try {
    const YAML::Node v = YAML::LoadFile(record.string());
    if (v["status"].as<std::string>("") != "ok" || v["fingerprint"].as<std::string>("") != fingerprint) return false;
  } catch (const YAML::Exception&) {
    return false;
  }
  return sweep.base_is_study ? fs::exists(dir / "study.csv") : run_ok(dir);
}



Outcome run_variant_here(const Sweep& sweep, const VariantInputs& in, PluginRegistry& registry, const fs::path& dir,
                         const SweepOptions& options) {
  try {
    if (sweep.base_is_study) {
      const WearStudy study = read_wear_study(sweep.base, in.overrides, registry, in.sources);
      StudyOptions run;
      run.output_dir = dir;
      run.threads = options.threads;
      run.log = options.log;
      run_wear_study(study, registry, run);
      return {};
    }
    RunOptions run;
    run.output_dir = dir;
    run.threads = options.threads;
    run.progress_lines = options.log != nullptr;
    run.log = options.log;
    if (!checkpoint_files(dir).empty()) try {  // the pool kept the folder: the same inputs, interrupted or killed
        Scenario scenario = load_scenario(sweep.base, in.overrides, registry, in.sources);
        const fs::path checkpoint = resume_from_checkpoint(scenario, dir, registry);
        sink(options) << "sweep " << sweep.name << ": resuming " << dir.string() << " from " << checkpoint.string() << "\n";
        const RunSummary summary = run_scenario(scenario, registry, run);
        return {summary.exit_code, summary.message};
      } catch (const InputError& e) {  // a checkpoint that cannot be taken up: the variant starts afresh
        sink(options) << "sweep " << sweep.name << ": " << dir.string() << " starts afresh (" << e.what() << ")\n";
        fs::remove_all(dir / "checkpoints");
      }
    Scenario scenario = load_scenario(sweep.base, in.overrides, registry, in.sources);
    const RunSummary summary = run_scenario(scenario, registry, run);
    return {summary.exit_code, summary.message};
  } catch (const std::exception& e) {  // a wear study's broken liner update too: a numerical failure of that variant
    return {exit_code_of(e), e.what()};
  }
}

}  // namespace

void validate_variants(const Sweep& sweep, PluginRegistry& registry, std::vector<std::string>* notes) {
  std::vector<Diagnostic> problems;
  // every message names its variant: where the location (a sweep file line) does not already
  auto keep = [&](const std::string& what, const InputError& e) {
    if (e.diagnostics().empty()) {
      Diagnostic d;
      d.where.file = what;
      d.message = e.what();
      problems.push_back(d);
    }
    for (Diagnostic d : e.diagnostics()) {
      if (d.where.file.find("(" + what + ")") == std::string::npos) d.message += " (" + what + ")";
      problems.push_back(d);
    }
  };
  fs::path state;
  if (sweep.continuation) {
    try {
      state = finished_state(sweep, registry);  // loads the continued scenario: its errors show here
      if (state.empty() && notes)
        notes->push_back("the continued scenario " + sweep.continuation->scenario.string() +
                         " has not run yet: the variants are checked without its final state");
    } catch (const InputError& e) {
      keep("study.continue.from", e);
    }
  }
  for (const SweepVariant& v : sweep.variants) {
    try {
      load_variant(sweep, variant_inputs(sweep, v, state), registry, [](const YAML::Node&, const fs::path&) {});
    } catch (const InputError& e) {
      keep("variant " + v.name, e);
    }
  }
  if (!problems.empty()) throw InputError(problems);
}

fs::path run_sweep_prerequisites(const Sweep& sweep, PluginRegistry& registry, const SweepOptions& options) {
  const fs::path out = sweep_output_dir(sweep, options);
  fs::create_directories(out);
  if (sweep.base_is_study) {  // a K taken from another study: its calibration, once, before the variants
    StudyOptions study;
    study.threads = options.threads * std::max(1, options.jobs);
    study.log = options.log;
    for (const SweepVariant& v : sweep.variants)
      calibrate_constant_source(read_wear_study(sweep.base, variant_inputs(sweep, v, {}).overrides, registry), registry, study);
  }
  if (!sweep.continuation) {
    write_sweep_info(sweep, out, {});
    return {};
  }
  const ContinuedRun base = continued_run(*sweep.continuation, registry);
  if (base.status != BaseRun::current) {
    Scenario scenario = load_scenario(sweep.continuation->scenario, {}, registry);
    sink(options) << "sweep " << sweep.name << ": the variants continue " << sweep.continuation->scenario.string()
                  << (base.status == BaseRun::missing ? ", which has not run: running it first in "
                                                      : ", which has changed since its run (" + base.why + "): running it again in ")
                  << base.dir.string() << "\n";
    RunOptions run;
    run.threads = options.threads * std::max(1, options.jobs);
    run.progress_lines = options.log != nullptr;
    run.log = options.log;
    fs::remove(base.dir / "inputs.fingerprint");
    if (!checkpoint_files(base.dir).empty()) try {  // interrupted or killed before: go on where it stopped
        const fs::path checkpoint = resume_from_checkpoint(scenario, base.dir, registry);
        sink(options) << "sweep " << sweep.name << ": resuming it from " << checkpoint.string() << "\n";
      } catch (const InputError& e) {
        sink(options) << "sweep " << sweep.name << ": starting it afresh (" << e.what() << ")\n";
        scenario = load_scenario(sweep.continuation->scenario, {}, registry);
      }
    const RunSummary summary = run_scenario(scenario, registry, run);
    if (summary.exit_code == ExitCode::interrupted) throw InterruptedError("the continued scenario " + sweep.continuation->scenario.string() + " " + summary.message);
    if (summary.exit_code != ExitCode::ok)
      throw NumericalError("the continued scenario " + sweep.continuation->scenario.string() + " failed: " + summary.message);
    write_text_atomically(base.dir / "inputs.fingerprint", base.fingerprint + "\n");
  }
  const fs::path state = fs::absolute(base.dir / "final_state.h5");
  write_sweep_info(sweep, out, state);
  return state;
}

ExitCode run_sweep_variant(const Sweep& sweep, const std::string& name, PluginRegistry& registry, const SweepOptions& options) {
  const SweepVariant& variant = find_variant(sweep, name);
  const fs::path dir = variant_dir(sweep_output_dir(sweep, options), name);
  const auto start = std::chrono::steady_clock::now();
  const fs::path state = finished_state(sweep, registry);
  const VariantInputs in = variant_inputs(sweep, variant, state);
  VariantFingerprint fingerprint;
  Outcome outcome;
  try {
    if (sweep.continuation && state.empty())
      throw InputError(sweep.file.string() + ": the continued scenario has not run (or has changed since): `millsim run " +
                       sweep.file.string() + " --prerequisites-only` first");
    fingerprint = fingerprint_of(sweep, in, registry);
  } catch (const InputError& e) {
    outcome = {ExitCode::input, e.what()};
  }
  if (outcome.exit_code == ExitCode::ok && variant_done(sweep, dir, fingerprint.hex)) {
    sink(options) << "sweep " << sweep.name << ": variant " << name << ": done before (" << dir.string() << ")\n";
    return ExitCode::ok;
  }
  // a variant interrupted or killed with the same inputs goes on (a study from its finished
  // steps, a run from its newest checkpoint); anything else starts afresh
  const YAML::Node previous = previous_record(dir);
  const bool same_inputs = previous.IsMap() && previous["fingerprint"].as<std::string>("") == fingerprint.hex;
  if (previous.IsMap() && !same_inputs && outcome.exit_code == ExitCode::ok)
    sink(options) << "sweep " << sweep.name << ": variant " << name << ": running it again: " << why_again(previous, fingerprint) << "\n";
  const bool resume = (sweep.base_is_study || !checkpoint_files(dir).empty()) && outcome.exit_code == ExitCode::ok && same_inputs;
  if (!resume) fs::remove_all(dir);
  // the wall time of the earlier sittings it goes on from (one killed before its record: lost)
  const double earlier_wall = resume && previous["wall_s"].IsScalar() ? previous["wall_s"].as<double>(0.0) : 0.0;
  fs::create_directories(dir);
  fs::remove(dir / "variant.previous.json");
  if (outcome.exit_code == ExitCode::ok) {
    write_variant_record(dir, variant, fingerprint, {ExitCode::ok, "running", true}, earlier_wall > 0.0 ? earlier_wall : NAN, options.threads);
    outcome = run_variant_here(sweep, in, registry, dir, options);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_variant_record(dir, variant, fingerprint, outcome, earlier_wall + wall, options.threads);
  return outcome.exit_code;
}

namespace sweep_detail {

fs::path finished_state(const Sweep& sweep, PluginRegistry& registry) {
  if (!sweep.continuation) return {};
  const ContinuedRun base = continued_run(*sweep.continuation, registry);
  return base.status == BaseRun::current ? fs::absolute(base.dir / "final_state.h5") : fs::path();
}

bool variant_finished(const Sweep& sweep, const fs::path& out, const SweepVariant& variant, const fs::path& state,
                      PluginRegistry& registry, std::string* rerun_reason) {
  try {
    const fs::path dir = variant_dir(out, variant.name);
    const VariantFingerprint now = fingerprint_of(sweep, variant_inputs(sweep, variant, state), registry);
    if (variant_done(sweep, dir, now.hex)) return true;
    const YAML::Node previous = previous_record(dir);
    if (rerun_reason && previous.IsMap() && previous["status"].as<std::string>("") == "ok" &&
        previous["fingerprint"].as<std::string>("") != now.hex)
      *rerun_reason = why_again(previous, now);
    return false;
  } catch (const InputError&) {
    return false;
  }
}

void write_sweep_info(const Sweep& sweep, const fs::path& out, const fs::path& state) {
  double from = sweep.report_from_s, to = sweep.report_to_s;
  if (from < 0.0 && sweep.continuation && !state.empty()) from = variant_inputs(sweep, sweep.variants.front(), state).window_from_s;
  YAML::Emitter info;
  info << YAML::BeginMap << YAML::Key << "name" << YAML::Value << sweep.name << YAML::Key << "file" << YAML::Value
       << sweep.file.string() << YAML::Key << "base" << YAML::Value << sweep.base.string() << YAML::Key << "base_is_study"
       << YAML::Value << sweep.base_is_study << YAML::Key << "keys" << YAML::Value << YAML::Flow << sweep.keys << YAML::Key
       << "report_from_s" << YAML::Value << from << YAML::Key << "report_to_s" << YAML::Value << to << YAML::Key << "variants"
       << YAML::Value << YAML::BeginSeq;
  for (const SweepVariant& v : sweep.variants) {
    info << YAML::BeginMap << YAML::Key << "name" << YAML::Value << v.name << YAML::Key << "values" << YAML::Value << YAML::BeginMap;
    for (const auto& [key, value] : v.values) info << YAML::Key << key << YAML::Value << YAML::Flow << value;
    info << YAML::EndMap << YAML::EndMap;
  }
  info << YAML::EndSeq << YAML::EndMap;
  write_text_atomically(out / "sweep_info.yaml", "# written by millsim " + std::string(MILLSIM_VERSION) + " from " +
                                                   sweep.file.string() + "\n" + info.c_str() + "\n");
  std::ofstream resolved(out / "sweep.resolved.yaml");
  resolved << sweep.resolved << "\n";
}

}  // namespace sweep_detail

}  // namespace millsim
