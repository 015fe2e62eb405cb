// docs/mills.md#mill-geometry: the facet mesh has a geometric role only. A smooth drum built from a coarse and from
// a fine polygon of facets draws the same averaged rotation power within 1 % plus two standard
// errors (the issue's criterion), over the same steady window.
#include "../support.hpp"

#include <millsim/app/report/report.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace millsim;
using namespace test_support;

namespace {

const char* drum_scenario = R"(scenario: drum-resolution
description: a smooth drum (periodic slice, 432 balls of 15 mm, 78 % of critical) for the mesh-resolution test
materials:
  steel: {density: 7640}
time: {dt: 3.0e-5, end: 2.0}
bodies:
  - type: mill
    name: drum
    material: steel
    length: 0.06
    shell_diameter: 0.3
    cylinder_segments: 48
    speed: {rpm: 60}
    ends: periodic
    charge: {material: steel, ball_diameter: 0.015, filling_pct: 30, bulk_density: 4580, seed: 1}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: 1.0e5, restitution: 0.8, mu: 0.75}
recorders:
  - {type: energy_csv, interval: 0.01}
  - {type: centre_of_gravity_csv, interval: 0.01}
)";

/// The drum's rotation power over 1-2 s with `segments` facets round the shell.
MeanError drum_power(int segments) {
  const fs::path dir = scratch_dir("mesh_resolution");
  write_text(dir / "drum.yaml", drum_scenario);
  const fs::path out = dir / ("segments_" + std::to_string(segments));
  auto r = run(cli + " run '" + (dir / "drum.yaml").string() + "' -q --threads 2 -o '" + out.string() +
               "' --set bodies.0.cylinder_segments=" + std::to_string(segments));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  ReportOptions options;
  options.from = 1.0;  // the charge is steady from about 0.9 s
  const Report report = make_report(out, options);
  CHECK(report.samples == 100);
  return report.power.at("drive_avg_W");
}

}  // namespace

TEST_CASE("a drum from a coarse and from a fine facet mesh draws the same power", "[physics][slow]") {
  const MeanError coarse = drum_power(48), fine = drum_power(192);
  INFO("48 facets round: " << coarse.mean << " +- " << coarse.error << " W; 192: " << fine.mean << " +- " << fine.error
                           << " W");
  REQUIRE(fine.mean > 10.0);  // the charge is lifted (about 17 W)
  REQUIRE(fine.error < 0.05 * fine.mean);
  CHECK(std::abs(coarse.mean - fine.mean) <= 0.01 * fine.mean + 2.0 * std::hypot(coarse.error, fine.error));
}
