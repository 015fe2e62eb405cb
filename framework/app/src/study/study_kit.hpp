#pragma once
// What the wear study's parts share (docs/wear-study.md): the study's context while it runs (its
// DEM runs with their overrides), a run's master-plate rates and power, and small formatters.
#include <millsim/app/run/provenance.hpp>
#include <millsim/app/scene/plate.hpp>
#include <millsim/app/study/wear_study.hpp>
#include <millsim/app/wear/calibration.hpp>
#include <millsim/app/wear/wear_report.hpp>
#include <millsim/app/wear/wear_units.hpp>
#include <millsim/plugin.hpp>
#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>

#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace millsim::study {

namespace fs = std::filesystem;

constexpr double seconds_per_hour = 3600.0;

/// "2383h": hours as the study's folder and file names write them.
std::string hours_text(double hours);
/// A number with all 17 digits (files a continued study reads back).
std::string exact(double value);
/// Whether a run folder holds a finished run with its final state and wear outputs.
bool run_finished(const fs::path& run_dir);
/// The plate's lowest point above the shell, mm.
double min_height_mm(const PlateSurface& plate);
/// A wear constant written in FILE at LINE (COLUMN's cell): the whole cell one number, finite and
/// > 0, else an InputError naming SUBJECT.
double positive_constant(const std::string& text, const fs::path& file, int line, const std::string& column,
                         const std::string& subject, const std::string& hint = "");

/// The study's smoother plugin, its block validated (study_file.cpp).
PluginPtr<Smoother> make_smoother(const WearStudy& study, const PluginRegistry& registry, const fs::path& out);
/// K from a calibrated study's calibration.csv: the model's hour-weighted K ("all") or one
/// interval's, with its unit (the K_unit column; m^2/N in a file without it) (study_file.cpp).
struct CalibratedConstant {
  double k = 0.0;
  std::string unit;
};
CalibratedConstant calibrated_constant(const fs::path& folder, const std::string& model, const std::string& interval);

/// The study's context while it runs.
struct StudyRun {
  const WearStudy& study;
  PluginRegistry& registry;
  const StudyOptions& options;
  fs::path out;
  const StudyMill& mill;
  std::vector<double> stations_mm;
  PluginPtr<Smoother> smoother;

  std::vector<LibraryHash> libraries;  ///< what computes the study's numbers: its scenario's libraries and the smoother's

  std::ostream& log() const;
  /// A DEM run of the study's scenario with `overrides`, unless it finished before with the same
  /// resolved scenario and libraries; returns whether it ran now. Throws InterruptedError or
  /// NumericalError when the run ends so.
  bool ensure_run(const fs::path& run_dir, std::vector<std::string> overrides, const std::string& what) const;
  /// Whether the run in `run_dir` goes on from a checkpoint (an interrupted or killed run of
  /// the same scenario); otherwise it starts afresh.
  bool resumed(Scenario& scenario, const fs::path& run_dir, const std::string& what) const;
  /// Overrides for a run that continues `state` on another liner, recording after `settle` rotations.
  std::vector<std::string> continued(const fs::path& state, double start_s, const std::string& liner) const;
  std::vector<std::string> from_rest() const;
  /// The run ends at `end_s`; every wear model records from `record_from_s`.
  std::vector<std::string> recording(double end_s, double record_from_s) const;
};

/// A run's liner and master-plate rates of every wear model, from its wear.h5.
struct RunWear {
  PlateMap map;
  PlateSurface plate;
  std::vector<std::size_t> plate_facets;  ///< liner facet of each plate-0 facet
  std::map<std::string, std::vector<double>> master_rate;  ///< per master facet, by model
  std::map<std::string, WearUnits> units;                 ///< by model, from its value unit in wear.h5
  double power_w = NAN;                   ///< mean drive power over the recording window

  std::vector<double> plate_rate(const std::string& model) const;
};

/// The rates, and the drive power from the energy recorder's file as the run's resolved scenario
/// names it (NaN without an energy recorder).
RunWear read_run_wear(const fs::path& run_dir, const StudyRun& s);

/// The calibration (docs/wear-study.md#calibration-wear_constant-calibrate): DEM runs on the
/// measured liners, K fitted per model and interval, calibration.csv, calibration.md and the
/// per-model plots' CSVs. Returns the study's model's K.
/// K's band per model as a calibration wrote it (wear_constant_band.yaml in `folder`): K, its
/// standard error, the intervals' spread, the half-width and its basis. Throws InputError when the
/// folder has none for `model` (a calibration by an earlier millsim: calibrate again).
WearConstantBand read_wear_constant_band(const fs::path& folder, const std::string& model);
/// The file a calibration writes its bands to.
inline constexpr const char* band_file = "wear_constant_band.yaml";

/// K and the model it is for: the study's model, or with wear_model: best the calibration's best.
struct Calibrated {
  double k = 0.0;
  std::string model;
};
Calibrated calibrate(const StudyRun& s, const fs::path& first_run, double first_end_s);

}  // namespace millsim::study
