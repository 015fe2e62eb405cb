// Sweeps (docs/sweeps.md): expansion and naming, validation that names the variant, the local
// pool with resume, failed variants, fingerprints of the inputs, continuation of a base run, and
// the report against the variants' own reports.
#include "../support.hpp"

#include <millsim/app/report/report.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/io/hdf5.hpp>

#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <map>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

const fs::path drum = source_dir / "scenarios" / "examples" / "drum.yaml";

fs::path write_sweep(const fs::path& dir, const std::string& body) {
  const fs::path file = dir / "sweep.yaml";
  write_text(file, "study:\n  type: sweep\n" + body);
  return file;
}

std::vector<std::string> names_of(const millsim::Sweep& sweep) {
  std::vector<std::string> names;
  for (const auto& v : sweep.variants) names.push_back(v.name);
  return names;
}

/// The drum with its shell as an STL file, so that a test can edit a file a variant reads.
fs::path drum_with_stl_shell(const fs::path& dir) {
  const auto mesh = run(cli + " mesh " + quoted(drum) + " --name shell -o " + quoted(dir / "shell.stl"));
  REQUIRE(mesh.exit_code == 0);
  std::string text = read_text(drum);
  const std::string cylinder = "cylinder: {radius: 0.1, length: 0.04, segments: 48, rows: 2}";
  REQUIRE(text.find(cylinder) != std::string::npos);
  text.replace(text.find(cylinder), cylinder.size(), "stl: shell.stl");
  write_text(dir / "drum.yaml", text);
  return dir / "drum.yaml";
}

/// A CSV file's rows as column -> text (the sweep index has text columns).
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& file) {
  std::istringstream in(read_text(file));
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = fields(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields(line);
    REQUIRE(f.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < f.size(); ++k) row[header[k]] = f[k];
    rows.push_back(row);
  }
  return rows;
}

double number_of(const std::string& text) { return std::stod(text); }

YAML::Node variant_record(const fs::path& out, const std::string& name) {
  return YAML::LoadFile((out / "variants" / name / "variant.json").string());
}

}  // namespace

TEST_CASE("a sweep's grids and list expand to variants named from their values", "[sweep]") {
  const fs::path dir = scratch_dir("sweep_expand");
  millsim::PluginRegistry registry;
  load_plugins(registry);
  const fs::path file = write_sweep(dir, "  name: s\n  base: " + drum.string() +
                                             "\n"
                                             "  grid:\n"
                                             "    - {contact.restitution: [0.3, 0.6], contact.mu: [0.25, 0.5, 0.75]}\n"
                                             "    - {contact.kn: [1.0e6], contact.mu: [0.5]}\n"
                                             "  variants:\n"
                                             "    - {materials.steel.density: 7000, contact.type: {type: hertz_mindlin}}\n"
                                             "    - {name: reference}\n");
  const millsim::Sweep sweep = millsim::read_sweep(file, {}, registry);
  CHECK(names_of(sweep) == std::vector<std::string>{"restitution=0.3_mu=0.25", "restitution=0.3_mu=0.5",
                                                     "restitution=0.3_mu=0.75", "restitution=0.6_mu=0.25",
                                                     "restitution=0.6_mu=0.5", "restitution=0.6_mu=0.75",
                                                     "kn=1.0e6_mu=0.5", "density=7000_type=hertz_mindlin", "reference"});
  CHECK(sweep.keys == std::vector<std::string>{"contact.restitution", "contact.mu", "contact.kn", "materials.steel.density",
                                               "contact.type"});
  REQUIRE(sweep.variants[6].overrides == std::vector<std::string>{"contact.kn=1.0e6", "contact.mu=0.5"});
  CHECK_THAT(sweep.variants[6].sources[0], Contains("sweep.yaml:7:") && Contains("(variant kn=1.0e6_mu=0.5)"));
  CHECK(sweep.variants[7].overrides[1] == "contact.type={type: hertz_mindlin}");

  SECTION("two keys with the same last part are named by their whole path") {
    const millsim::Sweep two = millsim::read_sweep(
        write_sweep(dir, "  name: s\n  base: " + drum.string() + "\n  grid: {contact.mu: [0.5], materials.mu: [1]}\n"), {}, registry);
    CHECK(names_of(two) == std::vector<std::string>{"contact.mu=0.5_materials.mu=1"});
  }
  SECTION("structural errors come all at once, with the sweep file's line") {
    const std::string message = input_error_of([&] {
      millsim::read_sweep(write_sweep(dir, "  name: s\n  base: nowhere.yaml\n  grid: {contact.mu: 0.5}\n"
                                           "  variants: [{name: a, contact.kn: 1}, {name: a, contact.kn: 2}]\n"),
                          {}, registry);
    });
    CHECK_THAT(message, Contains("sweep.yaml:4:") && Contains("study.base") && Contains("no such file"));
    CHECK_THAT(message, Contains("sweep.yaml:5:") && Contains("study.grid.contact.mu") && Contains("non-empty list"));
    const std::string twins = input_error_of([&] {
      millsim::read_sweep(write_sweep(dir, "  name: s\n  base: " + drum.string() +
                                               "\n  variants: [{name: a, contact.kn: 1}, {name: a, contact.kn: 2}]\n"),
                          {}, registry);
    });
    CHECK_THAT(twins, Contains("two variants are both named 'a'"));
    CHECK_THAT(input_error_of([&] { millsim::read_sweep(write_sweep(dir, "  name: s\n  base: " + drum.string() + "\n"), {}, registry); }),
               Contains("no variants"));
  }
}

TEST_CASE("every variant is validated before any runs, each error naming the variant and its line", "[sweep]") {
  const fs::path dir = scratch_dir("sweep_validate");
  const fs::path file = write_sweep(dir, "  name: bad\n  base: " + drum.string() +
                                             "\n  grid:\n    contact.mu: [0.5, -1]\n"
                                             "  variants:\n    - {contact.kn: fast}\n");
  const auto check = run(cli + " check " + quoted(file));
  CHECK(check.exit_code == 2);
  CHECK_THAT(check.output, Contains("sweep.yaml:6:") && Contains("(variant mu=-1)") && Contains("contact.mu"));
  CHECK_THAT(check.output, Contains("sweep.yaml:8:") && Contains("(variant kn=fast)") && Contains("contact.kn"));
  CHECK_THAT(check.output, !Contains("variant mu=0.5"));
  // a key the sweep's set: misspells is blamed on that line, not on the base file
  const fs::path misspelt = write_sweep(dir, "  name: bad\n  base: " + drum.string() + "\n  set: [contacts.mu=0.3]\n  variants: [{contact.mu: 0.5}]\n");
  const auto blamed = run(cli + " check " + quoted(misspelt));
  CHECK(blamed.exit_code == 2);
  CHECK_THAT(blamed.output, Contains("sweep.yaml:5:") && Contains("contacts: unknown key; did you mean 'contact'?"));
  write_sweep(dir, "  name: bad\n  base: " + drum.string() + "\n  grid:\n    contact.mu: [0.5, -1]\n  variants:\n    - {contact.kn: fast}\n");
  const auto run_it = run(cli + " run " + quoted(file) + " -o " + quoted(dir / "out"));
  CHECK(run_it.exit_code == 2);
  CHECK_FALSE(fs::exists(dir / "out" / "variants"));  // nothing ran

  const auto ok = run(cli + " check " + quoted(file) + " --set 'study.grid={contact.mu: [0.5]}' --set study.variants=[]");
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output, Contains("1 variants, every one valid") && Contains("mu=0.5"));
}

TEST_CASE("a sweep continues a base run, resumes finished variants, reruns failed and edited ones", "[sweep]") {
  const fs::path dir = scratch_dir("sweep_run");
  const fs::path base = drum_with_stl_shell(dir);
  {  // the continued scenario: the same drum for 0.2 s, in its own output folder
    std::string text = read_text(base);
    text.replace(text.find("end: 0.5"), 8, "end: 0.2");
    text.replace(text.find("dir: runs/drum"), 14, "dir: " + (dir / "base-run").string());
    write_text(dir / "base.yaml", text);
  }
  const fs::path file = write_sweep(dir, "  name: pool\n  base: drum.yaml\n"
                                         "  set: [\"recorders=[{type: energy_csv, interval: 0.005}]\", \"wear=[{type: archard}]\"]\n"
                                         "  continue: {from: base.yaml, settle_s: 0.05, record_s: 0.15}\n"
                                         "  grid: {contact.mu: [0.3, 0.6]}\n"
                                         "  variants:\n"
                                         "    - {name: blows-up, contact.kn: 1.0e9, contact.restitution: 1, time.dt: 1.0e-3}\n");
  const fs::path out = dir / "out";
  const std::string command = "cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out -j 2 --threads 1";
  const auto first = run(command);
  CHECK(first.exit_code == 3);  // one variant failed
  CHECK_THAT(first.output, Contains("has not run: running it first"));
  CHECK_THAT(first.output, Contains("3 to run") && Contains("variant blows-up failed"));
  REQUIRE(fs::exists(dir / "base-run" / "final_state.h5"));
  CHECK(variant_record(out, "mu=0.3")["status"].as<std::string>() == "ok");
  CHECK(variant_record(out, "blows-up")["status"].as<std::string>() == "failed");
  CHECK(variant_record(out, "blows-up")["exit_code"].as<int>() == 3);
  CHECK_THAT(variant_record(out, "blows-up")["message"].as<std::string>(), Contains("faster than anything"));
  const YAML::Node resolved = YAML::LoadFile((out / "variants" / "mu=0.3" / "scenario.resolved.yaml").string());
  CHECK(resolved["time"]["end"].as<double>() == Approx(0.4));  // the state's 0.2 s + settle + record
  CHECK(resolved["initial_state"]["file"].as<std::string>() == (dir / "base-run" / "final_state.h5").string());

  SECTION("the report's averages are each variant's own report over the sweep's window") {
    const auto index = csv_rows(out / "sweep.csv");
    millsim::ReportOptions window;
    window.from = 0.25;
    window.output = dir / "own-report";
    const millsim::Report own = millsim::make_report(out / "variants" / "mu=0.6", window);
    REQUIRE(index.size() == 3);
    CHECK(index[1].at("name") == "mu=0.6");
    CHECK(number_of(index[1].at("drive_W")) == Approx(own.power.at("drive_avg_W").mean).epsilon(1e-9));
    CHECK(number_of(index[1].at("drive_W_err")) == Approx(own.power.at("drive_avg_W").error).epsilon(1e-9));
    CHECK(number_of(index[1].at("tangential_share_pct")) == Approx(own.dissipation_share_pct.at("tangential")).epsilon(1e-9));
    CHECK(index[0].at("contact.mu") == "0.3");
    CHECK(number_of(index[0].at("wear_archard_W_m2")) > 0.0);  // the liner-area mean of the wear model's rate
    CHECK(index[2].at("status") == "failed");
    CHECK(index[2].at("exit_code") == "3");
    CHECK_THAT(read_text(out / "report.md"), Contains("| mu=0.6 | 0.6 |") && Contains("failed (exit 3)"));
    const millsim::H5File h5 = millsim::H5File::open(out / "sweep.h5");
    CHECK(h5.read_ints("/exit_code") == std::vector<std::int32_t>{0, 0, 3});
    CHECK(h5.read_doubles("/figures/drive_W")[1] == Approx(own.power.at("drive_avg_W").mean).epsilon(1e-12));
    CHECK(h5.read_doubles("/values/contact.mu")[0] == 0.3);
  }
  SECTION("a rerun skips the finished variants and reruns the failed one") {
    const auto before = fs::last_write_time(out / "variants" / "mu=0.3" / "variant.json");
    const auto again = run(command);
    CHECK(again.exit_code == 3);
    CHECK_THAT(again.output, Contains("2 done before, 1 to run"));
    CHECK(fs::last_write_time(out / "variants" / "mu=0.3" / "variant.json") == before);
  }
  SECTION("an edited input file invalidates the results that read it") {
    std::string stl = read_text(dir / "shell.stl");
    stl.replace(0, 6, "edited");  // the binary STL's header: the same facets, other bytes
    write_text(dir / "shell.stl", stl);
    const auto after_edit = run(command + " --set study.variants=[]");
    CHECK(after_edit.exit_code == 0);
    CHECK_THAT(after_edit.output, Contains("0 done before, 2 to run"));
  }
  SECTION("an edited continued scenario runs again first, and every variant after it") {
    std::string text = read_text(dir / "base.yaml");
    text.replace(text.find("end: 0.2"), 8, "end: 0.21");
    write_text(dir / "base.yaml", text);
    const auto after_edit = run(command + " --set study.variants=[]");
    CHECK(after_edit.exit_code == 0);
    CHECK_THAT(after_edit.output, Contains("which has changed since its run (its inputs have changed): running it again"));
    CHECK_THAT(after_edit.output, Contains("0 done before, 2 to run"));
    const auto again = run(command + " --set study.variants=[]");
    CHECK_THAT(again.output, Contains("2 done before, 0 to run") && !Contains("running it again"));
  }
  SECTION("a variant runs alone in this process as a Slurm task does") {
    const auto alone = run("cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out --variant mu=0.3");
    CHECK(alone.exit_code == 0);
    CHECK_THAT(alone.output, Contains("variant mu=0.3: done before"));
    CHECK(run("cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out --variant nope").exit_code == 2);
  }
}

TEST_CASE("a sweep's continuation with a bad or missing time is refused with that key's own error", "[sweep]") {
  millsim::PluginRegistry registry;
  load_plugins(registry);
  const fs::path sweep = source_dir / "scenarios" / "sweeps" / "case1-e-mu.yaml";
  const std::string bad = input_error_of([&] { millsim::read_sweep(sweep, {"study.continue.settle_s=-1"}, registry); });
  CHECK_THAT(bad, Contains("study.continue.settle_s: value -1 is out of range: expected >= 0 s"));
  CHECK_THAT(bad, !Contains("no valid value"));
  const std::string missing =
      input_error_of([&] { millsim::read_sweep(sweep, {"study.continue={from: ../lab-mill/case1.yaml, settle_s: 1}"}, registry); });
  CHECK_THAT(missing, Contains("study.continue.record_s: missing required key"));
}

TEST_CASE("a variant stopped on its own is interrupted, not failed, and its rerun adds up its wall time", "[sweep]") {
  const fs::path dir = scratch_dir("sweep_variant_term");
  const fs::path file = write_sweep(dir, "  name: term\n  base: " + drum.string() +
                                             "\n  set: [time.end=0.1]\n  variants: [{name: a, contact.mu: 0.4}]\n");
  const std::string sweep = cli + " run " + quoted(file) + " -o " + quoted(dir / "out") + " --threads 1";
  const auto stopped = run("MILLSIM_TEST_TERM_AT_STEP=12000 " + sweep);  // the variant's process signals itself
  INFO(stopped.output);
  CHECK(stopped.exit_code == 4);
  CHECK_THAT(stopped.output, Contains("variant a interrupted with a checkpoint") && !Contains("failed (see"));
  const YAML::Node first = variant_record(dir / "out", "a");
  CHECK(first["status"].as<std::string>() == "interrupted");
  const double first_wall = first["wall_s"].as<double>();
  const auto resumed = run(sweep);
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  const YAML::Node second = variant_record(dir / "out", "a");
  CHECK(second["status"].as<std::string>() == "ok");
  const double run_wall = YAML::LoadFile((dir / "out/variants/a/summary.json").string())["wall_s"].as<double>();
  CHECK(second["wall_s"].as<double>() > first_wall + run_wall);
}

TEST_CASE("a swept map the base writes in block style takes one line of the report's table", "[sweep]") {
  // what case1-laws showed: its `linear` variant keeps the base's block-style contact map
  const fs::path out = scratch_dir("sweep_report_flow");
  write_text(out / "sweep_info.yaml", "name: laws\nfile: laws.yaml\nbase: base.yaml\nbase_is_study: false\n"
                                      "keys: [contact]\nreport_from_s: 6\nreport_to_s: -1\n"
                                      "variants:\n  - name: linear\n    values: {}\n"
                                      "  - name: hm\n    values:\n      contact: {type: hertz_mindlin, mu: 0.75}\n");
  write_text(out / "variants" / "linear" / "scenario.resolved.yaml",
             "contact:\n  type: linear\n  kn: 1.0e5\n  layers:\n    - 1\n    - 2\n");
  millsim::report_sweep(out);
  const std::string md = read_text(out / "report.md");
  CHECK_THAT(md, Contains("| linear | {type: linear, kn: 1.0e5, layers: [1, 2]} |"));
  CHECK_THAT(md, Contains("| hm | {type: hertz_mindlin, mu: 0.75} |"));
  CHECK_THAT(md, Contains("Averages from t = 6 s to the run's end"));
  const auto index = csv_rows(out / "sweep.csv");
  REQUIRE(index.size() == 2);
  CHECK(index[0].at("contact") == "{type: linear; kn: 1.0e5; layers: [1; 2]}");  // the index's commas become ;
}

TEST_CASE("a sweep's index and report carry the carried-ball count of each variant's own report", "[sweep]") {
  // a 60 mm periodic slice of the lab mill at 20 % filling for 0.3 s: balls lie in the liner's
  // valleys at the bottom and move with it
  const fs::path dir = scratch_dir("sweep_carried");
  const fs::path lab = source_dir / "scenarios" / "lab-mill" / "case1-smoke.yaml";
  const fs::path file = write_sweep(
      dir, "  name: carried\n  base: " + lab.string() +
               "\n  set: [bodies.0.length=0.06, bodies.0.y_centre=0.03, bodies.0.ends=periodic, "
               "bodies.0.charge.filling_pct=20, time.end=0.3, "
               "\"recorders=[{type: energy_csv, interval: 0.01}, {type: position_density, interval: 0.01, block: 0.05}]\"]\n"
               "  grid: {contact.mu: [0.75]}\n");
  const auto r = run("cd " + quoted(dir) + " && " + cli + " run sweep.yaml -o out --threads 1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto index = csv_rows(dir / "out" / "sweep.csv");
  REQUIRE(index.size() == 1);
  millsim::ReportOptions own;
  own.output = dir / "own-report";
  const millsim::Report report = millsim::make_report(dir / "out" / "variants" / "mu=0.75", own);
  REQUIRE(report.has_final_state);
  CHECK(report.carried.carried > 0);
  CHECK(number_of(index[0].at("carried_balls")) == report.carried.carried);
  CHECK(number_of(index[0].at("carried_above_axis")) == report.carried.carried_above_axis);
  CHECK_THAT(read_text(dir / "out" / "report.md"),
             Contains("carried balls (above the axis)") &&
                 Contains(" " + std::to_string(report.carried.carried) + " (" +
                          std::to_string(report.carried.carried_above_axis) + ") |"));
}

TEST_CASE("a running variant's ETA is read from its log's last progress line", "[sweep]") {
  const fs::path dir = scratch_dir("sweep_logged_eta");
  const fs::path log = dir / "linear.log";
  CHECK(millsim::logged_eta_s(log) == -1.0);  // no log yet
  write_text(log, "sweep variant linear\n");
  CHECK(millsim::logged_eta_s(log) == -1.0);
  const std::string line = "  t = 6.0500 / 8.0000 s  251 steps/s (4.79e+06 particle-steps/s)  ETA ";
  write_text(log, std::string(10000, '#') + "\n" + line + "12m53s\n" + line + "11m59s\n");
  CHECK(millsim::logged_eta_s(log) == Approx(719.0).margin(5.0));  // less the seconds since the write
  write_text(log, line + "1h02m\n");
  CHECK(millsim::logged_eta_s(log) == Approx(3720.0).margin(5.0));
  write_text(log, line + "51s\n");
  CHECK(millsim::logged_eta_s(log) == Approx(51.0).margin(5.0));
  // a line written 10 minutes ago has aged by as much
  fs::last_write_time(log, fs::file_time_type::clock::now() - std::chrono::minutes(10));
  CHECK(millsim::logged_eta_s(log) == 0.0);
  write_text(log, line + "1h02m\n");
  fs::last_write_time(log, fs::file_time_type::clock::now() - std::chrono::minutes(10));
  CHECK(millsim::logged_eta_s(log) == Approx(3120.0).margin(5.0));
  write_text(log, line + "?\n");
  CHECK(millsim::logged_eta_s(log) == -1.0);
  write_text(log, line + "99999999999999999999m00s\n");  // a damaged number is no ETA
  CHECK(millsim::logged_eta_s(log) == -1.0);
}

TEST_CASE("a sweep's ETA spreads the work over the jobs but never under the longest running variant", "[sweep]") {
  // case1-laws: one variant finished, the other runs alone with 12 minutes left
  CHECK(millsim::sweep_time_left({720.0}, 0, 515.0, 2) == 720.0);
  CHECK(millsim::sweep_time_left({100.0, 100.0}, 2, 500.0, 2) == 600.0);
  CHECK(millsim::sweep_time_left({}, 3, 100.0, 1) == 300.0);
}

TEST_CASE("the shipped sweeps are valid, every variant", "[sweep]") {
  millsim::PluginRegistry registry;
  load_plugins(registry);
  const fs::path folder = source_dir / "scenarios" / "sweeps";
  const bool peers_files = fs::exists(source_dir / "scenarios" / "examples" / "peers-data" / "liner.stl");
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    INFO(entry.path().string());
    const millsim::Sweep sweep = millsim::read_sweep(entry.path(), {}, registry);
    CHECK_FALSE(sweep.variants.empty());
    if (sweep.name == "peers-drum-detectors" && !peers_files) continue;  // tools/peers/generate.sh writes its files
    CHECK_NOTHROW(millsim::validate_variants(sweep, registry));
    ++checked;
  }
  CHECK(checked >= 2);
  const millsim::Sweep a = millsim::read_sweep(folder / "case1-e-mu.yaml", {}, registry);
  CHECK(a.variants.size() == 12);
}
