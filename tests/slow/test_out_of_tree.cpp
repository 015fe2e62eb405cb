#include "../support.hpp"

#include <millsim/io/hdf5.hpp>

#include <numeric>

#include <catch2/catch.hpp>

using namespace test_support;
using millsim::H5File;
using Catch::Matchers::Contains;

namespace {

/// Installs the build tree into `dir`/prefix and builds the example folder against it in
/// `dir`/build (REQUIRE on every step); returns the installed millsim.
std::string install_and_build(const fs::path& dir, const fs::path& example) {
  const fs::path prefix = dir / "prefix", build = dir / "build";
  const std::string cmake = MILLSIM_CMAKE_COMMAND;
  auto install = run(cmake + " --install '" + binary_dir.string() + "' --prefix '" + prefix.string() + "'");
  INFO(install.output);
  REQUIRE(install.exit_code == 0);
  auto configure = run(cmake + " -S '" + example.string() + "' -B '" + build.string() +
                       "' -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH='" + prefix.string() + "'");
  INFO(configure.output);
  REQUIRE(configure.exit_code == 0);
  auto compile = run(cmake + " --build '" + build.string() + "'");
  INFO(compile.output);
  REQUIRE(compile.exit_code == 0);
  return (prefix / "bin" / "millsim").string();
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
