// The wear study's report (docs/wear-study.md#files-of-a-study-folder): per output hour the lowest
// point, the worn volume and mass, the error against the measured profile and a uniform loss's,
// the axial grooves of a 2D plate; the liner's life, the power per step, the DEM wall time;
// study.csv and report.md.
#include "study_kit.hpp"

#include <millsim/io/csv.hpp>
#include <millsim/atomic_file.hpp>
#include <millsim/error.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>

namespace millsim {

using namespace study;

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


/// A number with `digits` decimals for the tables ("-" when not finite, no "-0.0").
std::string cell(double v, int digits) {
  std::ostringstream c;
  if (std::isfinite(v)) c << std::fixed << std::setprecision(digits) << (std::abs(v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : v);
  else c << "-";
  return c.str();
}

/// What the report reads of a study folder.
struct StudyFolder {
  fs::path out;
  YAML::Node info;
  std::vector<double> steps, hours;  ///< the steps; every step and output hour, rising
  CsvColumns measured;               ///< empty without measured profiles
  std::vector<double> start_measured;
  double density = 0.0, limit = 0.0;
  PlateSurface start;
  bool two_d = false;
};

StudyFolder read_study_folder(const fs::path& out) {
  if (!fs::exists(out / "study_info.yaml"))
    throw InputError(out.string() + ": not a study folder (no study_info.yaml; `millsim run STUDY.yaml` writes one)");
  StudyFolder f;
  f.out = out;
  f.info = YAML::LoadFile((out / "study_info.yaml").string());
  f.steps = f.info["steps"].as<std::vector<double>>();
  f.hours = f.info["outputs"].as<std::vector<double>>();
  f.hours.insert(f.hours.end(), f.steps.begin(), f.steps.end());
  std::sort(f.hours.begin(), f.hours.end());
  f.hours.erase(std::unique(f.hours.begin(), f.hours.end()), f.hours.end());
  const std::string measured_file = f.info["measured"].as<std::string>("");
  if (!measured_file.empty()) f.measured = read_csv_columns(measured_file);
  f.density = f.info["density_kg_m3"].as<double>();
  f.limit = f.info["life_limit_mm"].as<double>();
  const fs::path first_plate = out / "plates" / ("plate_" + hours_text(f.steps.front()) + ".h5");
  if (!fs::exists(first_plate)) throw InputError(out.string() + ": the study has no liner yet (its first step has not finished)");
  f.start = read_plate_file(first_plate);
  if (!f.measured.names.empty()) f.start_measured = measured_at(f.measured, f.steps.front());
  f.two_d = is_2d_plate(f.start);
  return f;
}

/// The liner at one hour against the measured profile.
struct LinerRow {
  double hours = 0.0, low = 0.0, volume = 0.0;
  ProfileError e, uniform;
  Grooves g;
  std::size_t stations = 0;
};

LinerRow liner_row(const StudyFolder& f, double h, const PlateSurface& plate) {
  LinerRow r;
  r.hours = h;
  r.volume = volume_between(f.start, plate);
  r.low = min_height_mm(plate);
  const CsvColumns profile = read_csv_columns(f.out / "profiles" / ("profile_" + hours_text(h) + ".csv"));
  const std::vector<double> z = profile["z_mm"];
  if (f.two_d) r.g = grooves_of(plate, profile["x_mm"]);
  const std::vector<double> m = f.measured.names.empty() ? std::vector<double>{} : measured_at(f.measured, h);
  r.stations = m.size();
  if (m.empty() || m.size() != z.size()) return r;
  r.e = profile_error(z, m);
  if (f.start_measured.empty()) return r;
  double mean_loss = 0.0;  // a uniform loss: the first measured profile lowered by the measured mean loss
  for (std::size_t k = 0; k < m.size(); ++k) mean_loss += (f.start_measured[k] - m[k]) / static_cast<double>(m.size());
  std::vector<double> shifted;
  for (double v : f.start_measured) shifted.push_back(v - mean_loss);
  r.uniform = profile_error(shifted, m);
  return r;
}

/// The grooves' table row and report line of a 2D plate at one hour.
void add_groove_row(const StudyFolder& f, const LinerRow& r, std::ostringstream& grooves, std::vector<std::string>& lines) {
  const std::vector<double> depth = f.measured.names.empty() ? std::vector<double>{} : measured_grooves_at(f.measured, r.hours);
  double depth_mean = NAN, depth_max = NAN;
  if (!depth.empty()) depth_mean = std::accumulate(depth.begin(), depth.end(), 0.0) / static_cast<double>(depth.size()),
                      depth_max = *std::max_element(depth.begin(), depth.end());
  const Grooves& g = r.g;
  grooves << "| " << r.hours << " | " << cell(g.mean_mm, 2) << " | " << cell(g.max_mm, 2) << " | " << cell(g.middle_mean_mm, 2)
          << " | " << cell(g.middle_max_mm, 2) << " | " << cell(depth_mean, 2) << " | " << cell(depth_max, 2) << " |\n";
  lines.push_back("grooves at " + hours_text(r.hours) + ": mean depth " + cell(g.mean_mm, 2) + " mm (largest " + cell(g.max_mm, 2) +
                  "), middle half of the slice " + cell(g.middle_mean_mm, 2) + " mm (largest " + cell(g.middle_max_mm, 2) + ")" +
                  (depth.empty() ? std::string() : "; measured " + cell(depth_mean, 2) + " mm (largest " + cell(depth_max, 2) + ")"));
}

/// When the lowest point reaches `limit` mm above the shell (linear between written hours; the
/// first hour when it is at or below from the start), NaN when it stays above through the last.
double life_hours(const std::vector<std::pair<double, double>>& heights, double limit) {
  if (!heights.empty() && heights.front().second <= limit) return heights.front().first;  // worn out from the start
  for (std::size_t k = 1; k < heights.size(); ++k)
    if (heights[k].second <= limit) {
      const auto& [h0, z0] = heights[k - 1];
      const auto& [h1, z1] = heights[k];
      return h0 + (h1 - h0) * (z0 - limit) / (z0 - z1);
    }
  return NAN;
}

/// The liner's life: when its lowest point reaches `limit` mm above the shell.
std::string life_text(const std::vector<std::pair<double, double>>& heights, double limit) {
  if (!(limit > 0.0) || heights.empty()) return "no life limit given";
  std::ostringstream text;
  text << std::setprecision(4);
  if (heights.front().second <= limit) {
    text << "the lowest point is at or below the " << limit << " mm limit from the start (" << heights.front().second << " mm)";
    return text.str();
  }
  text << "the lowest point stays above " << limit << " mm through " << hours_text(heights.back().first) << " ("
       << heights.back().second << " mm then)";
  if (const double life = life_hours(heights, limit); std::isfinite(life)) {
    text.str("");
    text << "the lowest point reaches " << limit << " mm above the shell at about " << hours_text(life) << " (the liner's life)";
  }
  return text.str();
}

/// The band's studies (bands/k_low and bands/k_high, with bands/band.yaml), when the study ran them.
struct Band {
  bool present = false;
  YAML::Node record;
  StudyFolder low, high;
};

/// The K and model the study's first step moved the liner with (its step.json), if it finished.
std::optional<std::pair<double, std::string>> first_step_constant(const StudyFolder& f) {
  const fs::path step = f.out / "steps" / ("1_" + hours_text(f.steps.front())) / "step.json";
  if (!fs::exists(step)) return std::nullopt;
  const YAML::Node record = YAML::LoadFile(step.string());
  return std::make_pair(record["wear_constant"].as<double>(), record["wear_model"].as<std::string>());
}

/// The band's studies, when they were run at this study's K and model (a band of an earlier
/// calibration is not the band of this one).
Band read_band(const StudyFolder& f) {
  Band b;
  const fs::path bands = f.out / "bands";
  if (!fs::exists(bands / "band.yaml") || !fs::exists(bands / "k_low" / "study_info.yaml") ||
      !fs::exists(bands / "k_high" / "study_info.yaml"))
    return b;
  b.record = YAML::LoadFile((bands / "band.yaml").string());
  const auto central = first_step_constant(f);
  if (!central || !(std::abs(b.record["K"].as<double>() - central->first) <= 1e-12 * std::abs(central->first)) ||
      b.record["wear_model"].as<std::string>("") != central->second)
    return b;
  b.low = read_study_folder(bands / "k_low");
  b.high = read_study_folder(bands / "k_high");
  b.present = true;
  return b;
}

/// A band study's liner at `hours`, when it wrote one.
std::optional<LinerRow> band_row(const StudyFolder& f, double hours) {
  const fs::path plate_file = f.out / "plates" / ("plate_" + hours_text(hours) + ".h5");
  if (!fs::exists(plate_file)) return std::nullopt;
  return liner_row(f, hours, read_plate_file(plate_file));
}

/// profiles/band_<h>h.csv: the profile at K -, K and K + at each station, when all three have it.
void write_band_profile(const StudyFolder& f, const Band& band, double hours) {
  const std::string name = "profile_" + hours_text(hours) + ".csv";
  const fs::path central = f.out / "profiles" / name, low = band.low.out / "profiles" / name, high = band.high.out / "profiles" / name;
  if (!fs::exists(central) || !fs::exists(low) || !fs::exists(high)) return;
  const CsvColumns z = read_csv_columns(central), z_low = read_csv_columns(low), z_high = read_csv_columns(high);
  std::ostringstream csv;
  csv << "# " << f.info["name"].as<std::string>() << ": the master-plate profile at " << hours
      << " h at K - / K / K + the band's half-width (bands/band.yaml); z as profile_<h>h.csv\nx_mm,z_k_low_mm,z_mm,z_k_high_mm\n"
      << std::setprecision(10);
  for (std::size_t k = 0; k < z["x_mm"].size(); ++k)
    csv << z["x_mm"][k] << ',' << z_low["z_mm"][k] << ',' << z["z_mm"][k] << ',' << z_high["z_mm"][k] << '\n';
  write_text_atomically(f.out / "profiles" / ("band_" + hours_text(hours) + ".csv"), csv.str());
}

/// The band's table row at one hour: K - and + the half-width beside the central study's.
void add_band_row(const LinerRow& r, const std::optional<LinerRow>& low, const std::optional<LinerRow>& high,
                  std::ostringstream& table) {
  auto three = [&](auto value, int digits, double scale) {
    return cell(low ? value(*low) * scale : NAN, digits) + " / " + cell(value(r) * scale, digits) + " / " +
           cell(high ? value(*high) * scale : NAN, digits);
  };
  table << "| " << r.hours << " | " << three([](const LinerRow& x) { return x.low; }, 1, 1.0) << " | "
        << three([](const LinerRow& x) { return x.volume; }, 0, 1e6) << " | "
        << three([](const LinerRow& x) { return x.e.rms; }, 2, 1.0) << " |\n";
}

/// The drive power of each step's recording window (step.json), "" before any step finished.
std::string power_text(const fs::path& out) {
  std::vector<std::pair<double, double>> powers;  // (hours, W)
  if (fs::exists(out / "steps"))
    for (const auto& entry : fs::directory_iterator(out / "steps"))
      if (fs::exists(entry.path() / "step.json")) {
        const YAML::Node step = YAML::LoadFile((entry.path() / "step.json").string());
        powers.emplace_back(step["from_h"].as<double>(), step["power_W"].IsNull() ? NAN : step["power_W"].as<double>(NAN));
      }
  if (powers.empty()) return "";
  std::sort(powers.begin(), powers.end());
  std::ostringstream text;
  text << "Power (drive, mean over each step's recording window):";
  for (const auto& [h, w] : powers) text << " " << hours_text(h) << ": " << std::fixed << std::setprecision(1) << w / 1e3 << " kW;";
  return text.str();
}

/// The DEM runs' wall time together (their summary.json wall_s).
std::string timing_text(const fs::path& out) {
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
  return timing.str();
}

/// A life in hours for the report, or what it means when the liner outlives the study.
std::string life_cell(double hours) { return std::isfinite(hours) ? hours_text(std::round(hours)) : "beyond the study"; }

/// The log's line on the band.
std::string band_summary(const Band& band, double low_life, double high_life) {
  std::ostringstream text;
  text << std::setprecision(3) << "band: K -+ " << 100.0 * band.record["relative_half_width"].as<double>() << " % ("
       << band.record["basis"].as<std::string>() << "): life " << life_cell(low_life) << " at K - (less wear), "
       << life_cell(high_life) << " at K + (bands/k_low, bands/k_high)";
  return text.str();
}

/// report.md's band section: K's band, the table, the life's band.
std::string band_markdown(const Band& band, const std::string& table, double low_life, double life, double high_life, double limit) {
  std::ostringstream text;
  text << std::setprecision(4) << "## Band\n\nThe study run again at K - and K + the half-width of K's band ("
       << 100.0 * band.record["relative_half_width"].as<double>() << " % of K, the "
       << (band.record["basis"].as<std::string>() == "standard_error" ? "standard error of K, larger than the spread between the calibration's intervals"
                                                                     : "spread between the calibration's intervals, larger than K's standard error")
       << ": " << 100.0 * band.record["relative_standard_error"].as<double>(NAN) << " % and "
       << 100.0 * band.record["relative_spread"].as<double>(NAN) << " %; the larger, since the standard error takes the "
          "stations' residuals as independent, which neighbours on a smooth profile are not, and the spread is how K moves "
          "as the liner wears"
       << "; K = " << band.record["K"].as<double>() << ", " << band.record["k_low"].as<double>() << " and "
       << band.record["k_high"].as<double>() << "; bands/k_low and bands/k_high): at each hour K - / K / K +.\n\n"
       << table << "\nThe liner's life at " << limit << " mm: " << life_cell(low_life) << " at K -, " << life_cell(life)
       << " at K, " << life_cell(high_life) << " at K +.\n\n";
  return text.str();
}

/// report.md from its parts.
std::string report_markdown(const StudyFolder& f, const std::string& table, const std::string& life, const std::string& power,
                            const std::string& timing, const std::string& grooves, const std::string& band) {
  std::string calibration;
  if (fs::exists(f.out / "calibration.md")) {
    const std::string text = read_text_file(f.out / "calibration.md");
    calibration = "\n## Calibration\n\n" + text.substr(text.find("\n\n") + 2);
  }
  return "# Wear study " + f.info["name"].as<std::string>() + "\n\nWear model " + f.info["wear_model"].as<std::string>() +
         "; profiles in profiles/, liners in liners/ (ParaView), plates in plates/. Errors against the measured average "
         "profile at its 20 mm stations; a uniform loss: the first measured profile lowered by the measured mean loss.\n\n" +
         table + "\n" + life + ".\n\n" + band + (power.empty() ? std::string() : power + "\n\n") + timing +
         ".\n\n![profiles](profiles.png)\n" +
         (f.two_d ? "\n## Axial grooves\n\nDepth at a station: the highest minus the lowest height of the plate's section "
                    "along the slice (over its whole length, and over its middle half, away from the lanes frictionless end "
                    "walls wear next to them); the mean and the largest over the stations. Measured: max minus min of the "
                    "measurement file.\n\n" + grooves
                  : std::string()) +
         calibration;
}

}  // namespace

std::vector<std::string> report_wear_study(const fs::path& out, bool) {
  const StudyFolder f = read_study_folder(out);
  std::ostringstream csv, table, grooves;
  const Band band = read_band(f);
  std::ostringstream band_table;
  band_table << "| hours | lowest point (mm), K - / K / K + | worn volume per plate (cm^3) | RMS error (mm) |\n|---|---|---|---|\n";
  std::vector<std::pair<double, double>> low_heights, high_heights;
  csv << "hours,min_height_mm,worn_volume_m3,worn_mass_kg,rms_mm,max_mm,uniform_rms_mm,groove_mean_mm,groove_max_mm,"
         "groove_middle_mean_mm,groove_middle_max_mm,min_height_mm_k_low,min_height_mm_k_high,worn_volume_m3_k_low,"
         "worn_volume_m3_k_high,rms_mm_k_low,rms_mm_k_high\n"
      << std::setprecision(8);
  table << "| hours | lowest point above the shell (mm) | worn volume per plate (cm^3) | worn mass per plate (kg) | "
           "RMS error (mm) | max error (mm) | RMS of a uniform loss (mm) |\n|---|---|---|---|---|---|---|\n";
  grooves << "| hours | mean groove depth (mm) | largest (mm) | mean, middle half of the slice (mm) | largest, middle "
             "half (mm) | measured mean (mm) | measured largest (mm) |\n|---|---|---|---|---|---|---|\n";
  std::vector<std::pair<double, double>> heights;
  std::vector<std::string> lines;
  for (double h : f.hours) {
    const fs::path plate_file = out / "plates" / ("plate_" + hours_text(h) + ".h5");
    if (!fs::exists(plate_file)) continue;
    const LinerRow r = liner_row(f, h, read_plate_file(plate_file));
    heights.emplace_back(h, r.low);
    const std::optional<LinerRow> low = band.present ? band_row(band.low, h) : std::nullopt;
    const std::optional<LinerRow> high = band.present ? band_row(band.high, h) : std::nullopt;
    if (low) low_heights.emplace_back(h, low->low);
    if (high) high_heights.emplace_back(h, high->low);
    if (band.present) add_band_row(r, low, high, band_table), write_band_profile(f, band, h);
    csv << h << ',' << r.low << ',' << r.volume << ',' << r.volume * f.density << ',' << r.e.rms << ',' << r.e.max << ','
        << r.uniform.rms << ',' << r.g.mean_mm << ',' << r.g.max_mm << ',' << r.g.middle_mean_mm << ',' << r.g.middle_max_mm << ','
        << (low ? low->low : NAN) << ',' << (high ? high->low : NAN) << ',' << (low ? low->volume : NAN) << ','
        << (high ? high->volume : NAN) << ',' << (low ? low->e.rms : NAN) << ',' << (high ? high->e.rms : NAN) << '\n';
    if (f.two_d) add_groove_row(f, r, grooves, lines);
    table << "| " << h << " | " << cell(r.low, 1) << " | " << cell(r.volume * 1e6, 0) << " | " << cell(r.volume * f.density, 2)
          << " | " << cell(r.e.rms, 2) << " | " << cell(r.e.max, 2) << " | " << cell(r.uniform.rms, 2) << " |\n";
    if (std::isfinite(r.e.rms))
      lines.push_back("profile at " + hours_text(h) + ": RMS error " + cell(r.e.rms, 2) + " mm, max " + cell(r.e.max, 2) +
                      " mm over " + std::to_string(r.stations) + " stations (a uniform loss: RMS " + cell(r.uniform.rms, 2) + " mm)");
  }
  const std::string life = life_text(heights, f.limit);
  lines.push_back(life);
  const std::string band_text = band.present ? band_markdown(band, band_table.str(), life_hours(low_heights, f.limit),
                                                             life_hours(heights, f.limit), life_hours(high_heights, f.limit), f.limit)
                                             : std::string();
  if (band.present) lines.push_back(band_summary(band, life_hours(low_heights, f.limit), life_hours(high_heights, f.limit)));
  const std::string power = power_text(out);
  if (!power.empty()) lines.push_back(power);
  const std::string timing = timing_text(out);
  lines.push_back(timing);
  write_text_atomically(out / "study.csv", csv.str());
  write_text_atomically(out / "report.md", report_markdown(f, table.str(), life, power, timing, grooves.str(), band_text));
  lines.insert(lines.begin(), "study report: " + (out / "report.md").string());
  return lines;
}

}  // namespace millsim
