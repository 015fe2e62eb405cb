#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/app/report.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "json.hpp"

namespace millsim {

namespace fs = std::filesystem;

bool CsvColumns::has(const std::string& name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<double>& CsvColumns::operator[](const std::string& name) const {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw InputError(file.string() + ": no column '" + name + "'");
  return columns[static_cast<std::size_t>(it - names.begin())];
}

namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// A time or length for messages, as short as its value allows (2.5, not 2.500000).
std::string short_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

double parse_csv_number(const std::string& cell, const fs::path& file, int line, const std::string& column) {
  std::size_t used = 0;
  double value = std::numeric_limits<double>::quiet_NaN();
  try {
    value = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != cell.size())
    throw InputError(file.string() + ":" + std::to_string(line) + ": column '" + column + "': expected a number, got '" +
                     cell + "'");
  return value;
}

CsvColumns read_csv_columns(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read (missing? the run needs the recorder that writes it)");
  CsvColumns table;
  table.file = file;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> cells = split_commas(line);
    if (table.names.empty()) {
      table.names = cells;
      table.columns.resize(cells.size());
      table.header_line = number;
      continue;
    }
    if (cells.size() != table.names.size())
      throw InputError(file.string() + ":" + std::to_string(number) + ": expected " + std::to_string(table.names.size()) +
                       " values, got " + std::to_string(cells.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) table.columns[c].push_back(parse_csv_number(cells[c], file, number, table.names[c]));
    table.lines.push_back(number);
  }
  if (table.names.empty()) throw InputError(file.string() + ": empty file (expected a header row)");
  return table;
}

MeanError batch_mean(const std::vector<double>& values, int batches) {
  const std::size_t size = values.size() / static_cast<std::size_t>(batches);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (size == 0) return {nan, nan};
  std::vector<double> means(static_cast<std::size_t>(batches), 0.0);
  for (std::size_t b = 0; b < means.size(); ++b) {
    for (std::size_t i = b * size; i < (b + 1) * size; ++i) means[b] += values[i];
    means[b] /= static_cast<double>(size);
  }
  double mean = 0.0, spread = 0.0;
  for (double m : means) mean += m;
  mean /= batches;
  for (double m : means) spread += (m - mean) * (m - mean);
  return {mean, std::sqrt(spread / (batches - 1)) / std::sqrt(static_cast<double>(batches))};
}

namespace {

struct Blocks {
  std::vector<double> start, x, z;
};

Blocks block_means(const std::vector<double>& time, const std::vector<double>& x, const std::vector<double>& z,
                   double length) {
  Blocks blocks;
  std::vector<int> counts;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double start = std::floor(time[i] / length + 1e-9) * length;
    if (blocks.start.empty() || start > blocks.start.back() + 0.5 * length) {
      blocks.start.push_back(start);
      blocks.x.push_back(0.0);
      blocks.z.push_back(0.0);
      counts.push_back(0);
    }
    blocks.x.back() += x[i];
    blocks.z.back() += z[i];
    ++counts.back();
  }
  for (std::size_t b = 0; b < counts.size(); ++b) {
    blocks.x[b] /= counts[b];
    blocks.z[b] /= counts[b];
  }
  return blocks;
}

/// Mean of v[from..] and the scatter of its values estimated from successive differences
/// (sqrt(mean (v[i+1] - v[i])^2 / 2)), which a slow drift does not inflate.
std::pair<double, double> mean_and_scatter(const std::vector<double>& v, std::size_t from) {
  double mean = 0.0, squares = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) mean += v[i];
  mean /= static_cast<double>(v.size() - from);
  for (std::size_t i = from + 1; i < v.size(); ++i) squares += (v[i] - v[i - 1]) * (v[i] - v[i - 1]);
  const std::size_t differences = v.size() - from - 1;
  return {mean, differences > 0 ? std::sqrt(squares / differences / 2.0) : 0.0};
}

}  // namespace

SteadyState detect_steady_state(const std::vector<double>& time, const std::vector<double>& x,
                                const std::vector<double>& z, const SteadyCriterion& criterion) {
  SteadyState result;
  if (time.size() < 2) {
    result.reason = "fewer than two samples";
    return result;
  }
  const Blocks blocks = block_means(time, x, z, criterion.block);
  const double reference_start = time.back() - criterion.reference_fraction * (time.back() - time.front());
  std::size_t first_reference = 0;
  while (first_reference < blocks.start.size() && blocks.start[first_reference] < reference_start - 1e-9) ++first_reference;
  if (blocks.start.size() - first_reference < static_cast<std::size_t>(criterion.min_reference_blocks)) {
    std::ostringstream why;
    why << "the run is too short: its last " << criterion.reference_fraction * 100 << " % holds fewer than "
        << criterion.min_reference_blocks << " blocks of " << criterion.block << " s";
    result.reason = why.str();
    return result;
  }
  const auto [mx, sx] = mean_and_scatter(blocks.x, first_reference);
  const auto [mz, sz] = mean_and_scatter(blocks.z, first_reference);
  result.reference_x = mx;
  result.reference_z = mz;
  const double relative = criterion.relative * std::hypot(mx - criterion.x_axis, mz - criterion.z_axis);
  result.tolerance_x = std::max({criterion.sigmas * sx, relative, criterion.floor});
  result.tolerance_z = std::max({criterion.sigmas * sz, relative, criterion.floor});
  std::size_t first = blocks.start.size();
  while (first > 0 && std::abs(blocks.x[first - 1] - mx) <= result.tolerance_x &&
         std::abs(blocks.z[first - 1] - mz) <= result.tolerance_z)
    --first;
  if (first > first_reference) {
    result.reason = "the centre of gravity still drifts in the run's last part";
    return result;
  }
  result.found = true;
  result.start = std::max(blocks.start[first], time.front());
  return result;
}

double density_limit(const CellGrid& grid) {
  double sum = 0.0;
  long filled = 0;
  for (double v : grid.values)
    if (v > 0.0) {
      sum += v;
      ++filled;
    }
  return filled > 0 ? sum / filled / 10.0 : 0.0;
}

namespace {

/// Where the contour crosses the edge between two cell centres (linear interpolation).
std::pair<double, double> crossing(double ua, double va, double fa, double ub, double vb, double fb, double level) {
  const double t = (level - fa) / (fb - fa);
  return {ua + t * (ub - ua), va + t * (vb - va)};
}

}  // namespace

std::vector<Segment> contour_segments(const CellGrid& grid, double level) {
  std::vector<Segment> segments;
  for (int row = 0; row + 1 < grid.rows; ++row) {
    for (int column = 0; column + 1 < grid.columns; ++column) {
      // corners counter-clockwise: (c, r), (c+1, r), (c+1, r+1), (c, r+1); edge k joins corner k and k+1
      const int cu[4] = {column, column + 1, column + 1, column};
      const int cv[4] = {row, row, row + 1, row + 1};
      double f[4];
      bool high[4];
      for (int k = 0; k < 4; ++k) {
        f[k] = grid.at(cu[k], cv[k]);
        high[k] = f[k] >= level;
      }
      std::vector<std::pair<double, double>> points;
      std::vector<int> edges;
      for (int k = 0; k < 4; ++k) {
        const int next = (k + 1) % 4;
        if (high[k] == high[next]) continue;
        points.push_back(crossing(grid.u(cu[k]), grid.v(cv[k]), f[k], grid.u(cu[next]), grid.v(cv[next]), f[next], level));
        edges.push_back(k);
      }
      if (points.size() == 2) {
        segments.push_back({points[0].first, points[0].second, points[1].first, points[1].second});
      } else if (points.size() == 4) {
        // saddle: if the centre is on corner 0's side, corner 0's region links across the square and
        // the two other corners are cut off (edges 0-1 and 2-3); otherwise corner 0 is (3-0, 1-2)
        const bool centre_high = 0.25 * (f[0] + f[1] + f[2] + f[3]) >= level;
        const bool link_corner0 = centre_high == high[0];
        const int pairs[2][2] = {{link_corner0 ? 0 : 3, link_corner0 ? 1 : 0}, {link_corner0 ? 2 : 1, link_corner0 ? 3 : 2}};
        for (const auto& pair : pairs)
          segments.push_back({points[pair[0]].first, points[pair[0]].second, points[pair[1]].first, points[pair[1]].second});
      }
    }
  }
  return segments;
}

namespace {

/// The mean band density per degree from 6 o'clock, index 0..359 for -180..180 degrees.
std::vector<double> band_profile(const CellGrid& xz, const AngleBand& band) {
  std::vector<double> sum(360, 0.0), count(360, 0.0);
  for (int row = 0; row < xz.rows; ++row) {
    for (int column = 0; column < xz.columns; ++column) {
      const double dx = xz.u(column) - band.x_axis, dz = xz.v(row) - band.z_axis, r = std::hypot(dx, dz);
      if (r < band.inner || r > band.outer) continue;
      const double degrees = std::atan2(band.rising_sign * dx, -dz) * 180.0 / std::numbers::pi;
      const int bin = std::clamp(static_cast<int>(std::floor(degrees + 180.0)), 0, 359);
      sum[bin] += xz.at(column, row);
      count[bin] += 1.0;
    }
  }
  for (int b = 0; b < 360; ++b) sum[b] = count[b] > 0.0 ? sum[b] / count[b] : 0.0;
  return sum;
}

/// Walks from the bin at 6 o'clock in `step` (+1 or -1) until the profile falls below `level`;
/// returns the angle of the crossing, interpolated between bin centres.
double walk_to_edge(const std::vector<double>& profile, double level, int step) {
  int bin = step > 0 ? 180 : 179;  // the bins just either side of 6 o'clock
  while (true) {
    const int next = bin + step;
    if (next < 0 || next > 359) return 180.0;  // dense all round
    if (profile[next] < level) {
      const double centre = bin - 180 + 0.5, t = (profile[bin] - level) / (profile[bin] - profile[next]);
      return std::abs(centre + step * t);
    }
    bin = next;
  }
}

}  // namespace

ChargeAngles charge_angles(const CellGrid& xz, double level, const AngleBand& band) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> profile = band_profile(xz, band);
  if (profile[180] < level || profile[179] < level) return {nan, nan};
  return {walk_to_edge(profile, level, +1), walk_to_edge(profile, level, -1)};
}

CarriedBalls count_carried_balls(const std::vector<Vec3>& x, const std::vector<Vec3>& v, double inner_radius,
                                 double omega_y, double tolerance) {
  CarriedBalls result;
  result.total = static_cast<long>(x.size());
  const Vec3 omega(0.0, omega_y, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 radial(x[i].x(), 0.0, x[i].z());
    if (radial.norm() <= inner_radius) continue;
    ++result.in_valleys;
    if ((v[i] - omega.cross(radial)).norm() > tolerance) continue;
    ++result.carried;
    if (x[i].z() > 0.0) ++result.carried_above_axis;
  }
  return result;
}

namespace {

CellGrid empty_grid(const H5File& h5, const char* second_axis, const char* rows_key) {
  CellGrid grid;
  grid.columns = static_cast<int>(h5.int_attribute("/", "cells"));
  grid.rows = static_cast<int>(h5.int_attribute("/", rows_key));
  grid.u_min = h5.double_attribute("/", "x_min_m");
  grid.u_max = h5.double_attribute("/", "x_max_m");
  grid.v_min = h5.double_attribute("/", std::string(second_axis) + "_min_m");
  grid.v_max = h5.double_attribute("/", std::string(second_axis) + "_max_m");
  grid.values.assign(static_cast<std::size_t>(grid.columns) * grid.rows, 0.0);
  return grid;
}

void add_block(CellGrid& grid, const std::vector<double>& counts) {
  for (std::size_t i = 0; i < counts.size(); ++i) grid.values[i] += counts[i];
}

}  // namespace

DensityWindow read_density_window(const fs::path& file, double start, double end) {
  H5File h5 = H5File::open(file);
  DensityWindow window;
  window.xz = empty_grid(h5, "z", "cells");
  window.xy = empty_grid(h5, "y", "y_cells");
  window.start = std::numeric_limits<double>::infinity();
  window.end = -window.start;
  const std::size_t columns = static_cast<std::size_t>(window.xz.columns);
  for (const std::string& name : h5.members("/blocks")) {
    const std::string block = "/blocks/" + name;
    const double block_start = h5.double_attribute(block, "start_s"), block_end = h5.double_attribute(block, "end_s");
    if (block_start < start - 1e-9 || block_end > end + 1e-9) continue;
    add_block(window.xz, h5.read_doubles(block + "/xz", columns));
    add_block(window.xy, h5.read_doubles(block + "/xy", columns));
    window.samples += h5.int_attribute(block, "samples");
    window.start = std::min(window.start, block_start);
    window.end = std::max(window.end, block_end);
  }
  if (window.samples == 0)
    throw InputError(file.string() + ": no whole density block of " + short_number(h5.double_attribute("/", "block_s")) +
                     " s lies inside the window " + short_number(start) + "-" + short_number(end) + " s");
  for (CellGrid* grid : {&window.xz, &window.xy})
    for (double& v : grid->values) v /= static_cast<double>(window.samples);
  return window;
}

namespace {

/// The mill numbers of summary.json's `derived` map (JSON is YAML), by suffix.
struct MillInfo {
  double shell_radius = 0.0, inner_radius = 0.0, mean_radius = 0.0, rpm = 0.0;
};

MillInfo read_mill_info(const fs::path& run_dir) {
  MillInfo info;
  const fs::path file = run_dir / "summary.json";
  if (!fs::exists(file)) return info;
  for (const auto& item : YAML::LoadFile(file.string())["derived"]) {
    const std::string key = item.first.as<std::string>();
    if (ends_with(key, ".shell_diameter_m")) info.shell_radius = 0.5 * item.second.as<double>();
    if (ends_with(key, ".inner_diameter_m")) info.inner_radius = 0.5 * item.second.as<double>();
    if (ends_with(key, ".mean_diameter_m")) info.mean_radius = 0.5 * item.second.as<double>();
    if (ends_with(key, ".rpm")) info.rpm = item.second.as<double>();
  }
  return info;
}

/// The records whose interval (previous record, this record] has its middle inside
/// [start, end]: an interval average belongs to the window it mostly covers, also when dt does
/// not divide the record interval and a record falls just after the window's start. The first
/// record closes no interval and belongs to no window.
std::vector<std::size_t> window_records(const std::vector<double>& time, double start, double end) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 1; i < time.size(); ++i) {
    const double middle = 0.5 * (time[i - 1] + time[i]);
    if (middle >= start - 1e-12 && middle <= end + 1e-12) kept.push_back(i);
  }
  return kept;
}

std::vector<double> picked(const std::vector<double>& values, const std::vector<std::size_t>& records) {
  std::vector<double> kept;
  kept.reserve(records.size());
  for (std::size_t i : records) kept.push_back(values[i]);
  return kept;
}

/// The window from the centre of gravity's steady state, or the options; `t` the record times.
void choose_window(Report& report, const std::vector<double>& t, const CsvColumns* cog, const ReportOptions& options) {
  if (cog != nullptr) {
    report.steady = detect_steady_state(t, (*cog)["x_m"], (*cog)["z_m"], options.steady);
  } else {
    report.steady.found = false;
    report.steady.reason = "no centre_of_gravity_csv recorder";
  }
  const double run_end = t.empty() ? 0.0 : t.back(), run_start = t.empty() ? 0.0 : t.front();
  report.window_end = options.to >= 0.0 ? options.to : run_end;
  if (options.from >= 0.0) {
    report.window_start = options.from;
    if (report.steady.found && report.steady.start > options.from + 1e-9)
      report.notes.push_back("the window starts before the detected steady state (" + short_number(report.steady.start) +
                             " s)");
  } else if (report.steady.found) {
    report.window_start = report.steady.start;
  } else {
    report.window_start = run_start;
    report.notes.push_back("no pseudo-steady state detected (" + report.steady.reason +
                           "): the averages cover the whole run");
  }
  if (!(report.window_end > report.window_start))
    throw InputError("the averaging window " + short_number(report.window_start) + "-" +
                     short_number(report.window_end) + " s is empty");
}

void average_powers(Report& report, const CsvColumns& energy) {
  for (const char* needed : {"drive_avg_W", "dissipation_avg_W", "artificial_avg_W"})
    if (!energy.has(needed))
      throw InputError(energy.file.string() + ": no column '" + needed + "' (expected the file of an energy_csv recorder)");
  const std::vector<std::size_t> records = window_records(energy["time_s"], report.window_start, report.window_end);
  for (const std::string& name : energy.names) {
    const bool averaged = ends_with(name, "_avg_W");
    const bool per_body = name.rfind("drive_", 0) == 0 && !averaged && name != "drive_W" && name != "drive_J";
    if (!averaged && !per_body) continue;
    report.power[name] = batch_mean(picked(energy[name], records));
  }
  report.samples = static_cast<long>(records.size());
  const MeanError drive = report.power["drive_avg_W"], artificial = report.power["artificial_avg_W"];
  report.artificial_pct = {100.0 * artificial.mean / drive.mean, 100.0 * artificial.error / std::abs(drive.mean)};
  const double dissipation = report.power["dissipation_avg_W"].mean;
  for (const char* term : {"normal", "tangential", "sliding", "clamp"})
    report.dissipation_share_pct[term] = 100.0 * report.power[std::string(term) + "_avg_W"].mean / dissipation;
}

void write_grid(const CellGrid& grid, const fs::path& file, const std::string& u, const std::string& v) {
  std::ofstream out(file);
  out << "# position density: balls per cell and sample (cell centres; docs/mills.md#outputs-of-a-mill-run)\n"
      << u << "," << v << ",balls_per_cell\n";
  out << std::setprecision(8);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.columns; ++c) out << grid.u(c) << ',' << grid.v(r) << ',' << grid.at(c, r) << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_contour(const std::vector<Segment>& segments, const fs::path& file, double level) {
  std::ofstream out(file);
  out << "# position density limit contour at " << level << " balls per cell and sample (segments)\n"
      << "x0_m,z0_m,x1_m,z1_m\n"
      << std::setprecision(8);
  for (const Segment& s : segments) out << s.u0 << ',' << s.v0 << ',' << s.u1 << ',' << s.v1 << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void add_density(Report& report, const fs::path& file, const MillInfo& mill, const ReportOptions& options) {
  report.density = read_density_window(file, report.window_start, report.window_end);
  report.has_density = true;
  report.limit = density_limit(report.density.xz);
  const std::vector<Segment> contour = contour_segments(report.density.xz, report.limit);
  const double width = options.band >= 0.0 ? options.band : 0.05 * mill.shell_radius;
  report.band = {mill.inner_radius - width, mill.inner_radius, 0.0, 0.0, +1.0};  // a `mill` turns negatively about +y
  report.angles = charge_angles(report.density.xz, report.limit, report.band);
  write_grid(report.density.xz, report.output / "density_xz.csv", "x_m", "z_m");
  write_grid(report.density.xy, report.output / "density_xy.csv", "x_m", "y_m");
  write_contour(contour, report.output / "limit_contour_xz.csv", report.limit);
}

std::string json_mean_error(const MeanError& m) {
  return "[" + json_number(m.mean) + ", " + json_number(m.error) + "]";
}

void write_json(const Report& r, const MillInfo& mill) {
  std::ofstream out(r.output / "report.json");
  out << "{\n  \"run\": " << json_string(r.run.string()) << ",\n";
  out << "  \"steady_state\": {\"found\": " << (r.steady.found ? "true" : "false")
      << ", \"start_s\": " << json_number(r.steady.found ? r.steady.start : NAN) << ", \"reason\": " << json_string(r.steady.reason)
      << ", \"tolerance_x_m\": " << json_number(r.steady.tolerance_x) << ", \"tolerance_z_m\": " << json_number(r.steady.tolerance_z)
      << "},\n";
  out << "  \"window_s\": [" << json_number(r.window_start) << ", " << json_number(r.window_end) << "],\n"
      << "  \"samples\": " << r.samples << ",\n  \"power_W\": {";
  for (auto it = r.power.begin(); it != r.power.end(); ++it)
    out << (it == r.power.begin() ? "" : ", ") << json_string(it->first) << ": " << json_mean_error(it->second);
  out << "},\n  \"artificial_pct\": " << (r.has_power ? json_mean_error(r.artificial_pct) : "null")
      << ",\n  \"dissipation_share_pct\": {";
  for (auto it = r.dissipation_share_pct.begin(); it != r.dissipation_share_pct.end(); ++it)
    out << (it == r.dissipation_share_pct.begin() ? "" : ", ") << json_string(it->first) << ": " << json_number(it->second);
  if (r.has_centre_of_gravity)
    out << "},\n  \"centre_of_gravity_m\": {\"x\": " << json_mean_error(r.cog_x) << ", \"z\": " << json_mean_error(r.cog_z) << "},\n";
  else
    out << "},\n  \"centre_of_gravity_m\": null,\n";
  if (r.has_density)
    out << "  \"density\": {\"window_s\": [" << json_number(r.density.start) << ", " << json_number(r.density.end)
        << "], \"samples\": " << r.density.samples << ", \"limit_balls_per_cell\": " << json_number(r.limit)
        << ", \"shoulder_deg\": " << json_number(r.angles.shoulder_deg) << ", \"toe_deg\": " << json_number(r.angles.toe_deg)
        << ", \"band_m\": [" << json_number(r.band.inner) << ", " << json_number(r.band.outer) << "]},\n";
  if (r.has_final_state)
    out << "  \"carried_balls\": {\"total\": " << r.carried.total << ", \"in_valleys\": " << r.carried.in_valleys
        << ", \"carried\": " << r.carried.carried << ", \"carried_above_axis\": " << r.carried.carried_above_axis << "},\n";
  out << "  \"mill\": {\"shell_radius_m\": " << json_number(mill.shell_radius) << ", \"inner_radius_m\": "
      << json_number(mill.inner_radius) << ", \"mean_radius_m\": " << json_number(mill.mean_radius) << "},\n";
  out << "  \"notes\": [";
  for (std::size_t i = 0; i < r.notes.size(); ++i) out << (i ? ", " : "") << json_string(r.notes[i]);
  out << "]\n}\n";
  if (!out) throw std::runtime_error("cannot write " + (r.output / "report.json").string());
}

std::string format(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

void write_markdown(const Report& r) {
  std::ofstream out(r.output / "report.md");
  out << "# Report of " << r.run.string() << "\n\n";
  out << "Window " << format(r.window_start, 3) << "-" << format(r.window_end, 3) << " s (" << r.samples << " samples; "
      << (r.steady.found ? "steady state detected from " + format(r.steady.start, 2) + " s" : "no steady state detected")
      << "). Errors are standard errors by batch means.\n\n| quantity | mean | standard error |\n|---|---:|---:|\n";
  const std::vector<std::pair<std::string, std::string>> labels{
      {"drive_avg_W", "rotation power (drive)"}, {"normal_avg_W", "normal damping"}, {"tangential_avg_W", "tangential"},
      {"sliding_avg_W", "sliding"}, {"clamp_avg_W", "clamp loss"}, {"dissipation_avg_W", "dissipation (all four)"},
      {"artificial_avg_W", "artificial power (rotation - dissipation)"}};
  auto row = [&](const std::string& label, const MeanError& value) {
    out << "| " << label << " | " << format(value.mean, 1) << " W | " << format(value.error, 1) << " W |\n";
  };
  for (const auto& [name, label] : labels)
    if (r.power.count(name)) row(label, r.power.at(name));
  for (const auto& [name, value] : r.power)  // per body: means of the instantaneous samples
    if (!ends_with(name, "_avg_W")) row(name.substr(0, name.size() - 2) + " (samples)", value);
  if (r.has_power)
    out << "| artificial power | " << format(r.artificial_pct.mean, 2) << " % | " << format(r.artificial_pct.error, 2) << " % |\n";
  if (r.has_centre_of_gravity)
    out << "| centre of gravity x | " << format(1000 * r.cog_x.mean, 2) << " mm | " << format(1000 * r.cog_x.error, 2) << " mm |\n"
        << "| centre of gravity z | " << format(1000 * r.cog_z.mean, 2) << " mm | " << format(1000 * r.cog_z.error, 2) << " mm |\n";
  if (r.has_density)
    out << "\nPosition density over " << format(r.density.start, 2) << "-" << format(r.density.end, 2) << " s ("
        << r.density.samples << " samples), limit " << format(r.limit, 4) << " balls per cell and sample: shoulder "
        << format(r.angles.shoulder_deg, 1) << " deg, toe " << format(r.angles.toe_deg, 1) << " deg from 6 o'clock.\n";
  if (r.has_final_state)
    out << "\nIn the final state " << r.carried.in_valleys << " balls lie beyond the liner's innermost radius; "
        << r.carried.carried << " of them (" << format(100.0 * r.carried.carried / r.carried.total, 1)
        << " % of the charge) move with the liner, " << r.carried.carried_above_axis
        << " of those above the axis, held there against gravity.\n";
  for (const std::string& note : r.notes) out << "\nNote: " << note << "\n";
}

}  // namespace

RunFiles find_run_files(const fs::path& run_dir) {
  const fs::path resolved = run_dir / "scenario.resolved.yaml";
  if (!fs::exists(resolved))
    throw InputError(resolved.string() + ": not found; " + run_dir.string() +
                     " is not the output folder of a millsim run (every run writes scenario.resolved.yaml)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(resolved.string());
  } catch (const YAML::Exception& e) {
    throw InputError(resolved.string() + ": cannot read it: " + e.what());
  }
  RunFiles files;
  const std::map<std::string, fs::path*> wanted{{"energy_csv", &files.energy},
                                                {"centre_of_gravity_csv", &files.centre_of_gravity},
                                                {"position_density", &files.position_density}};
  for (const auto& recorder : root["recorders"]) {
    const auto it = wanted.find(recorder["type"] ? recorder["type"].as<std::string>() : "");
    if (it == wanted.end() || !it->second->empty()) continue;  // the first of a type is reported
    if (!recorder["file"]) continue;
    *it->second = run_dir / recorder["file"].as<std::string>();
    if (!fs::exists(*it->second))
      throw InputError(it->second->string() + ": not found, though the run's " + it->first +
                       " recorder writes it (was the run interrupted, or the file moved?)");
  }
  const YAML::Node final_state = root["output"]["final_state"];
  if ((!final_state || final_state.as<bool>()) && fs::exists(run_dir / "final_state.h5"))
    files.final_state = run_dir / "final_state.h5";
  return files;
}

Report make_report(const fs::path& run_dir, const ReportOptions& options) {
  Report report;
  report.run = run_dir;
  const RunFiles files = find_run_files(run_dir);
  if (files.energy.empty() && files.centre_of_gravity.empty())
    throw InputError(run_dir.string() + ": nothing to report: the run had neither an energy_csv nor a "
                     "centre_of_gravity_csv recorder (scenario.resolved.yaml)");
  report.output = options.output.empty() ? run_dir / "report" : options.output;
  fs::create_directories(report.output);
  const CsvColumns cog = files.centre_of_gravity.empty() ? CsvColumns{} : read_csv_columns(files.centre_of_gravity);
  const CsvColumns energy = files.energy.empty() ? CsvColumns{} : read_csv_columns(files.energy);
  const MillInfo mill = read_mill_info(run_dir);
  const bool with_cog = !files.centre_of_gravity.empty();
  choose_window(report, with_cog ? cog["time_s"] : energy["time_s"], with_cog ? &cog : nullptr, options);
  if (files.energy.empty()) {
    report.notes.push_back("no energy_csv recorder: no powers, dissipation shares or artificial power");
  } else {
    average_powers(report, energy);
    report.has_power = true;
  }
  if (with_cog) {
    const std::vector<std::size_t> records = window_records(cog["time_s"], report.window_start, report.window_end);
    report.cog_x = batch_mean(picked(cog["x_m"], records));
    report.cog_z = batch_mean(picked(cog["z_m"], records));
    report.has_centre_of_gravity = true;
  } else {
    report.notes.push_back("no centre_of_gravity_csv recorder: no steady-state detection and no centre of gravity");
  }
  if (!files.position_density.empty()) {
    if (!(mill.inner_radius > 0.0))
      report.notes.push_back("no mill body in summary.json's derived numbers: no shoulder and toe");
    else
      add_density(report, files.position_density, mill, options);
  } else {
    report.notes.push_back("no position_density recorder: no density plot, shoulder or toe");
  }
  if (!files.final_state.empty() && mill.inner_radius > 0.0) {
    const H5File state = H5File::open(files.final_state);
    const double omega_y = -mill.rpm * 2.0 * std::numbers::pi / 60.0;  // a `mill` turns negatively about +y
    report.carried = count_carried_balls(state.read_vec3("/spheres/x"), state.read_vec3("/spheres/v"), mill.inner_radius,
                                         omega_y);
    report.has_final_state = true;
  }
  write_json(report, mill);
  write_markdown(report);
  return report;
}

}  // namespace millsim
