// Results do not depend on the thread count: the same scenario with 1 and 2 threads writes
// byte-identical outputs (detection in fixed sphere ranges, per-contact forces, serial gather).
#include "../support.hpp"

#include <catch2/catch.hpp>

using namespace test_support;

TEST_CASE("1 and 2 threads give bitwise identical results", "[threads]") {
  // 5000 balls packed slightly overlapping (spacing 1.98 r) in a turning drum: thousands of
  // contacts from the first step, enough for every parallel loop to run in parallel.
  const fs::path dir = scratch_dir("threads");
  write_text(dir / "packed.yaml", R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 0.003}
bodies:
  - {type: lattice, material: steel, radius: 0.005, spacing: 0.0099, low: [-0.2, -0.06, -0.2], high: [0.2, 0.06, 0.02],
     cylinder_radius: 0.195, count: 5000}
  - {type: mesh, name: shell, material: steel, cylinder: {radius: 0.2, length: 0.12, segments: 96, rows: 4},
     motion: {axis: [0, 1, 0], rpm: -30}}
  - {type: plane, material: steel, point: [0, -0.06, 0], normal: [0, 1, 0], motion: {axis: [0, 1, 0], rpm: -30}}
  - {type: plane, material: steel, point: [0, 0.06, 0], normal: [0, -1, 0], motion: {axis: [0, 1, 0], rpm: -30}}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders:
  - {type: sphere_csv, interval: 0.001, precision: 17}
  - {type: energy_csv, interval: 0.001, precision: 17}
)");
  std::string outputs[2];
  for (int threads : {1, 2}) {
    const fs::path out = dir / ("out" + std::to_string(threads));
    auto r = run(cli + " run '" + (dir / "packed.yaml").string() + "' -q -o '" + out.string() + "' --threads " +
                 std::to_string(threads));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    outputs[threads - 1] = read_text(out / "spheres.csv") + read_text(out / "energy.csv");
    const std::string summary = read_text(out / "summary.json");
    CHECK(summary.find("\"threads\": " + std::to_string(threads)) != std::string::npos);
    CHECK(summary.find("\"balls\": 5000") != std::string::npos);
  }
  CHECK(outputs[0].size() > 1000000);
  CHECK(read_text(dir / "out1" / "summary.json").find("\"contacts_final\": 4") != std::string::npos);
  CHECK(outputs[0] == outputs[1]);
}
