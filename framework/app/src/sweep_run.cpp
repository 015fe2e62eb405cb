// Running a sweep: validation of every variant, the continued base run, one variant in this
// process (with its fingerprint), and the local pool of child processes.
#include <millsim/app/atomic_file.hpp>
#include <millsim/app/run.hpp>
#include <millsim/app/scenario_file.hpp>
#include <millsim/app/sweep.hpp>
#include <millsim/app/wear_study.hpp>
#include <millsim/error.hpp>
#include <millsim/version.hpp>

#include "json.hpp"
#include "sweep_internal.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace millsim {

namespace fs = std::filesystem;
using namespace sweep_detail;

namespace {

std::ostream& sink(const SweepOptions& options) {
  static std::ostringstream nowhere;
  return options.log ? *options.log : nowhere;
}

const SweepVariant& find_variant(const Sweep& sweep, const std::string& name) {
  for (const SweepVariant& v : sweep.variants)
    if (v.name == name) return v;
  std::string names;
  for (const SweepVariant& v : sweep.variants) names += (names.empty() ? "" : ", ") + v.name;
  throw InputError(sweep.file.string() + ": no variant '" + name + "' (the sweep has: " + names + ")");
}

// 64-bit FNV-1a: a change detector for a variant's inputs, not a cryptographic hash.
struct Fingerprint {
  std::uint64_t h = 14695981039346656037ull;
  void add(const std::string& bytes) {
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;  // a separator, so that "ab"+"c" differs from "a"+"bc"
  }
  void add_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    add(file.string());
    add(bytes.str());
  }
  std::string hex() const {
    std::ostringstream out;
    out << std::hex << std::setw(16) << std::setfill('0') << h;
    return out.str();
  }
};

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
/// `tree(root, dir)` with every resolved YAML tree it reads.
template <class Visit>
void load_variant(const Sweep& sweep, const VariantInputs& in, PluginRegistry& registry, Visit&& tree) {
  if (!sweep.base_is_study) {
    const Scenario scenario = load_scenario(sweep.base, in.overrides, registry, in.sources);
    tree(scenario.root, scenario.dir);
    return;
  }
  const WearStudy study = read_wear_study(sweep.base, in.overrides, registry, in.sources);
  tree(study.resolved, study.dir);
  const Scenario scenario = load_scenario(study.scenario, study.scenario_overrides, registry);
  tree(scenario.root, scenario.dir);
}

std::string fingerprint_of(const Sweep& sweep, const VariantInputs& in, PluginRegistry& registry) {
  Fingerprint f;
  f.add(MILLSIM_VERSION);
  load_variant(sweep, in, registry, [&](const YAML::Node& root, const fs::path& dir) {
    f.add(emitted(root));
    std::vector<fs::path> files;
    named_files(root, dir, files);
    for (const fs::path& file : files) f.add_file(file);
  });
  return f.hex();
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

struct Outcome {
  int exit_code = 0;
  std::string message;
};

void write_variant_record(const fs::path& dir, const SweepVariant& v, const std::string& fingerprint, const Outcome& o,
                          double wall_s, int threads) {
  std::ostringstream json;
  json << "{\n  \"name\": " << json_string(v.name) << ",\n  \"status\": " << json_string(o.exit_code == 0 ? "ok" : "failed")
       << ",\n  \"exit_code\": " << o.exit_code << ",\n  \"message\": " << json_string(o.message)
       << ",\n  \"fingerprint\": " << json_string(fingerprint) << ",\n  \"wall_s\": " << json_number(wall_s)
       << ",\n  \"threads\": " << threads << ",\n  \"millsim_version\": " << json_string(MILLSIM_VERSION) << ",\n  \"values\": {";
  for (std::size_t k = 0; k < v.values.size(); ++k) {
    YAML::Emitter value;
    value << YAML::Flow << v.values[k].second;
    json << (k ? ", " : "") << json_string(v.values[k].first) << ": " << json_string(value.c_str());
  }
  json << "}\n}\n";
  fs::create_directories(dir);
  write_atomically(dir / "variant.json", [&](const fs::path& temporary) {
    std::ofstream out(temporary);
    out << json.str();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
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
    Scenario scenario = load_scenario(sweep.base, in.overrides, registry, in.sources);
    RunOptions run;
    run.output_dir = dir;
    run.threads = options.threads;
    run.progress_lines = options.log != nullptr;
    run.log = options.log;
    const RunSummary summary = run_scenario(scenario, registry, run);
    return {summary.exit_code, summary.message};
  } catch (const InputError& e) {
    return {2, e.what()};
  } catch (const NumericalError& e) {
    return {3, e.what()};
  } catch (const std::exception& e) {
    return {1, e.what()};
  }
}

}  // namespace

std::string variant_fingerprint(const Sweep& sweep, const SweepVariant& variant, PluginRegistry& registry) {
  return fingerprint_of(sweep, variant_inputs(sweep, variant, finished_state(sweep, registry)), registry);
}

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
      load_scenario(sweep.continuation->scenario, {}, registry);
      state = finished_state(sweep, registry);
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
  if (!sweep.continuation) return {};
  const fs::path state = finished_state(sweep, registry);
  if (!state.empty()) return state;
  Scenario scenario = load_scenario(sweep.continuation->scenario, {}, registry);
  sink(options) << "sweep " << sweep.name << ": the variants continue " << sweep.continuation->scenario.string()
                << ", which has not run: running it first in " << scenario.output_dir.string() << "\n";
  RunOptions run;
  run.threads = options.threads * std::max(1, options.jobs);
  run.progress_lines = options.log != nullptr;
  run.log = options.log;
  const RunSummary summary = run_scenario(scenario, registry, run);
  if (summary.exit_code != 0)
    throw NumericalError("the continued scenario " + sweep.continuation->scenario.string() + " failed: " + summary.message);
  return fs::absolute(scenario.output_dir / "final_state.h5");
}

int run_sweep_variant(const Sweep& sweep, const std::string& name, PluginRegistry& registry, const SweepOptions& options) {
  const SweepVariant& variant = find_variant(sweep, name);
  const fs::path state = finished_state(sweep, registry);
  if (sweep.continuation && state.empty())
    throw InputError(sweep.file.string() + ": the continued scenario has not run: `millsim run " + sweep.file.string() +
                     " --prerequisites-only` first");
  const fs::path dir = variant_dir(sweep_output_dir(sweep, options), name);
  const VariantInputs in = variant_inputs(sweep, variant, state);
  const auto start = std::chrono::steady_clock::now();
  std::string fingerprint;
  Outcome outcome;
  try {
    fingerprint = fingerprint_of(sweep, in, registry);
  } catch (const InputError& e) {
    outcome = {2, e.what()};
  }
  if (outcome.exit_code == 0 && variant_done(sweep, dir, fingerprint)) {
    sink(options) << "sweep " << sweep.name << ": variant " << name << ": done before (" << dir.string() << ")\n";
    return 0;
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (outcome.exit_code == 0) outcome = run_variant_here(sweep, in, registry, dir, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_variant_record(dir, variant, fingerprint, outcome, wall, options.threads);
  return outcome.exit_code;
}

// ---- the local pool ----

namespace {

struct Child {
  pid_t pid;
  std::size_t variant;
  std::chrono::steady_clock::time_point start;
};

pid_t spawn_variant(const Sweep& sweep, const SweepVariant& v, const SweepOptions& options, const fs::path& out) {
  std::vector<std::string> args{options.executable.string(), "run", sweep.file.string(), "--variant", v.name,
                                "-o", out.string(), "--threads", std::to_string(options.threads)};
  for (const std::string& o : options.sweep_overrides) args.insert(args.end(), {"--set", o});
  for (const fs::path& folder : options.plugin_folders) args.insert(args.end(), {"--plugin-path", folder.string()});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = out / "logs" / (v.name + ".log");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("cannot start " + options.executable.string() + ": " + std::strerror(error));
  return pid;
}

std::string duration_text(double seconds) {
  std::ostringstream out;
  const long s = std::lround(seconds);
  if (s >= 3600) out << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
  else out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

/// The status a child left in its variant.json (or the signal that ended it, recorded as failed).
bool child_succeeded(const SweepVariant& v, const fs::path& out, int status, const SweepOptions& options) {
  const fs::path dir = variant_dir(out, v.name);
  if (WIFSIGNALED(status) || !fs::exists(dir / "variant.json")) {
    std::ostringstream why;
    if (WIFSIGNALED(status)) why << "the variant's process ended by signal " << WTERMSIG(status);
    else why << "the variant's process exited with code " << WEXITSTATUS(status) << " without a result";
    why << " (log: " << (out / "logs" / (v.name + ".log")).string() << ")";
    write_variant_record(dir, v, "", {WIFSIGNALED(status) ? 1 : WEXITSTATUS(status), why.str()}, NAN, options.threads);
    return false;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

int run_sweep(const Sweep& sweep, PluginRegistry& registry, const SweepOptions& options) {
  std::vector<std::string> notes;
  validate_variants(sweep, registry, &notes);
  for (const std::string& note : notes) sink(options) << "sweep " << sweep.name << ": note: " << note << "\n";
  const fs::path state = run_sweep_prerequisites(sweep, registry, options);
  const fs::path out = sweep_output_dir(sweep, options);
  fs::create_directories(out / "logs");
  write_sweep_info(sweep, out, state);
  std::vector<std::size_t> waiting;
  std::size_t done = 0, failed = 0;
  for (std::size_t i = 0; i < sweep.variants.size(); ++i) {
    const SweepVariant& v = sweep.variants[i];
    if (variant_finished(sweep, out, v, state, registry)) ++done;
    else waiting.push_back(i);
  }
  sink(options) << "sweep " << sweep.name << ": " << sweep.variants.size() << " variants, " << done << " done before, "
                << waiting.size() << " to run, " << options.jobs << " at a time with " << options.threads << " thread"
                << (options.threads == 1 ? "" : "s") << " each; logs in " << (out / "logs").string() << "\n";
  std::vector<Child> running;
  std::vector<double> walls;
  auto last_line = std::chrono::steady_clock::now();
  auto progress = [&] {
    std::ostringstream line;
    line << "sweep " << sweep.name << ": " << done << "/" << sweep.variants.size() << " done, " << failed << " failed, "
         << running.size() << " running, " << waiting.size() << " waiting";
    if (!walls.empty() && (running.size() + waiting.size()) > 0) {
      double mean = 0.0;
      for (double w : walls) mean += w / static_cast<double>(walls.size());
      line << "; ETA " << duration_text(mean * (static_cast<double>(waiting.size()) + 0.5 * static_cast<double>(running.size())) /
                                        std::max(1, options.jobs));
    }
    sink(options) << line.str() << std::endl;
    last_line = std::chrono::steady_clock::now();
  };
  std::reverse(waiting.begin(), waiting.end());  // pop_back takes them in the file's order
  while (!waiting.empty() || !running.empty()) {
    bool changed = false;
    while (!waiting.empty() && static_cast<int>(running.size()) < std::max(1, options.jobs)) {
      const std::size_t i = waiting.back();
      waiting.pop_back();
      running.push_back({spawn_variant(sweep, sweep.variants[i], options, out), i, std::chrono::steady_clock::now()});
      changed = true;
    }
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (waitpid(it->pid, &status, WNOHANG) != it->pid) {
        ++it;
        continue;
      }
      const SweepVariant& v = sweep.variants[it->variant];
      walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count());
      const bool ok = child_succeeded(v, out, status, options);
      ++done;
      if (!ok) {
        ++failed;
        sink(options) << "sweep " << sweep.name << ": variant " << v.name << " failed (see "
                      << (variant_dir(out, v.name) / "variant.json").string() << ")\n";
      }
      it = running.erase(it);
      changed = true;
    }
    if (changed || std::chrono::steady_clock::now() - last_line > std::chrono::seconds(60)) progress();
    if (!running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (const std::string& line : report_sweep(out)) sink(options) << line << "\n";
  return static_cast<int>(failed);
}

namespace sweep_detail {

fs::path finished_state(const Sweep& sweep, PluginRegistry& registry) {
  if (!sweep.continuation) return {};
  const fs::path dir = continued_run_dir(*sweep.continuation, registry);
  return run_ok(dir) && fs::exists(dir / "final_state.h5") ? fs::absolute(dir / "final_state.h5") : fs::path();
}

bool variant_finished(const Sweep& sweep, const fs::path& out, const SweepVariant& variant, const fs::path& state,
                      PluginRegistry& registry) {
  try {
    return variant_done(sweep, variant_dir(out, variant.name), fingerprint_of(sweep, variant_inputs(sweep, variant, state), registry));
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
  write_atomically(out / "sweep_info.yaml", [&](const fs::path& temporary) {
    std::ofstream file(temporary);
    file << "# written by millsim " << MILLSIM_VERSION << " from " << sweep.file.string() << "\n" << info.c_str() << "\n";
    if (!file) throw std::runtime_error("cannot write " + temporary.string());
  });
  std::ofstream resolved(out / "sweep.resolved.yaml");
  resolved << sweep.resolved << "\n";
}

}  // namespace sweep_detail

}  // namespace millsim
