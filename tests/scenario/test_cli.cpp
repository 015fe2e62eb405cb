#include "../support.hpp"

#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

fs::path example(const std::string& name) { return source_dir / "scenarios" / "examples" / name; }

}  // namespace

TEST_CASE("millsim --version and --help of every command", "[cli]") {
  auto version = run(cli + " --version");
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.output, Contains("millsim 0."));
  for (const std::string command : {"", " run", " check", " plugins", " timestep", " mesh", " report"}) {
    auto help = run(cli + command + " --help");
    CHECK(help.exit_code == 0);
    CHECK_THAT(help.output, Contains("Usage"));
  }
  CHECK(run(cli).exit_code == 2);  // a subcommand is required
  CHECK(run(cli + " fly").exit_code == 2);
  // the top-level help names every subcommand with its line, the inputs of run, the plugin path and the docs
  const std::string help = run(cli + " --help").output;
  for (const char* command : {"run", "check", "timestep", "mesh", "report", "wear", "real-wear", "plugins"})
    CHECK_THAT(help, Contains(std::string("  ") + command + " "));
  CHECK_THAT(help, Contains("a wear study or a sweep") && Contains("MILLSIM_PLUGIN_PATH") && Contains("--plugin-path DIR"));
  CHECK_THAT(help, Contains("Documentation: " + (source_dir / "docs").string()));  // a build tree's millsim: the source's docs
}

TEST_CASE("millsim check accepts the example and rejects an unknown key with its position", "[cli]") {
  auto ok = run(cli + " check " + quoted(example("drum.yaml")));
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output, Contains("ok (200 spheres, 192 facets, 2 planes"));

  const fs::path dir = scratch_dir("check");
  std::string yaml = read_text(example("drum.yaml"));
  yaml.replace(yaml.find("  end: 0.5"), 10, "  ende: 0.5");
  write_text(dir / "bad.yaml", yaml);
  auto bad = run(cli + " check " + quoted(dir / "bad.yaml"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("bad.yaml:14:3: time.ende: unknown key; did you mean 'end'?"));
  CHECK(run(cli + " check " + quoted(dir / "bad.yaml") + " --set time.end=0.1").exit_code == 2);
}

TEST_CASE("millsim run writes the resolved scenario, the summary and recorder output", "[cli]") {
  const fs::path out = scratch_dir("run");
  auto result = run(cli + " run " + quoted(example("drum.yaml")) + " -o " + quoted(out) +
                    " --set time.end=0.01 --set time.dt=2e-5 --set recorders.0.interval=0.005 --threads 1");
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("selecting contact linear_spring_slider_damper from"));
  CHECK_THAT(result.output, !Contains("ETA"));  // no progress line when stdout is not a terminal
  const std::string summary = read_text(out / "summary.json");
  for (const char* key : {"\"scenario\": \"drum\"", "\"balls\": 200", "\"facets\": 192", "\"steps\": 500",
                          "\"dt_s\": 2e-05", "\"simulated_s\": 0.01", "\"wall_s\"", "\"particle_steps_per_s\"",
                          "\"status\": \"ok\"", "\"exit_code\": 0", "\"threads\": 1"})
    CHECK_THAT(summary, Contains(key));
  // the wall time of each phase of the steps: the main ones took time, and all of them less than the run
  auto number_after = [&](const std::string& key) {
    const auto at = summary.find("\"" + key + "\": ");
    REQUIRE(at != std::string::npos);
    return std::stod(summary.substr(at + key.size() + 4));
  };
  double phases = 0.0;
  for (const char* phase : {"detect", "checks", "history", "law", "gather", "wear", "integrate", "energy", "record"}) {
    const double seconds = number_after(phase);
    CHECK(seconds >= 0.0);
    phases += seconds;
  }
  for (const char* phase : {"detect", "law", "integrate", "energy", "record"}) CHECK(number_after(phase) > 0.0);
  CHECK(phases <= number_after("wall_s"));
  const std::string resolved = read_text(out / "scenario.resolved.yaml");
  CHECK_THAT(resolved, Contains("# --set time.end=0.01"));
  CHECK(fs::exists(out / "energy.csv"));
  CHECK_THAT(resolved, Contains("end: 0.01"));
  CHECK_THAT(resolved, Contains("damping_mass: lightest_sphere_pair"));  // defaults are written out
  const std::string csv = read_text(out / "spheres.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 3 * 200);  // header, t = 0, 0.005, 0.01
}

TEST_CASE("millsim run reports bad input with exit code 2", "[cli]") {
  auto result = run(cli + " run " + quoted(example("drum.yaml")) + " --set contact.kn=-1 -o " +
                    quoted(scratch_dir("bad_run")));
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("contact.kn: value -1 is out of range: expected > 0 N/m"));
}

TEST_CASE("a run that blows up stops with exit code 3 and says so in the summary", "[cli]") {
  const fs::path out = scratch_dir("blow_up");
  // dt far above the stability bound of kn = 1e9 for 4 g balls: the state diverges.
  auto result = run(cli + " run " + quoted(example("drum.yaml")) + " -o " + quoted(out) +
                    " --set contact.kn=1e9 --set contact.restitution=1 --set time.dt=1e-3 --set time.end=2");
  CHECK(result.exit_code == 3);
  CHECK_THAT(result.output, Contains("numerical failure"));
  CHECK_THAT(read_text(out / "summary.json"), Contains("\"status\": \"numerical_failure\""));
}

TEST_CASE("millsim plugins lists every plugin with its parameters and units", "[cli]") {
  auto all = run(cli + " plugins");
  REQUIRE(all.exit_code == 0);
  for (const char* text : {"detector:", "contact:", "wear:", "smoother:", "recorder:", "brute_force",
                           "linear_spring_slider_damper", "sphere_csv", "kn                 number, N/m, optional",
                           "interval           number, s, required, > 0"})
    CHECK_THAT(all.output, Contains(text));
  auto recorders = run(cli + " plugins --kind recorder");
  CHECK(recorders.exit_code == 0);
  CHECK_THAT(recorders.output, Contains("sphere_csv"));
  CHECK_THAT(recorders.output, !Contains("brute_force"));
  auto bad = run(cli + " plugins --kind nonsense");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("valid kinds: detector, contact, wear, smoother, recorder"));
  auto extra = run(cli + " plugins --kind wear --plugin-path " + quoted(plugin_sets / "kinds"));
  CHECK_THAT(extra.output, Contains("test_wear"));
  auto old_spelling = run(cli + " plugins --kind contact_law");
  CHECK(old_spelling.exit_code == 0);
  CHECK_THAT(old_spelling.output, Contains("plugin kind 'contact_law' is now called 'contact'"));
  CHECK_THAT(old_spelling.output, Contains("hertz_mindlin"));
}

TEST_CASE("docs/plugins.md is what millsim plugins --markdown prints", "[cli]") {
  auto markdown = run(cli + " plugins --markdown");
  REQUIRE(markdown.exit_code == 0);
  INFO("regenerate with: build/bin/millsim plugins --markdown > docs/plugins.md");
  CHECK(markdown.output == read_text(source_dir / "docs" / "plugins.md"));
}

TEST_CASE("millsim timestep prints the advice for a scenario", "[cli]") {
  auto advice = run(cli + " timestep " + quoted(example("drum.yaml")) + " --energy-budget 0.02");
  REQUIRE(advice.exit_code == 0);
  for (const char* text : {"contact law linear_spring_slider_damper", "sphere-sphere steel/steel",
                           "sphere-wall steel/steel", "cn N s/m", "contact time", "restitution effective",
                           "max overlap", "stability bound", "recommended dt"})
    CHECK_THAT(advice.output, Contains(text));
  CHECK_THAT(advice.output, Contains("steps per contact for 2 % artificial energy"));
}

TEST_CASE("dt: auto and millsim timestep work with per-material values and with Hertz-Mindlin", "[cli]") {
  const std::string drum = quoted(example("drum.yaml"));
  const std::vector<std::pair<std::string, std::string>> laws{
      {"per-material", "contact={type: linear_spring_slider_damper, restitution: 0.8, materials: {steel: {kn: 2.0e5, mu: 1.5}}}"},
      {"hertz_mindlin", "contact={type: hertz_mindlin, equivalent_kn: 1.0e5, restitution: 0.8, mu: 0.75}"}};
  for (const auto& [name, law] : laws) {
    INFO(name);
    auto advice = run(cli + " timestep " + drum + " --set '" + law + "'");
    INFO(advice.output);
    CHECK(advice.exit_code == 0);
    CHECK_THAT(advice.output, Contains("sphere-sphere steel/steel") && Contains("recommended dt"));
    const fs::path out = scratch_dir("dt_auto_" + name);
    auto ran = run(cli + " run " + drum + " -q -o " + quoted(out) + " --set time.end=0.02 --set '" + law + "'");
    INFO(ran.output);
    CHECK(ran.exit_code == 0);
    const YAML::Node resolved = YAML::LoadFile((out / "scenario.resolved.yaml").string());
    CHECK(resolved["time"]["dt"].as<double>() > 1e-6);  // the number the run used
    CHECK(resolved["time"]["dt"].as<double>() < 1e-4);
  }
  // elementary kn = kt = 2e5 in series with themselves are the drum's pair values 1e5: the same advice
  auto pair_values = run(cli + " timestep " + drum);
  auto elementary = run(cli + " timestep " + drum + " --set '" + laws[0].second + "'");
  const auto recommended = [](const std::string& text) { return text.substr(text.find("recommended dt")); };
  REQUIRE(pair_values.exit_code == 0);
  CHECK(recommended(elementary.output) == recommended(pair_values.output));
}

TEST_CASE("millsim mesh writes a scenario's liner to STL or VTK, and says what it cannot", "[cli]") {
  const fs::path out = scratch_dir("mesh_export");
  const std::string scenario = quoted(source_dir / "scenarios" / "lab-mill" / "case1.yaml");
  auto ok = run(cli + " mesh " + scenario + " -o " + quoted(out / "liner.vtp"));
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output, Contains("2320 facets"));
  CHECK(fs::file_size(out / "liner.vtp") > 10000);
  CHECK(run(cli + " mesh " + scenario + " -o " + quoted(out / "liner.stl")).exit_code == 0);
  auto bad = run(cli + " mesh " + scenario + " -o " + quoted(out / "liner.obj"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("must end in .stl or .vtp"));
  auto unknown = run(cli + " mesh " + scenario + " --name shell -o " + quoted(out / "x.stl"));
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.output, Contains("no mesh named 'shell' (the scenario has: liner)"));
}

TEST_CASE("millsim report says which file a run folder lacks, and reports a drum run", "[cli]") {
  const fs::path empty = scratch_dir("report_empty");
  auto missing = run(cli + " report '" + empty.string() + "'");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("scenario.resolved.yaml: not found") && Contains("not the output folder"));
  CHECK(run(cli + " report '" + (empty / "nowhere").string() + "'").exit_code == 2);

  const fs::path out = scratch_dir("report_drum");
  const std::string drum = (source_dir / "scenarios" / "examples" / "drum.yaml").string();
  auto r = run(cli + " run '" + drum + "' -q -o '" + out.string() + "' --set time.end=0.2 --set 'recorders=[{type: energy_csv, "
               "interval: 0.01}, {type: centre_of_gravity_csv, interval: 0.01}]'");
  REQUIRE(r.exit_code == 0);
  auto report = run(cli + " report '" + out.string() + "' --from 0.1");
  INFO(report.output);
  CHECK(report.exit_code == 0);
  CHECK_THAT(report.output, Contains("window 0.1-0.19") && Contains(" s, 10 samples") && Contains("no position_density recorder"));
  const std::string figures = read_text(out / "report" / "report.json");
  CHECK_THAT(figures, Contains("\"drive_avg_W\": [") && Contains("\"window_s\": [0.1, 0.19"));
  CHECK(run(cli + " report '" + out.string() + "' --from 0.3").exit_code == 2);  // an empty window

  SECTION("recorders that write other file names give the same figures") {
    const fs::path renamed = scratch_dir("report_drum_renamed");
    auto again = run(cli + " run '" + drum + "' -q -o '" + renamed.string() + "' --set time.end=0.2 --set 'recorders=[{type: "
                     "energy_csv, interval: 0.01, file: power.csv}, {type: centre_of_gravity_csv, interval: 0.01, file: "
                     "cog.csv}]'");
    REQUIRE(again.exit_code == 0);
    REQUIRE_FALSE(fs::exists(renamed / "energy.csv"));
    auto renamed_report = run(cli + " report '" + renamed.string() + "' --from 0.1");
    INFO(renamed_report.output);
    REQUIRE(renamed_report.exit_code == 0);
    std::string renamed_figures = read_text(renamed / "report" / "report.json");
    const auto run_name = [](std::string& json, const fs::path& dir) {  // the one line that names the folder
      json.replace(json.find(dir.string()), dir.string().size(), "RUN");
    };
    std::string original = figures;
    run_name(original, out);
    run_name(renamed_figures, renamed);
    CHECK(renamed_figures == original);
  }
  SECTION("a recorder that was not on is named in the report, whose other figures stay") {
    const fs::path power_only = scratch_dir("report_drum_power_only");
    REQUIRE(run(cli + " run '" + drum + "' -q -o '" + power_only.string() +
                "' --set time.end=0.2 --set 'recorders=[{type: energy_csv, interval: 0.01}]'").exit_code == 0);
    auto partial = run(cli + " report '" + power_only.string() + "' --from 0.1");
    INFO(partial.output);
    CHECK(partial.exit_code == 0);
    CHECK_THAT(partial.output, Contains("no centre_of_gravity_csv recorder: no steady-state detection"));
    CHECK_THAT(read_text(power_only / "report" / "report.json"), Contains("\"drive_avg_W\": [") &&
                                                                   Contains("\"centre_of_gravity_m\": null"));
    fs::remove(power_only / "energy.csv");
    auto lost = run(cli + " report '" + power_only.string() + "'");
    CHECK(lost.exit_code == 2);
    CHECK_THAT(lost.output, Contains("energy.csv: not found, though the run's energy_csv recorder writes it"));
  }
  SECTION("a run without either recorder has nothing to report") {
    const fs::path none = scratch_dir("report_drum_none");
    REQUIRE(run(cli + " run '" + drum + "' -q -o '" + none.string() + "' --set time.end=0.05 --set 'recorders=[]'").exit_code == 0);
    auto nothing = run(cli + " report '" + none.string() + "'");
    CHECK(nothing.exit_code == 2);
    CHECK_THAT(nothing.output, Contains("nothing to report"));
  }
}
