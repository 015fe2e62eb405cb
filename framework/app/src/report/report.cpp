// `millsim report RUN_DIR` (docs/report.md): the run's files found through its resolved scenario,
// the window and its averages, the density and charge angles, report.json and report.md.
#include <millsim/app/report/report.hpp>

#include <millsim/app/files/json.hpp>
#include <millsim/app/report/text.hpp>
#include <millsim/app/scene/mill.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}


}  // namespace

namespace {

/// The mill of summary.json's `derived` map (JSON is YAML), as MillFacts reads it back.
struct MillInfo {
  double shell_radius = 0.0, inner_radius = 0.0, mean_radius = 0.0, rpm = 0.0;
};

MillInfo read_mill_info(const fs::path& run_dir) {
  MillInfo info;
  const fs::path file = run_dir / "summary.json";
  if (!fs::exists(file)) return info;
  std::map<std::string, double> derived;
  for (const auto& item : YAML::LoadFile(file.string())["derived"])
    derived[item.first.as<std::string>()] = item.second.as<double>();
  const std::vector<MillFacts> mills = MillFacts::read_from(derived);
  if (mills.empty()) return info;
  const MillFacts& mill = mills.back();  // several mills: the last by name, as the numbers were read before
  info.shell_radius = 0.5 * mill.shell_diameter_m;
  info.inner_radius = 0.5 * mill.inner_diameter_m;
  info.mean_radius = 0.5 * mill.mean_diameter_m;
  info.rpm = mill.rpm;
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
