#pragma once
/// Sweeps (docs/sweeps.md): a study file with a top-level `study:` block of type `sweep` that runs
/// a base scenario or a base study once per variant - a cartesian grid and/or a list of values of
/// any keys - on a local pool of processes or as a Slurm job array, resumable, with an index and a
/// comparison report. Run by `millsim run`, checked by `millsim check`, reported by `millsim report`.
#include <millsim/app/run/exit_code.hpp>
#include <millsim/export.hpp>
#include <millsim/registry.hpp>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

/// One variant: the base with `overrides` applied (after the sweep's own `set:` list).
struct MILLSIM_API SweepVariant {
  std::string name;                                        ///< its run folder's name, from its values
  std::vector<std::pair<std::string, YAML::Node>> values;  ///< swept key -> value, in the sweep file's order
  std::vector<std::string> overrides;                      ///< "key=value"
  std::vector<std::string> sources;                        ///< "file:line:col (variant NAME)" of each override
};

/// The base run whose final state every variant continues (`continue:`), run first when missing.
struct MILLSIM_API SweepContinuation {
  std::filesystem::path scenario;  ///< absolute
  double settle_s = 0.0;           ///< simulated seconds before the averaging window
  double record_s = 0.0;           ///< the averaging window
};

struct MILLSIM_API Sweep {
  std::filesystem::path file, dir;  ///< the sweep file and its folder (relative paths resolve here)
  std::string name;
  std::filesystem::path base;       ///< the base scenario or study file (absolute)
  bool base_is_study = false;
  std::vector<std::string> set, set_sources;  ///< the `set:` overrides of every variant
  std::optional<SweepContinuation> continuation;
  std::vector<std::string> keys;    ///< every swept key, in order of first appearance
  std::vector<SweepVariant> variants;
  double report_from_s = -1.0, report_to_s = -1.0;  ///< the averaging window (< 0: the report's default)
  std::vector<std::string> sbatch_options;          ///< Slurm: `slurm: {options: [...]}`
  YAML::Node resolved;                               ///< the sweep file after --set overrides, with defaults
};

/// Reads a sweep file and expands its variants: structure, names and keys are checked here (all
/// problems at once, InputError with file:line); the variants' scenarios by validate_variants().
MILLSIM_API Sweep read_sweep(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                             PluginRegistry& registry);

/// Whether a study file's `study.type` is `sweep`.
MILLSIM_API bool is_sweep_file(const std::filesystem::path& file);

/// Loads every variant's scenario (or study) as it would run: an InputError listing every
/// variant's problems, each message naming the variant. When the continued base has not run yet
/// its state is left out, and `notes` says so.
MILLSIM_API void validate_variants(const Sweep& sweep, PluginRegistry& registry, std::vector<std::string>* notes = nullptr);

struct MILLSIM_API SweepOptions {
  std::filesystem::path output_dir;  ///< empty: runs/<sweep name>
  int jobs = 1;                      ///< variants at a time (local pool)
  int threads = 1;                   ///< threads per variant
  std::ostream* log = nullptr;
  std::vector<std::string> sweep_overrides;  ///< the --set overrides of the sweep file (passed on to each variant)
  std::filesystem::path executable;          ///< the millsim binary the pool starts per variant
  std::vector<std::filesystem::path> plugin_folders;  ///< --plugin-path folders, passed on
};

/// The sweep's output folder for `options`.
MILLSIM_API std::filesystem::path sweep_output_dir(const Sweep& sweep, const SweepOptions& options);

/// Runs the continued base when it has not finished (in this process). Returns its state file.
MILLSIM_API std::filesystem::path run_sweep_prerequisites(const Sweep& sweep, PluginRegistry& registry,
                                                          const SweepOptions& options);

/// Runs one variant in this process unless it finished before with the same fingerprint; writes
/// its variant.json (status ok or failed, exit code, message, wall time, fingerprint). Returns the
/// exit code (ok also when skipped; input, numerical or other when it failed).
MILLSIM_API ExitCode run_sweep_variant(const Sweep& sweep, const std::string& variant, PluginRegistry& registry,
                                       const SweepOptions& options);

/// Validates, runs the prerequisites, then every unfinished variant as a child process
/// (`millsim run SWEEP --variant NAME`), `jobs` at a time, with a progress line; then the report.
/// Returns the sweep's exit code: ok when every variant is, numerical when one failed, interrupted
/// when none failed but one was interrupted on its own (its process sent SIGTERM or SIGINT: a rerun goes on).
MILLSIM_API ExitCode run_sweep(const Sweep& sweep, PluginRegistry& registry, const SweepOptions& options);

struct MILLSIM_API SlurmOptions {
  bool emit_only = false;                  ///< write the scripts, do not submit
  std::vector<std::string> sbatch_options;  ///< from the command line, after the file's
};

/// Writes the job scripts (prerequisite job, job array of the unfinished variants, report job) to
/// OUT/slurm/ and submits them with sbatch unless `emit_only`. Returns the lines to print.
MILLSIM_API std::vector<std::string> submit_sweep_to_slurm(const Sweep& sweep, PluginRegistry& registry,
                                                           const SweepOptions& options, const SlurmOptions& slurm);

/// What a variant's log says is left of the run it is in: its last progress line's ETA ("1h02m",
/// "12m53s", "51s") less the time since the log was last written, in seconds (>= 0); -1 when the
/// log has none. The sweep's ETA takes it for a running variant slower than the finished ones' mean.
MILLSIM_API double logged_eta_s(const std::filesystem::path& log);

/// The sweep's time left: the work left (what each running variant has left, and the finished
/// variants' mean for each waiting one) spread over the jobs, but never less than the longest
/// running variant's own time left (a job cannot share it).
MILLSIM_API double sweep_time_left(const std::vector<double>& running_left, std::size_t waiting, double mean_s, int jobs);

/// Writes the index (sweep.csv, sweep.h5), report.md and the per-variant figures from a sweep
/// folder's files. Returns the lines to print.
MILLSIM_API std::vector<std::string> report_sweep(const std::filesystem::path& output_dir);

}  // namespace millsim
