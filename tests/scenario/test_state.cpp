// Saved state and restart: a run continued from its saved state is the run that did not stop.
#include "../support.hpp"

#include <millsim/simulation.hpp>
#include <millsim/state.hpp>

#include <catch2/catch.hpp>

#include <algorithm>

using namespace test_support;
using namespace millsim;

namespace {

const fs::path drum = source_dir / "scenarios" / "examples" / "drum.yaml";

/// Positions and velocities equal to the last bit.
bool same_spheres(const Scene& a, const Scene& b) {
  return a.spheres.x == b.spheres.x && a.spheres.v == b.spheres.v && a.spheres.w == b.spheres.w;
}

}  // namespace

TEST_CASE("a run continued from its saved state is bitwise the uninterrupted run", "[state]") {
  const fs::path dir = scratch_dir("state_restart");
  PluginRegistry registry;
  load_plugins(registry);
  // also with the spheres reordered by position every 997 steps: twice in the compared steps
  const std::string reorder = GENERATE(std::string("0"), std::string("997"));
  const std::vector<std::string> no_recorders{"recorders=[]", "detector.reorder_every=" + reorder};
  Scenario whole = load_scenario(drum, no_recorders, registry);
  Simulation uninterrupted(whole, registry, dir / "whole");
  uninterrupted.run(25000);  // the charge is moving: thousands of contacts have tangential history
  REQUIRE(uninterrupted.contacts().size() > 50);
  const fs::path file = dir / "state.h5";
  write_state_file(file, uninterrupted);

  auto overrides = no_recorders;
  overrides.push_back("initial_state.file=" + file.string());
  Scenario continued_scenario = load_scenario(drum, overrides, registry);
  REQUIRE(continued_scenario.scene.step == 25000);
  CHECK(continued_scenario.scene.time == whole.scene.time);
  CHECK(same_spheres(continued_scenario.scene, whole.scene));
  REQUIRE(continued_scenario.time.dt == whole.time.dt);
  Simulation continued(continued_scenario, registry, dir / "continued");
  for (int k = 0; k < 2000; ++k) {
    uninterrupted.step();
    continued.step();
    INFO("reorder_every " << reorder << ", step " << whole.scene.step);
    REQUIRE(uninterrupted.contacts().size() == continued.contacts().size());
    REQUIRE(same_spheres(continued_scenario.scene, whole.scene));
  }
  CHECK(continued_scenario.scene.time == whole.scene.time);
  const std::vector<int>& ids = whole.scene.spheres.id;
  CHECK(std::is_sorted(ids.begin(), ids.end()) == (reorder == "0"));  // reordered, and the same order in both
  CHECK(continued_scenario.scene.spheres.id == ids);
}

namespace {

/// A state of the drum example after `steps` steps, written to `file`.
void save_drum_state(PluginRegistry& registry, const fs::path& file, int steps, const std::string& extra_history = "") {
  Scenario scenario = load_scenario(drum, {"recorders=[]"}, registry);
  Simulation simulation(scenario, registry, file.parent_path() / "run");
  simulation.run(steps);
  if (extra_history.empty()) {
    write_state_file(file, simulation);
    return;
  }
  SavedState state = simulation.saved_state();
  state.contacts.history(state.contacts.add_history_column(extra_history)).assign(state.contacts.size(), 1.0);
  write_state(file, scenario.scene, state);
}

std::string load_error(PluginRegistry& registry, std::vector<std::string> overrides) {
  return input_error_of([&] {
    Scenario s = load_scenario(drum, overrides, registry);
    Simulation simulation(s, registry, scratch_dir("state_errors_run"));
  });
}

}  // namespace

TEST_CASE("a state that does not fit the scenario is refused with a clear message", "[state]") {
  const fs::path dir = scratch_dir("state_errors");
  PluginRegistry registry;
  load_plugins(registry);
  const fs::path file = dir / "state.h5";
  save_drum_state(registry, file, 200);
  const std::string with_state = "initial_state.file=" + file.string();

  CHECK_THAT(load_error(registry, {with_state, "bodies.0.count=150"}),
             Catch::Contains("initial_state.file") && Catch::Contains("holds 200 spheres, the scenario's bodies 150"));
  CHECK_THAT(load_error(registry, {"initial_state.file=" + drum.string()}), Catch::Contains("not an HDF5 file"));
  CHECK_THAT(load_error(registry, {"initial_state.file=" + (dir / "missing.h5").string()}),
             Catch::Contains("missing.h5: file not found"));
  CHECK_THAT(load_error(registry, {with_state, "time.end=0.0001"}),
             Catch::Contains("time.end") && Catch::Contains("not after the state's time"));
  CHECK(load_error(registry, {with_state}).empty());

  const fs::path other_law = dir / "other_law.h5";
  save_drum_state(registry, other_law, 200, "spin_history");
  const std::string with_other = "initial_state.file=" + other_law.string();
  CHECK_THAT(load_error(registry, {with_other}),
             Catch::Contains("history 'spin_history'") && Catch::Contains("contact_history: drop"));
  CHECK(load_error(registry, {with_other, "initial_state.contact_history=drop"}).empty());
}

TEST_CASE("a continued run writes the uninterrupted run's files byte for byte", "[state]") {
  // HDF5 without object timestamps: the same state gives the same bytes
  const fs::path dir = scratch_dir("state_cli");
  const std::string run_drum = cli + " run '" + drum.string() + "' -q --set recorders=[] ";
  const fs::path whole = dir / "whole", first = dir / "first", second = dir / "second";
  REQUIRE(run(run_drum + "-o '" + whole.string() + "' --set time.end=0.2").exit_code == 0);
  REQUIRE(run(run_drum + "-o '" + first.string() + "' --set time.end=0.1").exit_code == 0);
  auto r = run(run_drum + "-o '" + second.string() + "' --set time.end=0.2 --set initial_state.file='" +
               (first / "final_state.h5").string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(read_text(whole / "final_state.h5") == read_text(second / "final_state.h5"));
  const std::string summary = read_text(second / "summary.json");
  CHECK_THAT(summary, Catch::Contains("\"start_s\": 0.1") && Catch::Contains("first/final_state.h5"));
}

TEST_CASE("going back to a state saved in another memory order continues it exactly", "[state]") {
  // spheres reordered every 50 steps: the state saved at step 120 has the order of step 100; the
  // simulation has moved on to step 150's order when it goes back, and must continue as a fresh
  // run from the state does (read_state_file tells the detector of the order change)
  const fs::path dir = scratch_dir("state_memory_order");
  const fs::path packed_drum = source_dir / "scenarios" / "examples" / "packed-drum.yaml";
  PluginRegistry registry;
  load_plugins(registry);
  const std::vector<std::string> overrides{"recorders=[]", "detector.reorder_every=50"};
  Scenario scenario = load_scenario(packed_drum, overrides, registry);
  Simulation back(scenario, registry, dir / "back");
  back.run(120);
  const fs::path file = dir / "step120.h5";
  write_state_file(file, back);
  const std::vector<int> saved_order = scenario.scene.spheres.id;
  back.run(40);  // reordered at step 150
  REQUIRE(scenario.scene.spheres.id != saved_order);
  read_state_file(file, back);
  REQUIRE(scenario.scene.spheres.id == saved_order);

  auto continued_overrides = overrides;
  continued_overrides.push_back("initial_state.file=" + file.string());
  Scenario fresh_scenario = load_scenario(packed_drum, continued_overrides, registry);
  Simulation fresh(fresh_scenario, registry, dir / "fresh");
  for (int k = 0; k < 60; ++k) {  // through the reordering at step 150 again
    back.step();
    fresh.step();
    INFO("step " << scenario.scene.step);
    REQUIRE(back.contacts().size() == fresh.contacts().size());
    REQUIRE(same_spheres(scenario.scene, fresh_scenario.scene));
  }
}

TEST_CASE("a plugin that accumulates continues from the saved state as if the run had not stopped", "[state]") {
  const fs::path dir = scratch_dir("state_plugin");
  PluginRegistry registry;
  load_plugins(registry);
  registry.load_folder(fs::path(MILLSIM_TEST_PLUGIN_SETS) / "kinds");
  const std::vector<std::string> with_wear{"recorders=[]", "wear=[{type: test_wear}]"};
  auto count_in = [](const Simulation& run) { return run.wear_models().at(0).second->facet_wear().recorded; };
  for (const char* run : {"whole", "first", "continued", "plain"}) fs::create_directories(dir / run);

  Scenario whole = load_scenario(drum, with_wear, registry);
  Simulation uninterrupted(whole, registry, dir / "whole");
  uninterrupted.run(60000);  // 0.33 s: the charge has landed and tumbles
  uninterrupted.finish();

  Scenario first_scenario = load_scenario(drum, with_wear, registry);
  Simulation first(first_scenario, registry, dir / "first");
  first.run(35000);
  first.finish();
  const fs::path file = dir / "first_state.h5";
  write_state_file(file, first);
  REQUIRE(first.saved_state().plugins.count("wear.0.test_wear") == 1);

  auto continued_overrides = with_wear;
  continued_overrides.push_back("initial_state.file=" + file.string());
  Scenario continued_scenario = load_scenario(drum, continued_overrides, registry);
  REQUIRE(continued_scenario.initial_state->plugins.count("wear.0.test_wear") == 1);
  Simulation continued(continued_scenario, registry, dir / "continued");
  continued.run(25000);
  continued.finish();
  const double whole_count = count_in(uninterrupted);
  INFO("first part " << count_in(first) << ", continued " << count_in(continued) << ", whole "
                     << whole_count);
  CHECK(count_in(first) > 100);         // contacts began in both parts
  CHECK(count_in(first) < whole_count - 100);
  CHECK(count_in(continued) == whole_count);

  // a scenario without that plugin continues from the same file, ignoring its state
  auto without = continued_overrides;
  without[1] = "wear=[]";
  Scenario plain = load_scenario(drum, without, registry);
  Simulation plain_run(plain, registry, dir / "plain");
  CHECK(plain_run.ignored_plugin_states() == std::vector<std::string>{"wear.0.test_wear"});
  CHECK(continued.ignored_plugin_states().empty());
}

TEST_CASE("SIGTERM ends a run with a checkpoint and exit code 4, and --resume goes on to the uninterrupted run's files", "[state]") {
  const fs::path dir = scratch_dir("state_sigterm"), whole = dir / "whole", stopped = dir / "stopped";
  fs::copy_file(drum, dir / "drum.yaml");  // started with a relative path from its folder, resumed from anywhere
  const std::string in_dir = "cd '" + dir.string() + "' && ";
  const std::string run_drum = cli + " run drum.yaml --threads 2 --set time.end=0.1 " +
                               "--set 'recorders=[{type: energy_csv, interval: 0.005}]' ";
  REQUIRE(run(in_dir + run_drum + "-o '" + whole.string() + "'").exit_code == 0);
  const auto r = run(in_dir + "MILLSIM_TEST_TERM_AT_STEP=3000 " + run_drum + "-o '" + stopped.string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 4);
  CHECK_THAT(r.output, Catch::Contains("interrupted by SIGTERM") && Catch::Contains("--resume"));
  CHECK_THAT(read_text(stopped / "summary.json"), Catch::Contains("\"status\": \"interrupted\"") &&
                                                      Catch::Contains("\"exit_code\": 4"));
  CHECK(fs::exists(stopped / "checkpoints" / "checkpoint_000000003000.h5"));
  CHECK_FALSE(fs::exists(stopped / "final_state.h5"));
  CHECK(run(cli + " run --resume '" + stopped.string() + "' --set time.end=0.2").exit_code == 2);  // the run's own overrides only
  const auto resumed = run(cli + " run --resume '" + stopped.string() + "'");
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Catch::Contains("checkpoint_000000003000.h5"));
  CHECK(read_text(whole / "final_state.h5") == read_text(stopped / "final_state.h5"));
  CHECK(read_text(whole / "energy.csv") == read_text(stopped / "energy.csv"));
  CHECK_THAT(read_text(stopped / "summary.json"), Catch::Contains("\"status\": \"ok\""));
}

TEST_CASE("resuming refuses a folder without checkpoints and a scenario that reads differently now", "[state]") {
  const fs::path dir = scratch_dir("state_resume_errors"), out = dir / "run";
  const fs::path scenario = dir / "drum.yaml";
  fs::copy_file(drum, scenario);
  REQUIRE(run(cli + " run '" + scenario.string() + "' -q --set time.end=0.02 -o '" + out.string() + "'").exit_code == 0);
  auto r = run(cli + " run --resume '" + out.string() + "'");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("has finished") && Catch::Contains("nothing to resume"));
  fs::remove(out / "summary.json");  // as if it had been killed before its first checkpoint
  r = run(cli + " run --resume '" + out.string() + "'");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("no checkpoint to resume from"));
  r = run("MILLSIM_TEST_TERM_AT_STEP=500 " + cli + " run '" + scenario.string() + "' -q --set time.end=0.02 -o '" + out.string() + "'");
  REQUIRE(r.exit_code == 4);
  std::string edited = read_text(scenario);
  edited.replace(edited.find("seed: 7"), 7, "seed: 8");
  write_text(scenario, edited);
  r = run(cli + " run --resume '" + out.string() + "'");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("reads differently now"));
  r = run(cli + " run --resume '" + dir.string() + "'");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("run.yaml") && Catch::Contains("not found"));
}
