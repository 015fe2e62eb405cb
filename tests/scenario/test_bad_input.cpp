// The bad-input catalogue (docs/reliability.md#bad-input): one case per class of bad input, each
// run through `millsim run` as a user would: exit code 2, a message that names the file (with
// line and column where there is one), the key and what was expected, and no output folder
// left behind (nothing is written before the input is known to be good).
#include "../support.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

/// A small drum: 20 balls in a turning cylinder.
const std::string good = R"(scenario: catalogue
materials:
  steel: {density: 7640}
time: {dt: 1.0e-5, end: 0.001}
bodies:
  - type: lattice
    material: steel
    radius: 0.005
    low: [-0.05, -0.02, -0.05]
    high: [0.05, 0.02, 0.0]
    count: 20
  - type: mesh
    name: shell
    material: steel
    cylinder: {radius: 0.1, length: 0.04, segments: 24, rows: 1}
    motion: {axis: [0, 1, 0], rpm: -40}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.8, mu: 0.5}
)";

/// A small mill with a smooth shell: 20 balls.
const std::string mill = R"(scenario: catalogue_mill
materials:
  steel: {density: 7640}
time: {dt: 1.0e-5, end: 0.001}
bodies:
  - type: mill
    name: shell
    material: steel
    length: 0.04
    shell_diameter: 0.8
    speed: {critical_pct: 70}
    ends: periodic
    charge: {material: steel, ball_diameter: 0.015, balls: 20}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.8, mu: 0.5}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

struct BadInput {
  std::string name;      ///< the class of bad input
  std::string scenario;  ///< the scenario's text
  std::vector<std::string> message;  ///< what the message must contain
  std::string extra = "";            ///< more command-line arguments
  std::vector<std::string> absent = {};  ///< what it must not contain (follow-on errors)
};

/// Runs `millsim run` on the case and checks exit code 2, the message and that nothing was written.
void check_refused(const BadInput& c, const fs::path& dir) {
  const fs::path file = dir / (c.name + ".yaml"), out = dir / ("out_" + c.name);
  write_text(file, c.scenario);
  const bool own_output = c.extra.find("-o ") != std::string::npos;
  const auto r = run(cli + " run " + quoted(file) + (own_output ? "" : " -o " + quoted(out)) + " " + c.extra);
  INFO(c.name << ": " << r.output);
  CHECK(r.exit_code == 2);
  for (const std::string& part : c.message) CHECK_THAT(r.output, Contains(part));
  for (const std::string& part : c.absent) CHECK_THAT(r.output, !Contains(part));
  CHECK_FALSE(fs::exists(out));
}

}  // namespace

TEST_CASE("every class of bad input is refused with exit code 2, a message that says where and what, and no output", "[cli][bad-input]") {
  const fs::path dir = scratch_dir("bad_input");
  // input files the cases name
  write_text(dir / "bad_profile.csv", "angle_deg,radius_m\n0,0.38\n9,\n18,0.38\n");
  write_text(dir / "no_radius.csv", "angle_deg,height_m\n0,0.38\n9,0.37\n18,0.38\n");
  write_text(dir / "truncated.stl", "solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n");
  write_text(dir / "degenerate.stl", "solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 2 0 0\n"
                                     " endloop\nendfacet\nendsolid x\n");
  fs::create_directories(dir / "a_folder.stl");
  write_text(dir / "a_file", "");
  {  // a state from another scene: 30 balls
    const fs::path other = dir / "other.yaml";
    write_text(other, replaced(good, "count: 20", "count: 30"));
    REQUIRE(run(cli + " run " + quoted(other) + " -q -o " + quoted(dir / "other_run")).exit_code == 0);
  }
  const std::string mesh = "cylinder: {radius: 0.1, length: 0.04, segments: 24, rows: 1}";
  const std::vector<BadInput> cases{
      {"syntax_error", replaced(good, "count: 20", "count: [20"), {"syntax_error.yaml:", "YAML syntax error"}},
      {"unknown_key", replaced(good, "time: {", "tyme: {"), {"unknown_key.yaml:4:1", "unknown", "did you mean 'time'"}},
      {"wrong_type", replaced(good, "end: 0.001", "end: soon"), {"wrong_type.yaml:4:", "time.end", "expected a number"}},
      {"out_of_range", replaced(good, "restitution: 0.8", "restitution: 1.8"), {"out_of_range.yaml:17:", "contact.restitution", "out of range: expected (0, 1]"}},
      {"spring_limit_without_spring", replaced(good, "restitution: 0.8,", "restitution: 0.8, kt: 0, coulomb: spring,"),
       {"spring_limit_without_spring.yaml:17:", "contact.kt", "nothing would limit the damper"}},
      {"spring_limit_without_spring_per_material",
       replaced(good, "kn: 1.0e5, restitution: 0.8, mu: 0.5}", "restitution: 0.8, coulomb: spring, materials: {steel: {kn: 1.0e5, kt: 0, mu: 0.5}}}"),
       {"spring_limit_without_spring_per_material.yaml:17:", "contact.materials.steel.kt", "nothing would limit the damper"}},
      {"non_finite", replaced(good, "density: 7640", "density: .nan"), {"non_finite.yaml:3:", "materials.steel.density", "finite"}},
      {"missing_file", replaced(good, mesh, "stl: none.stl"), {"missing_file.yaml:15:", "bodies.1.stl", "none.stl: STL file not found"}},
      {"unreadable_file", replaced(good, mesh, "stl: a_folder.stl"), {"unreadable_file.yaml:15:", "bodies.1.stl", "a folder, not a STL file"}},
      {"bad_csv", replaced(good, mesh, "liner: {profile: bad_profile.csv, plates: 20, rows: 1, length: 0.04}"),
       {"bad_profile.csv:3", "expected two numbers"}},
      {"bad_stl", replaced(good, mesh, "stl: truncated.stl"), {"bad_stl.yaml:15:", "bodies.1.stl", "truncated.stl"}},
      {"degenerate_facet", replaced(good, mesh, "stl: degenerate.stl"), {"bodies.1.stl", "facet 0 is degenerate (zero area)"}},
      {"inconsistent_orientation",
       replaced(good, mesh, "vertices: [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]\n    triangles: [[0, 1, 2], [0, 3, 2]]"),
       {"bodies.1", "not consistently oriented"}},
      {"mesh_not_enclosing", replaced(good, "radius: 0.1, length", "radius: 0.03, length"),
       {"bodies", "outside the turning mesh 'shell'", "must enclose the spheres"}},
      {"lattice_too_small", replaced(good, "count: 20", "count: 2000"),
       {"lattice_too_small.yaml:11:", "bodies.0.count", "2000 spheres requested", "holds only"}},
      // a library that cannot be loaded is skipped (a run that needs none of it goes on); asked for, it is named with why
      {"plugin_other_api", replaced(good, "contact: {", "detector: {type: old_api}\ncontact: {"),
       {"plugin_other_api.yaml:17:", "unknown detector plugin 'old_api'", "plugin API version 0", "this millsim has version"},
       "--plugin-path " + quoted(plugin_sets / "version")},
      {"plugin_other_cpu", replaced(good, "contact: {", "detector: {type: other_cpu}\ncontact: {"),
       {"unknown detector plugin 'other_cpu'", "compiled for other CPU flags"}, "--plugin-path " + quoted(plugin_sets / "cpu")},
      {"state_of_another_scene", good + "initial_state: {file: " + (dir / "other_run" / "final_state.h5").string() + "}\n",
       {"initial_state.file", "holds 30 spheres, the scenario's bodies 20"}},
      {"output_folder_not_writable", good, {"output folder", "cannot be created"}, "-o " + quoted(dir / "a_file" / "out")},
      // values that are almost surely a unit mistake (docs/mills.md#plausibility-checks)
      {"shell_in_millimetres", replaced(mill, "shell_diameter: 0.8", "shell_diameter: 800"),
       {"shell_in_millimetres.yaml:10:", "bodies.0.shell_diameter", "shell radius is 400 m, above 10 m",
        "set bodies.0.plausibility_checks: false"}},
      {"shell_below_ball", replaced(mill, "shell_diameter: 0.8", "shell_diameter: 0.01"),
       {"shell_below_ball.yaml:10:", "bodies.0.shell_diameter", "below a ball's radius (0.0075 m)"}},
      {"speed_above_critical", replaced(mill, "{critical_pct: 70}", "{rpm: 600}"),
       {"speed_above_critical.yaml:11:", "bodies.0.speed", "% of its critical speed", "10-100 %"}},
      {"charge_without_ball_diameter", replaced(mill, "ball_diameter: 0.015, ", ""),
       {"bodies.0.charge.ball_diameter", "missing required key"}},
      // the first error of a block, and what follows from it counted, not listed
      {"profile_without_radius",
       replaced(mill, "shell_diameter: 0.8", "liner: {profile: no_radius.csv, plates: 20, rows: 1}") +
           "wear: [{type: archard}, {type: finnie}, {type: sliding_energy}]\n",
       {"no_radius.csv", "radius_m", "further problems of the plugins' checks against the scene follow from the error above"},
       "", {"no mesh"}},
  };
  for (const BadInput& c : cases) check_refused(c, dir);
}

TEST_CASE("a deliberate value outside the plausible range passes with plausibility_checks: false", "[cli][bad-input]") {
  const fs::path dir = scratch_dir("bad_input_deliberate");
  write_text(dir / "fast.yaml", replaced(replaced(mill, "{critical_pct: 70}", "{critical_pct: 150}"), "ends: periodic",
                                         "ends: periodic\n    plausibility_checks: false"));
  const auto r = run(cli + " check " + quoted(dir / "fast.yaml"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("critical_pct = 150"));
}

TEST_CASE("a broken library on the plugin path is skipped with a warning: a run that needs none of it goes on", "[cli][bad-input]") {
  const fs::path dir = scratch_dir("bad_input_skipped");
  write_text(dir / "good.yaml", good);
  const auto r = run(cli + " run " + quoted(dir / "good.yaml") + " -q -o " + quoted(dir / "out") + " --plugin-path " +
                     quoted(plugin_sets / "version"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("millsim: warning: skipped plugin library") && Contains("plugin API version 0"));
}
