#pragma once
/// Post-processing of a run's outputs (`millsim report RUN_DIR`, docs/report.md): pseudo-steady
/// state from the centre of gravity, window averages of the power terms with standard errors,
/// the artificial power, the position density with its limit contour, and the shoulder and toe
/// angles read from that contour (docs/mills.md#outputs-of-a-mill-run).
#include <millsim/app/report/charge_shape.hpp>
#include <millsim/app/report/statistics.hpp>
#include <millsim/export.hpp>
#include <millsim/io/csv.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace millsim {

struct ReportOptions {
  double from = -1.0;  ///< s: the window's start; < 0: the detected steady state's start
  double to = -1.0;    ///< s: the window's end; < 0: the run's end
  double band = -1.0;  ///< m: shoulder/toe band width inside the lifter tips; < 0: 5 % of the shell radius
  std::filesystem::path output;  ///< default RUN_DIR/report
  SteadyCriterion steady;
};

/// What `millsim report` computed; also written as report.json and report.md.
struct Report {
  std::filesystem::path run, output;
  SteadyState steady;
  double window_start = 0.0, window_end = 0.0;
  long samples = 0;
  bool has_power = false;  ///< the run had an energy_csv recorder
  std::map<std::string, MeanError> power;  ///< W, by energy.csv's averaged columns (drive, normal, ...)
  MeanError artificial_pct;
  std::map<std::string, double> dissipation_share_pct;
  bool has_centre_of_gravity = false;  ///< the run had a centre_of_gravity_csv recorder
  MeanError cog_x, cog_z;
  bool has_density = false;
  DensityWindow density;
  double limit = 0.0;
  ChargeAngles angles;
  AngleBand band;
  bool has_final_state = false;
  CarriedBalls carried;  ///< in the final state
  std::vector<std::string> notes;  ///< warnings a reader must see (no steady state found, ...)
};

/// The files of a run that the report reads, found through RUN_DIR/scenario.resolved.yaml (the
/// recorders' types and file names); empty paths for recorders that were not on.
struct MILLSIM_API RunFiles {
  std::filesystem::path energy;             ///< energy_csv's file
  std::filesystem::path centre_of_gravity;  ///< centre_of_gravity_csv's file
  std::filesystem::path position_density;   ///< position_density's file
  std::filesystem::path final_state;        ///< final_state.h5, when written
};
/// Throws InputError when the folder holds no resolved scenario, or a recorder's file is missing.
MILLSIM_API RunFiles find_run_files(const std::filesystem::path& run_dir);

/// Reads the files find_run_files() names and summary.json, and writes report.json, report.md
/// and the density data to the output; says in its notes what it cannot report and why.
MILLSIM_API Report make_report(const std::filesystem::path& run_dir, const ReportOptions& options);

}  // namespace millsim
