#include <millsim/atomic_file.hpp>
#include <millsim/app/liner.hpp>
#include <millsim/app/liner_update.hpp>
#include <millsim/app/real_wear.hpp>
#include <millsim/app/report.hpp>
#include <millsim/app/run.hpp>
#include <millsim/app/scenario_file.hpp>
#include <millsim/app/wear_report.hpp>
#include <millsim/app/wear_study.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/io/meshes.hpp>
#include <millsim/version.hpp>

#include "json.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <numeric>
#include <tuple>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

constexpr double seconds_per_hour = 3600.0;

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

StudyMill mill_facts(const Scenario& scenario) {
  StudyMill facts;
  const YAML::Node bodies = scenario.root["bodies"];
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (bodies[b]["type"].as<std::string>("") == "mill" && bodies[b]["liner"].IsMap()) {
      facts.body = static_cast<int>(b);
      facts.mesh_name = bodies[b]["name"].as<std::string>("mill");
      facts.plates = bodies[b]["liner"]["plates"].as<int>(0);
      facts.periodic = bodies[b]["ends"].as<std::string>("") == "periodic";
    }
  for (const YAML::Node& w : scenario.root["wear"]) facts.wear_models.push_back(w["type"].as<std::string>(""));
  for (const Mesh& mesh : scenario.scene.meshes)
    if (mesh.name == facts.mesh_name) {
      facts.period_s = 2.0 * std::numbers::pi / std::abs(mesh.motion.omega);
      facts.density = scenario.scene.materials.at(static_cast<std::size_t>(mesh.material)).density;
    }
  return facts;
}

bool run_finished(const fs::path& run_dir) {
  return fs::exists(run_dir / "final_state.h5") && fs::exists(run_dir / "wear.h5") && run_ok(run_dir);
}

/// The study's context while it runs.
struct StudyRun {
  const WearStudy& study;
  PluginRegistry& registry;
  const StudyOptions& options;
  fs::path out;
  const StudyMill& mill;
  std::vector<double> stations_mm;
  PluginPtr<Smoother> smoother;

  std::ostream& log() const {
    static std::ostringstream sink;
    return options.log ? *options.log : sink;
  }

  /// A DEM run of the study's scenario with `overrides`, unless it finished before.
  void ensure_run(const fs::path& run_dir, std::vector<std::string> overrides, const std::string& what) const {
    if (run_finished(run_dir)) {
      log() << "study " << study.name << ": " << what << ": done before (" << run_dir.string() << ")\n";
      return;
    }
    overrides.insert(overrides.begin(), study.scenario_overrides.begin(), study.scenario_overrides.end());
    Scenario scenario = load_scenario(study.scenario, overrides, registry);
    const bool resuming = resumed(scenario, run_dir, what);
    if (!resuming) {
      fs::remove_all(run_dir);
      scenario = load_scenario(study.scenario, overrides, registry);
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
      scenario = load_scenario(study.scenario, overrides, registry);
      summary = run_scenario(scenario, registry, run);
    }
    if (summary.exit_code == 4) throw InterruptedError("study " + study.name + ": " + what + " " + summary.message);
    if (summary.exit_code != 0)
      throw NumericalError(what + " failed (" + run_dir.string() + "): " + summary.message);
  }

  /// Whether the run in `run_dir` goes on from a checkpoint (an interrupted or killed run of
  /// the same scenario); otherwise it starts afresh.
  bool resumed(Scenario& scenario, const fs::path& run_dir, const std::string& what) const {
    if (checkpoint_files(run_dir).empty()) return false;
    try {
      const fs::path checkpoint = resume_from_checkpoint(scenario, run_dir);
      log() << "study " << study.name << ": " << what << ": resuming from " << checkpoint.string() << "\n";
      return true;
    } catch (const InputError& e) {
      log() << "study " << study.name << ": " << what << ": starting afresh (" << e.what() << ")\n";
      return false;
    }
  }

  /// Overrides for a run that continues `state` on another liner, recording after `settle` rotations.
  std::vector<std::string> continued(const fs::path& state, double start_s, const std::string& liner) const {
    std::vector<std::string> o = recording(start_s + (study.settle_rotations + study.record_rotations) * mill.period_s,
                                           start_s + study.settle_rotations * mill.period_s);
    o.push_back("initial_state={file: '" + fs::absolute(state).string() + "', plugin_state: drop}");
    o.push_back("bodies." + std::to_string(mill.body) + ".liner" + liner);
    return o;
  }

  std::vector<std::string> from_rest() const {
    return recording((study.first_rotations + study.record_rotations) * mill.period_s, study.first_rotations * mill.period_s);
  }

  /// The run ends at `end_s`; every wear model records from `record_from_s`.
  std::vector<std::string> recording(double end_s, double record_from_s) const {
    std::vector<std::string> o{"time.end=" + exact(end_s)};
    for (std::size_t w = 0; w < mill.wear_models.size(); ++w)
      o.push_back("wear." + std::to_string(w) + ".record_from=" + exact(record_from_s));
    return o;
  }
};

/// A run's liner and master-plate rates of every wear model, from its wear.h5.
struct RunWear {
  PlateMap map;
  PlateSurface plate;
  std::vector<std::size_t> plate_facets;  ///< liner facet of each plate-0 facet
  std::map<std::string, std::vector<double>> master_rate;  ///< W/m^2 per master facet, by model
  double power_w = NAN;                   ///< mean drive power over the recording window

  std::vector<double> plate_rate(const std::string& model) const {
    std::vector<double> out;
    for (std::size_t f : plate_facets) out.push_back(master_rate.at(model)[static_cast<std::size_t>(map.master[f])]);
    return out;
  }
};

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
    record_from = in.double_attribute("/models/" + model, "record_from_s");
  }
  if (fs::exists(run_dir / "energy.csv")) {
    const CsvColumns energy = read_csv_columns(run_dir / "energy.csv");
    std::vector<double> drive;
    for (std::size_t k = 0; k < energy["time_s"].size(); ++k)
      if (energy["time_s"][k] > record_from) drive.push_back(energy["drive_W"][k]);
    if (!drive.empty()) w.power_w = std::accumulate(drive.begin(), drive.end(), 0.0) / static_cast<double>(drive.size());
  }
  return w;
}

// ---- calibration (SPEC 4 stage 5) ----

/// Linear interpolation of (angle, value) pairs (angles rising), clamped at the ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

struct Interval {
  double from_h, to_h;
  fs::path run_dir;
  std::vector<double> x_mm, real;  ///< per master facet: position and real height-loss rate (m/s)
  RunWear dem;
};

double calibrate(const StudyRun& s, const fs::path& first_run, double first_end_s) {
  const WearStudy& study = s.study;
  std::vector<Interval> intervals;
  for (auto it = study.calibration_profiles.begin(); std::next(it) != study.calibration_profiles.end(); ++it) {
    Interval interval{it->first, std::next(it)->first, first_run, {}, {}, {}};
    if (it != study.calibration_profiles.begin()) {
      interval.run_dir = s.out / "calibration" / hours_text(it->first) / "run";
      s.ensure_run(interval.run_dir,
                   s.continued(first_run / "final_state.h5", first_end_s,
                               ".profile='" + fs::absolute(it->second).string() + "'"),
                   "calibration run on the " + hours_text(it->first) + " profile");
    }
    intervals.push_back(std::move(interval));
  }
  std::ostringstream table, csv;
  csv << "model,from_h,to_h,K_m2_per_N,mse,relative_error\n";
  std::map<std::string, double> average_k;
  std::map<std::string, std::vector<double>> k_of, mse_of;
  for (Interval& in : intervals) {
    in.dem = read_run_wear(in.run_dir, s);
    const ProfileCurve earlier = read_profile_csv(study.calibration_profiles.at(in.from_h));
    const ProfileCurve later = read_profile_csv(study.calibration_profiles.at(in.to_h));
    const int segments = in.dem.map.one_dimensional ? static_cast<int>(in.dem.map.masters()) : 35;
    const RealWear real = real_wear(earlier, later, s.mill.plates, segments, in.to_h - in.from_h);
    for (std::size_t m = 0; m < in.dem.map.masters(); ++m) {
      in.x_mm.push_back(nominal_plate_x_mm(in.dem.map.angle[m], in.dem.map.sector()));
      in.real.push_back(interpolate(real.angle, real.rate, in.dem.map.angle[m]));
    }
  }
  const std::vector<std::string> models = [&] {
    std::vector<std::string> names;
    for (const auto& [name, rate] : intervals.front().dem.master_rate) names.push_back(name);
    return names;
  }();
  double total_hours = 0.0;
  for (const Interval& in : intervals) total_hours += in.to_h - in.from_h;
  for (const std::string& model : models) {
    double weighted = 0.0;
    for (const Interval& in : intervals) {
      const std::vector<double>& a = in.dem.master_rate.at(model);
      double ab = 0.0, aa = 0.0;
      for (std::size_t m = 0; m < a.size(); ++m) ab += a[m] * in.real[m], aa += a[m] * a[m];
      k_of[model].push_back(aa > 0.0 && ab > 0.0 ? ab / aa : NAN);  // no DEM rate, or rates opposite to the real: no K
      weighted += k_of[model].back() * (in.to_h - in.from_h);
    }
    average_k[model] = weighted / total_hours;
    for (const Interval& in : intervals) {
      const std::vector<double>& a = in.dem.master_rate.at(model);
      double sum = 0.0;
      for (std::size_t m = 0; m < a.size(); ++m) sum += std::pow(average_k[model] * a[m] - in.real[m], 2);
      mse_of[model].push_back(sum / static_cast<double>(a.size()));
      std::ofstream plot(s.out / ("calibration_" + model + "_" + hours_text(in.from_h) + "-" + hours_text(in.to_h) + ".csv"));
      plot << "x_mm,dem_rate_W_m2,K_interval_x_dem_m_s,K_x_dem_m_s,real_m_s\n" << std::setprecision(10);
      const double k_interval = k_of[model][static_cast<std::size_t>(&in - intervals.data())];
      for (std::size_t m = 0; m < a.size(); ++m)
        plot << in.x_mm[m] << ',' << a[m] << ',' << k_interval * a[m] << ',' << average_k[model] * a[m] << ',' << in.real[m] << '\n';
    }
  }
  std::map<std::string, double> score;
  std::map<std::string, std::vector<double>> relative_of;  // mse over the interval's worst model's
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    double worst = 0.0;
    for (const std::string& model : models) worst = std::max(worst, mse_of[model][i]);
    for (const std::string& model : models) {
      const double relative = worst > 0.0 ? mse_of[model][i] / worst : NAN;
      relative_of[model].push_back(relative);
      score[model] += relative;
      csv << model << ',' << exact(intervals[i].from_h) << ',' << exact(intervals[i].to_h) << ',' << exact(k_of[model][i])
          << ',' << exact(mse_of[model][i]) << ',' << exact(relative) << '\n';
    }
  }
  for (const std::string& model : models)
    csv << model << ",all,all," << exact(average_k[model]) << ",," << exact(score[model]) << '\n';
  if (!average_k.count(study.model)) throw InputError("the calibration runs have no wear model " + study.model);
  if (!(average_k.at(study.model) > 0.0) || !std::isfinite(average_k.at(study.model)))
    throw NumericalError("the calibration gives no positive K for " + study.model +
                         " (its DEM rates are zero on some interval's liner, or do not correlate with the real rates): see " +
                         (s.out / "calibration.csv").string());
  std::string best;
  for (const std::string& model : models)  // a model without a finite score cannot be best
    if (std::isfinite(score[model]) && (best.empty() || score[model] < score[best])) best = model;
  if (best.empty()) best = "none";
  table << "| model | ";
  for (const Interval& in : intervals) table << "K " << in.from_h << "-" << in.to_h << " h (m^2/N) | ";
  table << "K, hour-weighted (m^2/N) | ";
  for (const Interval& in : intervals) table << "error " << in.from_h << "-" << in.to_h << " h | ";
  table << "sum of errors |\n|---|";
  for (std::size_t i = 0; i < 2 * intervals.size() + 2; ++i) table << "---|";
  table << "\n" << std::setprecision(3);
  for (const std::string& model : models) {
    table << "| " << model << (model == best ? " (best)" : "") << " | ";
    for (double k : k_of[model]) table << k << " | ";
    table << average_k[model] << " | ";
    for (double relative : relative_of[model]) table << relative << " | ";
    table << score[model] << " |\n";
  }
  write_text_atomically(s.out / "calibration.csv", csv.str());
  write_text_atomically(s.out / "calibration.md",
                  "# Calibration of " + study.name + "\n\nK = sum(a b) / sum(a^2) over the master facets per interval (a: the DEM "
                  "rate in W/m^2 on the liner measured at the interval's start, b: the real height-loss rate in m/s from the "
                  "measured profiles), averaged weighted by the intervals' hours; error: mean squared error with the "
                  "averaged K relative to the worst model of the interval. Best: the smallest sum.\n\n" + table.str() +
                  "\nBest model: " + best + "; the study's model " + study.model + " has K = " + exact(average_k.at(study.model)) +
                  " m^2/N.\n");
  s.log() << "study " << study.name << ": calibrated K = " << average_k.at(study.model) << " m^2/N for " << study.model
          << " (best model: " << best << ")\n";
  return average_k.at(study.model);
}

// ---- geometry (SPEC 4 stage 6) ----

struct Advanced {
  PlateSurface plate;
  WearUpdate update;
  double smoothed_m3 = 0.0;  ///< volume between the start and the smoothed, regularised plate
};

Advanced advance(const StudyRun& s, const PlateSurface& start, const std::vector<double>& rate, double k, double hours) {
  Advanced a{start, {}, 0.0};
  std::vector<double> loss(rate.size());
  for (std::size_t f = 0; f < rate.size(); ++f) loss[f] = k * rate[f] * hours * seconds_per_hour;
  a.update = apply_wear(a.plate, loss);
  s.smoother->smooth(a.plate);
  regularise(a.plate);
  if (const std::string problem = worn_surface_problem(start, a.plate, loss); !problem.empty())
    throw GeometryError("the liner after " + hours_text(hours) + " of wear, smoothed by " +
                        s.study.smoother["type"].as<std::string>() + " (the update folded " +
                        std::to_string(a.update.folded_facets) + " facets before smoothing): " + problem);
  a.smoothed_m3 = volume_between(start, a.plate);
  return a;
}

double min_height_mm(const PlateSurface& plate) {
  double low = INFINITY;
  for (const Vec3& v : plate.vertices) low = std::min(low, plate.height(v));
  return 1e3 * low;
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

std::vector<double> default_stations() {
  std::vector<double> x;
  for (int k = -240; k <= 240; k += 20) x.push_back(k);
  return x;
}

/// The smoother block's parameters, validated against its plugin's (errors into `check`'s diagnostics).
Params smoother_params(const BlockValidator& check, const YAML::Node& where, const YAML::Node& smoother,
                       const PluginRegistry& registry) {
  if (!scalar_at(smoother, "type")) {
    check.error(where, "study.smoother", "expected a map with a `type` (none, relaxation, thin_plate_spline)");
    return {};
  }
  try {
    YAML::Node params = YAML::Clone(smoother);
    params.remove("type");
    return check.validate(params, "study.smoother", registry.info(PluginKind::smoother, smoother["type"].as<std::string>()).params);
  } catch (const InputError& e) {
    check.error(where["type"], "study.smoother.type", e.what());
    return {};
  }
}

PluginPtr<Smoother> make_smoother(const WearStudy& study, const PluginRegistry& registry, const fs::path& out) {
  static const Scene no_scene;
  YamlContext context{study.file.string(), {}};
  Diagnostics diagnostics;
  const Params params = smoother_params(BlockValidator(context, diagnostics), study.smoother, study.smoother, registry);
  diagnostics.throw_if_any();
  return registry.create<Smoother>(PluginKind::smoother, study.smoother["type"].as<std::string>(),
                                   PluginArgs{params, no_scene, study.dir, out});
}

/// A wear constant written in FILE at LINE (COLUMN's cell): the whole cell one number, finite and > 0, else an
/// error naming SUBJECT.
double positive_constant(const std::string& text, const fs::path& file, int line, const std::string& column,
                         const std::string& subject, const std::string& hint = "") {
  const double k = parse_csv_number(text, file, line, column);
  if (!(std::isfinite(k) && k > 0.0))
    throw InputError(file.string() + ":" + std::to_string(line) + ": " + subject + " is " + text + ", not a positive number" + hint);
  return k;
}

/// K from a calibrated study's calibration.csv: the model's hour-weighted K ("all") or one interval's.
double calibrated_constant(const fs::path& folder, const std::string& model, const std::string& interval) {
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
    // calibrate() writes nan for an interval no ball wore
    return positive_constant(cells[3], file, line_number, "K_m2_per_N", model + "'s K for interval " + interval,
                             ": that interval calibrated no K");
  }
  throw InputError(file.string() + ": no K for model " + model + " and interval " + interval);
}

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
    check.error(where, "study.wear_constant", "expected a positive number (m^2/N), 'calibrate' or {from_study: FILE}, got '" +
                                                  describe(value) + "'");
}

}  // namespace

bool is_study_file(const fs::path& file) {
  try {
    const YAML::Node root = load_yaml_file(file);
    return root.IsMap() && root["study"].IsDefined();
  } catch (const InputError&) {
    return false;
  }
}

namespace {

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
  static const ParamSpecs specs{
      ParamSpec::choice("type", {"wear", "sweep"}, "the kind of study: wear, the multi-step liner-wear study (sweep: docs/sweeps.md)"),
      ParamSpec::string("name", "study name (output folder runs/<name>)"),
      ParamSpec::string("scenario", "the mill scenario (balls, contact law, wear models), relative to the study file"),
      ParamSpec::node("set", "overrides of the scenario's keys, [\"a.b=value\", ...]").with_default("[]"),
      ParamSpec::string("wear_model", "the scenario's wear model (its type) whose rates move the liner"),
      ParamSpec::node("wear_constant", "K in m^2/N; `calibrate` (from the measured profiles first); or {from_study: FOLDER, "
                                       "interval: all | <from hours>, scale: 1}: a calibrated study's K").with_default("calibrate"),
      ParamSpec::node("calibration", "{profiles: {hours: plate profile CSV, ...}}: measured liners; intervals are "
                                     "consecutive hours, the first must be the first step's").with_default("null"),
      ParamSpec::node("smoother", "{type: none | relaxation | thin_plate_spline, ...its parameters}").with_default("{type: none}"),
      ParamSpec::number_list("steps", "h", "operating hours of the liners the DEM runs on, rising; the last is the end"),
      ParamSpec::number_list("outputs", "h", "hours at which profiles are written (between the first and last step)").with_default("[]"),
      ParamSpec::string("measured", "measured profiles CSV for the report (x_mm, <h>h_avg or <h>h_max and _min)").with_default("null"),
      ParamSpec::number("shell_radius", "m", "the shell radius: the datum of heights and of the measured profiles").positive(),
      ParamSpec::integer("first_rotations", "rotations from rest before recording (first step)").with_default("2").at_least(0),
      ParamSpec::integer("settle_rotations", "rotations on a new liner before recording (later steps)").with_default("1").at_least(0),
      ParamSpec::integer("record_rotations", "recorded rotations per step").with_default("3").at_least(1),
      ParamSpec::number("life_limit_mm", "mm", "smallest plate height above the shell the liner may reach").with_default("0").non_negative()};
  const YAML::Node block = root["study"];
  if (!check.expect_map(block, "study")) diagnostics.throw_if_any();
  const Params p = check.validate(block, "study", specs);
  diagnostics.throw_if_any();
  if (p.string("type") != "wear") throw InputError(file.string() + ": a " + p.string("type") + " study, not a wear study");
  study.name = p.string("name");
  study.scenario = study.dir / p.string("scenario");
  for (const YAML::Node& o : p.node("set")) study.scenario_overrides.push_back(o.as<std::string>());
  study.model = p.string("wear_model");
  read_wear_constant(check, block["wear_constant"], p.node("wear_constant"), study);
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
  study.shell_radius = p.number("shell_radius");
  study.first_rotations = static_cast<int>(p.integer("first_rotations"));
  study.settle_rotations = static_cast<int>(p.integer("settle_rotations"));
  study.record_rotations = static_cast<int>(p.integer("record_rotations"));
  study.life_limit_mm = p.number("life_limit_mm");
  study.smoother = p.node("smoother");
  smoother_params(check, block["smoother"], study.smoother, registry);
  const YAML::Node calibration = p.has("calibration") ? p.node("calibration") : YAML::Node();
  if (study.calibrate) {
    if (!calibration.IsMap() || !calibration["profiles"].IsDefined() || !calibration["profiles"].IsMap() ||
        calibration["profiles"].size() < 2) {
      check.error(block["calibration"], "study.calibration",
                  "wear_constant: calibrate needs calibration: {profiles: {hours: profile CSV, ...}} with two or more profiles");
    } else {
      for (const auto& entry : calibration["profiles"]) {
        const double hours = entry.first.as<double>(NAN);
        const fs::path profile = study.dir / entry.second.as<std::string>("");
        if (!std::isfinite(hours)) check.error(entry.first, "study.calibration.profiles", "expected hours as keys");
        else if (!fs::exists(profile)) check.error(entry.second, "study.calibration.profiles." + entry.first.as<std::string>(),
                                                   profile.string() + ": no such file");
        else study.calibration_profiles[hours] = profile;
      }
      if (!study.steps.empty() && !study.calibration_profiles.empty() &&
          study.calibration_profiles.begin()->first != study.steps.front())
        check.error(block["calibration"], "study.calibration.profiles",
                    "the first calibration profile must be the first step's liner (" + hours_text(study.steps.front()) + ")");
    }
  }
  diagnostics.throw_if_any();
  if (!study.constant_from.empty()) read_wear_study(study.constant_from, {}, registry);  // valid as a whole
  Scenario scenario = load_scenario(study.scenario, study.scenario_overrides, registry);
  const StudyMill facts = mill_facts(scenario);
  if (facts.body < 0) throw InputError(study.scenario.string() + ": the study needs a `mill` body with a `liner`");
  const YAML::Node critical = scenario.root["bodies"][facts.body]["speed"]["critical_pct"];
  if (critical.IsDefined() && !critical.IsNull())
    throw InputError(study.scenario.string() + ": bodies." + std::to_string(facts.body) +
                     ".speed: give the study's mill its speed in rpm (a critical_pct speed would change with the worn "
                     "liner's diameter from step to step)");
  study.resolved = root;
  study.mill = facts;
  if (std::find(facts.wear_models.begin(), facts.wear_models.end(), study.model) == facts.wear_models.end())
    throw InputError(file.string() + ": study.wear_model: the scenario has no wear model '" + study.model + "' in its `wear` list");
  return study;
}

}  // namespace

WearStudy read_wear_study(const fs::path& file, const std::vector<std::string>& overrides, PluginRegistry& registry,
                          const std::vector<std::string>& override_sources) {
  Diagnostics diagnostics;
  return reporting_diagnostics(diagnostics,
                               [&] { return read_wear_study_file(file, overrides, registry, override_sources, diagnostics); });
}

fs::path calibrate_constant_source(const WearStudy& study, PluginRegistry& registry, const StudyOptions& options) {
  if (study.constant_from.empty()) return {};
  const WearStudy source = read_wear_study(study.constant_from, {}, registry);
  const fs::path source_out = fs::path("runs") / source.name;
  if (fs::exists(source_out / "calibration.csv")) return source_out;
  if (options.log)
    *options.log << "study " << study.name << ": K comes from " << study.constant_from.string() << ", which has not been calibrated: "
                 << "running it as far as its calibration in " << source_out.string() << "\n";
  StudyOptions first = options;
  first.output_dir = source_out;
  first.stop_after_steps = 1;
  run_wear_study(source, registry, first);
  return source_out;
}

fs::path run_wear_study(const WearStudy& study, PluginRegistry& registry, const StudyOptions& options) {
  const fs::path out = options.output_dir.empty() ? fs::path("runs") / study.name : options.output_dir;
  fs::create_directories(out);
  StudyRun s{study, registry, options, out, study.mill,
             study.measured.empty() ? default_stations() : read_csv_columns(study.measured)["x_mm"],
             make_smoother(study, registry, out)};
  {
    YAML::Emitter info;
    info << YAML::BeginMap << YAML::Key << "name" << YAML::Value << study.name << YAML::Key << "measured" << YAML::Value
         << (study.measured.empty() ? std::string() : fs::absolute(study.measured).string()) << YAML::Key << "steps"
         << YAML::Value << YAML::Flow << study.steps << YAML::Key << "outputs" << YAML::Value << YAML::Flow << study.outputs
         << YAML::Key << "life_limit_mm" << YAML::Value << study.life_limit_mm << YAML::Key << "density_kg_m3"
         << YAML::Value << s.mill.density << YAML::Key << "wear_model" << YAML::Value << study.model << YAML::Key
         << "calibrate" << YAML::Value << study.calibrate << YAML::EndMap;
    write_text_atomically(out / "study_info.yaml", std::string(info.c_str()) + "\n");
  }
  {
    std::ostringstream resolved;
    resolved << "# resolved by millsim " << MILLSIM_VERSION << " from " << study.file.string() << " (after --set)\n"
             << study.resolved << "\n";
    write_text_atomically(out / "study.resolved.yaml", resolved.str());
  }
  double k = study.wear_constant;
  if (!study.constant_from.empty()) {
    const fs::path source_out = calibrate_constant_source(study, registry, options);
    k = study.constant_scale * calibrated_constant(source_out, study.model, study.constant_interval);
    s.log() << "study " << study.name << ": K = " << k << " m^2/N (" << study.constant_scale << " x " << study.model << "'s K, "
            << study.constant_interval << ", of " << source_out.string() << ")\n";
  }
  const fs::path k_file = out / "wear_constant.txt";
  if (study.calibrate && fs::exists(k_file)) {
    std::string text = read_text_file(k_file);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    k = positive_constant(text, k_file, 1, "K", "K");
  }
  double end_s = (study.first_rotations + study.record_rotations) * s.mill.period_s;
  fs::path previous_run;
  int finished = 0;
  for (std::size_t i = 0; i + 1 < study.steps.size(); ++i) {
    const double from_h = study.steps[i], to_h = study.steps[i + 1];
    const fs::path step_dir = out / "steps" / (std::to_string(i + 1) + "_" + hours_text(from_h));
    const fs::path run_dir = step_dir / "run";
    const fs::path start_plate = out / "plates" / ("plate_" + hours_text(from_h) + ".h5");  // written by the step before
    if (i == 0) {
      s.ensure_run(run_dir, s.from_rest(), "step 1 (" + hours_text(from_h) + ", from rest)");
    } else {
      s.ensure_run(run_dir,
                   s.continued(previous_run / "final_state.h5", end_s,
                               "={plate_mesh: '" + fs::absolute(start_plate).string() + "', plates: " + std::to_string(s.mill.plates) + "}"),
                   "step " + std::to_string(i + 1) + " (" + hours_text(from_h) + ")");
      end_s += (study.settle_rotations + study.record_rotations) * s.mill.period_s;
    }
    if (i == 0 && study.calibrate && !fs::exists(k_file)) {
      k = calibrate(s, run_dir, end_s);
      write_text_atomically(k_file, exact(k) + "\n");
    }
    previous_run = run_dir;
    if (fs::exists(step_dir / "step.json")) {
      ++finished;
      continue;
    }
    const RunWear wear = read_run_wear(run_dir, s);
    const PlateSurface start = i == 0 ? wear.plate : read_plate_file(start_plate);
    if (i == 0) write_liner(s, start, from_h, "the scenario's liner");
    const std::vector<double> rate = wear.plate_rate(study.model);
    std::vector<double> hours;
    for (double h : study.outputs)
      if (h > from_h && h < to_h) hours.push_back(h);
    hours.push_back(to_h);
    std::ostringstream json;
    json << "{\n  \"step\": " << i + 1 << ",\n  \"from_h\": " << from_h << ",\n  \"to_h\": " << to_h
         << ",\n  \"wear_model\": " << json_string(study.model) << ",\n  \"wear_constant_m2_per_N\": " << exact(k)
         << ",\n  \"power_W\": " << json_number(wear.power_w) << ",\n  \"run\": " << json_string(run_dir.string())
         << ",\n  \"liners\": [";
    for (std::size_t j = 0; j < hours.size(); ++j) {
      const Advanced a = advance(s, start, rate, k, hours[j] - from_h);
      write_liner(s, a.plate, hours[j], "step " + std::to_string(i + 1) + " rates from " + hours_text(from_h));
      json << (j ? "," : "") << "\n    {\"hours\": " << hours[j] << ", \"predicted_m3\": " << json_number(a.update.predicted_m3)
           << ", \"removed_m3\": " << json_number(a.update.removed_m3) << ", \"smoothed_m3\": " << json_number(a.smoothed_m3)
           << ", \"max_move_mm\": " << json_number(1e3 * a.update.max_move_m) << ", \"min_height_mm\": "
           << json_number(min_height_mm(a.plate)) << ", \"folded_before_smoothing\": " << a.update.folded_facets << "}";
      s.log() << "study " << study.name << ": liner at " << hours_text(hours[j]) << ": removed "
              << a.update.removed_m3 * 1e6 << " cm^3 per plate (losses: " << a.update.predicted_m3 * 1e6
              << "), after smoothing " << a.smoothed_m3 * 1e6 << " cm^3; lowest point " << min_height_mm(a.plate)
              << " mm above the shell";
      if (a.update.folded_facets > 0)
        s.log() << "; " << a.update.folded_facets << " facets folded before smoothing, none after";
      s.log() << "\n";
    }
    json << "\n  ]\n}\n";
    write_text_atomically(step_dir / "step.json", json.str());
    ++finished;
    if (options.stop_after_steps >= 0 && finished >= options.stop_after_steps) return out;
  }
  for (const std::string& line : report_wear_study(out, true)) s.log() << line << "\n";
  return out;
}

namespace {

/// The measured profile at `hours` (its avg column, or the mean of max and min), empty if none.
std::vector<double> measured_at(const CsvColumns& measured, double hours) {
  const std::string h = hours_text(hours);
  if (measured.has(h + "_avg")) return measured[h + "_avg"];
  if (!measured.has(h + "_max") || !measured.has(h + "_min")) return {};
  std::vector<double> z;
  for (std::size_t k = 0; k < measured[h + "_max"].size(); ++k) z.push_back(0.5 * (measured[h + "_max"][k] + measured[h + "_min"][k]));
  return z;
}

struct ProfileError {
  double rms = NAN, max = NAN;
};
ProfileError profile_error(const std::vector<double>& predicted, const std::vector<double>& measured) {
  ProfileError e{0.0, 0.0};
  for (std::size_t k = 0; k < measured.size(); ++k) {
    const double d = predicted[k] - measured[k];
    e.rms += d * d;
    e.max = std::max(e.max, std::abs(d));
  }
  e.rms = std::sqrt(e.rms / static_cast<double>(measured.size()));
  return e;
}

/// Axial grooves of a 2D plate: the mean and the largest depth (highest minus lowest height of
/// the section) over the stations, over the slice's length and over its middle half (away from
/// the lanes that frictionless end walls wear next to them).
struct Grooves {
  double mean_mm = NAN, max_mm = NAN, middle_mean_mm = NAN, middle_max_mm = NAN;
};

std::pair<double, double> mean_and_max_depth(const std::vector<std::pair<double, double>>& range) {
  double mean = 0.0, max = -INFINITY;
  for (const auto& [low, high] : range) mean += (high - low) / static_cast<double>(range.size()), max = std::max(max, high - low);
  return {mean, max};
}

Grooves grooves_of(const PlateSurface& plate, const std::vector<double>& x_mm) {
  const double quarter = 0.25 * (plate.y_high - plate.y_low);
  Grooves g;
  std::tie(g.mean_mm, g.max_mm) = mean_and_max_depth(profile_z_range_mm(plate, x_mm, plate.y_low, plate.y_high));
  std::tie(g.middle_mean_mm, g.middle_max_mm) =
      mean_and_max_depth(profile_z_range_mm(plate, x_mm, plate.y_low + quarter, plate.y_high - quarter));
  return g;
}

/// The measured grooves at `hours` (max minus min per station), empty when the file has none then.
std::vector<double> measured_grooves_at(const CsvColumns& measured, double hours) {
  const std::string h = hours_text(hours);
  if (!measured.has(h + "_max") || !measured.has(h + "_min")) return {};
  std::vector<double> depth;
  for (std::size_t k = 0; k < measured[h + "_max"].size(); ++k) depth.push_back(measured[h + "_max"][k] - measured[h + "_min"][k]);
  return depth;
}

bool is_2d_plate(const PlateSurface& plate) { return !plate.segment.empty() && plate.segment.front() < 0; }

}  // namespace

std::vector<std::string> report_wear_study(const fs::path& out, bool) {
  if (!fs::exists(out / "study_info.yaml"))
    throw InputError(out.string() + ": not a study folder (no study_info.yaml; `millsim run STUDY.yaml` writes one)");
  const YAML::Node info = YAML::LoadFile((out / "study_info.yaml").string());
  const auto steps = info["steps"].as<std::vector<double>>();
  std::vector<double> hours = info["outputs"].as<std::vector<double>>();
  hours.insert(hours.end(), steps.begin(), steps.end());
  std::sort(hours.begin(), hours.end());
  hours.erase(std::unique(hours.begin(), hours.end()), hours.end());
  const std::string measured_file = info["measured"].as<std::string>("");
  const CsvColumns measured = measured_file.empty() ? CsvColumns{} : read_csv_columns(measured_file);
  const double density = info["density_kg_m3"].as<double>(), limit = info["life_limit_mm"].as<double>();
  const fs::path first_plate = out / "plates" / ("plate_" + hours_text(steps.front()) + ".h5");
  if (!fs::exists(first_plate)) throw InputError(out.string() + ": the study has no liner yet (its first step has not finished)");
  const PlateSurface start = read_plate_file(first_plate);
  const std::vector<double> start_measured = measured.names.empty() ? std::vector<double>{} : measured_at(measured, steps.front());

  std::ostringstream csv, table;
  csv << "hours,min_height_mm,worn_volume_m3,worn_mass_kg,rms_mm,max_mm,uniform_rms_mm,groove_mean_mm,groove_max_mm,"
         "groove_middle_mean_mm,groove_middle_max_mm\n"
      << std::setprecision(8);
  table << "| hours | lowest point above the shell (mm) | worn volume per plate (cm^3) | worn mass per plate (kg) | "
           "RMS error (mm) | max error (mm) | RMS of a uniform loss (mm) |\n|---|---|---|---|---|---|---|\n";
  std::vector<std::pair<double, double>> heights;
  std::vector<std::string> lines;
  const bool two_d = is_2d_plate(start);
  std::ostringstream grooves;
  grooves << "| hours | mean groove depth (mm) | largest (mm) | mean, middle half of the slice (mm) | largest, middle "
             "half (mm) | measured mean (mm) | measured largest (mm) |\n|---|---|---|---|---|---|---|\n";
  for (double h : hours) {
    const fs::path plate_file = out / "plates" / ("plate_" + hours_text(h) + ".h5");
    if (!fs::exists(plate_file)) continue;
    const PlateSurface plate = read_plate_file(plate_file);
    const double volume = volume_between(start, plate), low = min_height_mm(plate);
    heights.emplace_back(h, low);
    const CsvColumns profile = read_csv_columns(out / "profiles" / ("profile_" + hours_text(h) + ".csv"));
    const std::vector<double> z = profile["z_mm"];
    const Grooves g = two_d ? grooves_of(plate, profile["x_mm"]) : Grooves{};
    const std::vector<double> m = measured.names.empty() ? std::vector<double>{} : measured_at(measured, h);
    ProfileError e, uniform;
    if (!m.empty() && m.size() == z.size()) {
      e = profile_error(z, m);
      if (!start_measured.empty()) {
        double mean_loss = 0.0;
        for (std::size_t k = 0; k < m.size(); ++k) mean_loss += (start_measured[k] - m[k]) / static_cast<double>(m.size());
        std::vector<double> shifted;
        for (double v : start_measured) shifted.push_back(v - mean_loss);
        uniform = profile_error(shifted, m);
      }
    }
    csv << h << ',' << low << ',' << volume << ',' << volume * density << ',' << e.rms << ',' << e.max << ',' << uniform.rms << ','
        << g.mean_mm << ',' << g.max_mm << ',' << g.middle_mean_mm << ',' << g.middle_max_mm << '\n';
    auto cell = [](double v, int digits) {
      std::ostringstream c;
      if (std::isfinite(v)) c << std::fixed << std::setprecision(digits) << (std::abs(v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : v);
      else c << "-";
      return c.str();
    };
    if (two_d) {
      const std::vector<double> depth = measured.names.empty() ? std::vector<double>{} : measured_grooves_at(measured, h);
      double depth_mean = NAN, depth_max = NAN;
      if (!depth.empty()) depth_mean = std::accumulate(depth.begin(), depth.end(), 0.0) / static_cast<double>(depth.size()),
                          depth_max = *std::max_element(depth.begin(), depth.end());
      grooves << "| " << h << " | " << cell(g.mean_mm, 2) << " | " << cell(g.max_mm, 2) << " | " << cell(g.middle_mean_mm, 2)
              << " | " << cell(g.middle_max_mm, 2) << " | " << cell(depth_mean, 2) << " | " << cell(depth_max, 2) << " |\n";
      lines.push_back("grooves at " + hours_text(h) + ": mean depth " + cell(g.mean_mm, 2) + " mm (largest " + cell(g.max_mm, 2) +
                      "), middle half of the slice " + cell(g.middle_mean_mm, 2) + " mm (largest " + cell(g.middle_max_mm, 2) + ")" +
                      (depth.empty() ? std::string() : "; measured " + cell(depth_mean, 2) + " mm (largest " + cell(depth_max, 2) + ")"));
    }
    table << "| " << h << " | " << cell(low, 1) << " | " << cell(volume * 1e6, 0) << " | " << cell(volume * density, 2)
          << " | " << cell(e.rms, 2) << " | " << cell(e.max, 2) << " | " << cell(uniform.rms, 2) << " |\n";
    if (std::isfinite(e.rms))
      lines.push_back("profile at " + hours_text(h) + ": RMS error " + cell(e.rms, 2) + " mm, max " + cell(e.max, 2) +
                      " mm over " + std::to_string(m.size()) + " stations (a uniform loss: RMS " + cell(uniform.rms, 2) + " mm)");
  }
  std::string life = "no life limit given";
  if (limit > 0.0 && !heights.empty()) {
    std::ostringstream text;
    text << std::setprecision(4);
    if (heights.front().second <= limit) {
      text << "the lowest point is at or below the " << limit << " mm limit from the start (" << heights.front().second << " mm)";
    } else {
      text << "the lowest point stays above " << limit << " mm through " << hours_text(heights.back().first) << " ("
           << heights.back().second << " mm then)";
      for (std::size_t k = 1; k < heights.size(); ++k)
        if (heights[k].second <= limit) {
          const auto& [h0, z0] = heights[k - 1];
          const auto& [h1, z1] = heights[k];
          text.str("");
          text << "the lowest point reaches " << limit << " mm above the shell at about "
               << hours_text(h0 + (h1 - h0) * (z0 - limit) / (z0 - z1)) << " (the liner's life)";
          break;
        }
    }
    life = text.str();
  }
  lines.push_back(life);
  std::vector<std::pair<double, double>> powers;  // (hours, W) per step's recording window
  if (fs::exists(out / "steps"))
    for (const auto& entry : fs::directory_iterator(out / "steps"))
      if (fs::exists(entry.path() / "step.json")) {
        const YAML::Node step = YAML::LoadFile((entry.path() / "step.json").string());
        powers.emplace_back(step["from_h"].as<double>(), step["power_W"].IsNull() ? NAN : step["power_W"].as<double>(NAN));
      }
  std::sort(powers.begin(), powers.end());
  std::ostringstream power_text;
  power_text << "Power (drive, mean over each step's recording window):";
  for (const auto& [h, w] : powers) power_text << " " << hours_text(h) << ": " << std::fixed << std::setprecision(1) << w / 1e3 << " kW;";
  if (!powers.empty()) lines.push_back(power_text.str());
  double dem_wall_s = 0.0;
  int dem_runs = 0;
  for (const char* group : {"steps", "calibration"})
    if (fs::exists(out / group))
      for (const auto& entry : fs::directory_iterator(out / group))
        if (run_finished(entry.path() / "run")) {
          dem_wall_s += YAML::LoadFile((entry.path() / "run" / "summary.json").string())["wall_s"].as<double>(0.0);
          ++dem_runs;
        }
  std::ostringstream timing;
  timing << std::fixed << std::setprecision(1) << dem_runs << " DEM runs, " << dem_wall_s / 60.0
         << " min of wall time together (their summary.json wall_s)";
  lines.push_back(timing.str());
  std::string calibration;
  if (fs::exists(out / "calibration.md")) calibration = "\n## Calibration\n\n" + read_text_file(out / "calibration.md").substr(read_text_file(out / "calibration.md").find("\n\n") + 2);
  write_text_atomically(out / "study.csv", csv.str());
  write_text_atomically(out / "report.md", "# Wear study " + info["name"].as<std::string>() + "\n\nWear model " +
                                         info["wear_model"].as<std::string>() + "; profiles in profiles/, liners in liners/ "
                                         "(ParaView), plates in plates/. Errors against the measured average profile at "
                                         "its 20 mm stations; a uniform loss: the first measured profile lowered by the "
                                         "measured mean loss.\n\n" + table.str() + "\n" + life + ".\n\n" + (powers.empty() ? std::string() : power_text.str() + "\n\n") +
                                         timing.str() + ".\n\n![profiles](profiles.png)\n" +
                                         (two_d ? "\n## Axial grooves\n\nDepth at a station: the highest minus the lowest "
                                                  "height of the plate's section along the slice (over its whole length, and "
                                                  "over its middle half, away from the lanes frictionless end walls wear next "
                                                  "to them); the mean and the largest over the stations. Measured: max minus "
                                                  "min of the measurement file.\n\n" + grooves.str()
                                                : std::string()) +
                                         calibration);
  lines.insert(lines.begin(), "study report: " + (out / "report.md").string());
  return lines;
}

}  // namespace millsim
