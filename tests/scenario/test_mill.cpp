// Ball-mill scenes (docs/mills.md#mill-geometry, 3): the numbers they are built from, the initial fill, and the
// lab mill's smoke run.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/scene/mill.hpp>
#include <millsim/app/report/report.hpp>
#include <millsim/app/scene/timestep.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

const fs::path lab = source_dir / "scenarios" / "lab-mill";

double liner_mean_radius(const std::string& liner, int plates) {
  return 0.5 * mean_diameter(read_profile_csv(lab / "liners" / (liner + ".csv")), plates);
}

}  // namespace

TEST_CASE("ball counts and speeds of the four lab cases from their filling and % critical", "[mill]") {
  // by hand, case 1: 0.30 * pi * 0.386^2 * 0.4 m^3 * 4580 / 7640 / (4/3 pi 0.0075^3) = 19,054.8 -> 19,054
  const double by_hand = 0.30 * std::numbers::pi * 0.386 * 0.386 * 0.4 * 4580.0 / 7640.0 /
                         (4.0 / 3.0 * std::numbers::pi * std::pow(0.0075, 3));
  CHECK(by_hand == Approx(19054.8).margin(0.05));
  CHECK(ball_count(0.30, 0.386, 0.4, 4580, 7640, 0.0075) == 19054);
  const double perfecto = liner_mean_radius("perfecto_abab_v2", 40), duolift = liner_mean_radius("duolift_eu", 20);
  CHECK(liner_mean_radius("perfecto_abab_v1", 40) == Approx(perfecto).epsilon(1e-9));  // the same mill on version 1
  CHECK(ball_count(0.30, perfecto, 0.4, 4580, 7640, 0.0075) == 19054);  // case 1, 2
  CHECK(ball_count(0.40, perfecto, 0.4, 4580, 7640, 0.0075) == 25406);  // case 3
  CHECK(ball_count(0.30, duolift, 0.4, 4580, 7640, 0.0075) == 18642);   // case 4
  // critical speed sqrt(g / r): N_c = 42.3 / sqrt(D) rpm in the practical formula
  CHECK(critical_speed_rpm(0.386, 9.81) == Approx(42.3 / std::sqrt(0.772)).epsilon(1e-3));
  CHECK(0.70 * critical_speed_rpm(perfecto, 9.81) == Approx(33.70).margin(0.005));
  CHECK(0.80 * critical_speed_rpm(perfecto, 9.81) == Approx(38.51).margin(0.005));
  CHECK(0.70 * critical_speed_rpm(duolift, 9.81) == Approx(33.88).margin(0.005));
}

TEST_CASE("the lattice fill touches nothing and is reproducible from its seed", "[mill]") {
  LatticeFill fill;
  fill.ball_radius = 0.0075;
  fill.inner_radius = 0.4 - 0.0354;
  fill.y_low = 0.0;
  fill.y_high = 0.4;
  fill.count = 19054;
  const std::vector<Vec3> a = fill_mill_lattice(fill), b = fill_mill_lattice(fill);
  REQUIRE(a.size() == 19054u);
  CHECK(a == b);
  fill.seed = 2;
  CHECK(fill_mill_lattice(fill) != a);
  double closest2 = 1e300, widest = 0.0, lowest = 1e300;
  for (std::size_t i = 0; i < a.size(); ++i) {
    widest = std::max(widest, std::hypot(a[i].x(), a[i].z()));
    lowest = std::min(lowest, a[i].z());
    // neighbours on the lattice are within two spacings in each coordinate
    for (std::size_t j = i + 1; j < a.size() && j < i + 2000; ++j) closest2 = std::min(closest2, (a[i] - a[j]).squaredNorm());
    CHECK((a[i].y() - 0.0075 > 0.0 && a[i].y() + 0.0075 < 0.4));
  }
  CHECK(std::sqrt(closest2) > 0.015);                         // no two balls touch
  CHECK(std::sqrt(closest2) < 0.015 + 0.1 * 0.0075);          // the gap is 0.1 r less the jitter
  CHECK(widest + 0.0075 + 4 * 0.0075 <= 0.4 - 0.0354 + 1e-12);  // 4 r from the liner's innermost point
  CHECK(lowest < -0.3);                                        // filled from the bottom up
  fill.count = 200000;
  CHECK_THROWS_WITH(fill_mill_lattice(fill), Contains("holds only") && Contains("not the 200000 balls"));
}

TEST_CASE("a mill body reports what does not fit", "[mill]") {
  PluginRegistry registry;
  load_plugins(registry);
  const fs::path scenario = lab / "case1-smoke.yaml";
  auto error = [&](std::vector<std::string> overrides) {
    return input_error_of([&] { load_scenario(scenario, overrides, registry); });
  };
  CHECK_THAT(error({"bodies.0.shell_diameter=0.8"}), Contains("exactly one of 'liner'"));
  CHECK_THAT(error({"bodies.0.speed={rpm: 30, critical_pct: 70}"}), Contains("bodies.0.speed") && Contains("exactly one of rpm"));
  CHECK_THAT(error({"bodies.0.charge.balls=100"}), Contains("bodies.0.charge") && Contains("either balls or filling_pct"));
  CHECK_THAT(error({"bodies.0.charge.filling_pct=60"}), Contains("holds only"));
  CHECK_THAT(error({"bodies.0.liner.plates=20"}), Contains("the profile spans 9 deg"));
  Scenario smooth = load_scenario(scenario, {"bodies.0.liner=null", "bodies.0.shell_diameter=0.8", "bodies.0.charge={material: steel, ball_diameter: 0.015, balls: 1000}", "bodies.0.ends=periodic"}, registry);
  CHECK(smooth.scene.spheres.size() == 1000u);
  CHECK(smooth.scene.planes.empty());
  CHECK(smooth.scene.periodic.axis == 1);
  CHECK(smooth.scene.derived.at("liner.rpm") == Approx(0.7 * critical_speed_rpm(smooth.scene.derived.at("liner.mean_diameter_m") / 2, 9.81)));
}

TEST_CASE("a charge of several sizes: counts and masses per size exact, mixed, apart, and reproducible from its seed", "[mill]") {
  PluginRegistry registry;
  load_plugins(registry);
  const fs::path scenario = lab / "case1-smoke.yaml";
  const std::string sizes = "bodies.0.charge={material: steel, mass: 60, sizes: [{diameter: 0.02, mass_pct: 40}, "
                            "{diameter: 0.015, mass_pct: 35}, {diameter: 0.01, mass_pct: 25}]}";
  const Scenario mixed = load_scenario(scenario, {sizes}, registry);
  const Spheres& s = mixed.scene.spheres;
  // counts by hand: the nearest whole number of balls of 7640 kg/m^3 in each share of 60 kg
  // (24 kg / 32.005 g = 749.94, 21 kg / 13.502 g = 1555.44, 15 kg / 4.0003 g = 3749.72)
  const double diameters[] = {0.02, 0.015, 0.01}, shares[] = {0.40, 0.35, 0.25};
  const long long by_hand[] = {750, 1555, 3750};
  std::map<double, long long> count;
  std::map<double, double> mass, height;
  for (std::size_t i = 0; i < s.size(); ++i) ++count[2.0 * s.r[i]], mass[2.0 * s.r[i]] += s.m[i], height[2.0 * s.r[i]] += s.x[i].z();
  REQUIRE(count.size() == 3u);
  long long total = 0;
  for (int k = 0; k < 3; ++k) {
    const double ball = 7640.0 * std::numbers::pi / 6.0 * std::pow(diameters[k], 3);
    const long long expected = by_hand[k];
    INFO("diameter " << diameters[k]);
    const auto it = std::find_if(count.begin(), count.end(), [&](const auto& c) { return std::abs(c.first - diameters[k]) < 1e-12; });
    REQUIRE(it != count.end());
    CHECK(it->second == expected);
    CHECK(mass.at(it->first) == Approx(expected * ball).epsilon(1e-9));
    CHECK(std::abs(mass.at(it->first) - 60.0 * shares[k]) <= 0.5 * ball);  // the share, to half a ball
    total += expected;
  }
  CHECK(static_cast<long long>(s.size()) == total);
  CHECK(mixed.scene.derived.at("liner.balls") == Approx(static_cast<double>(total)));
  // apart: no two balls touch (brute force over every pair)
  double closest = INFINITY;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) closest = std::min(closest, (s.x[i] - s.x[j]).norm() - s.r[i] - s.r[j]);
  CHECK(closest > 0.0);
  // mixed, not layered: every size's mean height within a few standard errors of the others'
  double z_mean = 0.0, z2 = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) z_mean += s.x[i].z() / s.size(), z2 += s.x[i].z() * s.x[i].z() / s.size();
  const double z_sd = std::sqrt(z2 - z_mean * z_mean);
  for (const auto& [d, n] : count) CHECK(std::abs(height[d] / n - z_mean) < 4.0 * z_sd / std::sqrt(static_cast<double>(n)));
  // reproducible from its seed, another seed another deal
  const Scenario again = load_scenario(scenario, {sizes}, registry);
  CHECK(again.scene.spheres.x == s.x);
  CHECK(again.scene.spheres.r == s.r);
  const Scenario other = load_scenario(scenario, {sizes, "bodies.0.charge.seed=2"}, registry);
  CHECK(other.scene.spheres.r != s.r);
  // one size: the very balls of the lattice fill, as before the sizes came
  const Scenario one = load_scenario(scenario, {"bodies.0.charge={material: steel, ball_diameter: 0.015, balls: 500, seed: 3}"}, registry);
  LatticeFill lattice;
  lattice.ball_radius = 0.0075;
  lattice.inner_radius = one.scene.derived.at("liner.inner_diameter_m") / 2.0;
  lattice.y_low = one.scene.derived.at("liner.y_centre_m") - 0.2;
  lattice.y_high = one.scene.derived.at("liner.y_centre_m") + 0.2;
  lattice.count = 500;
  lattice.seed = 3;
  CHECK(one.scene.spheres.x == fill_mill_lattice(lattice));
  // by count; and by the filling ratio's mass
  const Scenario counted = load_scenario(scenario, {"bodies.0.charge={material: steel, sizes: [{diameter: 0.02, count: 300}, {diameter: 0.01, count: 500}]}"}, registry);
  CHECK(counted.scene.spheres.size() == 800u);
  CHECK(std::count(counted.scene.spheres.r.begin(), counted.scene.spheres.r.end(), 0.01) == 300);
  const Scenario filled = load_scenario(scenario, {"bodies.0.charge={material: steel, filling_pct: 10, bulk_density: 4580, sizes: [{diameter: 0.02, mass_pct: 50}, {diameter: 0.015, mass_pct: 50}]}"}, registry);
  const double r = filled.scene.derived.at("liner.mean_diameter_m") / 2.0, filling_kg = 0.10 * std::numbers::pi * r * r * 0.4 * 4580.0;
  double filled_kg = 0.0;
  for (double m : filled.scene.spheres.m) filled_kg += m;
  CHECK(std::abs(filled_kg - filling_kg) < 7640.0 * std::numbers::pi / 6.0 * std::pow(0.02, 3));
}

TEST_CASE("a charge of several sizes refuses a share or total that does not add up, with its key", "[mill]") {
  PluginRegistry registry;
  load_plugins(registry);
  const fs::path scenario = lab / "case1-smoke.yaml";
  auto error = [&](const std::string& charge) {
    return input_error_of([&] { load_scenario(scenario, {"bodies.0.charge={material: steel, " + charge + "}"}, registry); });
  };
  CHECK_THAT(error("mass: 60, sizes: [{diameter: 0.02, mass_pct: 40}, {diameter: 0.01, mass_pct: 50}]"),
             Contains("bodies.0.charge.sizes") && Contains("add up to 90, not 100"));
  CHECK_THAT(error("mass: 60, sizes: [{diameter: 0.02, mass_pct: 40}, {diameter: 0.01, count: 50}]"), Contains("not a mix"));
  CHECK_THAT(error("balls: 100, sizes: [{diameter: 0.02, count: 40}]"), Contains("bodies.0.charge.balls") && Contains("balls counts one size"));
  CHECK_THAT(error("ball_diameter: 0.015, balls: 10, sizes: [{diameter: 0.02, count: 40}]"), Contains("bodies.0.charge.sizes") && Contains("not both"));
  CHECK_THAT(error("balls: 10"), Contains("bodies.0.charge.ball_diameter") && Contains("missing required key: give ball_diameter (one size) or sizes"));
  CHECK_THAT(error("sizes: [{diameter: 0.02, mass_pct: 100}]"), Contains("bodies.0.charge:") && Contains("need the charge's mass"));
  CHECK_THAT(error("mass: 60, sizes: [{diameter: 0.02, mass_pct: 50}, {diameter: 0.02, mass_pct: 50}]"),
             Contains("bodies.0.charge.sizes.1.diameter") && Contains("given twice"));
  CHECK_THAT(error("mass: 60, filling_pct: 10, bulk_density: 4580, sizes: [{diameter: 0.02, mass_pct: 100}]"), Contains("need the charge's mass: give mass, or filling_pct"));
  CHECK_THAT(error("mass: 60, sizes: [{diameter: 0.02, count: 10}]"), Contains("sizes given by count set the charge"));
  CHECK_THAT(error("mass: 60, sizes: []"), Contains("bodies.0.charge.sizes") && Contains("at least one size"));
  CHECK_THAT(error("mass: 1.0e30, sizes: [{diameter: 0.02, mass_pct: 100}]"), Contains("more than 1000000000 balls"));
  CHECK_THAT(error("ball_diameter: 0.015, mass: 60"), Contains("bodies.0.charge.mass") && Contains("mass goes with sizes"));
  // shares rounded to four digits pass
  CHECK_NOTHROW(load_scenario(scenario, {"bodies.0.charge={material: steel, mass: 60, sizes: [{diameter: 0.02, mass_pct: 33.333}, "
                                         "{diameter: 0.015, mass_pct: 33.333}, {diameter: 0.01, mass_pct: 33.333}]}"}, registry));
  CHECK_THAT(error("mass: 60, sizes: [{diameter: 0.02}]"), Contains("bodies.0.charge.sizes.0") && Contains("exactly one of mass_pct or count"));
  CHECK_THAT(error("mass: 0.001, sizes: [{diameter: 0.02, mass_pct: 50}, {diameter: 0.01, mass_pct: 50}]"), Contains("gets no ball"));
}

TEST_CASE("the time-step advisor weighs every pair of sizes", "[mill]") {
  PluginRegistry registry;
  load_plugins(registry);
  Scenario mixed = load_scenario(lab / "case1-smoke.yaml", {"bodies.0.charge={material: steel, sizes: [{diameter: 0.02, count: 30}, {diameter: 0.01, count: 30}]}"}, registry);
  const TimestepAdvice advice = advise_timestep(mixed, registry, 0.01, 2.0);
  std::vector<std::string> kinds;
  for (const ImpactAdvice& a : advice.impacts) kinds.push_back(a.kind);
  CHECK(kinds == std::vector<std::string>{"sphere-sphere steel 10 mm/steel 10 mm", "sphere-sphere steel 10 mm/steel 20 mm",
                                          "sphere-wall steel 10 mm/steel", "sphere-sphere steel 20 mm/steel 20 mm",
                                          "sphere-wall steel 20 mm/steel"});
  // the lightest pair's contact is the shortest (the linear law's contact time grows with m_eff):
  // the small balls' pair sets the dt, below what the large balls alone would get
  CHECK(advice.impacts.front().timing.contact_time < advice.impacts[3].timing.contact_time);
  CHECK(advice.dt_budget == Approx(advice.impacts.front().dt_budget));
}

TEST_CASE("the lab mill's smoke run: all 19,054 balls land and are lifted, every power finite", "[mill]") {
  const fs::path out = scratch_dir("case1_smoke");
  auto r = run(cli + " run '" + (lab / "case1-smoke.yaml").string() + "' -q -o '" + out.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string summary = read_text(out / "summary.json");
  CHECK_THAT(summary, Contains("\"balls\": 19054") && Contains("\"liner.balls\": 19054"));
  const auto at = summary.find("\"liner.mean_diameter_m\": ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(summary.substr(at + 25)) == Approx(0.772).epsilon(1e-9));
  std::istringstream energy(read_text(out / "energy.csv"));
  std::string header, line, last;
  std::getline(energy, header);
  CHECK_THAT(header, Contains("drive_avg_W") && Contains("artificial_avg_W") && Contains("sliding_avg_W"));
  int rows = 0;
  while (std::getline(energy, line)) {
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) CHECK(std::isfinite(std::stod(cell)));
    last = line;
    ++rows;
  }
  CHECK(rows == 16);  // t = 0, 0.01, ..., 0.15
  const double drive = std::stod(last.substr(last.find(',') + 1));
  CHECK(drive > 100.0);  // the liner drives the landed charge
  CHECK(fs::exists(out / "vtk" / "snapshot_spheres.pvd"));
  CHECK(fs::exists(out / "vtk" / "snapshot_liner_3.vtp"));
  CHECK(fs::exists(out / "centre_of_gravity.csv"));
  CHECK(fs::exists(out / "timeseries.h5"));

  // the report: too short for a steady state (it says so), but every number present
  auto report = run(cli + " report '" + out.string() + "'");
  INFO(report.output);
  REQUIRE(report.exit_code == 0);
  CHECK_THAT(report.output, Contains("no pseudo-steady state detected"));
  const Report rep = make_report(out, {});
  CHECK(rep.samples == 15);
  CHECK(std::isfinite(rep.artificial_pct.mean));
  CHECK(rep.power.at("drive_avg_W").mean > 0.0);
  REQUIRE(rep.has_density);
  CHECK(rep.density.samples == 15);  // three whole blocks of 0.05 s, 5 samples each (t = 0.15 s opens a fourth)
  // every ball is inside the shell diameter and the mill's length: counts per sample = balls
  double xz = 0.0, xy = 0.0;
  for (double v : rep.density.xz.values) xz += v;
  for (double v : rep.density.xy.values) xy += v;
  CHECK(xz == Approx(19054));
  CHECK(xy == Approx(19054));
  CHECK(rep.density.xz.columns == 150);
  // 0.4 m of length over the grid's width, the liner's outermost diameter: perfecto_abab_v2's
  // plates meet 9.5 mm inside the 0.8 m shell
  CHECK(rep.density.xy.rows == std::lround(150 * 0.4 / (0.8 - 2 * 0.0095)));  // 77
  CHECK(std::isfinite(rep.angles.shoulder_deg));
  CHECK(std::isfinite(rep.angles.toe_deg));
  for (const char* file : {"report.json", "report.md", "density_xz.csv", "density_xy.csv", "limit_contour_xz.csv"})
    CHECK(fs::exists(out / "report" / file));
}
