#pragma once
/// Running a loaded scenario end to end: output folder, resolved scenario, progress, summary.json
/// and the final state (docs/state.md).
#include <millsim/app/run/exit_code.hpp>
#include <millsim/export.hpp>
#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>
#include <millsim/simulation.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

/// What a run reports in summary.json.
struct MILLSIM_API RunSummary {
  std::string scenario;
  std::string status = "ok";  ///< ok, numerical_failure, interrupted (exit code 4: a checkpoint to resume from), bad_input, error
  std::string message;
  std::size_t balls = 0;
  std::size_t facets = 0;
  std::size_t planes = 0;
  std::int64_t steps = 0;
  std::map<std::string, double> derived;  ///< numbers derived while building the scene (Scene::derived)
  std::string initial_state;  ///< the state file the run continued, if any
  double start_s = 0.0;       ///< simulated time at the start
  double dt_s = 0.0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double particle_steps_per_s = 0.0;
  std::vector<std::pair<std::string, double>> phase_wall_s;  ///< wall time per phase of a step (Simulation::phase_names)
  std::size_t contacts_final = 0;
  double contacts_mean = 0.0;  ///< over the run's steps
  double peak_memory_mib = 0.0;  ///< the process's peak resident memory
  int threads = 1;
  ExitCode exit_code = ExitCode::ok;
  struct Mark {
    std::int64_t step;
    double time_s, wall_s;
  };
  std::vector<Mark> timing;  ///< wall time since the start every RunOptions::timing_every steps, and at the end
};

struct MILLSIM_API RunOptions {
  std::filesystem::path output_dir;  ///< empty: the scenario's output.dir
  int threads = 0;                   ///< 0: OpenMP's default (OMP_NUM_THREADS)
  bool progress = false;             ///< a live progress line (for terminals)
  bool progress_lines = false;       ///< a progress line per 5 % of the steps, 10 s apart at least (log files)
  std::ostream* log = nullptr;       ///< progress and messages
  std::int64_t timing_every = 10000; ///< steps between the wall-time marks of summary.json
};

/// Runs a loaded scenario end to end, writing scenario.resolved.yaml, run.yaml, summary.json,
/// checkpoints (output.checkpoint_every, output.checkpoint_every_wall) and what the recorders
/// write. NumericalError is caught and reported in the summary (ExitCode::numerical); SIGTERM and
/// SIGINT stop the run after the step in progress with a checkpoint (status interrupted,
/// ExitCode::interrupted). A scenario made ready by resume_from_checkpoint continues its run folder.
MILLSIM_API RunSummary run_scenario(Scenario& scenario, const PluginRegistry& registry,
                                    const RunOptions& options);

/// Whether the run in `run_dir` finished: its summary.json says ok.
MILLSIM_API bool run_ok(const std::filesystem::path& run_dir);

/// Whether the run in `run_dir` was made from `scenario` as it resolves now: its
/// scenario.resolved.yaml holds the same tree (comments, which name files and overrides, aside).
MILLSIM_API bool resolves_as_before(const Scenario& scenario, const std::filesystem::path& run_dir);

/// A run folder's checkpoints (checkpoints/checkpoint_<step>.h5), the newest first.
MILLSIM_API std::vector<std::filesystem::path> checkpoint_files(const std::filesystem::path& run_dir);

/// Makes `scenario` (loaded as the run in `run_dir` was: same file, same overrides) resume that
/// run from its newest readable checkpoint: spheres, contacts, the plugins' and recorders'
/// states, the energy integrals and the wear outputs. Returns the checkpoint. Throws InputError
/// when the folder has none, none can be read, the scenario reads differently now, or a library
/// that computes it differs from the one its run.yaml records (millsim/app/run/provenance.hpp).
MILLSIM_API std::filesystem::path resume_from_checkpoint(Scenario& scenario, const std::filesystem::path& run_dir,
                                                         const PluginRegistry& registry);

/// What differs between the libraries the run in `run_dir` records (run.yaml) and those that
/// would compute `scenario` now, one line each; empty when the same.
MILLSIM_API std::vector<std::string> libraries_changed_since(const Scenario& scenario, const PluginRegistry& registry,
                                                             const std::filesystem::path& run_dir);

MILLSIM_API void write_summary_json(const std::filesystem::path& file, const RunSummary& summary);

/// Writes every sphere's state (id, x, v, w, force, torque, radius, mass) as CSV, e.g. the state
/// at a numerical failure, for inspection.
MILLSIM_API void write_sphere_state_csv(const std::filesystem::path& file, const Scene& scene);

}  // namespace millsim
