// The `millsim` command line: run, check, timestep, mesh, report, wear and plugins.
#include <millsim/io/meshes.hpp>
#include <millsim/registry.hpp>
#include <millsim/app/liner.hpp>
#include <millsim/app/liner_update.hpp>
#include <millsim/app/real_wear.hpp>
#include <millsim/app/report.hpp>
#include <millsim/app/run.hpp>
#include <millsim/app/scenario_file.hpp>
#include <millsim/app/shell.hpp>
#include <millsim/app/sweep.hpp>
#include <millsim/scenario.hpp>
#include <millsim/simulation.hpp>
#include <millsim/app/timestep.hpp>
#include <millsim/app/wear_report.hpp>
#include <millsim/app/wear_study.hpp>
#include <millsim/version.hpp>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <numeric>

namespace {

using namespace millsim;
namespace fs = std::filesystem;

constexpr int exit_ok = 0;
constexpr int exit_other = 1;
constexpr int exit_input = 2;
constexpr int exit_numerical = 3;
constexpr int exit_interrupted = 4;

void load_default_plugins(PluginRegistry& registry, const std::vector<std::string>& extra_folders) {
  for (const auto& folder : PluginRegistry::default_search_path()) registry.load_folder(folder);
  for (const auto& folder : extra_folders) registry.load_folder(folder);
}

struct Options {
  std::string scenario;
  std::string output_dir;
  std::vector<std::string> overrides;
  std::vector<std::string> plugin_folders;
  int threads = 0;
  std::string kind;
  bool markdown = false;
  bool quiet = false;
  double energy_budget = 0.0;  // 0: the scenario's
  double impact_speed = 0.0;
  std::string mesh_name;
  std::string output_file;  // mesh, real-wear: the file to write
  std::string run_dir;
  std::string resume_dir;
  ReportOptions report;
  std::string report_output;
  std::string measured_profiles;
  bool no_plots = false;
  std::string earlier_profile, later_profile;
  double hours = 0.0;
  int plates = 36, segments = 35;
  int stop_after_steps = -1;
  int jobs = 1;                  // a sweep: variants at a time
  std::string variant;           // a sweep: run this variant only (the pool's child, a Slurm task)
  bool prerequisites_only = false;
  bool slurm = false, emit_only = false;
  std::vector<std::string> sbatch_options;
};

/// Runs tools/<folder>/<script> (installed or in the source tree) with Debian's python3, where
/// python3-matplotlib installs (tools/install-deps.sh --docs), before any other on PATH.
void run_plot_script(const std::string& script, const std::string& arguments, const std::string& folder = "wear") {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path exe = fs::canonical("/proc/self/exe", error);
  fs::path found;
  for (const fs::path& candidate : {exe.parent_path().parent_path() / "share/millsim/tools" / script,
                                    fs::path(MILLSIM_SOURCE_DIR) / "tools" / folder / script})
    if (found.empty() && fs::exists(candidate)) found = candidate;
  if (found.empty()) {
    std::cout << "note: " << script << " not found: no plots\n";
    return;
  }
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " + shell_quote(found.string()) + " " + arguments;
  if (std::system(command.c_str()) != 0)
    std::cout << "note: the plots failed (they need python3-matplotlib: tools/install-deps.sh --docs); the tables are written\n";
}

/// The numbers a scene builder derived (a mill's mean diameter, rpm, balls), one per line.
void print_derived(const Scene& scene) {
  for (const auto& [key, value] : scene.derived) std::cout << "  " << key << " = " << value << "\n";
}

int command_check(const Options& o) {
  PluginRegistry registry;
  load_default_plugins(registry, o.plugin_folders);
  if (is_sweep_file(o.scenario)) {
    const Sweep sweep = read_sweep(o.scenario, o.overrides, registry);
    std::vector<std::string> notes;
    validate_variants(sweep, registry, &notes);
    std::cout << o.scenario << ": ok (sweep " << sweep.name << ", " << sweep.variants.size() << " variants, every one valid)\n";
    for (const SweepVariant& v : sweep.variants) std::cout << "  " << v.name << "\n";
    for (const std::string& note : notes) std::cout << "  note: " << note << "\n";
    return exit_ok;
  }
  if (is_study_file(o.scenario)) {
    const WearStudy study = read_wear_study(o.scenario, o.overrides, registry);
    std::cout << o.scenario << ": ok (wear study " << study.name << ", " << study.steps.size() - 1 << " steps from "
              << study.steps.front() << " to " << study.steps.back() << " h)\n";
    return exit_ok;
  }
  Scenario scenario = load_scenario(o.scenario, o.overrides, registry);
  std::cout << o.scenario << ": ok (" << scenario.scene.spheres.size() << " spheres, "
            << scenario.scene.facet_count() << " facets, " << scenario.scene.planes.size() << " planes, "
            << scenario.time.steps(scenario.scene.time) << " steps of " << scenario.time.dt << " s)\n";
  print_derived(scenario.scene);
  return exit_ok;
}

/// A study file: the wear study's steps (docs/wear-study.md), then its report and plots.
int command_run_study(const Options& o, PluginRegistry& registry) {
  const WearStudy study = read_wear_study(o.scenario, o.overrides, registry);
  StudyOptions options;
  options.output_dir = o.output_dir;
  options.threads = o.threads;
  options.log = o.quiet ? nullptr : &std::cout;
  options.stop_after_steps = o.stop_after_steps;
  const std::filesystem::path out = run_wear_study(study, registry, options);
  if (o.stop_after_steps < 0) run_plot_script("plot_study.py", shell_quote(out.string()));
  return exit_ok;
}

/// A sweep file (docs/sweeps.md): the local pool, one variant (a pool's child or a Slurm task),
/// the prerequisites alone, or the Slurm job scripts.
int command_run_sweep(const Options& o, PluginRegistry& registry) {
  registry.set_log(nullptr);  // every variant is loaded to check it: its plugin choices are in its own log
  const Sweep sweep = read_sweep(o.scenario, o.overrides, registry);
  SweepOptions options;
  options.output_dir = o.output_dir;
  options.jobs = o.jobs;
  const int cores = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  options.threads = o.threads > 0 ? o.threads : std::max(1, cores / std::max(1, o.jobs));
  options.log = o.quiet ? nullptr : &std::cout;
  options.sweep_overrides = o.overrides;
  options.executable = std::filesystem::canonical("/proc/self/exe");
  for (const std::string& folder : o.plugin_folders) options.plugin_folders.emplace_back(folder);
  if (!o.variant.empty()) return run_sweep_variant(sweep, o.variant, registry, options);
  if (o.prerequisites_only) {
    validate_variants(sweep, registry);
    run_sweep_prerequisites(sweep, registry, options);
    return exit_ok;
  }
  if (o.slurm) {
    SlurmOptions slurm;
    slurm.emit_only = o.emit_only;
    slurm.sbatch_options = o.sbatch_options;
    for (const std::string& line : submit_sweep_to_slurm(sweep, registry, options, slurm)) std::cout << line << "\n";
    return exit_ok;
  }
  const int exit_code = run_sweep(sweep, registry, options);
  run_plot_script("plot_sweep.py", shell_quote(sweep_output_dir(sweep, options).string()), "sweep");
  return exit_code;
}

/// `--resume RUN`: the scenario and overrides of RUN/run.yaml, loaded from the working folder
/// the run started in, continued from RUN's newest checkpoint.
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
  const fs::path checkpoint = resume_from_checkpoint(scenario, dir);
  std::cout << "resuming " << dir.string() << " from " << checkpoint.filename().string() << " (t = " << scenario.scene.time
            << " s)" << std::endl;  // in a log even if the run is killed
  output_dir = dir.string();
  return scenario;
}

int command_run(const Options& o) {
  PluginRegistry registry;
  const bool terminal = isatty(STDOUT_FILENO) != 0;
  if (!o.quiet) registry.set_log(&std::cout);
  load_default_plugins(registry, o.plugin_folders);
  std::string output_dir = o.output_dir;
  if (o.resume_dir.empty()) {
    if (o.scenario.empty()) throw InputError("run: a scenario file, or --resume RUN_DIR, is required");
    if (is_sweep_file(o.scenario)) return command_run_sweep(o, registry);
    if (is_study_file(o.scenario)) return command_run_study(o, registry);
  }
  Scenario scenario = o.resume_dir.empty() ? load_scenario(o.scenario, o.overrides, registry)
                                           : scenario_to_resume(o.resume_dir, registry, output_dir);
  RunOptions options;
  options.output_dir = output_dir;
  options.threads = o.threads;
  options.progress = terminal && !o.quiet;
  options.progress_lines = !terminal && !o.quiet;  // a log file gets a line per 5 %
  options.log = &std::cout;
  if (!o.quiet)
    std::cout << "running " << scenario.name << ": " << scenario.scene.spheres.size() << " spheres, "
              << scenario.scene.facet_count() << " facets, " << scenario.time.steps(scenario.scene.time) << " steps\n";
  if (!o.quiet) print_derived(scenario.scene);
  RunSummary summary = run_scenario(scenario, registry, options);
  const std::string out = (output_dir.empty() ? scenario.output_dir.string() : output_dir);
  if (summary.exit_code == exit_numerical) {
    std::cerr << "millsim: numerical failure: " << summary.message << "\n";
    return exit_numerical;
  }
  if (summary.exit_code == exit_interrupted) {
    std::cerr << "millsim: " << summary.message << "\n";
    return exit_interrupted;
  }
  if (!o.quiet)
    std::cout << "done: " << summary.steps << " steps in " << summary.wall_s << " s ("
              << summary.particle_steps_per_s << " particle-steps/s); output in " << out << "\n";
  return exit_ok;
}

/// Writes a scenario's mesh (a built liner, say) to STL or VTK for CAD tools and ParaView.
int command_mesh(const Options& o) {
  PluginRegistry registry;
  load_default_plugins(registry, o.plugin_folders);
  Scenario scenario = load_scenario(o.scenario, o.overrides, registry);
  const auto& meshes = scenario.scene.meshes;
  std::string names;
  for (const Mesh& mesh : meshes) names += (names.empty() ? "" : ", ") + mesh.name;
  if (meshes.empty()) throw InputError(o.scenario + ": the scenario has no mesh");
  const Mesh* chosen = o.mesh_name.empty() && meshes.size() == 1 ? &meshes.front() : nullptr;
  for (const Mesh& mesh : meshes)
    if (mesh.name == o.mesh_name) chosen = &mesh;
  if (chosen == nullptr)
    throw InputError(o.mesh_name.empty() ? "the scenario has several meshes: choose one with --name (" + names + ")"
                                         : "no mesh named '" + o.mesh_name + "' (the scenario has: " + names + ")");
  const std::filesystem::path file = o.output_file;
  if (file.extension() == ".stl") write_stl(*chosen, file);
  else if (file.extension() == ".vtp") write_vtp(*chosen, file);
  else throw InputError(o.output_file + ": the file name must end in .stl or .vtp");
  std::cout << "wrote mesh '" << chosen->name << "' (" << chosen->facets() << " facets, its own frame) to " << o.output_file
            << "\n";
  return exit_ok;
}

/// Steady state, window averages, density and shoulder/toe of a finished run (docs/report.md).
int command_report(Options& o) {
  if (std::filesystem::exists(std::filesystem::path(o.run_dir) / "sweep_info.yaml")) {
    for (const std::string& line : report_sweep(o.run_dir)) std::cout << line << "\n";
    run_plot_script("plot_sweep.py", shell_quote(o.run_dir), "sweep");
    return exit_ok;
  }
  if (std::filesystem::exists(std::filesystem::path(o.run_dir) / "study_info.yaml")) {
    for (const std::string& line : report_wear_study(o.run_dir)) std::cout << line << "\n";
    run_plot_script("plot_study.py", shell_quote(o.run_dir));
    return exit_ok;
  }
  o.report.output = o.report_output;
  const Report r = make_report(o.run_dir, o.report);
  std::cout << "window " << r.window_start << "-" << r.window_end << " s, " << r.samples << " samples";
  if (r.steady.found) std::cout << " (steady state from " << r.steady.start << " s)";
  std::cout << "\n";
  for (const char* name : {"drive_avg_W", "dissipation_avg_W", "artificial_avg_W"}) {
    auto it = r.power.find(name);
    if (it != r.power.end()) std::cout << "  " << name << " = " << it->second.mean << " +- " << it->second.error << "\n";
  }
  std::cout << "  artificial power " << r.artificial_pct.mean << " +- " << r.artificial_pct.error << " %\n";
  if (r.has_density)
    std::cout << "  shoulder " << r.angles.shoulder_deg << " deg, toe " << r.angles.toe_deg << " deg\n";
  for (const std::string& note : r.notes) std::cout << "  note: " << note << "\n";
  std::cout << "wrote " << (r.output / "report.json").string() << " and report.md\n";
  return exit_ok;
}

/// Master plate, spread and convergence of a run's wear outputs, and their plots (docs/wear.md).
int command_wear(const Options& o) {
  const WearReport r = make_wear_report(o.run_dir, o.report_output, o.measured_profiles);
  for (const std::string& line : r.lines) std::cout << "  " << line << "\n";
  std::cout << "wrote " << (r.output / "master_plate.csv").string() << ", master_plate.h5 and convergence.csv\n";
  if (o.no_plots) return exit_ok;
  std::string arguments = shell_quote(r.output.string());
  if (!o.measured_profiles.empty()) arguments += " --measured " + shell_quote((r.output / "measured_loss.csv").string());
  run_plot_script("plot_wear.py", arguments);
  return exit_ok;
}

/// Real height loss per segment between two measured plate profiles (docs/wear.md).
int command_real_wear(const Options& o) {
  const RealWear w = real_wear(read_profile_csv(o.earlier_profile), read_profile_csv(o.later_profile), o.plates,
                               o.segments, o.hours);
  const double sector = 2.0 * std::numbers::pi / o.plates;
  std::ofstream out(o.output_file);
  out << "# real wear from " << o.earlier_profile << " to " << o.later_profile << " over " << o.hours
      << " h (docs/wear.md#real-wear-from-measured-profiles)\n"
      << std::setprecision(10) << "segment,angle_deg,x_nominal_mm,loss_mm,rate_m_s\n";
  for (std::size_t s = 0; s < w.loss.size(); ++s)
    out << s << ',' << w.angle[s] * 180.0 / std::numbers::pi << ',' << nominal_plate_x_mm(w.angle[s], sector) << ','
        << 1e3 * w.loss[s] << ',' << w.rate[s] << '\n';
  if (!out) throw std::runtime_error("cannot write " + o.output_file);
  const auto peak = std::max_element(w.loss.begin(), w.loss.end()) - w.loss.begin();
  const double mean = std::accumulate(w.loss.begin(), w.loss.end(), 0.0) / static_cast<double>(w.loss.size());
  std::cout << "mean loss " << 1e3 * mean << " mm, largest " << 1e3 * w.loss[peak] << " mm at x = "
            << nominal_plate_x_mm(w.angle[peak], sector) << " mm; wrote " << o.output_file << "\n";
  return exit_ok;
}

int command_timestep(const Options& o) {
  PluginRegistry registry;
  load_default_plugins(registry, o.plugin_folders);
  Scenario scenario = load_scenario(o.scenario, o.overrides, registry);
  const double budget = o.energy_budget > 0.0 ? o.energy_budget : scenario.time.energy_budget;
  const double speed = o.impact_speed > 0.0 ? o.impact_speed : scenario.time.impact_speed;
  const TimestepAdvice advice = advise_timestep(scenario, registry, budget, speed);
  print_advice(std::cout, advice);
  if (!scenario.time.dt_auto)
    std::cout << "the scenario's dt " << scenario.time.dt << " s is " << scenario.time.dt / advice.dt
              << " x the recommended dt\n";
  return exit_ok;
}

int command_plugins(const Options& o) {
  PluginRegistry registry;
  load_default_plugins(registry, o.plugin_folders);
  std::vector<PluginKind> kinds = all_plugin_kinds();
  if (!o.kind.empty()) {
    auto kind = plugin_kind_from_string(o.kind);
    if (!kind && (kind = plugin_kind_from_old_spelling(o.kind)))
      std::cerr << "note: plugin kind '" << o.kind << "' is now called '" << to_string(*kind) << "'\n";
    if (!kind) {
      std::string valid;
      for (auto k : all_plugin_kinds()) valid += (valid.empty() ? "" : ", ") + std::string(to_string(k));
      throw InputError("--kind " + o.kind + ": unknown plugin kind; valid kinds: " + valid);
    }
    kinds = {*kind};
  }
  print_plugins(std::cout, registry, kinds, o.markdown);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"millsim - discrete element simulation of tumbling ball mills"};
  app.set_version_flag("--version", std::string("millsim ") + MILLSIM_VERSION);
  app.require_subcommand(1);
  Options o;

  auto* run = app.add_subcommand("run", "run a scenario or a study (a file with a `study:` block) and write its outputs");
  auto* scenario_file = run->add_option("scenario", o.scenario, "scenario YAML file")->check(CLI::ExistingFile);
  auto* resume = run->add_option("--resume", o.resume_dir, "go on with the run in this output folder from its newest "
                                                          "checkpoint (the scenario and overrides it was started "
                                                          "with, from its run.yaml)")
                     ->excludes(scenario_file)
                     ->check(CLI::ExistingDirectory);
  run->add_option("-o,--output", o.output_dir, "output folder (default: the scenario's output.dir)")->excludes(resume);
  run->add_option("--set", o.overrides, "override a scenario key: a.b.c=value (repeatable)")->excludes(resume);
  run->add_option("--threads", o.threads, "number of threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::PositiveNumber);
  run->add_option("--plugin-path", o.plugin_folders, "extra plugin folder (repeatable)");
  run->add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  run->add_option("--stop-after-steps", o.stop_after_steps, "a study: stop after this many finished steps (a rerun goes on)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("-j,--jobs", o.jobs, "a sweep: variants run at a time (default 1; threads per variant: --threads, "
                                       "default cores / jobs)")
      ->check(CLI::PositiveNumber);
  run->add_option("--variant", o.variant, "a sweep: run only this variant (by name), in this process");
  run->add_flag("--prerequisites-only", o.prerequisites_only, "a sweep: run only the base run its variants continue");
  auto* slurm = run->add_flag("--slurm", o.slurm, "a sweep: write the Slurm job scripts to OUT/slurm/ and submit them");
  run->add_flag("--emit-only", o.emit_only, "with --slurm: write the scripts, do not submit")->needs(slurm);
  run->add_option("--sbatch", o.sbatch_options, "with --slurm: an sbatch option, e.g. --sbatch=--partition=long (repeatable)")
      ->needs(slurm)
      ->allow_extra_args(false);

  auto* check = app.add_subcommand("check", "validate a scenario without running it (exit 0 if valid, 2 if not)");
  check->add_option("scenario", o.scenario, "scenario YAML file")->required()->check(CLI::ExistingFile);
  check->add_option("--set", o.overrides, "override a scenario key: a.b.c=value (repeatable)");
  check->add_option("--plugin-path", o.plugin_folders, "extra plugin folder (repeatable)");

  auto* timestep = app.add_subcommand("timestep", "advise a time step for a scenario's materials and contact law");
  timestep->add_option("scenario", o.scenario, "scenario YAML file")->required()->check(CLI::ExistingFile);
  timestep->add_option("--set", o.overrides, "override a scenario key: a.b.c=value (repeatable)");
  timestep->add_option("--energy-budget", o.energy_budget, "artificial energy fraction allowed (default: "
                                                         "the scenario's time.energy_budget, 0.01)")
      ->check(CLI::Range(1e-9, 0.999));
  timestep->add_option("--impact-speed", o.impact_speed, "impact speed for the overlap estimate, m/s (default 5)")
      ->check(CLI::PositiveNumber);
  timestep->add_option("--plugin-path", o.plugin_folders, "extra plugin folder (repeatable)");

  auto* mesh = app.add_subcommand("mesh", "write a scenario's mesh (a built liner) to STL or VTK (.vtp, with plate, "
                                           "segment, row and area per facet)");
  mesh->add_option("scenario", o.scenario, "scenario YAML file")->required()->check(CLI::ExistingFile);
  mesh->add_option("-o,--output", o.output_file, "output file, .stl or .vtp")->required();
  mesh->add_option("--name", o.mesh_name, "which mesh (needed when the scenario has several)");
  mesh->add_option("--set", o.overrides, "override a scenario key: a.b.c=value (repeatable)");
  mesh->add_option("--plugin-path", o.plugin_folders, "extra plugin folder (repeatable)");

  auto* report = app.add_subcommand("report", "steady state, window averages with standard errors, artificial power, "
                                               "position density, limit contour, shoulder and toe of a run");
  report->add_option("run_dir", o.run_dir, "a run's or a study's output folder")->required()->check(CLI::ExistingDirectory);
  report->add_option("--from", o.report.from, "window start, s (default: the detected steady state)")
      ->check(CLI::NonNegativeNumber);
  report->add_option("--to", o.report.to, "window end, s (default: the run's end)")->check(CLI::NonNegativeNumber);
  report->add_option("--band", o.report.band, "width of the band just inside the lifter tips where shoulder and toe "
                                              "are read, m (default: 5 % of the shell radius)")
      ->check(CLI::NonNegativeNumber);
  report->add_option("-o,--output", o.report_output, "output folder (default: RUN_DIR/report)");

  auto* wear = app.add_subcommand("wear", "master plate of a run's wear rates (every plate and axial stripe averaged, "
                                           "with spread), convergence per rotation, CSV, HDF5 and PNG plots");
  wear->add_option("run_dir", o.run_dir, "a run's output folder (with wear.h5)")->required()->check(CLI::ExistingDirectory);
  wear->add_option("-o,--output", o.report_output, "output folder (default: RUN_DIR/wear)");
  wear->add_option("--measured", o.measured_profiles,
                   "measured profiles CSV (e.g. scenarios/industrial-wear/data/duolift_5p8m_profiles.csv): the plots "
                   "show the height loss between its 2383 h and 7060 h profiles beside the rates")
      ->check(CLI::ExistingFile);
  wear->add_flag("--no-plots", o.no_plots, "tables only");

  auto* real = app.add_subcommand("real-wear", "real height loss per segment between two measured plate profiles "
                                              "(the earlier one cut in equal segments, projected along its normals)");
  real->add_option("earlier", o.earlier_profile, "earlier plate profile (angle_deg,radius_m)")->required()->check(CLI::ExistingFile);
  real->add_option("later", o.later_profile, "later plate profile")->required()->check(CLI::ExistingFile);
  real->add_option("--hours", o.hours, "operating hours between them")->required()->check(CLI::PositiveNumber);
  real->add_option("--plates", o.plates, "plates per ring (default 36)")->check(CLI::PositiveNumber);
  real->add_option("--segments", o.segments, "equal segments per plate, as the 1D mesh (default 35)")->check(CLI::PositiveNumber);
  real->add_option("-o,--output", o.output_file, "CSV to write")->required();

  auto* plugins = app.add_subcommand("plugins", "list the available plugins and their parameters");
  plugins->add_option("--kind", o.kind, "only this kind: detector, contact, wear, smoother, recorder");
  plugins->add_flag("--markdown", o.markdown, "print the reference in Markdown (docs/plugins.md)");
  plugins->add_option("--plugin-path", o.plugin_folders, "extra plugin folder (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_input;
  }

  try {
    if (*run) return command_run(o);
    if (*check) return command_check(o);
    if (*plugins) return command_plugins(o);
    if (*timestep) return command_timestep(o);
    if (*mesh) return command_mesh(o);
    if (*report) return command_report(o);
    if (*wear) return command_wear(o);
    if (*real) return command_real_wear(o);
  } catch (const InputError& e) {
    std::cerr << "millsim: error:\n" << e.what() << "\n";
    return exit_input;
  } catch (const NumericalError& e) {
    std::cerr << "millsim: numerical failure: " << e.what() << "\n";
    return exit_numerical;
  } catch (const GeometryError& e) {  // a wear study's liner update: the steps' numbers, not the input, broke it
    std::cerr << "millsim: numerical failure: " << e.what() << "\n";
    return exit_numerical;
  } catch (const InterruptedError& e) {
    std::cerr << "millsim: " << e.what() << "\n";
    return exit_interrupted;
  } catch (const std::exception& e) {
    std::cerr << "millsim: " << e.what() << "\n";
    return exit_other;
  }
  return exit_other;
}
