// The wear study's shared parts: its DEM runs (with their overrides, resumed where they stopped)
// and a run's master-plate rates and power.
#include "study_kit.hpp"

#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/report/report.hpp>
#include <millsim/app/run/run.hpp>
#include <millsim/error.hpp>
#include <millsim/io/csv.hpp>
#include <millsim/io/hdf5.hpp>

#include <iomanip>
#include <numeric>
#include <sstream>

namespace millsim::study {

std::string hours_text(double hours) {
  std::ostringstream out;
  out << std::setprecision(10) << hours << "h";
  return out.str();
}

std::string exact(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

bool run_finished(const fs::path& run_dir) {
  return fs::exists(run_dir / "final_state.h5") && fs::exists(run_dir / "wear.h5") && run_ok(run_dir);
}

double min_height_mm(const PlateSurface& plate) {
  double low = INFINITY;
  for (const Vec3& v : plate.vertices) low = std::min(low, plate.height(v));
  return 1e3 * low;
}

double positive_constant(const std::string& text, const fs::path& file, int line, const std::string& column,
                         const std::string& subject, const std::string& hint) {
  const double k = parse_csv_number(text, file, line, column);
  if (!(std::isfinite(k) && k > 0.0))
    throw InputError(file.string() + ":" + std::to_string(line) + ": " + subject + " is " + text + ", not a positive number" + hint);
  return k;
}

std::ostream& StudyRun::log() const {
  static std::ostringstream sink;
  return options.log ? *options.log : sink;
}

/// A DEM run of the study's scenario with `overrides`, unless it finished before with the same
/// resolved scenario and libraries.
bool StudyRun::ensure_run(const fs::path& run_dir, std::vector<std::string> overrides, const std::string& what) const {
  overrides.insert(overrides.begin(), study.scenario_overrides.begin(), study.scenario_overrides.end());
  const std::vector<std::string>& sources = study.scenario_override_sources;  // the study's own overrides follow: none
  Scenario scenario = load_scenario(study.scenario, overrides, registry, sources);
  if (run_finished(run_dir)) {
    const std::vector<std::string> changes = libraries_changed_since(scenario, registry, run_dir);
    const bool same_scenario = resolves_as_before(scenario, run_dir);
    if (same_scenario && changes.empty()) {
      log() << "study " << study.name << ": " << what << ": done before (" << run_dir.string() << ")\n";
      return false;
    }
    log() << "study " << study.name << ": " << what << ": running it again: "
          << (!changes.empty() ? library_change_text(changes)
                               : std::string("its scenario reads differently now"))
          << "\n";
  }
  const bool resuming = resumed(scenario, run_dir, what);
  if (!resuming) {
    fs::remove_all(run_dir);
    scenario = load_scenario(study.scenario, overrides, registry, sources);
  }
  log() << "study " << study.name << ": " << what << ": " << scenario.time.steps(scenario.scene.time) << " steps to "
        << scenario.time.end << " s in " << run_dir.string() << "\n";
  RunOptions run;
  run.output_dir = run_dir;
  run.threads = options.threads;
  run.progress_lines = options.progress_lines;
  run.log = options.log;
  RunSummary summary;
  try {
    summary = run_scenario(scenario, registry, run);
  } catch (const InputError& e) {
    if (!resuming) throw;
    log() << "study " << study.name << ": " << what << ": its checkpoint cannot be taken up (" << e.what()
          << "): starting afresh\n";
    fs::remove_all(run_dir);
    scenario = load_scenario(study.scenario, overrides, registry, sources);
    summary = run_scenario(scenario, registry, run);
  }
  if (summary.exit_code == ExitCode::interrupted) throw InterruptedError("study " + study.name + ": " + what + " " + summary.message);
  if (summary.exit_code != ExitCode::ok)
    throw NumericalError(what + " failed (" + run_dir.string() + "): " + summary.message);
  return true;
}

/// Whether the run in `run_dir` goes on from a checkpoint (an interrupted or killed run of
/// the same scenario); otherwise it starts afresh.
bool StudyRun::resumed(Scenario& scenario, const fs::path& run_dir, const std::string& what) const {
  if (checkpoint_files(run_dir).empty()) return false;
  try {
    const fs::path checkpoint = resume_from_checkpoint(scenario, run_dir, registry);
    log() << "study " << study.name << ": " << what << ": resuming from " << checkpoint.string() << "\n";
    return true;
  } catch (const InputError& e) {
    log() << "study " << study.name << ": " << what << ": starting afresh (" << e.what() << ")\n";
    return false;
  }
}

/// Overrides for a run that continues `state` on another liner, recording after `settle` rotations.
std::vector<std::string> StudyRun::continued(const fs::path& state, double start_s, const std::string& liner) const {
  std::vector<std::string> o = recording(start_s + (study.settle_rotations + study.record_rotations) * mill.period_s,
                                         start_s + study.settle_rotations * mill.period_s);
  o.push_back("initial_state={file: '" + fs::absolute(state).string() + "', plugin_state: drop}");
  o.push_back("bodies." + std::to_string(mill.body) + ".liner" + liner);
  return o;
}

std::vector<std::string> StudyRun::from_rest() const {
  return recording((study.first_rotations + study.record_rotations) * mill.period_s, study.first_rotations * mill.period_s);
}

/// The run ends at `end_s`; every wear model records from `record_from_s`.
std::vector<std::string> StudyRun::recording(double end_s, double record_from_s) const {
  std::vector<std::string> o{"time.end=" + exact(end_s)};
  for (std::size_t w = 0; w < mill.wear_models.size(); ++w)
    o.push_back("wear." + std::to_string(w) + ".record_from=" + exact(record_from_s));
  return o;
}

std::vector<double> RunWear::plate_rate(const std::string& model) const {
  std::vector<double> out;
  for (std::size_t f : plate_facets) out.push_back(master_rate.at(model)[static_cast<std::size_t>(map.master[f])]);
  return out;
}

RunWear read_run_wear(const fs::path& run_dir, const StudyRun& s) {
  const H5File in = H5File::open(run_dir / "wear.h5");
  const std::string at = "/meshes/" + s.mill.mesh_name + "/";
  const std::vector<Vec3> vertices = in.read_vec3(at + "vertices");
  const std::vector<std::int32_t> triangles = in.read_ints(at + "triangles", 3), plate = in.read_ints(at + "plate"),
                                  segment = in.read_ints(at + "segment"), row = in.read_ints(at + "row");
  RunWear w;
  w.map = map_master_plate(vertices, triangles, plate, segment);
  w.plate = master_plate_surface(vertices, triangles_of(triangles), {plate.begin(), plate.end()}, {segment.begin(), segment.end()},
                                 {row.begin(), row.end()}, s.mill.plates, s.mill.periodic, s.study.shell_radius);
  for (std::size_t f = 0; f < plate.size(); ++f)
    if (plate[f] == 0) w.plate_facets.push_back(f);
  double record_from = 0.0;
  for (const std::string& model : in.members("/models")) {
    w.master_rate[model] = master_stats(w.map, in.read_doubles("/models/" + model + "/" + s.mill.mesh_name + "/rate")).mean;
    w.units[model] = wear_units(in.string_attribute("/models/" + model, "unit"));
    record_from = in.double_attribute("/models/" + model, "record_from_s");
  }
  // the energy recorder's file as the run's resolved scenario names it: any file name it was given
  if (const fs::path file = find_run_files(run_dir).energy; !file.empty()) {
    const CsvColumns energy = read_csv_columns(file);
    std::vector<double> drive;
    for (std::size_t k = 0; k < energy["time_s"].size(); ++k)
      if (energy["time_s"][k] > record_from) drive.push_back(energy["drive_W"][k]);
    if (!drive.empty()) w.power_w = std::accumulate(drive.begin(), drive.end(), 0.0) / static_cast<double>(drive.size());
  }
  return w;
}

}  // namespace millsim::study
