// `millsim run`: a scenario, a wear study or a sweep (by the file's top-level keys:
// files/yaml_file.hpp's input_kind), or `--resume RUN` of an interrupted run.
#include "cli.hpp"

#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/run/run.hpp>
#include <millsim/app/study/wear_study.hpp>
#include <millsim/app/sweep/shell.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/error.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

namespace millsim::cli {

namespace {

namespace fs = std::filesystem;

struct RunArguments {
  std::string scenario, output_dir, resume_dir;
  std::vector<std::string> overrides, plugin_folders;
  int threads = 0;
  bool quiet = false;
  int stop_after_steps = -1;     // a study: stop after this many finished steps
  int jobs = 1;                  // a sweep: variants at a time
  std::string variant;           // a sweep: run this variant only (the pool's child, a Slurm task)
  bool prerequisites_only = false;
  bool slurm = false, emit_only = false;
  std::vector<std::string> sbatch_options;
};

/// A study file: the wear study's steps (docs/wear-study.md), then its report and plots.
ExitCode run_study(const RunArguments& a, PluginRegistry& registry) {
  const WearStudy study = read_wear_study(a.scenario, a.overrides, registry);
  StudyOptions options;
  options.output_dir = a.output_dir;
  options.threads = a.threads;
  options.log = a.quiet ? nullptr : &std::cout;
  options.stop_after_steps = a.stop_after_steps;
  const fs::path out = run_wear_study(study, registry, options);
  if (a.stop_after_steps < 0) run_plot_script("plot_study.py", shell_quote(out.string()));
  return ExitCode::ok;
}

/// A sweep file (docs/sweeps.md): the local pool, one variant (a pool's child or a Slurm task),
/// the prerequisites alone, or the Slurm job scripts.
ExitCode run_sweep_file(const RunArguments& a, PluginRegistry& registry) {
  registry.set_log(nullptr);  // every variant is loaded to check it: its plugin choices are in its own log
  const Sweep sweep = read_sweep(a.scenario, a.overrides, registry);
  SweepOptions options;
  options.output_dir = a.output_dir;
  options.jobs = a.jobs;
  const int cores = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  options.threads = a.threads > 0 ? a.threads : std::max(1, cores / std::max(1, a.jobs));
  options.log = a.quiet ? nullptr : &std::cout;
  options.sweep_overrides = a.overrides;
  options.executable = fs::canonical("/proc/self/exe");
  for (const std::string& folder : a.plugin_folders) options.plugin_folders.emplace_back(folder);
  if (!a.variant.empty()) return run_sweep_variant(sweep, a.variant, registry, options);
  if (a.prerequisites_only) {
    validate_variants(sweep, registry);
    run_sweep_prerequisites(sweep, registry, options);
    return ExitCode::ok;
  }
  if (a.slurm) {
    SlurmOptions slurm;
    slurm.emit_only = a.emit_only;
    slurm.sbatch_options = a.sbatch_options;
    for (const std::string& line : submit_sweep_to_slurm(sweep, registry, options, slurm)) std::cout << line << "\n";
    return ExitCode::ok;
  }
  const ExitCode code = run_sweep(sweep, registry, options);
  run_plot_script("plot_sweep.py", shell_quote(sweep_output_dir(sweep, options).string()), "sweep");
  return code;
}

/// `--resume RUN`: the scenario and overrides of RUN/run.yaml, loaded from the working folder
/// the run started in with the plugin folders it had, continued from RUN's newest checkpoint.
Scenario scenario_to_resume(const std::string& run_dir, PluginRegistry& registry, std::string& output_dir) {
  const fs::path dir = fs::absolute(run_dir), record = dir / "run.yaml";
  if (!fs::exists(record))
    throw InputError(record.string() + ": not found: --resume takes a run's output folder (a run writes run.yaml there)");
  YAML::Node run;
  try {
    run = YAML::LoadFile(record.string());
  } catch (const YAML::Exception& e) {
    throw InputError(record.string() + ": " + e.what());
  }
  const fs::path working = run["working_dir"].as<std::string>("");
  if (!working.empty() && fs::current_path() != working) {
    if (!fs::is_directory(working))
      throw InputError(record.string() + ": the run started in " + working.string() + ", which is gone");
    fs::current_path(working);
  }
  Scenario scenario = load_scenario(run["scenario"].as<std::string>(""), run["set"].as<std::vector<std::string>>(), registry);
  const fs::path checkpoint = resume_from_checkpoint(scenario, dir, registry);
  std::cout << "resuming " << dir.string() << " from " << checkpoint.filename().string() << " (t = " << scenario.scene.time
            << " s)" << std::endl;  // in a log even if the run is killed
  output_dir = dir.string();
  return scenario;
}

/// The plugins a run to resume had: millsim's own folder and the folders its run.yaml records
/// (its --plugin-path, MILLSIM_PLUGIN_PATH and scenario's plugins.paths then), in place of the
/// environment's now, which may hold another build of the same plugin; then `extra`. A run.yaml
/// without the record (an older millsim's) gets the default folders.
void load_resume_plugins(PluginRegistry& registry, const std::string& run_dir, const std::vector<std::string>& extra) {
  YAML::Node recorded;
  try {
    recorded = YAML::LoadFile((fs::path(run_dir) / "run.yaml").string())["plugin_path"];
  } catch (const YAML::Exception&) {
  }
  if (!recorded.IsDefined() || !recorded.IsSequence()) return load_default_plugins(registry, extra);
  registry.load_folder(PluginRegistry::default_search_path().front());
  for (const YAML::Node& folder : recorded) registry.load_folder(folder.as<std::string>());
  for (const std::string& folder : extra) registry.load_folder(folder);
}

/// A scenario (or the run to resume) run to its end; its summary's code.
ExitCode run_one_scenario(const RunArguments& a, PluginRegistry& registry) {
  std::string output_dir = a.output_dir;
  Scenario scenario = a.resume_dir.empty() ? load_scenario(a.scenario, a.overrides, registry)
                                           : scenario_to_resume(a.resume_dir, registry, output_dir);
  const bool terminal = isatty(STDOUT_FILENO) != 0;
  RunOptions options;
  options.output_dir = output_dir;
  options.threads = a.threads;
  options.progress = terminal && !a.quiet;
  options.progress_lines = !terminal && !a.quiet;  // a log file gets a line per 5 %
  options.log = &std::cout;
  if (!a.quiet) {
    std::cout << "running " << scenario.name << ": " << scenario.scene.spheres.size() << " spheres, "
              << scenario.scene.facet_count() << " facets, " << scenario.time.steps(scenario.scene.time) << " steps\n";
    print_derived(scenario.scene);
  }
  const RunSummary summary = run_scenario(scenario, registry, options);
  const std::string out = (output_dir.empty() ? scenario.output_dir.string() : output_dir);
  if (summary.exit_code == ExitCode::numerical) std::cerr << "millsim: numerical failure: " << summary.message << "\n";
  else if (summary.exit_code == ExitCode::interrupted) std::cerr << "millsim: " << summary.message << "\n";
  else if (!a.quiet)
    std::cout << "done: " << summary.steps << " steps in " << summary.wall_s << " s ("
              << summary.particle_steps_per_s << " particle-steps/s); output in " << out << "\n";
  return summary.exit_code;
}

ExitCode run(const RunArguments& a) {
  PluginRegistry registry;
  if (!a.quiet) registry.set_log(&std::cout);
  if (a.resume_dir.empty()) load_default_plugins(registry, a.plugin_folders);
  else load_resume_plugins(registry, a.resume_dir, a.plugin_folders);
  if (a.resume_dir.empty()) {
    if (a.scenario.empty()) throw InputError("run: a scenario file, or --resume RUN_DIR, is required");
    switch (input_kind(a.scenario)) {
      case InputKind::sweep: return run_sweep_file(a, registry);
      case InputKind::wear_study: return run_study(a, registry);
      case InputKind::scenario: break;
    }
  }
  return run_one_scenario(a, registry);
}

/// The options of a sweep file's run (docs/sweeps.md).
void add_sweep_options(CLI::App* run, RunArguments& a) {
  run->add_option("-j,--jobs", a.jobs, "a sweep: variants run at a time (default 1; threads per variant: --threads, "
                                       "default cores / jobs)")
      ->check(CLI::PositiveNumber);
  run->add_option("--variant", a.variant, "a sweep: run only this variant (by name), in this process");
  run->add_flag("--prerequisites-only", a.prerequisites_only, "a sweep: run only the base run its variants continue");
  auto* slurm = run->add_flag("--slurm", a.slurm, "a sweep: write the Slurm job scripts to OUT/slurm/ and submit them");
  run->add_flag("--emit-only", a.emit_only, "with --slurm: write the scripts, do not submit")->needs(slurm);
  run->add_option("--sbatch", a.sbatch_options, "with --slurm: an sbatch option, e.g. --sbatch=--partition=long (repeatable)")
      ->needs(slurm)
      ->allow_extra_args(false);
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArguments>();
  auto* run_app = app.add_subcommand("run", "run a scenario, a study (a file with a `study:` block) or a sweep and write its outputs");
  auto* scenario_file = add_scenario_argument(run_app, a->scenario, true);
  auto* resume = run_app->add_option("--resume", a->resume_dir, "go on with the run in this output folder from its newest "
                                                                "checkpoint (the scenario and overrides it was started "
                                                                "with, from its run.yaml)")
                     ->excludes(scenario_file)
                     ->check(CLI::ExistingDirectory);
  run_app->add_option("-o,--output", a->output_dir, "output folder (default: the scenario's output.dir)")->excludes(resume);
  add_set_option(run_app, a->overrides)->excludes(resume);
  run_app->add_option("--threads", a->threads, "number of threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::PositiveNumber);
  add_plugin_path_option(run_app, a->plugin_folders);
  run_app->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
  run_app->add_option("--stop-after-steps", a->stop_after_steps, "a study: stop after this many finished steps (a rerun goes on)")
      ->check(CLI::NonNegativeNumber);
  add_sweep_options(run_app, *a);
  return {run_app, [a] { return run(*a); }};
}

}  // namespace millsim::cli
