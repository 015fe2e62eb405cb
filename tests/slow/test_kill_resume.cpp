// Runs killed with SIGKILL at chosen steps (the test-only hook MILLSIM_TEST_KILL_AT_STEP) and at
// random moments, resumed each time with `millsim run --resume`, end with every output
// (summary.json and the checkpoints aside) byte for byte as the run that was never killed, and
// no resume recomputes more than one checkpoint interval (docs/reliability.md).
#include "../support.hpp"

#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>
#include <regex>

using namespace test_support;

namespace {

/// Every regular file under `dir` but summary.json and the checkpoints, by relative path.
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = fs::relative(entry.path(), dir).string();
    if (name == "summary.json" || name.rfind("checkpoints", 0) == 0) continue;
    files[name] = read_text(entry.path());
  }
  return files;
}

struct KillPlan {
  fs::path scenario;
  std::vector<std::string> overrides;
  double checkpoint_every;  ///< s
  int hook_kills;           ///< kills at chosen steps
  int random_kills;         ///< kills after a random wall time
};

/// The step a resumed run started from, from its "resuming ... from checkpoint_<step>.h5" line.
std::int64_t resumed_step(const std::string& output) {
  std::smatch m;
  REQUIRE(std::regex_search(output, m, std::regex("checkpoint_([0-9]+)\\.h5")));
  return std::stoll(m[1]);
}

/// Runs the plan's scenario whole and killed-and-resumed; returns the kill points taken.
int check_kills(const KillPlan& plan, const std::string& name) {
  const fs::path dir = scratch_dir("kill_resume_" + name), whole = dir / "whole", killed = dir / "killed";
  std::string run_scenario = cli + " run " + quoted(plan.scenario) + " --threads 2";
  for (const std::string& o : plan.overrides) run_scenario += " --set '" + o + "'";
  run_scenario += " --set output.checkpoint_every=" + std::to_string(plan.checkpoint_every);
  const auto reference = run(run_scenario + " -o " + quoted(whole));
  INFO(reference.output);
  REQUIRE(reference.exit_code == 0);
  const YAML::Node summary = YAML::LoadFile((whole / "summary.json").string());
  const auto steps = summary["steps"].as<std::int64_t>();
  const auto interval = static_cast<std::int64_t>(std::llround(plan.checkpoint_every / summary["dt_s"].as<double>()));
  REQUIRE(steps > 4 * interval);

  int kills = 0;
  std::int64_t last_kill = 0;
  // chosen steps: spread over the run, every other one on a checkpoint's own step (killed before writing it)
  for (int k = 1; k <= plan.hook_kills; ++k) {
    std::int64_t at = interval + (steps - 2 * interval) * k / (plan.hook_kills + 1);
    if (k % 2 == 0) at = (at / interval) * interval;
    if (at <= last_kill) continue;
    const std::string command = "MILLSIM_TEST_KILL_AT_STEP=" + std::to_string(at) + " " +
                                (kills == 0 ? run_scenario + " -o " + quoted(killed) : cli + " run --resume " + quoted(killed));
    const auto r = run(command);
    INFO("kill at step " << at << ": " << r.output);
    REQUIRE(r.exit_code == 128 + 9);  // the shell reports the SIGKILL
    if (kills > 0) CHECK(resumed_step(r.output) >= last_kill - interval);
    last_kill = at;
    ++kills;
  }
  bool finished = false;
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> delay(0.3, 2.0);
  for (int k = 0; k < plan.random_kills; ++k) {
    const std::string command = "sh -c '" + cli + " run --resume " + quoted(killed) + " & p=$!; sleep " +
                                std::to_string(delay(random)) + "; kill -9 $p; wait $p'";
    const auto r = run(command);
    INFO("random kill " << k << ": " << r.output);
    REQUIRE((r.exit_code == 137 || r.exit_code == 0));  // it may have finished first
    if ((finished = r.exit_code == 0)) break;
    ++kills;
  }
  if (!finished) {
    const auto last = run(cli + " run --resume " + quoted(killed));
    INFO(last.output);
    REQUIRE(last.exit_code == 0);
  }
  const auto again = run(cli + " run --resume " + quoted(killed));
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.output, Catch::Contains("has finished"));
  const auto expected = outputs(whole), got = outputs(killed);
  REQUIRE(expected.size() > 2);
  for (const auto& [file, bytes] : expected) {
    INFO(name << ": " << file);
    REQUIRE(got.count(file) == 1);
    CHECK(got.at(file) == bytes);
  }
  for (const auto& [file, bytes] : got) {
    INFO(name << ": a file the whole run does not write: " << file);
    CHECK(expected.count(file) == 1);
  }
  return kills;
}

}  // namespace

TEST_CASE("runs killed at any moment and resumed end byte for byte as the run that was never killed", "[slow][reliability]") {
  const int drum = check_kills({source_dir / "scenarios/examples/drum.yaml",
                                {"recorders=[{type: energy_csv, interval: 0.01}, {type: centre_of_gravity_csv, interval: 0.005}, "
                                 "{type: sphere_csv, interval: 0.05}, {type: timeseries_hdf5, interval: 0.01}, "
                                 "{type: vtk_snapshots, interval: 0.1}]",
                                 "wear=[{type: archard, record_from: 0.1}, {type: tangential_damping_energy}]"},
                                0.02, 12, 3},
                               "drum");
  const int lab = check_kills({source_dir / "scenarios/lab-mill/case1-smoke.yaml", {"time.end=0.02"}, 0.002, 8, 0}, "lab");
  CHECK(drum + lab >= 20);
}
