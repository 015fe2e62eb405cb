#include <millsim/app/run/run.hpp>
#include <millsim/app/files/state_file.hpp>
#include <millsim/app/wear/wear_output.hpp>
#include <millsim/version.hpp>

#include <millsim/app/files/json.hpp>
#include <millsim/app/run/progress_duration.hpp>
#include <millsim/app/run/provenance.hpp>
#include <millsim/app/run/stop_signals.hpp>

#include <millsim/atomic_file.hpp>

#include <yaml-cpp/yaml.h>

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

struct Interrupted {
  int signal;
};

const char* signal_name(int signal) { return signal == SIGTERM ? "SIGTERM" : signal == SIGINT ? "SIGINT" : "a signal"; }

/// Periodic checkpoints (docs/reliability.md): every `every_steps` steps of the run's clock and
/// every `every_wall` wall seconds, to checkpoints/checkpoint_<step>.h5, the last two kept.
class Checkpoints {
 public:
  Checkpoints(const Scenario& scenario, const fs::path& output_dir)
      : dir_(output_dir / "checkpoints"), every_wall_(scenario.checkpoint_every_wall) {
    if (scenario.checkpoint_every > 0.0)
      every_steps_ = std::max<std::int64_t>(1, std::llround(scenario.checkpoint_every / scenario.time.dt));
    if (fs::is_directory(dir_))  // a checkpoint being written when the run was killed
      for (const auto& entry : fs::directory_iterator(dir_))
        if (entry.path().extension() == ".part") fs::remove(entry.path());
  }
  bool due(std::int64_t step, double wall) const {
    return (every_steps_ > 0 && step % every_steps_ == 0) || (every_wall_ > 0.0 && wall - last_wall_ >= every_wall_);
  }
  void write(const Simulation& simulation, const WearOutput& wear, double wall) {
    SavedState state = simulation.saved_state(true);
    if (wear.active()) state.app["wear_output"] = wear.save_state();
    fs::create_directories(dir_);
    char name[48];
    std::snprintf(name, sizeof name, "checkpoint_%012lld.h5", static_cast<long long>(simulation.scene().step));
    write_atomically(dir_ / name, [&](const fs::path& temporary) { write_state(temporary, simulation.scene(), state); });
    std::vector<fs::path> kept = checkpoint_files(dir_.parent_path());
    for (std::size_t k = 2; k < kept.size(); ++k) fs::remove(kept[k]);
    last_wall_ = wall;
  }

 private:
  fs::path dir_;
  std::int64_t every_steps_ = 0;
  double every_wall_ = 0.0, last_wall_ = 0.0;
};

/// The test-only hooks of docs/reliability.md: MILLSIM_TEST_KILL_AT_STEP=N (SIGKILL) and
/// MILLSIM_TEST_TERM_AT_STEP=N (SIGTERM) signal the process itself when the run's clock reaches
/// step N, so that tests stop runs at reproducible points.
std::int64_t test_signal_step(const char* variable) {
  const char* text = std::getenv(variable);
  return text == nullptr ? -1 : std::atoll(text);
}

std::string resolved_text(const Scenario& scenario) {
  std::ostringstream text;
  text << "# resolved by millsim " << MILLSIM_VERSION << " from " << scenario.context.file << "\n";
  for (const auto& [path, source] : scenario.context.overrides) text << "# " << source << "\n";
  text << scenario.root << "\n";
  return text.str();
}

/// run.yaml: what `millsim run --resume` loads the scenario from again (file, working folder,
/// overrides, plugin folders) and the libraries that compute it.
void write_run_record(const fs::path& output_dir, const Scenario& scenario, const PluginRegistry& registry) {
  std::vector<std::string> folders;  // beyond the kernel's own plugin folder, which --resume loads anyway
  const fs::path own = fs::weakly_canonical(PluginRegistry::default_search_path().front());
  for (const fs::path& folder : registry.folders())
    if (folder != own) folders.push_back(fs::absolute(folder).string());
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "scenario" << YAML::Value << scenario.file.string() << YAML::Key
      << "working_dir" << YAML::Value << fs::current_path().string() << YAML::Key << "set" << YAML::Value << YAML::Flow
      << scenario.overrides << YAML::Key << "plugin_path" << YAML::Value << YAML::Block << folders << YAML::Key
      << "libraries" << YAML::Value << libraries_node(scenario_libraries(scenario, registry)) << YAML::EndMap;
  write_text_atomically(output_dir / "run.yaml", "# how this run was loaded: `millsim run --resume <this folder>` reads it\n" +
                                                     std::string(out.c_str()) + "\n");
}

/// The output folder, created, and writable: bad input (exit code 2), not a failure mid-run.
void prepare_output_folder(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError("output folder " + dir.string() + ": cannot be created (" +
                     (error ? error.message() : std::string("a file of that name exists")) +
                     "): choose another with -o or output.dir");
  const fs::path probe = dir / ".millsim-write-test";
  const bool writable = static_cast<bool>(std::ofstream(probe));
  fs::remove(probe, error);
  if (!writable) throw InputError("output folder " + dir.string() + ": cannot be written (permissions?): choose another with -o or output.dir");
}

}  // namespace

std::vector<fs::path> checkpoint_files(const fs::path& run_dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(run_dir / "checkpoints")) return files;
  for (const auto& entry : fs::directory_iterator(run_dir / "checkpoints")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && entry.path().extension() == ".h5") files.push_back(entry.path());
  }
  std::sort(files.rbegin(), files.rend());  // the step in the name has a fixed width
  return files;
}

bool run_ok(const fs::path& run_dir) {
  const fs::path summary = run_dir / "summary.json";
  if (!fs::exists(summary)) return false;
  try {
    return YAML::LoadFile(summary.string())["status"].as<std::string>("") == "ok";
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool resolves_as_before(const Scenario& scenario, const fs::path& run_dir) {
  const fs::path resolved = run_dir / "scenario.resolved.yaml";
  if (!fs::exists(resolved)) return false;
  auto emitted = [](const YAML::Node& node) {
    YAML::Emitter out;
    out << node;
    return std::string(out.c_str());
  };
  try {  // both through the parser: the same tree gives the same text whatever the comments
    return emitted(YAML::LoadFile(resolved.string())) == emitted(YAML::Load(emitted(scenario.root)));
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::vector<std::string> libraries_changed_since(const Scenario& scenario, const PluginRegistry& registry,
                                                const fs::path& run_dir) {
  YAML::Node recorded;
  try {
    recorded = YAML::LoadFile((run_dir / "run.yaml").string())["libraries"];
  } catch (const YAML::Exception&) {
  }
  return library_changes(recorded, scenario_libraries(scenario, registry));
}

fs::path resume_from_checkpoint(Scenario& scenario, const fs::path& run_dir, const PluginRegistry& registry) {
  const fs::path resolved = run_dir / "scenario.resolved.yaml";
  if (!fs::exists(resolved)) throw InputError(run_dir.string() + ": not a run folder (no scenario.resolved.yaml)");
  if (!resolves_as_before(scenario, run_dir))
    throw InputError(run_dir.string() + ": the scenario reads differently now than when the run started (its resolved "
                     "form differs from " + resolved.string() + "): resuming would mix two scenarios; start a new run");
  if (const auto changes = libraries_changed_since(scenario, registry, run_dir); !changes.empty())
    throw InputError(run_dir.string() + ": the libraries that computed the run have changed since it started (" + joined(changes) +
                     "): resuming would mix two builds' results; start a new run");
  const std::vector<fs::path> files = checkpoint_files(run_dir);
  if (files.empty())
    throw InputError(run_dir.string() + (run_ok(run_dir) ? ": the run has finished (summary.json): nothing to resume"
                                                         : ": the run has no checkpoint to resume from (checkpoints/)"));
  std::string problems;
  for (const fs::path& file : files) {
    try {
      SavedState state = read_state(file, scenario.scene);
      state.resume = true;
      scenario.initial_state = std::move(state);
      return file;
    } catch (const std::exception& e) {
      problems += "\n  " + file.string() + ": " + e.what();
    }
  }
  throw InputError(run_dir.string() + ": none of its checkpoints can be read:" + problems);
}

static void write_summary_now(const fs::path& file, const RunSummary& s);

void write_summary_json(const fs::path& file, const RunSummary& s) {
  write_atomically(file, [&](const fs::path& temporary) { write_summary_now(temporary, s); });
}

static void write_summary_now(const fs::path& file, const RunSummary& s) {
  std::ofstream out(file);
  out << "{\n"
      << "  \"millsim_version\": " << json_string(MILLSIM_VERSION) << ",\n"
      << "  \"scenario\": " << json_string(s.scenario) << ",\n"
      << "  \"status\": " << json_string(s.status) << ",\n"
      << "  \"exit_code\": " << to_int(s.exit_code) << ",\n"
      << "  \"message\": " << json_string(s.message) << ",\n"
      << "  \"balls\": " << s.balls << ",\n"
      << "  \"facets\": " << s.facets << ",\n"
      << "  \"planes\": " << s.planes << ",\n"
      << "  \"steps\": " << s.steps << ",\n"
      << "  \"initial_state\": " << json_string(s.initial_state) << ",\n"
      << "  \"derived\": {";
  for (auto it = s.derived.begin(); it != s.derived.end(); ++it)
    out << (it == s.derived.begin() ? "" : ", ") << json_string(it->first) << ": " << json_number(it->second);
  out << "},\n"
      << "  \"start_s\": " << json_number(s.start_s) << ",\n"
      << "  \"dt_s\": " << json_number(s.dt_s) << ",\n"
      << "  \"simulated_s\": " << json_number(s.simulated_s) << ",\n"
      << "  \"wall_s\": " << json_number(s.wall_s) << ",\n"
      << "  \"particle_steps_per_s\": " << json_number(s.particle_steps_per_s) << ",\n"
      << "  \"contacts_final\": " << s.contacts_final << ",\n"
      << "  \"contacts_mean\": " << json_number(s.contacts_mean) << ",\n"
      << "  \"peak_memory_mib\": " << json_number(s.peak_memory_mib) << ",\n"
      << "  \"threads\": " << s.threads << ",\n"
      << "  \"phase_wall_s\": {";
  for (std::size_t p = 0; p < s.phase_wall_s.size(); ++p)
    out << (p ? ", " : "") << json_string(s.phase_wall_s[p].first) << ": " << json_number(s.phase_wall_s[p].second);
  out << "},\n"
      << "  \"timing\": [";
  for (std::size_t i = 0; i < s.timing.size(); ++i)
    out << (i ? ", " : "") << "{\"step\": " << s.timing[i].step << ", \"time_s\": " << json_number(s.timing[i].time_s)
        << ", \"wall_s\": " << json_number(s.timing[i].wall_s) << "}";
  out << "]\n}\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_sphere_state_csv(const fs::path& file, const Scene& scene) {
  std::ofstream out(file);
  out << std::setprecision(17);
  out << "id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,fx_N,fy_N,fz_N,tx_N_m,ty_N_m,tz_N_m,"
         "radius_m,mass_kg\n";
  const Spheres& s = scene.spheres;
  for (const std::uint32_t i : s.indices_by_id()) {
    out << s.id[i];
    for (const Vec3* v : {&s.x[i], &s.v[i], &s.w[i], &s.f[i], &s.torque[i]})
      out << ',' << v->x() << ',' << v->y() << ',' << v->z();
    out << ',' << s.r[i] << ',' << s.m[i] << '\n';
  }
}

namespace {

/// Wall time since the run began.
struct WallClock {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

/// summary.json's timing marks, and the progress line: a live one on a terminal, one per 5 % of
/// the steps (at least 10 s apart) in a log file.
class ProgressReport {
 public:
  ProgressReport(const Scenario& scenario, const RunOptions& options, RunSummary& summary, const WallClock& clock,
                 std::int64_t steps)
      : scenario_(scenario), options_(options), summary_(summary), clock_(clock), steps_(steps),
        timing_every_(std::max<std::int64_t>(1, options.timing_every)) {}

  void operator()(std::int64_t done) {
    if (done % timing_every_ == 0 || done == steps_) summary_.timing.push_back({done, scenario_.scene.time, clock_.elapsed()});
    if (options_.log == nullptr) return;
    const bool live = options_.progress && done % 64 == 0;
    const bool line_due = options_.progress_lines && (done * 20) / steps_ != ((done - 1) * 20) / steps_;
    if (!live && !line_due) return;
    const double wall = clock_.elapsed();
    if (live && wall - last_report_ < 0.25 && done < steps_) return;  // a terminal needs a few updates per second
    if (!live && wall - last_report_ < 10.0) return;                  // a log file of a short run stays short
    last_report_ = wall;
    const double rate = done / std::max(wall, 1e-9);
    std::ostringstream line;
    line << (live ? "\r" : "") << "  t = " << std::fixed << std::setprecision(4) << scenario_.scene.time << " / "
         << scenario_.time.end << " s  " << std::setprecision(0) << rate << " steps/s ("
         << std::setprecision(2) << std::scientific << rate * summary_.balls << " particle-steps/s)  ETA "
         << format_duration((steps_ - done) / rate) << (live ? "      " : "\n");
    *options_.log << line.str() << std::flush;
  }

 private:
  const Scenario& scenario_;
  const RunOptions& options_;
  RunSummary& summary_;
  const WallClock& clock_;
  std::int64_t steps_, timing_every_;
  double last_report_ = 0.0;
};

/// What summary.json says of the run before it starts.
RunSummary first_summary(const Scenario& scenario) {
  RunSummary summary;
  summary.scenario = scenario.name;
  summary.balls = scenario.scene.spheres.size();
  summary.facets = scenario.scene.facet_count();
  summary.planes = scenario.scene.planes.size();
  summary.dt_s = scenario.time.dt;
  summary.start_s = scenario.scene.time;
  summary.derived = scenario.scene.derived;
  if (scenario.initial_state) summary.initial_state = scenario.initial_state->file.string();
  summary.threads = omp_get_max_threads();
  return summary;
}

/// A resumed run's wear outputs as its checkpoint left them.
void restore_wear_outputs(const Scenario& scenario, const RunSummary& summary, WearOutput& wear) {
  if (!wear.active()) return;
  const auto saved = scenario.initial_state->app.find("wear_output");
  if (saved == scenario.initial_state->app.end())
    throw InputError(summary.initial_state + ": the checkpoint has no wear outputs' state, but the run has wear models");
  wear.restore_state(saved->second);
}

/// How a run that stopped early ended, in its summary.
void note_numerical_failure(RunSummary& summary, const NumericalError& e, const fs::path& output_dir, const Scene& scene) {
  summary.status = "numerical_failure";
  summary.message = std::string(e.what()) + " The state at the failure is in failure_state.csv.";
  summary.exit_code = ExitCode::numerical;
  write_sphere_state_csv(output_dir / "failure_state.csv", scene);
}

void note_interruption(RunSummary& summary, int signal, const fs::path& output_dir, const Scene& scene) {
  summary.status = "interrupted";
  summary.exit_code = ExitCode::interrupted;
  std::ostringstream message;
  message << "interrupted by " << signal_name(signal) << " at t = " << scene.time << " s (step " << scene.step
          << "); a checkpoint is in " << (output_dir / "checkpoints").string() << ": `millsim run --resume "
          << output_dir.string() << "` goes on from it";
  summary.message = message.str();
}

/// The run's steps with wear outputs, progress, checkpoints and signals; then its final state,
/// its wear outputs and the summary's contacts and phase times.
void simulate(Scenario& scenario, const PluginRegistry& registry, const RunOptions& options, const fs::path& output_dir,
              std::int64_t steps, const WallClock& clock, RunSummary& summary) {
  ProgressReport progress(scenario, options, summary, clock, steps);
  Simulation simulation(scenario, registry, output_dir);
  if (options.log)
    for (const std::string& key : simulation.ignored_plugin_states())
      *options.log << "note: " << summary.initial_state << " holds the saved state of plugin " << key
                   << ", which this scenario does not have (same block, position and name): ignored\n";
  WearOutput wear(simulation, output_dir);
  if (scenario.initial_state && scenario.initial_state->resume) restore_wear_outputs(scenario, summary, wear);
  Checkpoints checkpoints(scenario, output_dir);
  const StopSignals signals;
  const std::int64_t kill_at = test_signal_step("MILLSIM_TEST_KILL_AT_STEP");
  const std::int64_t term_at = test_signal_step("MILLSIM_TEST_TERM_AT_STEP");
  auto step_done = [&](std::int64_t done) {
    wear.after_step(simulation);
    progress(done);
    if (scenario.scene.step == kill_at) std::raise(SIGKILL);
    if (scenario.scene.step == term_at) std::raise(SIGTERM);
    if (StopSignals::noted() != 0) throw Interrupted{StopSignals::noted()};
    if (done < steps && checkpoints.due(scenario.scene.step, clock.elapsed())) try {
        checkpoints.write(simulation, wear, clock.elapsed());
      } catch (const std::exception& e) {  // a full disk must not end the run: the next one may succeed
        if (options.log) *options.log << "\nwarning: checkpoint at step " << scenario.scene.step << " not written: " << e.what() << "\n";
      }
  };
  try {
    simulation.run(steps, step_done);
  } catch (const NumericalError& e) {
    note_numerical_failure(summary, e, output_dir, scenario.scene);
  } catch (const Interrupted& stop) {
    checkpoints.write(simulation, wear, clock.elapsed());
    note_interruption(summary, stop.signal, output_dir, scenario.scene);
  }
  simulation.finish();
  wear.write(simulation);  // also after a failure: what was accumulated up to it
  summary.contacts_final = simulation.contacts().size();
  summary.contacts_mean = simulation.mean_contacts();
  for (std::size_t p = 0; p < Simulation::phase_names().size(); ++p)
    summary.phase_wall_s.emplace_back(Simulation::phase_names()[p], simulation.phase_seconds()[p]);
  if (summary.exit_code == ExitCode::ok && scenario.write_final_state) write_state_file(output_dir / "final_state.h5", simulation);
  if (summary.exit_code == ExitCode::ok) fs::remove_all(output_dir / "checkpoints");  // finished: nothing to resume
}

}  // namespace

RunSummary run_scenario(Scenario& scenario, const PluginRegistry& registry, const RunOptions& options) {
  const fs::path output_dir = options.output_dir.empty() ? scenario.output_dir : options.output_dir;
  prepare_output_folder(output_dir);
  if (!(scenario.initial_state && scenario.initial_state->resume)) {
    fs::remove_all(output_dir / "checkpoints");  // a new run in this folder: older checkpoints are another run's
    write_text_atomically(output_dir / "scenario.resolved.yaml", resolved_text(scenario));
    write_run_record(output_dir, scenario, registry);
  }
  if (options.threads > 0) omp_set_num_threads(options.threads);
  RunSummary summary = first_summary(scenario);
  const std::int64_t first_step = scenario.scene.step;
  const std::int64_t steps = scenario.time.steps(scenario.scene.time);
  const WallClock clock;
  simulate(scenario, registry, options, output_dir, steps, clock, summary);
  if (options.progress && options.log) *options.log << "\n";
  summary.wall_s = clock.elapsed();
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) summary.peak_memory_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
  summary.steps = scenario.scene.step - first_step;
  summary.simulated_s = scenario.scene.time;
  summary.particle_steps_per_s =
      summary.wall_s > 0 ? static_cast<double>(summary.balls) * summary.steps / summary.wall_s : 0.0;
  write_summary_json(output_dir / "summary.json", summary);
  return summary;
}

}  // namespace millsim
