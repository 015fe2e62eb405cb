// A mill run with wear models end to end (docs/wear.md): wear.h5 with a snapshot per recorded
// rotation, the liner's .vtp, `millsim wear` with the master plate and convergence, accumulators
// across a restart, and bad input refused before anything runs.
#include "../support.hpp"

#include <millsim/io/hdf5.hpp>
#include <millsim/registry.hpp>
#include <millsim/simulation.hpp>

#include <catch2/catch.hpp>

#include <numeric>

using namespace test_support;
using millsim::H5File;
using Catch::Matchers::Contains;

namespace {

/// A 40 mm slice of the lab Duolift mill at 60 rpm (1 s a rotation; above the critical speed, so the
/// balls mostly ride with the liner: a test of the bookkeeping, not of a mill) with 60 balls.
std::string small_mill(const std::string& wear, double end = 2.25) {
  return R"(scenario: small_wear_mill
materials:
  steel: {density: 7640}
time: {dt: 2.0e-5, end: )" + std::to_string(end) + R"(}
bodies:
  - type: mill
    name: liner
    material: steel
    length: 0.04
    liner: {profile: )" + (source_dir / "scenarios/lab-mill/liners/duolift_eu.csv").string() +
         R"(, plates: 20, discretisation: equal, segments: 10, rows: 2}
    speed: {rpm: 60}
    plausibility_checks: false  # above the critical speed on purpose
    ends: periodic
    charge: {material: steel, ball_diameter: 0.015, balls: 60, seed: 3}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: []
wear: )" + wear + "\n";
}

fs::path write_scenario(const std::string& name, const std::string& yaml) {
  const fs::path file = scratch_dir("wear_scenarios/" + name) / (name + ".yaml");  // tests run side by side
  write_text(file, yaml);
  return file;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

}  // namespace

TEST_CASE("a mill run writes wear.h5 with a snapshot per recorded rotation, the liner's .vtp, and millsim wear maps it",
          "[wear]") {
  const fs::path out = scratch_dir("wear_run");
  const fs::path file = write_scenario(
      "wear_run", small_mill("[{type: archard, record_from: 0.2}, {type: excess_kinetic_energy, record_from: 0.2}]"));
  auto ran = run(cli + " run " + quoted(file) + " -o " + quoted(out));
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const H5File wear = H5File::open(out / "wear.h5");
  CHECK(wear.members("/models") == std::vector<std::string>{"archard", "excess_kinetic_energy"});
  CHECK(wear.string_attribute("/models/archard", "unit") == "N m");
  CHECK(wear.string_attribute("/models/archard", "rate_unit") == "W/m^2");
  CHECK(wear.double_attribute("/models/archard", "record_from_s") == 0.2);
  const double recorded = wear.double_attribute("/models/archard", "recorded_s");
  CHECK(recorded == Approx(2.05).margin(1e-9));
  const std::size_t facets = 20 * 10 * 2 * 2;
  const std::vector<double> rate = wear.read_doubles("/models/archard/liner/rate");
  const std::vector<double> value = wear.read_doubles("/models/archard/liner/value");
  const std::vector<double> area = wear.read_doubles("/meshes/liner/area");
  REQUIRE(rate.size() == facets);
  CHECK(sum(value) > 0.0);
  for (std::size_t f = 0; f < facets; f += 37) CHECK(rate[f] == Approx(value[f] / area[f] / recorded).epsilon(1e-12));
  CHECK(sum(wear.read_doubles("/models/excess_kinetic_energy/liner/new_contacts")) > 0.0);
  // after 1 and 2 rotations of the recording window (1.2 s and 2.2 s)
  const std::vector<double> ends = wear.read_doubles("/models/archard/liner/rotations/end_s");
  REQUIRE(ends.size() == 2);
  CHECK(ends[0] == Approx(1.2).margin(2e-5));
  CHECK(ends[1] == Approx(2.2).margin(2e-5));
  const std::vector<double> rotations = wear.read_doubles("/models/archard/liner/rotations/rate", facets);
  CHECK(rotations.size() == 2 * facets);
  CHECK(fs::exists(out / "wear_liner.vtp"));
  CHECK_THAT(read_text(out / "wear_liner.vtp"), Contains("archard_rate"));

  auto mapped = run(cli + " wear " + quoted(out) + " --no-plots");
  INFO(mapped.output);
  REQUIRE(mapped.exit_code == 0);
  CHECK_THAT(mapped.output, Contains("archard on liner: mean"));
  CHECK_THAT(mapped.output, Contains("peaks (W/m^2) x = "));
  const std::string table = read_text(out / "wear" / "master_plate.csv");
  CHECK(std::count(table.begin(), table.end(), '\n') == 1 + 2 * 10);  // two models x 10 master facets
  const std::string convergence = read_text(out / "wear" / "convergence.csv");
  CHECK_THAT(convergence, Contains("archard,liner,2,"));
  const H5File master = H5File::open(out / "wear" / "master_plate.h5");
  const std::vector<double> master_rate = master.read_doubles("/liner/archard/rate_mean");
  REQUIRE(master_rate.size() == 10);
  CHECK(sum(master_rate) / 10.0 == Approx(sum(rate) / static_cast<double>(facets)).epsilon(1e-12));  // equal areas
}

TEST_CASE("a wear model whose value is not an energy gets its own rate unit in wear.h5, millsim wear and a sweep's columns",
          "[wear]") {
  const fs::path dir = scratch_dir("wear_units");
  const std::string plugins = " --plugin-path " + quoted(plugin_sets / "units");
  const fs::path file = write_scenario("wear_units", small_mill("[{type: test_impacts}]", 0.6));
  auto ran = run(cli + " run " + quoted(file) + " -o " + quoted(dir / "run") + plugins);
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const H5File wear = H5File::open(dir / "run" / "wear.h5");
  CHECK(wear.string_attribute("/models/test_impacts", "unit") == "impacts");
  CHECK(wear.string_attribute("/models/test_impacts", "rate_unit") == "impacts/(m^2 s)");
  CHECK(sum(wear.read_doubles("/models/test_impacts/liner/value")) > 0.0);

  auto mapped = run(cli + " wear " + quoted(dir / "run") + " --no-plots");
  INFO(mapped.output);
  REQUIRE(mapped.exit_code == 0);
  CHECK_THAT(mapped.output, Contains("test_impacts on liner: mean"));
  CHECK_THAT(mapped.output, Contains("peaks (impacts/(m^2 s))"));
  CHECK_THAT(mapped.output, !Contains("W/m^2"));
  // 0.6 s of a mill turning once a second: rates, but no convergence per rotation, and it says so
  CHECK_THAT(mapped.output, Contains("test_impacts on liner: no convergence c_k: it recorded 0.6 s, 0 full rotation(s) of the "
                                     "mill (1 s each)"));
  const std::string table = read_text(dir / "run" / "wear" / "master_plate.csv");
  CHECK_THAT(table, Contains(",rate_unit\n") && Contains(",impacts/(m^2 s)\n"));

  write_text(dir / "sweep.yaml", "study:\n  type: sweep\n  name: units\n  base: " + file.string() +
                                     "\n  set: [time.end=0.3]\n  grid:\n    contact.mu: [0.3, 0.5]\n");
  auto swept = run(cli + " run " + quoted(dir / "sweep.yaml") + " -o " + quoted(dir / "sweep") + plugins);
  INFO(swept.output);
  REQUIRE(swept.exit_code == 0);
  CHECK_THAT(read_text(dir / "sweep" / "sweep.csv"), Contains(",wear_test_impacts_impacts_per_m2_s,"));
  CHECK(read_text(dir / "sweep" / "sweep_units.csv") == "column,unit\nwear_test_impacts_impacts_per_m2_s,impacts/(m^2 s)\n");
}

TEST_CASE("millsim wear refuses (exit 2) a run with nothing to map: no model recorded, or no mesh is a liner", "[wear]") {
  const fs::path dir = scratch_dir("wear_nothing");
  // a run shorter than its recording window does not start
  const fs::path late = write_scenario("wear_late", small_mill("[{type: archard, record_from: 5}, {type: finnie}]", 0.1));
  auto refused = run(cli + " run " + quoted(late) + " -q -o " + quoted(dir / "late"));
  INFO(refused.output);
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("wear.0.record_from: recording starts at 5 s, not before time.end (0.1 s)"));
  // a window that opens after the last step's force time (0.1 - dt): a run, but nothing recorded
  REQUIRE(run(cli + " run " + quoted(late) + " -q -o " + quoted(dir / "late") + " --set 'wear.*.record_from=0.09999'").exit_code == 0);
  auto mapped = run(cli + " wear " + quoted(dir / "late") + " --no-plots");
  INFO(mapped.output);
  CHECK(mapped.exit_code == 2);
  CHECK_THAT(mapped.output, Contains("nothing to map: no wear model recorded anything: archard (it records from 0.09999 s; the "
                                     "run ended at 0.1 s); finnie (it records from 0.09999 s") &&
                                Contains("--set 'wear.*.record_from=SECONDS'"));
  CHECK_FALSE(fs::exists(dir / "late" / "wear" / "master_plate.csv"));

  const fs::path drum = write_scenario("wear_floor", R"(scenario: wear_floor
materials:
  steel: {density: 7640}
time: {dt: 2.0e-5, end: 0.1}
bodies:
  - {type: lattice, material: steel, radius: 0.005, low: [-0.05, -0.01, -0.05], high: [0.05, 0.01, 0.0], count: 30}
  - {type: mesh, name: floor, material: steel, vertices: [[-0.1, -0.01, -0.06], [0.1, -0.01, -0.06], [0.1, 0.01, -0.06],
     [-0.1, 0.01, -0.06]], triangles: [[0, 1, 2], [0, 2, 3]]}
  - {type: plane, material: steel, point: [0, -0.01, 0], normal: [0, 1, 0], no_tangential: true}
  - {type: plane, material: steel, point: [0, 0.01, 0], normal: [0, -1, 0], no_tangential: true}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: []
wear: [{type: excess_kinetic_energy}]
)");
  REQUIRE(run(cli + " run " + quoted(drum) + " -q -o " + quoted(dir / "drum")).exit_code == 0);
  mapped = run(cli + " wear " + quoted(dir / "drum") + " --no-plots");
  INFO(mapped.output);
  CHECK(mapped.exit_code == 2);
  CHECK_THAT(mapped.output, Contains("nothing to map: no mesh of the run is a mill liner with plates (mesh floor skipped: "));
  CHECK_FALSE(fs::exists(dir / "drum" / "wear" / "master_plate.csv"));
}

TEST_CASE("before record_from a wear model asks for no kinematics or facet shares, and records the same wear", "[wear]") {
  millsim::PluginRegistry registry;
  load_plugins(registry);
  // alone, archard from 0.2 s; then beside a model recording from the start, which keeps the
  // kinematics and facet shares on throughout: archard's wear must not change
  auto archard_wear = [&](const std::string& models, bool alone) {
    millsim::Scenario scenario = millsim::load_scenario_text(small_mill(models, 0.3), "needs.yaml", {}, registry);
    millsim::Simulation sim(scenario, registry, scratch_dir("needs_at"));
    std::size_t shares_before = 0, shares_after = 0;
    int kinematics_before = 0, kinematics_after = 0;
    while (sim.scene().time < 0.3 - 1e-9) {
      sim.step();
      const bool before = sim.scene().time < 0.2 - 1e-6;  // the step just taken had its forces before 0.2 s
      (before ? shares_before : shares_after) += sim.contacts().share_facet.size();
      (before ? kinematics_before : kinematics_after) += sim.contacts().with_kinematics;
    }
    CHECK(shares_after > 0);
    CHECK(kinematics_after > 0);
    if (alone) {
      CHECK(shares_before == 0);
      CHECK(kinematics_before == 0);
    } else {
      CHECK(shares_before > 0);
      CHECK(kinematics_before > 0);
    }
    for (const auto& [key, model] : sim.wear_models())
      if (key == "wear.0.archard") return model->facet_wear().value;
    FAIL("no archard model");
    return std::vector<std::vector<double>>{};
  };
  const auto alone = archard_wear("[{type: archard, record_from: 0.2}]", true);
  const auto beside = archard_wear("[{type: archard, record_from: 0.2}, {type: finnie, record_from: 0}]", false);
  REQUIRE(alone.size() == 1);
  CHECK(sum(alone[0]) > 0.0);
  CHECK(alone == beside);
}

TEST_CASE("a continued run keeps accumulating wear where the first part stopped", "[wear]") {
  const std::string models = "[{type: archard}, {type: finnie}]";
  const fs::path whole = scratch_dir("wear_whole"), first = scratch_dir("wear_first"), rest = scratch_dir("wear_rest");
  REQUIRE(run(cli + " run " + quoted(write_scenario("whole", small_mill(models, 0.4))) + " -o " + quoted(whole)).exit_code == 0);
  REQUIRE(run(cli + " run " + quoted(write_scenario("first", small_mill(models, 0.25))) + " -o " + quoted(first)).exit_code == 0);
  auto continued = run(cli + " run " + quoted(write_scenario("rest", small_mill(models, 0.4))) + " -o " + quoted(rest) +
                       " --set initial_state.file=" + quoted(first / "final_state.h5"));
  INFO(continued.output);
  REQUIRE(continued.exit_code == 0);
  for (const char* model : {"archard", "finnie"}) {
    const std::string at = std::string("/models/") + model + "/liner/value";
    CHECK(H5File::open(rest / "wear.h5").read_doubles(at) == H5File::open(whole / "wear.h5").read_doubles(at));
  }
}

TEST_CASE("a continued run takes the rotation snapshots the uninterrupted run takes, numbered on", "[wear]") {
  const std::string models = "[{type: tangential_damping_energy, record_from: 0.2}]";
  const fs::path whole = scratch_dir("wear_rot_whole"), first = scratch_dir("wear_rot_first"),
                 rest = scratch_dir("wear_rot_rest");
  REQUIRE(run(cli + " run " + quoted(write_scenario("rot_whole", small_mill(models))) + " -o " + quoted(whole)).exit_code == 0);
  REQUIRE(run(cli + " run " + quoted(write_scenario("rot_first", small_mill(models, 1.7))) + " -o " + quoted(first)).exit_code == 0);
  REQUIRE(run(cli + " run " + quoted(write_scenario("rot_rest", small_mill(models))) + " -o " + quoted(rest) +
              " --set initial_state.file=" + quoted(first / "final_state.h5")).exit_code == 0);
  const std::string at = "/models/tangential_damping_energy/liner/rotations/";
  const H5File all = H5File::open(whole / "wear.h5"), continued = H5File::open(rest / "wear.h5");
  CHECK(all.read_ints(at + "index") == std::vector<std::int32_t>{1, 2});
  CHECK(H5File::open(first / "wear.h5").read_ints(at + "index") == std::vector<std::int32_t>{1});
  REQUIRE(continued.read_ints(at + "index") == std::vector<std::int32_t>{2});  // rotation 1 ended in the first part
  const std::vector<double> both = all.read_doubles(at + "rate", 800), second = continued.read_doubles(at + "rate", 800);
  CHECK(std::vector<double>(both.begin() + 800, both.end()) == second);
}

TEST_CASE("bad wear input is refused with file:line before anything runs", "[wear]") {
  struct Case {
    std::string name, yaml, message;
  };
  const std::string no_mesh = std::string(minimal_scenario) + "wear: [{type: archard}]\n";
  const std::vector<Case> cases{
      {"no_mesh", no_mesh, "no_mesh.yaml:19:8: wear.0.meshes: a wear model needs a mesh (a liner) to accumulate on"},
      {"late", small_mill("[{type: archard, record_from: {rotations: 3}}]"),
       "late.yaml:17:37: wear.0.record_from: recording starts at 3 s, not before time.end (2.25 s)"},
      {"unknown_mesh", small_mill("[{type: sliding_energy, meshes: [linr]}]"),
       "unknown_mesh.yaml:17:39: wear.0.meshes: unknown mesh 'linr'; did you mean 'liner'? (meshes: liner)"},
      {"bad_window", small_mill("[{type: finnie, record_from: {turns: 2}}]"),
       "wear.0.record_from: expected seconds >= 0 or {rotations: N}"}};
  for (const Case& c : cases) {
    const fs::path out = scratch_dir("wear_bad") / c.name;
    auto result = run(cli + " run " + quoted(write_scenario(c.name, c.yaml)) + " -o " + quoted(out));
    INFO(c.name << ": " << result.output);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(c.message));
    CHECK_FALSE(fs::exists(out / "summary.json"));  // nothing ran
  }
  // a liner profile with stations out of order, or one missing its value
  const fs::path profiles = scratch_dir("wear_bad_profiles");
  write_text(profiles / "unordered.csv", "angle_deg,radius_m\n0,0.38\n9,0.37\n4.5,0.36\n18,0.38\n");
  write_text(profiles / "missing.csv", "angle_deg,radius_m\n0,0.38\n9,\n18,0.38\n");
  for (const char* profile : {"unordered.csv", "missing.csv"}) {
    std::string yaml = small_mill("[{type: archard}]");
    yaml.replace(yaml.find((source_dir / "scenarios/lab-mill/liners/duolift_eu.csv").string()),
                 (source_dir / "scenarios/lab-mill/liners/duolift_eu.csv").string().size(), (profiles / profile).string());
    const fs::path out = scratch_dir("wear_bad") / profile;
    auto result = run(cli + " run " + quoted(write_scenario("profile", yaml)) + " -o " + quoted(out));
    INFO(result.output);
    CHECK(result.exit_code == 2);
    CHECK_FALSE(fs::exists(out / "summary.json"));
    CHECK_THAT(result.output, Contains(std::string(profile) + (std::string(profile) == "missing.csv" ? ":3: expected two numbers" : ":4: angles must rise")));
  }
}

TEST_CASE("millsim wear refuses a measured-profiles file with stations out of order or a value missing", "[wear]") {
  const fs::path out = scratch_dir("wear_measured");
  REQUIRE(run(cli + " run " + quoted(write_scenario("measured", small_mill("[{type: archard}]", 0.05))) + " -o " + quoted(out))
              .exit_code == 0);
  const fs::path dir = scratch_dir("wear_measured_files");
  const std::string header = "# measured\nx_mm,0h_avg,2383h_avg,7060h_max,7060h_min,12120h_avg\n";
  write_text(dir / "order.csv", header + "-240,108,99,95.5,92.5,89.5\n-200,92.5,84,77,76,71\n-220,104.5,96.5,90.5,88,82\n");
  write_text(dir / "gap.csv", header + "-240,108,99,95.5,92.5,89.5\n-220,104.5,96.5,,88,82\n");
  write_text(dir / "columns.csv", "x_mm,2383h_avg\n-240,99\n");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"order.csv", "order.csv:5: stations must rise"},
      {"gap.csv", "gap.csv:4: column '7060h_max': expected a number, got ''"},
      {"columns.csv", "columns.csv:1: expected a header with the column '7060h_max'"}};
  for (const auto& [file, message] : cases) {
    auto result = run(cli + " wear " + quoted(out) + " --no-plots -o " + quoted(dir / ("out_" + file)) + " --measured " +
                      quoted(dir / file));
    INFO(result.output);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(message));
    CHECK_FALSE(fs::exists(dir / ("out_" + file)));
  }
}

TEST_CASE("millsim real-wear writes the height loss per segment between two measured profiles", "[wear]") {
  const fs::path liners = source_dir / "scenarios/industrial-wear/liners";
  const fs::path out = scratch_dir("real_wear") / "real.csv";
  auto result = run(cli + " real-wear " + quoted(liners / "duolift_5p8m_2383h.csv") + " " +
                    quoted(liners / "duolift_5p8m_7060h.csv") + " --hours 4677 -o " + quoted(out));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("mean loss"));
  const std::string table = read_text(out);
  CHECK_THAT(table, Contains("segment,angle_deg,x_nominal_mm,loss_mm,rate_m_s"));
  CHECK(std::count(table.begin(), table.end(), '\n') == 2 + 35);
  auto mismatched = run(cli + " real-wear " + quoted(liners / "duolift_5p8m_2383h.csv") + " " +
                        quoted(liners / "duolift_5p8m_7060h.csv") + " --hours 4677 --plates 40 -o " + quoted(out));
  CHECK(mismatched.exit_code == 2);
  CHECK_THAT(mismatched.output, Contains("real wear"));
}
