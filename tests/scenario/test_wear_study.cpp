// The multi-step wear study end to end (docs/wear-study.md) on a small mill: calibration on two
// profiles, steps with geometry updates, profiles at output hours, the report, a resumed study
// bitwise identical to an uninterrupted one, and bad study files refused with file:line.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/io/csv.hpp>

#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

/// A 40 mm slice of the lab Duolift mill at 40 rpm (83 % of critical, 1.5 s a rotation) with 60
/// balls (as test_wear_run.cpp's), two wear models.
fs::path small_study(const std::string& name, const std::string& extra = "") {
  const fs::path dir = scratch_dir("study_" + name);
  const fs::path profile = source_dir / "scenarios/lab-mill/liners/duolift_eu.csv";
  // the "later" measured liner: 1 mm deeper everywhere after 100 h
  millsim::ProfileCurve later = millsim::read_profile_csv(profile);
  for (double& r : later.radius) r += 0.001;
  millsim::write_profile_csv(dir / "later.csv", later, "# the lab plate 1 mm deeper");
  for (double& r : later.radius) r += 0.003;  // 3 mm more in the next 200 h: another rate, another K, another weight
  millsim::write_profile_csv(dir / "latest.csv", later, "# the lab plate 4 mm deeper");
  write_text(dir / "mill.yaml", R"(scenario: small_study_mill
materials:
  steel: {density: 7640}
time: {dt: 4.0e-5, end: 1.0}
bodies:
  - type: mill
    name: liner
    material: steel
    length: 0.04
    liner: {profile: )" + profile.string() + R"(, plates: 20, discretisation: as_given, rows: 2}
    speed: {rpm: 40}
    ends: periodic
    charge: {material: steel, ball_diameter: 0.015, balls: 60, seed: 3}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: [{type: energy_csv, interval: 0.01}]
wear: [{type: archard}, {type: normal_damping_energy}]
)");
  write_text(dir / "study.yaml", R"(study:
  type: wear
  name: small
  scenario: mill.yaml
  wear_model: archard
  calibration: {profiles: {0: )" + profile.string() + R"(, 100: later.csv, 300: latest.csv}}
  smoother: {type: relaxation, passes: 1}
  steps: [0, 100, 200]
  outputs: [50, 100, 200]
  shell_radius: 0.39
  first_rotations: 1
  settle_rotations: 1
  record_rotations: 1
  life_limit_mm: 5
)" + extra);
  return dir;
}

/// calibration.csv's rows by "model,from_h" and "model,all".
struct CalibrationRow {
  double k = NAN, mse = NAN, relative = NAN;
  std::string text;  ///< K as written
};
std::map<std::string, CalibrationRow> read_calibration_csv(const fs::path& file) {
  std::map<std::string, CalibrationRow> rows;
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "model,from_h,to_h,K,mse,relative_error,K_unit");
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    while (cells.size() < 7) cells.emplace_back();
    auto number = [](const std::string& cell) { return cell.empty() ? NAN : std::stod(cell); };
    CHECK(cells[6] == "m^2/N");  // every built-in model's value is an energy (J or N m): K = m^3/J
    rows[cells[0] + "," + cells[1]] = {number(cells[3]), number(cells[4]), number(cells[5]), cells[3]};
  }
  return rows;
}

/// One calibration interval as this test reads it: each model's master-plate rate of the run
/// on the interval's first liner, and the real height-loss rate at the master facets' angles.
struct IntervalData {
  std::map<std::string, std::vector<double>> dem;
  std::vector<double> real;
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream row(line);
  for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
  return cells;
}

/// Linear interpolation in rising x, clamped at the ends.
double interpolated(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  std::size_t k = 1;
  while (x[k] < at) ++k;
  return y[k - 1] + (at - x[k - 1]) / (x[k] - x[k - 1]) * (y[k] - y[k - 1]);
}

IntervalData interval_data(const fs::path& run_dir, const fs::path& earlier, const fs::path& later, double hours,
                           const fs::path& work) {
  const auto wear = run(cli + " wear " + quoted(run_dir) + " -o " + quoted(work) + " --no-plots");
  REQUIRE(wear.exit_code == 0);
  // master_plate.csv: model,mesh,master_facet,angle_deg,...,rate_mean,...; text columns, so read here
  std::istringstream in(read_text(work / "master_plate.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header = split_csv(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t model_at = column("model"), angle_at = column("angle_deg"), rate_at = column("rate_mean");
  IntervalData data;
  std::vector<double> angle;
  std::string first_model;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_csv(line);
    if (first_model.empty()) first_model = cells[model_at];
    data.dem[cells[model_at]].push_back(std::stod(cells[rate_at]));
    if (cells[model_at] == first_model) angle.push_back(std::stod(cells[angle_at]));
  }
  const fs::path real_file = work / "real.csv";
  const auto real = run(cli + " real-wear " + quoted(earlier) + " " + quoted(later) + " --hours " + std::to_string(hours) +
                        " --plates 20 --segments " + std::to_string(angle.size()) + " -o " + quoted(real_file));
  REQUIRE(real.exit_code == 0);
  const millsim::CsvColumns measured = millsim::read_csv_columns(real_file);
  for (double a : angle) data.real.push_back(interpolated(measured["angle_deg"], measured["rate_m_s"], a));
  return data;
}

/// K = sum(a b) / sum(a^2) (docs/wear-study.md#calibration-wear_constant-calibrate).
double least_squares_k(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0.0, aa = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) ab += a[m] * b[m], aa += a[m] * a[m];
  return ab / aa;
}

}  // namespace

TEST_CASE("a wear study calibrates K, moves the liner step by step and reports", "[study]") {
  const fs::path dir = small_study("full");
  // without smoothing, so that the profile can only sink (relaxation fills a sharp valley a little)
  const auto ran = run(cli + " run " + quoted(dir / "study.yaml") + " -o " + quoted(dir / "out") +
                       " --threads 1 --set 'study.smoother={type: none}'");
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const fs::path out = dir / "out";
  CHECK_THAT(ran.output, Contains("calibrated K ="));
  // calibration.csv against the fit recomputed here from other commands' outputs: the DEM rates
  // of each interval's run (`millsim wear`'s master plate) and the real rates between its two
  // measured profiles (`millsim real-wear`)
  const std::map<std::string, CalibrationRow> rows = read_calibration_csv(out / "calibration.csv");
  const std::vector<IntervalData> intervals{
      interval_data(out / "steps/1_0h/run", source_dir / "scenarios/lab-mill/liners/duolift_eu.csv", dir / "later.csv", 100.0,
                    dir / "fit_0h"),
      interval_data(out / "calibration/100h/run", dir / "later.csv", dir / "latest.csv", 200.0, dir / "fit_100h")};
  const double hours[] = {100.0, 200.0};
  std::map<std::string, double> weighted, score;
  std::map<std::string, std::vector<double>> mse;
  for (const std::string model : {"archard", "normal_damping_energy"}) {
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const double k = least_squares_k(intervals[i].dem.at(model), intervals[i].real);
      INFO(model << " interval " << i);
      CHECK(k > 0.0);
      CHECK(rows.at(model + "," + std::to_string(100 * i)).k == Approx(k).epsilon(1e-6));
      weighted[model] += k * hours[i] / 300.0;  // weighted by the intervals' hours
    }
    CHECK(rows.at(model + ",all").k == Approx(weighted[model]).epsilon(1e-6));
    for (const IntervalData& in : intervals) {
      double sum = 0.0;
      for (std::size_t m = 0; m < in.real.size(); ++m) sum += std::pow(weighted[model] * in.dem.at(model)[m] - in.real[m], 2);
      mse[model].push_back(sum / static_cast<double>(in.real.size()));
    }
  }
  // the intervals' K differ (the second's real rate is 1.5 times the first's; the DEM's is not)
  CHECK(rows.at("archard,0").k != Approx(rows.at("archard,100").k).epsilon(0.05));
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const double worst = std::max(mse["archard"][i], mse["normal_damping_energy"][i]);
    for (const std::string model : {"archard", "normal_damping_energy"}) {
      CHECK(rows.at(model + "," + std::to_string(100 * i)).mse == Approx(mse[model][i]).epsilon(1e-5));
      CHECK(rows.at(model + "," + std::to_string(100 * i)).relative == Approx(mse[model][i] / worst).epsilon(1e-5));
      score[model] += mse[model][i] / worst;
    }
  }
  const std::string best = score["archard"] < score["normal_damping_energy"] ? "archard" : "normal_damping_energy";
  CHECK(rows.at("archard,all").relative == Approx(score["archard"]).epsilon(1e-5));
  CHECK_THAT(read_text(out / "calibration.md"), Contains("Best model: " + best + ";"));
  // the study moves the liner with the hour-weighted K of its model
  CHECK_THAT(read_text(out / "steps/1_0h/step.json"), Contains("\"wear_constant\": " + rows.at("archard,all").text + ",\n  \"wear_constant_unit\": \"m^2/N\""));
  for (const char* h : {"0h", "50h", "100h", "200h"}) {
    CHECK(fs::exists(out / "profiles" / (std::string("profile_") + h + ".csv")));
    CHECK(fs::exists(out / "liners" / (std::string("liner_") + h + ".vtp")));
  }
  // wear only removes material: the profile sinks everywhere, further by 200 h
  const auto z0 = millsim::read_csv_columns(out / "profiles/profile_0h.csv")["z_mm"];
  const auto z100 = millsim::read_csv_columns(out / "profiles/profile_100h.csv")["z_mm"];
  const auto z200 = millsim::read_csv_columns(out / "profiles/profile_200h.csv")["z_mm"];
  REQUIRE(z0.size() == 25);
  double mean_loss = 0.0, later_loss = 0.0;
  for (std::size_t k = 0; k < z0.size(); ++k) {
    CHECK(z100[k] < z0[k]);
    CHECK(z200[k] <= z100[k]);  // a facet no ball touched in step 2's recording keeps its height
    mean_loss += (z0[k] - z100[k]) / 25.0;
    later_loss += (z100[k] - z200[k]) / 25.0;
  }
  CHECK(later_loss > 0.0);
  CHECK(mean_loss > 0.3);  // about the calibrated 1 mm in 100 h, where the DEM wears as the profiles say
  CHECK(mean_loss < 3.0);
  CHECK(fs::exists(out / "report.md"));
  CHECK_THAT(read_text(out / "report.md"), Contains("| 200 |"));
  CHECK(fs::exists(out / "steps/2_100h/step.json"));
  const auto report = run(cli + " report " + quoted(out));
  CHECK(report.exit_code == 0);
  CHECK_THAT(report.output, Contains("study report"));
  // wear_model: best moves the liner with the model the scores above rank first, at its K (here
  // archard, which is also the fit's first model by name: that the fit's `best` is the ranking's
  // is checked above through calibration.md's "Best model")
  const auto chosen = run(cli + " run " + quoted(dir / "study.yaml") + " -o " + quoted(dir / "best") +
                          " --threads 1 --set 'study.smoother={type: none}' --set study.wear_model=best");
  INFO(chosen.output);
  REQUIRE(chosen.exit_code == 0);
  CHECK(read_text(dir / "best/wear_model.txt") == best + "\n");
  CHECK(read_text(dir / "best/calibration.csv") == read_text(out / "calibration.csv"));
  for (const char* step : {"steps/1_0h/step.json", "steps/2_100h/step.json"})
    CHECK_THAT(read_text(dir / "best" / step), Contains("\"wear_model\": \"" + best + "\"") &&
                                                   Contains("\"wear_constant\": " + rows.at(best + ",all").text + ","));
  CHECK_THAT(read_text(dir / "best/report.md"), Contains("Wear model " + best));
  CHECK_THAT(read_text(dir / "best/study_info.yaml"), Contains("wear_model: " + best));

  // K's band: its standard error from the facets' residuals about K over both intervals with the
  // measured profiles' points (per plate, or the facets where fewer) as the independent data, the
  // intervals' spread, the larger of the two as the half-width
  const YAML::Node band = YAML::LoadFile((out / "wear_constant_band.yaml").string())["archard"];
  const double k = rows.at("archard,all").k;
  const double points = static_cast<double>(millsim::read_profile_csv(source_dir / "scenarios/lab-mill/liners/duolift_eu.csv").size() - 1);
  double residual2 = 0.0, aa = 0.0, stations = 0.0;
  for (const IntervalData& in : intervals) {
    for (std::size_t m = 0; m < in.real.size(); ++m)
      residual2 += std::pow(in.real[m] - k * in.dem.at("archard")[m], 2), aa += std::pow(in.dem.at("archard")[m], 2);
    stations += std::min(points, static_cast<double>(in.real.size()));
  }
  const double se = std::sqrt(residual2 / aa / (stations - 1.0));
  const double spread = std::max(std::abs(rows.at("archard,0").k - k), std::abs(rows.at("archard,100").k - k));
  CHECK(band["K"].as<double>() == Approx(k).epsilon(1e-12));
  CHECK(band["standard_error"].as<double>() == Approx(se).epsilon(1e-5));
  CHECK(band["interval_spread"].as<double>() == Approx(spread).epsilon(1e-5));
  CHECK(band["half_width"].as<double>() == Approx(std::max(se, spread)).epsilon(1e-5));
  CHECK(band["basis"].as<std::string>() == (se > spread ? "standard_error" : "interval_spread"));
  CHECK_THAT(read_text(out / "calibration.md"), Contains("K's band for archard"));

  // bands: true (the central study done before) runs it again at K -+ the half-width
  const auto banded = run(cli + " run " + quoted(dir / "study.yaml") + " -o " + quoted(out) +
                          " --threads 1 --set 'study.smoother={type: none}' --set study.bands=true");
  INFO(banded.output);
  REQUIRE(banded.exit_code == 0);
  CHECK_THAT(banded.output, Contains("small-k_low: step 1 (0h, from rest): done before"));  // copied, not run again
  const double half = std::max(se, spread);
  for (const auto& [side, side_k] : {std::pair<std::string, double>{"k_low", k - half}, {"k_high", k + half}}) {
    const YAML::Node step = YAML::LoadFile((out / "bands" / side / "steps/2_100h/step.json").string());
    CHECK(step["wear_constant"].as<double>() == Approx(side_k).epsilon(1e-6));
  }
  const millsim::CsvColumns summary = millsim::read_csv_columns(out / "study.csv");
  const std::size_t last = summary["hours"].size() - 1;
  CHECK(summary["hours"][last] == 200.0);
  // less K, less wear; the central study in between
  CHECK(summary["worn_volume_m3_k_low"][last] < summary["worn_volume_m3"][last]);
  CHECK(summary["worn_volume_m3"][last] < summary["worn_volume_m3_k_high"][last]);
  CHECK(summary["min_height_mm_k_low"][last] > summary["min_height_mm_k_high"][last]);
  const std::string report_text = read_text(out / "report.md");
  CHECK_THAT(report_text, Contains("## Band") && Contains("The liner's life at 5 mm:"));
  // the profiles' band at each station: the band studies' own profiles beside the central one
  const millsim::CsvColumns band_200 = millsim::read_csv_columns(out / "profiles/band_200h.csv");
  const auto z_low = millsim::read_csv_columns(out / "bands/k_low/profiles/profile_200h.csv")["z_mm"];
  const auto z_high = millsim::read_csv_columns(out / "bands/k_high/profiles/profile_200h.csv")["z_mm"];
  REQUIRE(band_200["z_mm"].size() == z200.size());
  double low_mean = 0.0, high_mean = 0.0;
  for (std::size_t s = 0; s < z200.size(); ++s) {
    CHECK(band_200["z_mm"][s] == Approx(z200[s]).margin(1e-9));
    CHECK(band_200["z_k_low_mm"][s] == Approx(z_low[s]).margin(1e-9));
    CHECK(band_200["z_k_high_mm"][s] == Approx(z_high[s]).margin(1e-9));
    low_mean += z_low[s], high_mean += z_high[s];
  }
  CHECK(high_mean < low_mean);  // more K, more wear on the whole (a station may differ: step 2's rates differ)
}

TEST_CASE("a study finds the drive power in the file its energy recorder is told to write", "[study]") {
  const fs::path dir = small_study("power_file");
  // one step with a given K; the scenario's energy recorder writes power.csv, not energy.csv
  const auto ran = run(cli + " run " + quoted(dir / "study.yaml") + " -o " + quoted(dir / "out") + " --threads 1" +
                       " --set study.wear_constant=1e-13 --set 'study.steps=[0, 100]' --set 'study.outputs=[100]'" +
                       " --set 'study.set=[\"recorders.0.file=power.csv\"]'");
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const fs::path run_dir = dir / "out/steps/1_0h/run";
  REQUIRE(fs::exists(run_dir / "power.csv"));
  CHECK(!fs::exists(run_dir / "energy.csv"));
  // the mean of drive_W over the recorded rotation (after the first: 1.5 s at 40 rpm), computed here
  const millsim::CsvColumns energy = millsim::read_csv_columns(run_dir / "power.csv");
  double sum = 0.0;
  int samples = 0;
  for (std::size_t k = 0; k < energy["time_s"].size(); ++k)
    if (energy["time_s"][k] > 1.5) sum += energy["drive_W"][k], ++samples;
  REQUIRE(samples > 50);
  const YAML::Node step = YAML::LoadFile((dir / "out/steps/1_0h/step.json").string());
  REQUIRE(step["power_W"].IsScalar());
  CHECK(step["power_W"].as<double>() == Approx(sum / samples).epsilon(1e-9));
  CHECK(step["power_W"].as<double>() > 0.0);
}

TEST_CASE("a bad value in a study's set: list is reported at its line in the study file", "[study]") {
  const fs::path dir = small_study("bad_set", "  set: [\"contact.mu=-1\"]\n");
  const auto r = run(cli + " check " + quoted(dir / "study.yaml"));
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("study.yaml:15:") && Contains(" (study.set): contact.mu: value -1 is out of range"));
  const auto map = run(cli + " check " + quoted(dir / "study.yaml") + " --set 'study.set={contact.mu: 0.3}'");
  CHECK(map.exit_code == 2);
  CHECK_THAT(map.output, Contains("study.set: expected a list of \"key=value\" overrides of the scenario"));
  const auto nested = run(cli + " check " + quoted(dir / "study.yaml") + " --set 'study.set=[[contact.mu=0.3]]'");
  CHECK(nested.exit_code == 2);
  CHECK_THAT(nested.output, Contains("study.set.0: expected \"key=value\""));
}

TEST_CASE("a study settles and records for fractions of a rotation", "[study]") {
  const fs::path dir = small_study("fractions");
  // 40 rpm: 1.5 s a rotation; step 1 from rest 1 + 1 rotations (to 3 s), step 2 settles 0.5 and records 1
  const auto ran = run(cli + " run " + quoted(dir / "study.yaml") + " -o " + quoted(dir / "out") + " -q --threads 1" +
                       " --set study.wear_constant=1e-13 --set study.settle_rotations=0.5 --set 'study.outputs=[200]'");
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const YAML::Node summary = YAML::LoadFile((dir / "out/steps/2_100h/run/summary.json").string());
  CHECK(summary["simulated_s"].as<double>() == Approx(3.0 + 1.5 * 1.5).epsilon(1e-6));
  const std::string record = read_text(dir / "out/steps/2_100h/run/run.yaml");
  CHECK_THAT(record, Contains("wear.0.record_from=3.75"));
  const auto zero = run(cli + " check " + quoted(dir / "study.yaml") + " --set study.record_rotations=0");
  CHECK(zero.exit_code == 2);
  CHECK_THAT(zero.output, Contains("study.record_rotations") && Contains("out of range"));
}

TEST_CASE("a resumed wear study skips finished steps and ends bitwise as the uninterrupted one", "[study]") {
  const fs::path full = small_study("resume_full"), parts = small_study("resume_parts");
  REQUIRE(run(cli + " run " + quoted(full / "study.yaml") + " -o " + quoted(full / "out") + " -q --threads 1").exit_code == 0);
  const auto first = run(cli + " run " + quoted(parts / "study.yaml") + " -o " + quoted(parts / "out") +
                         " --stop-after-steps 1 --threads 2");
  REQUIRE(first.exit_code == 0);
  CHECK(fs::exists(parts / "out/steps/1_0h/step.json"));
  CHECK(!fs::exists(parts / "out/steps/2_100h"));
  // a step killed mid-run leaves a run folder without summary: it is run again
  fs::create_directories(parts / "out/steps/2_100h/run");
  write_text(parts / "out/steps/2_100h/run/energy.csv", "half-written");
  const auto second = run(cli + " run " + quoted(parts / "study.yaml") + " -o " + quoted(parts / "out") + " --threads 1");
  INFO(second.output);
  REQUIRE(second.exit_code == 0);
  CHECK_THAT(second.output, Contains("done before"));
  for (const char* file : {"plates/plate_200h.h5", "profiles/profile_200h.csv", "steps/2_100h/run/final_state.h5",
                           "calibration.csv"})
    CHECK(read_text(full / "out" / file) == read_text(parts / "out" / file));
}

TEST_CASE("a study reruns the steps a rebuilt plugin computed, and K's unit follows the model's value unit", "[study]") {
  const fs::path dir = small_study("rebuilt_plugin");
  // the study's wear model from a library of its own, which the test "rebuilds" by changing its bytes
  const fs::path plugins = dir / "plugins", library = plugins / "millsim_plugin_test_test_impacts.so";
  fs::create_directories(plugins);
  fs::copy_file(plugin_sets / "units" / "millsim_plugin_test_test_impacts.so", library);
  const std::string study = cli + " run " + quoted(dir / "study.yaml") + " -o " + quoted(dir / "out") + " --threads 1" +
                            " --plugin-path " + quoted(plugins) + " --set study.wear_constant=1e-15 --set study.wear_model=test_impacts" +
                            " --set 'study.outputs=[200]' --set 'study.set=[\"wear=[{type: test_impacts}]\"]'";
  const auto first = run(study);
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  const YAML::Node step = YAML::LoadFile((dir / "out/steps/1_0h/step.json").string());
  CHECK(step["wear_constant_unit"].as<std::string>() == "m^3/impacts");  // K x impacts/(m^2 s) = m/s
  CHECK(step["libraries"]["wear test_impacts"]["path"].as<std::string>() == fs::canonical(library).string());
  const std::string record = read_text(dir / "out/steps/1_0h/run/run.yaml");
  CHECK_THAT(record, Contains("plugin_path:") && Contains(plugins.string()) && Contains("libmillsim_app:"));

  const auto unchanged = run(study);
  INFO(unchanged.output);
  REQUIRE(unchanged.exit_code == 0);
  CHECK_THAT(unchanged.output, Contains("step 1 (0h, from rest): done before") && Contains("step 2 (100h): done before"));
  CHECK_THAT(unchanged.output, !Contains("running it again"));

  std::ofstream(library, std::ios::app) << "rebuilt";  // other bytes: what a rebuild with another formula gives
  const auto rebuilt = run(study);
  INFO(rebuilt.output);
  REQUIRE(rebuilt.exit_code == 0);
  CHECK_THAT(rebuilt.output, Contains("step 1 (0h, from rest): running it again: a library that computes it has changed "
                                      "(wear test_impacts: rebuilt (" + fs::canonical(library).string() + "))"));
  CHECK_THAT(rebuilt.output, !Contains("done before"));  // step 2 continues step 1's new run: made again too
  CHECK(fs::exists(dir / "out/steps/2_100h/step.json"));
}

TEST_CASE("a study takes K from a calibrated study's calibration.csv, and a damaged one is refused with its line",
          "[study]") {
  const fs::path dir = small_study("k_from_study");
  write_text(dir / "from.yaml", R"(study:
  type: wear
  name: from_small
  scenario: mill.yaml
  wear_model: archard
  wear_constant: {from_study: study.yaml, interval: 0, scale: 2}
  smoother: {type: none}
  steps: [0, 100]
  shell_radius: 0.39
  first_rotations: 1
  record_rotations: 1
)");
  // study.yaml's calibration, as if it had run (runs/<its name> from the working directory)
  const std::string header = "model,from_h,to_h,K_m2_per_N,mse,relative_error\n";  // a file before K_unit: read by position, m^2/N
  fs::create_directories(dir / "runs" / "small");
  write_text(dir / "runs/small/calibration.csv",
             header + "archard,0,100,1.25e-13,0,0\narchard,all,100,9e-13,0,0\nnormal_damping_energy,0,100,5e-13,0,0\n");
  const std::string in_dir = "cd " + quoted(dir) + " && ";
  const auto ran = run(in_dir + cli + " run from.yaml --threads 1");
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  CHECK_THAT(ran.output, Contains("K = 2.5e-13 m^2/N (2 x archard's K, 0, of runs/small)"));
  write_text(dir / "runs/small/calibration.csv", header + "archard,0,100,1.25e-1x,0,0\n");
  const auto damaged = run(in_dir + cli + " run from.yaml --threads 1 -o runs/again");
  CHECK(damaged.exit_code == 2);
  CHECK_THAT(damaged.output, Contains("runs/small/calibration.csv:2: column 'K': expected a number, got '1.25e-1x'"));
  // an interval no ball wore has K = nan (calibrate writes it so): refused, not a NaN wear rate
  write_text(dir / "runs/small/calibration.csv", header + "archard,0,100,nan,0,0\n");
  const auto no_k = run(in_dir + cli + " run from.yaml --threads 1 -o runs/again");
  CHECK(no_k.exit_code == 2);
  CHECK_THAT(no_k.output, Contains("calibration.csv:2: archard's K for interval 0 is nan, not a positive number"));
  // a calibrating study's own K, kept for its resume, damaged
  fs::create_directories(dir / "own");
  write_text(dir / "own/wear_constant.txt", "2.1e-13 x\n");
  const auto own = run(in_dir + cli + " run study.yaml --threads 1 -o own");
  CHECK(own.exit_code == 2);
  CHECK_THAT(own.output, Contains("own/wear_constant.txt:1: column 'K': expected a number, got '2.1e-13 x'"));
  write_text(dir / "own/wear_constant.txt", "-2.1e-13\n");
  const auto negative = run(in_dir + cli + " run study.yaml --threads 1 -o own");
  CHECK(negative.exit_code == 2);
  CHECK_THAT(negative.output, Contains("own/wear_constant.txt:1: K is -2.1e-13, not a positive number"));
}

TEST_CASE("a bad study file is refused with file:line before anything runs", "[study]") {
  const fs::path dir = small_study("bad", "  detail: 1\n");
  auto bad = run(cli + " check " + quoted(dir / "study.yaml"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("study.yaml:15") && Contains("detail"));
  const fs::path dir2 = small_study("bad_smoother");
  auto smoother = run(cli + " run " + quoted(dir2 / "study.yaml") + " --set 'study.smoother={type: relaxation, passes: -1}'" +
                      " -o " + quoted(dir2 / "out"));
  CHECK(smoother.exit_code == 2);
  CHECK_THAT(smoother.output, Contains("study.smoother.passes"));
  CHECK(!fs::exists(dir2 / "out"));
  auto both = run(cli + " check " + quoted(dir2 / "study.yaml") +
                  " --set 'study.smoother={type: relaxation, passes: 1, radius: 0.01}'");
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.output, Contains("study.smoother.passes") && Contains("give radius") && Contains("not both"));
  auto best = run(cli + " check " + quoted(dir2 / "study.yaml") + " --set study.wear_model=best --set study.wear_constant=1e-12");
  CHECK(best.exit_code == 2);
  CHECK_THAT(best.output, Contains("study.wear_model") && Contains("needs wear_constant: calibrate"));
  auto fixed_band = run(cli + " check " + quoted(dir2 / "study.yaml") + " --set study.bands=true --set study.wear_constant=1e-12");
  CHECK(fixed_band.exit_code == 2);
  CHECK_THAT(fixed_band.output, Contains("study.bands") && Contains("the band comes from a calibration"));
  auto segments = run(cli + " check " + quoted(dir2 / "study.yaml") + " --set study.calibration.segments=0");
  CHECK(segments.exit_code == 2);
  CHECK_THAT(segments.output, Contains("study.calibration.segments") && Contains("expected a whole number >= 1"));
  auto model = run(cli + " check " + quoted(dir2 / "study.yaml") + " --set study.wear_model=finnie");
  CHECK(model.exit_code == 2);
  CHECK_THAT(model.output, Contains("no wear model 'finnie'"));
  auto ok = run(cli + " check " + quoted(dir2 / "study.yaml"));
  CHECK(ok.exit_code == 0);
}

TEST_CASE("every shipped wear study is valid", "[study]") {
  int studies = 0;
  for (const auto& entry : fs::directory_iterator(source_dir / "scenarios/industrial-wear")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("study-", 0) != 0 || entry.path().extension() != ".yaml") continue;
    const auto checked = run(cli + " check " + quoted(entry.path()));
    INFO(name << ": " << checked.output);
    CHECK(checked.exit_code == 0);
    ++studies;
  }
  CHECK(studies >= 8);  // every study-*.yaml of the folder (8 when this was written)
}

TEST_CASE("a mill liner from a plate file: clear errors for a missing file or two sources", "[study]") {
  const fs::path dir = small_study("plate_mesh_errors");
  const std::string base = cli + " check " + quoted(dir / "mill.yaml");
  auto both = run(base + " --set 'bodies.0.liner.plate_mesh=plate.h5'");
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.output, Contains("exactly one of 'profile'") && Contains("'plate_mesh'"));
  auto missing = run(base + " --set 'bodies.0.liner={plate_mesh: nowhere.h5, plates: 20}'");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("nowhere.h5: no such plate file"));
}

TEST_CASE("a sweep over a wear study's smoother runs each study and indexes its last liner", "[study][sweep]") {
  const fs::path dir = small_study("sweep_base");
  write_text(dir / "sweep.yaml", "study:\n  type: sweep\n  name: smoothers\n  base: study.yaml\n"
                                 "  set: [\"study.steps=[0, 100]\", \"study.outputs=[100]\"]\n"
                                 "  grid: {study.smoother: [{type: none}, {type: relaxation, passes: 3}]}\n");
  const auto result = run("cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out -j 2 --threads 1");
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  for (const char* name : {"smoother=none", "smoother=relaxation"}) {
    CHECK(fs::exists(dir / "out" / "variants" / name / "study.csv"));
    CHECK(fs::exists(dir / "out" / "variants" / name / "plates" / "plate_100h.h5"));
  }
  const std::string index = read_text(dir / "out" / "sweep.csv");
  CHECK_THAT(index, Contains("min_height_mm") && Contains("smoother=relaxation,ok,0"));
  const millsim::CsvColumns none = millsim::read_csv_columns(dir / "out" / "variants" / "smoother=none" / "study.csv");
  REQUIRE(none["hours"].back() == 100.0);
  std::ostringstream lowest;
  lowest << std::fixed << std::setprecision(2) << none["min_height_mm"].back();
  CHECK_THAT(read_text(dir / "out" / "report.md"), Contains("| smoother=none | {type: none} | " + lowest.str() + " |"));
}
