#include "../support.hpp"

#include <millsim/io/hdf5.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include <catch2/catch.hpp>

using namespace test_support;
using millsim::H5File;
using Catch::Matchers::Contains;

namespace {

/// Builds (or builds again) the plugin project in `source` in `build` against the millsim
/// installed in `prefix`, with `options` for the configure step (REQUIRE on every step).
void build_plugin(const fs::path& source, const fs::path& build, const fs::path& prefix, const std::string& options = "") {
  const std::string cmake = MILLSIM_CMAKE_COMMAND;
  auto configure = run(cmake + " -S '" + source.string() + "' -B '" + build.string() + "' " + options +
                       " -DCMAKE_PREFIX_PATH='" + prefix.string() + "'");
  INFO(configure.output);
  REQUIRE(configure.exit_code == 0);
  auto compile = run(cmake + " --build '" + build.string() + "'");
  INFO(compile.output);
  REQUIRE(compile.exit_code == 0);
}

/// Installs the build tree into `dir`/prefix and returns the installed millsim.
std::string install(const fs::path& dir) {
  auto installed = run(std::string(MILLSIM_CMAKE_COMMAND) + " --install '" + binary_dir.string() + "' --prefix '" +
                       (dir / "prefix").string() + "'");
  INFO(installed.output);
  REQUIRE(installed.exit_code == 0);
  return (dir / "prefix" / "bin" / "millsim").string();
}

/// Installs the build tree into `dir`/prefix and builds the example folder against it in
/// `dir`/build; returns the installed millsim.
std::string install_and_build(const fs::path& dir, const fs::path& example) {
  const std::string installed = install(dir);
  build_plugin(example, dir / "build", dir / "prefix", "-DCMAKE_BUILD_TYPE=Release -DIMPACT_POWER_TESTS=OFF");
  return installed;
}

/// The wear-model tutorial's project copied to `dir`/source, to be edited and rebuilt.
fs::path copied_tutorial(const fs::path& dir) {
  const fs::path source = dir / "source";
  fs::remove_all(source);
  fs::copy(source_dir / "docs" / "examples" / "wear_model", source, fs::copy_options::recursive);
  return source;
}

/// A sweep.csv's column as numbers, by variant name.
std::map<std::string, double> sweep_column(const fs::path& csv, const std::string& column) {
  const std::string text = test_support::read_text(csv);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  auto cells = [](const std::string& row) {
    std::vector<std::string> out;
    std::stringstream s(row);
    for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
    return out;
  };
  const std::vector<std::string> header = cells(line);
  const auto at = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  REQUIRE(at < header.size());
  std::map<std::string, double> values;
  while (std::getline(in, line)) values[cells(line).at(0)] = std::stod(cells(line).at(at));
  return values;
}

}  // namespace

TEST_CASE("an out-of-tree plugin builds against the installed millsim and runs", "[out-of-tree]") {
  const fs::path dir = scratch_dir("out_of_tree");
  const fs::path prefix = dir / "prefix", build = dir / "build";
  const fs::path example = source_dir / "docs" / "examples" / "out_of_tree_plugin";
  const std::string installed = install_and_build(dir, example);

  auto listed = run("'" + installed + "' plugins --kind wear --plugin-path '" + build.string() + "'");
  CHECK_THAT(listed.output, Contains("impact_counter"));
  auto builtin = run("'" + installed + "' plugins --kind contact");
  CHECK_THAT(builtin.output, Contains((prefix / "lib").string()));  // the installed plugins, not the build's

  auto ran = run("MILLSIM_PLUGIN_PATH='" + build.string() + "' '" + installed + "' run '" +
                 (example / "scenario.yaml").string() + "' -o '" + (dir / "run").string() + "'");
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const H5File wear = H5File::open(dir / "run" / "wear.h5");
  CHECK(wear.string_attribute("/models/impact_counter", "unit") == "impacts");
  const std::vector<double> counts = wear.read_doubles("/models/impact_counter/shell/value");
  CHECK(counts.size() == 64);
  CHECK(std::accumulate(counts.begin(), counts.end(), 0.0) > 0.0);  // balls have landed on the shell
  CHECK(fs::exists(dir / "run" / "wear_shell.vtp"));
  // the installed millsim names its installed documentation, in --help and in messages
  CHECK_THAT(run("'" + installed + "' --help").output, Contains("Documentation: " + (prefix / "share/doc/millsim").string()));
  CHECK(fs::exists(prefix / "share/doc/millsim/scenarios.md"));
  write_text(dir / "floor.yaml", R"(scenario: floor
materials:
  steel: {density: 7640}
time: {dt: 2.0e-5, end: 0.01}
bodies:
  - {type: spheres, material: steel, radius: 0.005, positions: [[0, 0, 0.006]]}
  - {type: mesh, name: floor, material: steel, vertices: [[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0]],
     triangles: [[0, 1, 2], [0, 2, 3]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
wear: [{type: archard}]
)");
  REQUIRE(run("'" + installed + "' run '" + (dir / "floor.yaml").string() + "' -q -o '" + (dir / "floor").string() + "'").exit_code == 0);
  auto mapped = run("'" + installed + "' wear '" + (dir / "floor").string() + "' --no-plots");
  CHECK(mapped.exit_code == 2);  // a floor is no liner
  CHECK_THAT(mapped.output, Contains("(" + (prefix / "share/doc/millsim/wear.md").string() + "#master-plate-and-convergence)"));
}

TEST_CASE("the wear-model tutorial's plugin builds out of tree, runs, and agrees with excess_kinetic_energy", "[out-of-tree]") {
  const fs::path dir = scratch_dir("out_of_tree_wear");
  const fs::path build = dir / "build";
  const fs::path example = source_dir / "docs" / "examples" / "wear_model";
  const std::string installed = install_and_build(dir, example);
  auto ran = run("MILLSIM_PLUGIN_PATH='" + build.string() + "' '" + installed + "' run '" +
                 (example / "scenario.yaml").string() + "' -o '" + (dir / "run").string() + "'");
  INFO(ran.output);
  REQUIRE(ran.exit_code == 0);
  const H5File wear = H5File::open(dir / "run" / "wear.h5");
  auto total = [&](const std::string& model, const std::string& field) {
    const std::vector<double> v = wear.read_doubles("/models/" + model + "/shell/" + field);
    return std::accumulate(v.begin(), v.end(), 0.0);
  };
  const double mine = total("impact_power", "value"), reference = total("excess_kinetic_energy", "value");
  const double ball = 4.0 / 3.0 * 3.141592653589793 * 7640.0 * 0.005 * 0.005 * 0.005;
  CHECK(reference > 0.0);
  // m v_n^2 on every new contact; the reference leaves out those at 0.1 m/s or less
  CHECK(mine >= reference);
  CHECK(mine <= reference + total("impact_power", "new_contacts") * ball * 0.01);
  CHECK(wear.double_attribute("/models/impact_power_2", "record_from_s") == 0.1);
  CHECK(wear.double_attribute("/models/impact_power_2", "recorded_s") == Approx(0.2).margin(1e-9));
  CHECK(total("impact_power_2", "value") > 0.0);  // impacts after 0.1 s, three times as heavy
  CHECK(total("impact_power_2", "value") < 3.0 * mine);
  CHECK(fs::exists(dir / "run" / "wear_shell.vtp"));
}

TEST_CASE("a sweep reruns the variants a rebuilt plugin computed, and only those", "[out-of-tree]") {
  const fs::path dir = scratch_dir("out_of_tree_rebuilt");
  const std::string installed = install(dir);
  const fs::path source = copied_tutorial(dir), build = dir / "build";
  build_plugin(source, build, dir / "prefix", "-DIMPACT_POWER_TESTS=OFF");  // no build type: find_package(millsim) chooses Release
  CHECK_THAT(read_text(build / "CMakeCache.txt"), Contains("CMAKE_BUILD_TYPE:STRING=Release"));
  write_text(dir / "sweep.yaml", "study:\n  type: sweep\n  name: rebuilt\n  base: " + (source / "scenario.yaml").string() +
                                     "\n  set: [time.end=0.15]\n  grid:\n    wear.0.k: [1.0, 2.0]\n");
  const std::string sweep = "MILLSIM_PLUGIN_PATH='" + build.string() + "' '" + installed + "' run '" + (dir / "sweep.yaml").string() +
                            "' -o '" + (dir / "out").string() + "' --threads 1";
  const auto first = run(sweep);
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.output, !Contains("without optimisation"));
  const std::map<std::string, double> before = sweep_column(dir / "out" / "sweep.csv", "wear_impact_power_W_m2");
  REQUIRE(before.size() == 2);

  // another formula: twice the impact power
  const fs::path code = source / "impact_power.cpp";
  std::string text = read_text(code);
  const std::string formula = "k_ * scene.spheres.m[c.a[k]]";
  REQUIRE(text.find(formula) != std::string::npos);
  text.replace(text.find(formula), formula.size(), "2.0 * " + formula);
  write_text(code, text);
  build_plugin(source, build, dir / "prefix", "-DIMPACT_POWER_TESTS=OFF");
  const auto second = run(sweep);
  INFO(second.output);
  REQUIRE(second.exit_code == 0);
  for (const auto& [name, value] : before) {
    CHECK_THAT(second.output, Contains("variant " + name + ": running it again: a library that computes it has changed (wear "
                                       "impact_power: rebuilt"));
    // twice the impact power (sweep.csv has 10 digits)
    CHECK(sweep_column(dir / "out" / "sweep.csv", "wear_impact_power_W_m2").at(name) == Approx(2.0 * value).epsilon(1e-9));
  }
  const auto third = run(sweep);
  INFO(third.output);
  REQUIRE(third.exit_code == 0);
  CHECK_THAT(third.output, !Contains("running it again") && Contains("2 variants, 2 done before, 0 to run"));
}

TEST_CASE("an out-of-tree plugin's interrupted run resumes without the plugin variable, and a debug build is reported",
          "[out-of-tree]") {
  const fs::path dir = scratch_dir("out_of_tree_resume");
  const std::string installed = install(dir);
  const fs::path source = copied_tutorial(dir), build = dir / "build";
  build_plugin(source, build, dir / "prefix", "-DCMAKE_BUILD_TYPE=Debug -DIMPACT_POWER_TESTS=OFF");
  const std::string scenario = "'" + (source / "scenario.yaml").string() + "'";
  const auto stopped = run("MILLSIM_TEST_TERM_AT_STEP=4000 MILLSIM_PLUGIN_PATH='" + build.string() + "' '" + installed + "' run " +
                           scenario + " -o '" + (dir / "run").string() + "' --set output.checkpoint_every=0.05");
  INFO(stopped.output);
  REQUIRE(stopped.exit_code == 4);
  CHECK_THAT(stopped.output, Contains("'impact_power'") && Contains("compiled without optimisation"));
  // a fresh environment: no MILLSIM_PLUGIN_PATH; run.yaml has the folder
  const auto resumed = run("env -u MILLSIM_PLUGIN_PATH '" + installed + "' run --resume '" + (dir / "run").string() + "'");
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Contains("checkpoint_000000004000.h5"));
  const auto whole = run("MILLSIM_PLUGIN_PATH='" + build.string() + "' '" + installed + "' run " + scenario + " -q -o '" +
                         (dir / "whole").string() + "' --set output.checkpoint_every=0.05");
  REQUIRE(whole.exit_code == 0);
  CHECK(read_text(dir / "whole" / "wear.h5").size() > 0);
  CHECK(read_text(dir / "whole" / "final_state.h5") == read_text(dir / "run" / "final_state.h5"));

  // a rebuilt library refuses the resume of a run it did not start
  const auto again = run("MILLSIM_TEST_TERM_AT_STEP=4000 MILLSIM_PLUGIN_PATH='" + build.string() + "' '" + installed + "' run " +
                         scenario + " -q -o '" + (dir / "again").string() + "'");
  REQUIRE(again.exit_code == 4);
  std::ofstream(build / "millsim_plugin_wear_impact_power.so", std::ios::app) << "rebuilt";
  const auto refused = run("'" + installed + "' run --resume '" + (dir / "again").string() + "'");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("the libraries that computed the run have changed since it started (wear impact_power: rebuilt"));
}
