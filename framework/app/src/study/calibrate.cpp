// The study's calibration of K (docs/wear-study.md#calibration-wear_constant-calibrate): a DEM
// run on each measured liner (the first step's own run on the first), the real wear between
// consecutive measured profiles, the fit (wear/calibration.hpp), and its files.
#include "study_kit.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/wear/calibration.hpp>
#include <millsim/app/wear/real_wear.hpp>
#include <millsim/atomic_file.hpp>
#include <millsim/error.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace millsim::study {

namespace {

/// Linear interpolation of (angle, value) pairs (angles rising), clamped at the ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

/// An interval's fit data and where its master facets lie.
struct MeasuredInterval {
  CalibrationInterval data;
  std::vector<double> x_mm;  ///< per master facet
  std::map<std::string, WearUnits> units;  ///< by model
};

/// The DEM run on the measured liner at the start of each interval (the first: the first step's
/// run) and the real height-loss rate per master facet between its two profiles.
std::vector<MeasuredInterval> measure_intervals(const StudyRun& s, const fs::path& first_run, double first_end_s) {
  const WearStudy& study = s.study;
  std::vector<fs::path> run_dirs;  // every DEM run first, then their rates
  for (auto it = study.calibration_profiles.begin(); std::next(it) != study.calibration_profiles.end(); ++it) {
    run_dirs.push_back(first_run);
    if (it == study.calibration_profiles.begin()) continue;
    run_dirs.back() = s.out / "calibration" / hours_text(it->first) / "run";
    s.ensure_run(run_dirs.back(),
                 s.continued(first_run / "final_state.h5", first_end_s, ".profile='" + fs::absolute(it->second).string() + "'"),
                 "calibration run on the " + hours_text(it->first) + " profile");
  }
  std::vector<MeasuredInterval> intervals;
  auto it = study.calibration_profiles.begin();
  for (const fs::path& run_dir : run_dirs) {
    const RunWear dem = read_run_wear(run_dir, s);
    const auto next = std::next(it);
    const double from_h = it->first, to_h = next->first;
    // a 1D mesh's real wear on its own segments; a 2D mesh's on the study's calibration segments
    const int segments = dem.map.one_dimensional ? static_cast<int>(dem.map.masters()) : study.calibration_segments;
    const RealWear real =
        real_wear(read_profile_csv(it->second), read_profile_csv(next->second), s.mill.plates, segments, to_h - from_h);
    MeasuredInterval in{{from_h, to_h, dem.master_rate, {}, read_profile_csv(it->second).size() - 1}, {}, dem.units};
    for (std::size_t m = 0; m < dem.map.masters(); ++m) {
      in.x_mm.push_back(nominal_plate_x_mm(dem.map.angle[m], dem.map.sector()));
      in.data.real_rate.push_back(interpolate(real.angle, real.rate, dem.map.angle[m]));
    }
    intervals.push_back(std::move(in));
    it = next;
  }
  return intervals;
}

/// Per model and interval: calibration_<model>_<from>-<to>.csv, the rates along the plate.
void write_plot_tables(const StudyRun& s, const std::vector<MeasuredInterval>& intervals, const CalibrationFit& fit) {
  for (const std::string& model : fit.models)
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const MeasuredInterval& in = intervals[i];
      const std::vector<double>& a = in.data.dem_rate.at(model);
      std::ofstream plot(s.out / ("calibration_" + model + "_" + hours_text(in.data.from_h) + "-" + hours_text(in.data.to_h) + ".csv"));
      plot << "x_mm,dem_rate_" << in.units.at(model).rate_suffix << ",K_interval_x_dem_m_s,K_x_dem_m_s,real_m_s\n"
           << std::setprecision(10);
      for (std::size_t m = 0; m < a.size(); ++m)
        plot << in.x_mm[m] << ',' << a[m] << ',' << fit.k.at(model)[i] * a[m] << ',' << fit.k_weighted.at(model) * a[m] << ','
             << in.data.real_rate[m] << '\n';
    }
}

/// calibration.csv: a row per model and interval, then each model's hour-weighted K and score.
std::string calibration_csv(const std::vector<MeasuredInterval>& intervals, const CalibrationFit& fit) {
  std::ostringstream csv;
  csv << "model,from_h,to_h,K,mse,relative_error,K_unit\n";
  const auto& units = intervals.front().units;
  for (std::size_t i = 0; i < intervals.size(); ++i)
    for (const std::string& model : fit.models)
      csv << model << ',' << exact(intervals[i].data.from_h) << ',' << exact(intervals[i].data.to_h) << ','
          << exact(fit.k.at(model)[i]) << ',' << exact(fit.mse.at(model)[i]) << ',' << exact(fit.relative.at(model)[i]) << ','
          << units.at(model).constant << '\n';
  for (const std::string& model : fit.models)
    csv << model << ",all,all," << exact(fit.k_weighted.at(model)) << ",," << exact(fit.score.at(model)) << ','
        << units.at(model).constant << '\n';
  return csv.str();
}

/// calibration.md's table: K per interval and weighted, the relative errors and their sum.
std::string calibration_table(const std::vector<MeasuredInterval>& intervals, const CalibrationFit& fit) {
  std::ostringstream table;
  table << "| model | ";
  for (const MeasuredInterval& in : intervals) table << "K " << in.data.from_h << "-" << in.data.to_h << " h | ";
  table << "K, hour-weighted | K unit | ";
  for (const MeasuredInterval& in : intervals) table << "error " << in.data.from_h << "-" << in.data.to_h << " h | ";
  table << "sum of errors |\n|---|";
  for (std::size_t i = 0; i < 2 * intervals.size() + 3; ++i) table << "---|";
  table << "\n" << std::setprecision(3);
  for (const std::string& model : fit.models) {
    table << "| " << model << (model == fit.best ? " (best)" : "") << " | ";
    for (double k : fit.k.at(model)) table << k << " | ";
    table << fit.k_weighted.at(model) << " | " << intervals.front().units.at(model).constant << " | ";
    for (double relative : fit.relative.at(model)) table << relative << " | ";
    table << fit.score.at(model) << " |\n";
  }
  return table.str();
}

/// wear_constant_band.yaml: per model with a K, its band (17 digits).
std::string band_yaml(const CalibrationFit& fit) {
  std::ostringstream out;
  out << "# K's band per model (docs/wear-study.md#bands): the larger of K's standard error and the intervals' spread\n";
  for (const std::string& model : fit.models) {
    const WearConstantBand band = wear_constant_band(fit, model);
    if (!std::isfinite(band.k)) continue;
    out << model << ": {K: " << exact(band.k) << ", standard_error: " << exact(band.standard_error)
        << ", interval_spread: " << exact(band.spread) << ", half_width: " << exact(band.half_width) << ", basis: " << band.basis
        << "}\n";
  }
  return out.str();
}

/// calibration.md's sentence on the study's model's band.
std::string band_sentence(const CalibrationFit& fit, const std::string& model, const std::string& unit) {
  const WearConstantBand band = wear_constant_band(fit, model);
  std::ostringstream out;
  out << std::setprecision(3) << "K's band for " << model << ": K = " << band.k << " +- " << band.half_width << " " << unit
      << " (" << 100.0 * band.half_width / band.k << " %), the larger of its standard error, " << band.standard_error << " ("
      << 100.0 * band.standard_error / band.k << " %; the facets' residuals about K, taken as independent), and the "
      << "intervals' spread, " << band.spread << " (" << 100.0 * band.spread / band.k << " %; the largest distance of an "
      << "interval's own K from K): " << (band.basis == "standard_error" ? "the standard error" : "the spread") << ".";
  return out.str();
}

}  // namespace

WearConstantBand read_wear_constant_band(const fs::path& folder, const std::string& model) {
  const fs::path file = folder / band_file;
  if (!fs::exists(file))
    throw InputError(folder.string() + ": no " + band_file + " (K's band): its calibration was made by an earlier millsim; "
                     "calibrate again (a new output folder) to get the band");
  const YAML::Node node = YAML::LoadFile(file.string())[model];
  if (!node.IsMap()) throw InputError(file.string() + ": no band for wear model " + model + " (it has no K there)");
  WearConstantBand band;
  band.k = node["K"].as<double>();
  band.standard_error = node["standard_error"].as<double>();
  band.spread = node["interval_spread"].as<double>();
  band.half_width = node["half_width"].as<double>();
  band.basis = node["basis"].as<std::string>();
  return band;
}

Calibrated calibrate(const StudyRun& s, const fs::path& first_run, double first_end_s) {
  const WearStudy& study = s.study;
  const std::vector<MeasuredInterval> intervals = measure_intervals(s, first_run, first_end_s);
  std::vector<CalibrationInterval> data;
  for (const MeasuredInterval& in : intervals) data.push_back(in.data);
  const CalibrationFit fit = fit_wear_constants(data);
  write_plot_tables(s, intervals, fit);
  const std::string csv = calibration_csv(intervals, fit);
  const bool best = study.model == best_wear_model;
  if (best && !fit.k_weighted.count(fit.best))
    throw NumericalError("wear_model: best, but the calibration ranks no model (no model's K is finite and positive on "
                         "every interval): see " + (s.out / "calibration.csv").string());
  const std::string model = best ? fit.best : study.model;
  if (!fit.k_weighted.count(model)) throw InputError("the calibration runs have no wear model " + model);
  const double k = fit.k_weighted.at(model);
  if (!(k > 0.0) || !std::isfinite(k))
    throw NumericalError("the calibration gives no positive K for " + model +
                         " (its DEM rates are zero on some interval's liner, or do not correlate with the real rates): see " +
                         (s.out / "calibration.csv").string());
  write_text_atomically(s.out / "calibration.csv", csv);
  write_text_atomically(s.out / band_file, band_yaml(fit));
  write_text_atomically(s.out / "calibration.md",
                  "# Calibration of " + study.name + "\n\nK = sum(a b) / sum(a^2) over the master facets per interval (a: the DEM "
                  "rate (per m^2 and s; W/m^2 for an energy) on the liner measured at the interval's start, b: the real "
                  "height-loss rate in m/s from the "
                  "measured profiles), averaged weighted by the intervals' hours; error: mean squared error with the "
                  "averaged K relative to the worst model of the interval. Best: the smallest sum.\n\n" +
                  calibration_table(intervals, fit) + "\nBest model: " + fit.best + "; the study's model " + model +
                  (best ? " (wear_model: best)" : "") + " has K = " + exact(k) + " " + intervals.front().units.at(model).constant + ".\n\n" +
                  band_sentence(fit, model, intervals.front().units.at(model).constant) + "\n");
  s.log() << "study " << study.name << ": calibrated K = " << k << " " << intervals.front().units.at(model).constant
          << " for " << model << (best ? " (wear_model: best)" : " (best model: " + fit.best + ")") << "\n";
  return {k, model};
}

}  // namespace millsim::study
