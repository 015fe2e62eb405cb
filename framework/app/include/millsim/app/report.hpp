#pragma once
/// Post-processing of a run's outputs (`millsim report RUN_DIR`, docs/report.md): pseudo-steady
/// state from the centre of gravity, window averages of the power terms with standard errors,
/// the artificial power, the position density with its limit contour, and the shoulder and toe
/// angles read from that contour (docs/mills.md#outputs-of-a-mill-run).
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace millsim {

/// A numeric CSV table with a header row (the recorders' files), by column.
struct MILLSIM_API CsvColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  bool has(const std::string& name) const;
  /// The column of that name; throws InputError naming the file if it is missing.
  const std::vector<double>& operator[](const std::string& name) const;
  std::filesystem::path file;
  int header_line = 0;     ///< the file's line of the header row (1-based)
  std::vector<int> lines;  ///< the file's line of each row, for messages about a row
};

/// Reads a recorder's CSV; throws InputError with the file and line of a bad value.
MILLSIM_API CsvColumns read_csv_columns(const std::filesystem::path& file);

/// One CSV cell as a number, the whole cell; otherwise InputError "<file>:<line>: column
/// '<column>': expected a number, got '<cell>'".
MILLSIM_API double parse_csv_number(const std::string& cell, const std::filesystem::path& file, int line,
                                    const std::string& column);

struct MeanError {
  double mean = 0.0;
  double error = 0.0;  ///< standard error of the mean (NaN when there are too few samples)
};

/// Mean and standard error by batch means: the samples are cut into `batches` consecutive
/// batches; the error is the standard deviation of the batch means over sqrt(batches), which
/// allows for the correlation of neighbouring samples (tools/window_stats.py does the same).
MILLSIM_API MeanError batch_mean(const std::vector<double>& values, int batches = 10);

/// The pseudo-steady-state criterion (docs/report.md): block means of the centre of gravity's
/// x and z over `block` seconds; the reference is the mean of the blocks in the run's last
/// `reference_fraction`; the steady state starts with the first block from which on every
/// block mean lies within the tolerance of the reference, in x and in z. The tolerance is the
/// largest of `relative` times the reference's distance from the axis (the drive power is
/// m g x_cog omega, so 1 % of it is about 1 % of the power), `sigmas` times the scatter of the
/// reference blocks (estimated from successive differences, so that a drift does not widen it)
/// and `floor`. A charge still drifting through the reference part has no steady state.
struct SteadyCriterion {
  double block = 0.1;
  double reference_fraction = 0.5;
  double relative = 0.01;
  double sigmas = 4.0;
  double floor = 1e-4;  ///< m
  int min_reference_blocks = 4;
  double x_axis = 0.0, z_axis = 0.0;  ///< m: the mill axis
};

struct SteadyState {
  bool found = false;
  double start = 0.0;  ///< s: the first steady block's start
  std::string reason;  ///< why none was found
  double reference_x = 0.0, reference_z = 0.0, tolerance_x = 0.0, tolerance_z = 0.0;
};

MILLSIM_API SteadyState detect_steady_state(const std::vector<double>& time, const std::vector<double>& x,
                                            const std::vector<double>& z, const SteadyCriterion& criterion = {});

/// Values at the centres of a regular grid of cells, row-major (rows along the second axis).
struct MILLSIM_API CellGrid {
  int columns = 0, rows = 0;
  double u_min = 0.0, u_max = 0.0, v_min = 0.0, v_max = 0.0;
  std::vector<double> values;
  double cell_u() const { return (u_max - u_min) / columns; }
  double cell_v() const { return (v_max - v_min) / rows; }
  double u(int column) const { return u_min + (column + 0.5) * cell_u(); }
  double v(int row) const { return v_min + (row + 0.5) * cell_v(); }
  double at(int column, int row) const { return values[static_cast<std::size_t>(row) * columns + column]; }
};

struct Segment {
  double u0, v0, u1, v1;
};

/// The position density limit of docs/mills.md#outputs-of-a-mill-run: the mean over the non-empty cells, divided by 10.
MILLSIM_API double density_limit(const CellGrid& grid);

/// The contour of `grid` at `level` by marching squares between cell centres (saddles resolved
/// by the mean of the four corners), as line segments.
MILLSIM_API std::vector<Segment> contour_segments(const CellGrid& grid, double level);

/// Shoulder and toe angles in degrees from 6 o'clock, positive both ways (docs/mills.md#outputs-of-a-mill-run), where the
/// limit contour leaves the liner: the density is averaged over the cells of a band along the
/// liner (radii band_inner..band_outer from the axis, by default the 5 % of the shell radius
/// just inside the lifter tips, so that balls locked in the liner's valleys and carried round do
/// not count), per degree of angle; walking from 6 o'clock towards the side the liner rises
/// (`rising_sign` * x > 0) and towards the other, the angle where that band density falls below
/// the level is the shoulder and the toe (interpolated between degrees). NaN if the band is
/// below the level at 6 o'clock.
struct ChargeAngles {
  double shoulder_deg = 0.0, toe_deg = 0.0;
};
struct AngleBand {
  double inner = 0.0, outer = 0.0;  ///< m from the axis
  double x_axis = 0.0, z_axis = 0.0;
  double rising_sign = 1.0;
};
MILLSIM_API ChargeAngles charge_angles(const CellGrid& xz, double level, const AngleBand& band);

/// Balls carried round by the liner (a diagnostic for liners whose valleys wedge balls by
/// friction): at one instant, the balls beyond the liner's innermost radius (in its valleys)
/// whose velocity is the liner's rigid rotation within `tolerance`; those above the axis are held
/// against gravity. The mill turns with angular velocity (0, omega_y, 0) about the y axis.
struct CarriedBalls {
  long total = 0, in_valleys = 0, carried = 0, carried_above_axis = 0;
};
MILLSIM_API CarriedBalls count_carried_balls(const std::vector<Vec3>& x, const std::vector<Vec3>& v, double inner_radius,
                                             double omega_y, double tolerance = 0.05);

/// The position density summed over the blocks of a position_density file that lie inside
/// [start, end], per sample.
struct DensityWindow {
  CellGrid xz, xy;
  double start = 0.0, end = 0.0;  ///< the whole blocks used
  long samples = 0;
};
MILLSIM_API DensityWindow read_density_window(const std::filesystem::path& file, double start, double end);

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
