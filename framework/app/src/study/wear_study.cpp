// The wear study's steps (docs/wear-study.md#the-procedure): per step a DEM run on the step's
// liner, its rates on the master plate, the liner moved by K x rate x hours, smoothed and
// regularised, the liners written at the step's output hours, and step.json; then the report.
#include "study_kit.hpp"

#include <millsim/app/files/json.hpp>
#include <millsim/app/files/scenario_file.hpp>
#include <millsim/app/run/run.hpp>
#include <millsim/io/csv.hpp>
#include <millsim/app/wear/liner_update.hpp>
#include <millsim/atomic_file.hpp>
#include <millsim/error.hpp>
#include <millsim/io/meshes.hpp>
#include <millsim/version.hpp>

#include <cctype>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace millsim {

using namespace study;

namespace {

/// Where a study with wear_model: best keeps the model its calibration picked.
constexpr const char* chosen_model_file = "wear_model.txt";

struct Advanced {
  PlateSurface plate;
  WearUpdate update;
  double smoothed_m3 = 0.0;  ///< volume between the start and the smoothed, regularised plate
};

/// The start plate after `hours` at `rate` x K: updated, smoothed, regularised and checked.
Advanced advance(const StudyRun& s, const PlateSurface& start, const std::vector<double>& rate, double k, double hours) {
  Advanced a{start, {}, 0.0};
  std::vector<double> loss(rate.size());
  for (std::size_t f = 0; f < rate.size(); ++f) loss[f] = k * rate[f] * hours * seconds_per_hour;
  a.update = apply_wear(a.plate, loss);
  try {
    a.smoothed_m3 = smooth_worn_plate(a.plate, start, loss, a.update, *s.smoother, s.study.smoother["type"].as<std::string>());
  } catch (const GeometryError& e) {
    throw GeometryError("the liner after " + hours_text(hours) + " of wear, " + e.what());
  }
  return a;
}

/// Writes the liner at `hours`: plate file, ParaView mesh, profile CSV.
void write_liner(const StudyRun& s, const PlateSurface& plate, double hours, const std::string& provenance) {
  for (const char* dir : {"plates", "liners", "profiles"}) fs::create_directories(s.out / dir);
  write_plate_file(s.out / "plates" / ("plate_" + hours_text(hours) + ".h5"), plate, provenance);
  const Mesh ring = tile_plates(plate, s.mill.plates);
  write_atomically(s.out / "liners" / ("liner_" + hours_text(hours) + ".vtp"),
                   [&](const fs::path& temporary) { write_vtp(ring, temporary); });
  const std::vector<double> z = profile_z_mm(plate, s.stations_mm);
  std::ostringstream csv;
  csv << "# " << s.study.name << ": master-plate profile at " << hours << " h (" << provenance << "), millsim "
      << MILLSIM_VERSION << "\n# z_mm: height with the tangent-line datum of the " << 1e3 * s.study.shell_radius
      << " mm shell (as data/duolift_5p8m_profiles.csv), the mean over the slice's length\nx_mm,z_mm\n"
      << std::setprecision(10);
  for (std::size_t k = 0; k < z.size(); ++k) csv << s.stations_mm[k] << ',' << z[k] << '\n';
  write_text_atomically(s.out / "profiles" / ("profile_" + hours_text(hours) + ".csv"), csv.str());
}

/// study_info.yaml (what the report reads) and study.resolved.yaml.
void write_study_files(const StudyRun& s) {
  const WearStudy& study = s.study;
  YAML::Emitter info;
  info << YAML::BeginMap << YAML::Key << "name" << YAML::Value << study.name << YAML::Key << "measured" << YAML::Value
       << (study.measured.empty() ? std::string() : fs::absolute(study.measured).string()) << YAML::Key << "steps"
       << YAML::Value << YAML::Flow << study.steps << YAML::Key << "outputs" << YAML::Value << YAML::Flow << study.outputs
       << YAML::Key << "life_limit_mm" << YAML::Value << study.life_limit_mm << YAML::Key << "density_kg_m3"
       << YAML::Value << s.mill.density << YAML::Key << "wear_model" << YAML::Value << study.model << YAML::Key
       << "calibrate" << YAML::Value << study.calibrate << YAML::EndMap;
  write_text_atomically(s.out / "study_info.yaml", std::string(info.c_str()) + "\n");
  std::ostringstream resolved;
  resolved << "# resolved by millsim " << MILLSIM_VERSION << " from " << study.file.string() << " (after --set)\n"
           << study.resolved << "\n";
  write_text_atomically(s.out / "study.resolved.yaml", resolved.str());
}

/// A one-line file the study keeps (wear_constant.txt, wear_model.txt), without its line end.
std::string kept_line(const fs::path& file) {
  std::string text = read_text_file(file);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

/// The K a calibration kept in `k_file` (wear_constant.txt); InputError with its line when damaged.
double constant_in(const fs::path& k_file) { return positive_constant(kept_line(k_file), k_file, 1, "K", "K"); }

/// K as far as it is known before the first step: given, from another study's calibration, or
/// this study's own from an earlier invocation (wear_constant.txt).
double known_constant(const StudyRun& s, const fs::path& k_file) {
  const WearStudy& study = s.study;
  double k = study.wear_constant;
  if (!study.constant_from.empty()) {
    const fs::path source_out = calibrate_constant_source(study, s.registry, s.options);
    const CalibratedConstant source_k = calibrated_constant(source_out, study.model, study.constant_interval);
    k = study.constant_scale * source_k.k;
    s.log() << "study " << study.name << ": K = " << k << " " << source_k.unit << " (" << study.constant_scale << " x " << study.model << "'s K, "
            << study.constant_interval << ", of " << source_out.string() << ")\n";
  }
  if (study.calibrate && fs::exists(k_file)) k = constant_in(k_file);
  return k;
}

/// One step's geometry: the liner at each output hour inside the step and at its end, and
/// step.json with the volumes and checks of each.
void advance_step(const StudyRun& s, std::size_t i, const fs::path& run_dir, const RunWear& wear, const PlateSurface& start,
                  double k) {
  const WearStudy& study = s.study;
  const double from_h = study.steps[i], to_h = study.steps[i + 1];
  const std::vector<double> rate = wear.plate_rate(study.model);
  std::vector<double> hours;
  for (double h : study.outputs)
    if (h > from_h && h < to_h) hours.push_back(h);
  hours.push_back(to_h);
  std::ostringstream json;
  json << "{\n  \"step\": " << i + 1 << ",\n  \"from_h\": " << from_h << ",\n  \"to_h\": " << to_h
       << ",\n  \"wear_model\": " << json_string(study.model) << ",\n  \"wear_constant\": " << exact(k)
       << ",\n  \"wear_constant_unit\": " << json_string(wear.units.at(study.model).constant)
       << ",\n  \"power_W\": " << json_number(wear.power_w) << ",\n  \"run\": " << json_string(run_dir.string())
       << ",\n  \"libraries\": " << libraries_json(s.libraries) << ",\n  \"liners\": [";
  for (std::size_t j = 0; j < hours.size(); ++j) {
    const Advanced a = advance(s, start, rate, k, hours[j] - from_h);
    write_liner(s, a.plate, hours[j], "step " + std::to_string(i + 1) + " rates from " + hours_text(from_h));
    json << (j ? "," : "") << "\n    {\"hours\": " << hours[j] << ", \"predicted_m3\": " << json_number(a.update.predicted_m3)
         << ", \"removed_m3\": " << json_number(a.update.removed_m3) << ", \"smoothed_m3\": " << json_number(a.smoothed_m3)
         << ", \"max_move_mm\": " << json_number(1e3 * a.update.max_move_m) << ", \"min_height_mm\": "
         << json_number(min_height_mm(a.plate)) << ", \"folded_before_smoothing\": " << a.update.folded_facets << "}";
    s.log() << "study " << study.name << ": liner at " << hours_text(hours[j]) << ": removed " << a.update.removed_m3 * 1e6
            << " cm^3 per plate (losses: " << a.update.predicted_m3 * 1e6 << "), after smoothing " << a.smoothed_m3 * 1e6
            << " cm^3; lowest point " << min_height_mm(a.plate) << " mm above the shell";
    if (a.update.folded_facets > 0) s.log() << "; " << a.update.folded_facets << " facets folded before smoothing, none after";
    s.log() << "\n";
  }
  json << "\n  ]\n}\n";
  write_text_atomically(run_dir.parent_path() / "step.json", json.str());
}

/// Whether the step's geometry (step.json) was computed by the libraries that would compute it now.
bool step_current(const StudyRun& s, const fs::path& step_dir) {
  const fs::path record = step_dir / "step.json";
  if (!fs::exists(record)) return false;
  try {
    return library_changes(YAML::LoadFile(record.string())["libraries"], s.libraries).empty();
  } catch (const YAML::Exception&) {
    return false;
  }
}

/// Step `i` is computed again: its step.json and every later step come from it.
void forget_after(const StudyRun& s, std::size_t i, const fs::path& step_dir) {
  fs::remove(step_dir / "step.json");
  if (!fs::is_directory(s.out / "steps")) return;
  for (const auto& entry : fs::directory_iterator(s.out / "steps")) {
    const std::string name = entry.path().filename().string();
    const std::size_t number = std::strtoul(name.c_str(), nullptr, 10);  // "<step>_<hours>h"
    if (number > i + 1) fs::remove_all(entry.path());
  }
}

/// Step 1's run was made again: the calibration runs continue its final state, and K came from it.
void forget_calibration(const StudyRun& s, const fs::path& k_file) {
  fs::remove_all(s.out / "calibration");
  fs::remove(k_file);
  fs::remove(s.out / chosen_model_file);
}

/// The model a calibration in `out` fitted K for (chosen_model_file), "" when none says.
std::string calibrated_model(const fs::path& out) {
  return fs::exists(out / chosen_model_file) ? kept_line(out / chosen_model_file) : "";
}

/// Whether `out` holds a calibration of this study's K that it can go on with: K, the band, and
/// the model it was fitted for, which is the study's own (or any, with wear_model: best).
bool calibrated_before(const WearStudy& study, const fs::path& out, const fs::path& k_file) {
  if (!fs::exists(k_file) || !fs::exists(out / band_file)) return false;
  const std::string model = calibrated_model(out);
  return !model.empty() && (study.model == best_wear_model || model == study.model);
}

/// A calibrated study whose calibration the libraries of now computed: its step 1 run (whose
/// final state the calibration runs continue) records them. A calibration.csv without runs
/// beside it (a table written by hand) is taken as it is.
bool calibration_current(const WearStudy& study, const fs::path& out, PluginRegistry& registry) {
  if (!fs::exists(out / "calibration.csv")) return false;
  const fs::path first_run = out / "steps" / ("1_" + hours_text(study.steps.front())) / "run";
  if (!fs::exists(first_run / "run.yaml")) return true;
  if (!fs::exists(out / band_file)) return false;  // calibrated by a millsim that wrote no band
  const Scenario scenario = load_scenario(study.scenario, study.scenario_overrides, registry, study.scenario_override_sources);
  return libraries_changed_since(scenario, registry, first_run).empty();
}

/// K - and + the band's half-width: the study's own calibration's band for its model, or the
/// source study's (its relative half-width on this study's K, which may be scaled or one
/// interval's), and what it says about them.
struct BandConstants {
  double low = 0.0, high = 0.0, relative = 0.0, standard_error = 0.0, spread = 0.0;  ///< the last three relative to K
  std::string basis, source;
};

BandConstants band_constants(const StudyRun& s, double k) {
  const WearStudy& study = s.study;
  const fs::path source = study.constant_from.empty() ? s.out : calibrate_constant_source(study, s.registry, s.options);
  const WearConstantBand band = read_wear_constant_band(source, study.model);
  BandConstants b;
  b.relative = band.half_width / band.k;
  if (!(b.relative < 1.0))
    throw InputError("study " + study.name + ": K's band (" + band.basis + ") is " + std::to_string(100.0 * b.relative) +
                     " % of K, so K - the band would wear nothing: the calibration cannot bound K; run without bands");
  b.low = k * (1.0 - b.relative);
  b.high = k * (1.0 + b.relative);
  b.standard_error = band.standard_error / band.k;
  b.spread = band.spread / band.k;
  b.basis = band.basis;
  b.source = source.string();
  return b;
}

/// The study again at K - and + the band's half-width, in bands/k_low and bands/k_high (each a
/// study folder of its own; step 1's run, on the unworn liner, copied from this study's). A band
/// study whose recorded K differs from the band's now (a new calibration) is made afresh.
void run_band_studies(const StudyRun& s, double k) {
  const WearStudy& study = s.study;
  const BandConstants b = band_constants(s, k);
  const fs::path bands = s.out / "bands";
  fs::create_directories(bands);
  std::ostringstream record;
  record << std::setprecision(17) << "# the study's K band (docs/wear-study.md#bands)\nwear_model: " << study.model
         << "\nK: " << k << "\nk_low: " << b.low << "\nk_high: " << b.high << "\nrelative_half_width: " << b.relative
         << "\nrelative_standard_error: " << b.standard_error << "\nrelative_spread: " << b.spread << "\nbasis: " << b.basis
         << "\nsource: " << json_string(b.source) << "\n";
  if (!fs::exists(bands / "band.yaml") || read_text_file(bands / "band.yaml") != record.str()) {
    fs::remove_all(bands / "k_low");
    fs::remove_all(bands / "k_high");
  }
  write_text_atomically(bands / "band.yaml", record.str());
  const fs::path first_run = s.out / "steps" / ("1_" + hours_text(study.steps.front())) / "run";
  for (const auto& [name, side_k] : {std::pair<std::string, double>{"k_low", b.low}, {"k_high", b.high}}) {
    WearStudy side = study;
    side.name = study.name + "-" + name;
    side.calibrate = false;
    side.constant_from.clear();
    side.wear_constant = side_k;
    side.bands = false;
    side.resolved = YAML::Clone(study.resolved);  // its study.resolved.yaml says what it ran
    side.resolved["study"]["name"] = side.name;
    side.resolved["study"]["wear_model"] = side.model;
    side.resolved["study"]["wear_constant"] = side_k;
    side.resolved["study"]["bands"] = false;
    const fs::path side_run = bands / name / "steps" / first_run.parent_path().filename() / "run";
    if (!fs::exists(side_run) && run_finished(first_run)) {
      fs::create_directories(side_run.parent_path());
      fs::copy(first_run, side_run, fs::copy_options::recursive);
    }
    s.log() << "study " << study.name << ": band: K = " << side_k << " (K " << (name == "k_low" ? "-" : "+") << " "
            << 100.0 * b.relative << " %, " << b.basis << ") in " << (bands / name).string() << "\n";
    StudyOptions options = s.options;
    options.output_dir = bands / name;
    run_wear_study(side, s.registry, options);
  }
}

}  // namespace

std::vector<LibraryHash> study_libraries(const WearStudy& study, const Scenario& scenario, const PluginRegistry& registry) {
  std::vector<LibraryHash> out = scenario_libraries(scenario, registry);
  out.push_back(plugin_library(registry, PluginKind::smoother, study.smoother["type"].as<std::string>()));
  return out;
}

fs::path calibrate_constant_source(const WearStudy& study, PluginRegistry& registry, const StudyOptions& options) {
  if (study.constant_from.empty()) return {};
  const WearStudy source = read_wear_study(study.constant_from, {}, registry);
  const fs::path source_out = fs::path("runs") / source.name;
  if (calibration_current(source, source_out, registry)) return source_out;
  if (options.log)
    *options.log << "study " << study.name << ": K comes from " << study.constant_from.string()
                 << (fs::exists(source_out / "calibration.csv") ? ", whose calibration was computed by other libraries: "
                                                                : ", which has not been calibrated: ")
                 << "running it as far as its calibration in " << source_out.string() << "\n";
  StudyOptions first = options;
  first.output_dir = source_out;
  first.stop_after_steps = 1;
  run_wear_study(source, registry, first);
  return source_out;
}

fs::path run_wear_study(const WearStudy& given, PluginRegistry& registry, const StudyOptions& options) {
  const fs::path out = options.output_dir.empty() ? fs::path("runs") / given.name : options.output_dir;
  fs::create_directories(out);
  const fs::path k_file = out / "wear_constant.txt";
  // a K fitted for another model, or by a millsim that wrote no band, is fitted again (from the
  // calibration runs, which are kept); the steps then follow from the new K
  const std::string previous_k = fs::exists(k_file) ? read_text_file(k_file) : "";
  if (given.calibrate && fs::exists(k_file)) constant_in(k_file);  // a damaged K is reported, not fitted over
  if (given.calibrate && !calibrated_before(given, out, k_file)) fs::remove(k_file);
  WearStudy study = given;  // with wear_model: best, its model once the calibration has picked it
  if (given.model == best_wear_model && fs::exists(k_file)) study.model = calibrated_model(out);
  const StudyRun s{study, registry, options, out, study.mill,
                   study.measured.empty() ? default_stations_mm() : read_csv_columns(study.measured)["x_mm"],
                   make_smoother(study, registry, out),
                   study_libraries(study, load_scenario(study.scenario, study.scenario_overrides, registry, study.scenario_override_sources), registry)};
  write_study_files(s);
  double k = known_constant(s, k_file);
  if (study.bands && !study.constant_from.empty()) band_constants(s, k);  // the source's band, before any run
  double end_s = (study.first_rotations + study.record_rotations) * s.mill.period_s;
  fs::path previous_run;
  int finished = 0;
  for (std::size_t i = 0; i + 1 < study.steps.size(); ++i) {
    const double from_h = study.steps[i];
    const fs::path step_dir = out / "steps" / (std::to_string(i + 1) + "_" + hours_text(from_h));
    const fs::path run_dir = step_dir / "run";
    const fs::path start_plate = out / "plates" / ("plate_" + hours_text(from_h) + ".h5");  // written by the step before
    bool ran = false;
    if (i == 0) {
      ran = s.ensure_run(run_dir, s.from_rest(), "step 1 (" + hours_text(from_h) + ", from rest)");
      if (ran) forget_calibration(s, k_file), study.model = given.model;
    } else {
      ran = s.ensure_run(run_dir,
                         s.continued(previous_run / "final_state.h5", end_s,
                                     "={plate_mesh: '" + fs::absolute(start_plate).string() + "', plates: " + std::to_string(s.mill.plates) + "}"),
                         "step " + std::to_string(i + 1) + " (" + hours_text(from_h) + ")");
      end_s += (study.settle_rotations + study.record_rotations) * s.mill.period_s;
    }
    bool new_k = false;
    if (i == 0 && study.calibrate && !fs::exists(k_file)) {
      const Calibrated calibrated = calibrate(s, run_dir, end_s);
      k = calibrated.k;
      study.model = calibrated.model;
      write_text_atomically(out / chosen_model_file, study.model + "\n");
      if (given.model == best_wear_model) write_study_files(s);  // study_info.yaml names the model the report reads
      write_text_atomically(k_file, exact(k) + "\n");
      new_k = exact(k) + "\n" != previous_k;
    }
    previous_run = run_dir;
    ++finished;
    // finished before by the same libraries: a rerun goes on past it; else the later steps follow from it again
    if (ran || new_k || !step_current(s, step_dir)) {
      forget_after(s, i, step_dir);
      const RunWear wear = read_run_wear(run_dir, s);
      const PlateSurface start = i == 0 ? wear.plate : read_plate_file(start_plate);
      if (i == 0) write_liner(s, start, from_h, "the scenario's liner");
      advance_step(s, i, run_dir, wear, start, k);
    }
    if (options.stop_after_steps >= 0 && finished >= options.stop_after_steps) return out;
  }
  if (study.bands) {
    for (const std::string& line : report_wear_study(out, true)) s.log() << line << "\n";  // the central study's, first
    run_band_studies(s, k);
  }
  for (const std::string& line : report_wear_study(out, true)) s.log() << line << "\n";
  return out;
}

}  // namespace millsim
