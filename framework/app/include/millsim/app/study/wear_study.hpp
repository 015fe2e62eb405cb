#pragma once
/// The multi-step liner-wear study (docs/wear-study.md): a study file with a
/// top-level `study:` block of type `wear`, run by `millsim run` and reported by `millsim report`.
/// Per step: a DEM run on the step's liner (from rest, or from the previous run's final state with
/// one settling rotation), the master plate's rates of the chosen wear model, K (given, or
/// calibrated on measured profiles first), the geometry update, the smoother, regularisation,
/// the next liner. Resumable at step granularity: finished runs and steps are skipped.
#include <millsim/app/run/provenance.hpp>
#include <millsim/export.hpp>
#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace millsim {

/// Whether a YAML file is a study file (a top-level `study` key) rather than a scenario.
MILLSIM_API bool is_study_file(const std::filesystem::path& file);

/// What a study needs from its scenario, found when the study is read.
struct MILLSIM_API StudyMill {
  int body = -1;             ///< index in `bodies` of the mill with a liner
  std::string mesh_name;     ///< its liner mesh
  int plates = 0;
  bool periodic = false;
  double period_s = 0.0;     ///< one rotation
  double density = 0.0;      ///< of the liner material, kg/m^3
  std::vector<std::string> wear_models;  ///< types, in the scenario's order
};

/// The `wear_model` that takes the model the calibration ranks first (docs/wear-study.md#calibration-wear_constant-calibrate).
inline constexpr const char* best_wear_model = "best";

struct MILLSIM_API WearStudy {
  std::filesystem::path file, dir;  ///< the study file and its folder (relative paths resolve here)
  std::string name;
  std::filesystem::path scenario;   ///< the mill scenario (absolute)
  std::string model;                ///< the wear model (a `type` of the scenario's wear list) that moves the liner, or best_wear_model until the calibration picks it
  bool calibrate = true;            ///< K from the measured profiles first
  double wear_constant = 0.0;       ///< m^2/N, when given
  std::filesystem::path constant_from;  ///< or: the study whose calibration gives K (wear_constant: {from_study})
  std::string constant_interval = "all";
  double constant_scale = 1.0;
  std::map<double, std::filesystem::path> calibration_profiles;  ///< hours -> plate profile CSV
  int calibration_segments = 35;    ///< equal segments per plate of the real wear on a 2D mesh (a 1D mesh: its own)
  YAML::Node smoother;              ///< the smoother block (type and its parameters)
  std::vector<double> steps;        ///< operating hours of the liners the DEM runs on; the last: the end
  std::vector<double> outputs;      ///< hours at which profiles are written
  std::filesystem::path measured;   ///< measured profiles CSV (x_mm, <h>h_avg or <h>h_max/_min), may be empty
  double shell_radius = 0.0;        ///< m, the datum of the measured heights
  double first_rotations = 2, settle_rotations = 1, record_rotations = 3;  ///< of the mill; fractions allowed
  double life_limit_mm = 0.0;       ///< smallest plate height above the shell the liner may reach
  bool bands = false;               ///< also run the study at K - and + its band's half-width (docs/wear-study.md#bands)
  std::filesystem::path output_dir;
  std::vector<std::string> scenario_overrides;  ///< --set of the study file's `set:` list
  std::vector<std::string> scenario_override_sources;  ///< where each was written (the study file's line, or a sweep's)
  YAML::Node resolved;              ///< the study file after --set overrides, with defaults
  StudyMill mill;                   ///< from the scenario
};

/// Reads and validates a study file (every problem at once, InputError with file:line), loading
/// its scenario once to check the wear model, the smoother's block and the liner.
/// `override_sources` as for apply_overrides (a sweep's file:line of each override).
MILLSIM_API WearStudy read_wear_study(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                                      PluginRegistry& registry, const std::vector<std::string>& override_sources = {});

struct MILLSIM_API StudyOptions {
  std::filesystem::path output_dir;  ///< empty: runs/<study name>
  int threads = 0;
  std::ostream* log = nullptr;
  bool progress_lines = true;
  int stop_after_steps = -1;         ///< tests: stop after this many finished steps (-1: run to the end)
};

/// What computes a study's numbers: its scenario's libraries (millsim/app/run/provenance.hpp) and
/// its smoother's.
MILLSIM_API std::vector<LibraryHash> study_libraries(const WearStudy& study, const Scenario& scenario,
                                                     const PluginRegistry& registry);

/// For `wear_constant: {from_study}`: runs the source study as far as its calibration unless it
/// has one (runs/<source name>). Returns that folder (empty when K does not come from a study).
MILLSIM_API std::filesystem::path calibrate_constant_source(const WearStudy& study, PluginRegistry& registry,
                                                            const StudyOptions& options);

/// Runs the study (skipping what a previous invocation finished) and writes its report.
/// Returns the output folder.
MILLSIM_API std::filesystem::path run_wear_study(const WearStudy& study, PluginRegistry& registry,
                                                 const StudyOptions& options);

/// Rewrites report.md (and the plots, with `plots`) from a study folder's files.
MILLSIM_API std::vector<std::string> report_wear_study(const std::filesystem::path& output_dir, bool plots = true);

}  // namespace millsim
