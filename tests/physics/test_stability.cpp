// Stability stress tests (docs/physics.md#time-integration-and-time-step-rules): the time step at and beyond the stability bound, fast
// impacts, extreme stiffness and friction, and thin facets. Each has a pass criterion.
#include "physics_support.hpp"

#include <millsim/app/scene/timestep.hpp>

#include <catch2/catch.hpp>

using namespace physics;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const double bound = 0.22 * std::sqrt(mass / kn);  // docs/physics.md#time-integration-and-time-step-rules for kn = kt = 1e5 and 15 mm balls

/// scenarios/examples/dense-bed.yaml: 360 balls poured into a 94.5 mm square box.
const fs::path dense_bed = test_support::source_dir / "scenarios" / "examples" / "dense-bed.yaml";

std::vector<std::string> bed_overrides(double dt, double end) {
  return {"time.dt=" + num(dt), "time.end=" + num(end)};
}

struct CliRun {
  test_support::CommandResult result;
  std::string csv;
  std::string summary;
};

CliRun run_cli(const std::string& yaml, const std::string& name, const std::vector<std::string>& overrides = {}) {
  const auto dir = test_support::scratch_dir(name);
  const fs::path file = yaml.empty() ? dense_bed : dir / "scene.yaml";
  if (!yaml.empty()) test_support::write_text(file, yaml);
  std::string sets;
  for (const auto& o : overrides) sets += " --set " + o;
  CliRun run;
  run.result = test_support::run(test_support::cli + " run '" + file.string() + "' -q -o '" + (dir / "out").string() +
                                 "'" + sets);
  run.csv = test_support::read_text(dir / "out" / "spheres.csv");
  run.summary = test_support::read_text(dir / "out" / "summary.json");
  return run;
}

}  // namespace

TEST_CASE("just below the stability bound a dense bed stays bounded and comes to rest", "[physics][stability]") {
  Scenario s = load_scenario(dense_bed, bed_overrides(0.9 * bound, 1.0), registry());
  Simulation sim(s, registry(), test_support::scratch_dir("bed_stable"));
  double fastest = 0.0;
  for (std::int64_t k = 0; k < s.time.steps(); ++k) {
    sim.step();
    for (const Vec3& v : sim.scene().spheres.v) fastest = std::max(fastest, v.norm());
  }
  INFO("fastest sphere " << fastest << " m/s");
  CHECK(fastest < std::sqrt(2 * 9.81 * 0.3));  // never faster than the free fall from the top
  double kinetic = 0.0;
  for (std::size_t i = 0; i < sim.scene().spheres.size(); ++i)
    kinetic += 0.5 * sim.scene().spheres.m[i] * sim.scene().spheres.v[i].squaredNorm();
  CHECK(kinetic < 1e-3 * 360 * mass * 9.81 * 0.15);  // at rest: a tiny fraction of the energy released
}

TEST_CASE("well beyond the stability limit a dense bed stops with exit code 3 and no NaN written",
          "[physics][stability]") {
  // Measured on this bed (tools/bench/stability-limit.sh): stable up to 2.5x the bound,
  // unstable from 3x (docs/physics.md).
  const CliRun run = run_cli("", "bed_unstable", bed_overrides(4.0 * bound, 2.0));
  CHECK(run.result.exit_code == 3);
  CHECK_THAT(run.result.output, Contains("Likely cause"));
  CHECK_THAT(run.summary, Contains("\"status\": \"numerical_failure\""));
  CHECK(run.summary.find("\"steps\": ") != std::string::npos);
  const auto steps_at = run.summary.find("\"steps\": ");
  CHECK(std::stoll(run.summary.substr(steps_at + 9)) < 1000);  // caught within a bounded number of steps
  for (const char* bad : {"nan", "inf"}) CHECK(run.csv.find(bad) == std::string::npos);
}

TEST_CASE("a head-on impact at 20 m/s conserves momentum and restitutes within the restitution curve",
          "[physics][stability]") {
  const double e = 0.5, stiff = 1e7;
  Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: auto, end: 0.002, impact_speed: 20}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0], [0.0155, 0, 0]],
     velocities: [[10, 0, 0], [-10, 0, 0]]}
contact: {type: linear_spring_slider_damper, kn: )" + num(stiff) + ", restitution: " + num(e) + R"(, mu: 0.75,
          damping_mass: per_contact}
)");
  Simulation sim(s, registry(), test_support::scratch_dir("fast_impact"));
  sim.run(s.time.steps());
  const Spheres& sp = sim.scene().spheres;
  CHECK(std::abs(sp.m[0] * sp.v[0].x() + sp.m[1] * sp.v[1].x()) < 1e-12 * mass * 10);
  const double e_eff = (sp.v[1].x() - sp.v[0].x()) / 20.0;
  const LawOf law(s);
  const ImpactPair pair = sphere_pair(s.scene, 20.0);
  const double tc = std::numbers::pi / std::sqrt(stiff / (0.5 * mass) * (1 - std::pow(std::log(e), 2) /
                                                   (std::pow(std::log(e), 2) + std::numbers::pi * std::numbers::pi)));
  CHECK(law.data().impact_timing(pair).contact_time == Approx(tc).epsilon(1e-12));
  const double converged = converged_restitution(law.data(), pair, tc);
  const double n = tc / s.time.dt;
  const double worst = artificial_energy(law.data(), pair, tc, converged, n, 4096).p_n;  // over onset phases
  INFO("e_eff " << e_eff << ", converged " << converged << ", steps per contact " << n << ", p_n " << worst);
  CHECK(e_eff * e_eff / (converged * converged) - 1.0 <= worst + 1e-12);
  CHECK(e_eff > e);
  CHECK(e_eff < 1.0);
}

TEST_CASE("stiffness from 1e4 to 1e8 N/m and friction from 0 to 100 run with the advisor's dt",
          "[physics][stability]") {
  for (double k : {1e4, 1e6, 1e8}) {
    for (double mu : {0.0, 0.75, 100.0}) {
      Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: auto, end: 0.3}
bodies:
  - {type: lattice, material: steel, radius: 0.0075, low: [0, 0, 0], high: [0.048, 0.048, 0.048], jitter: 0.04}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: steel, point: [-0.01, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: steel, point: [0.058, 0, 0], normal: [-1, 0, 0]}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: )" + num(k) + ", restitution: 0.5, mu: " + num(mu) + R"(}
)");
      INFO("kn " << k << ", mu " << mu << ", dt " << s.time.dt);
      Simulation sim(s, registry(), test_support::scratch_dir("stiffness_friction"));
      REQUIRE_NOTHROW(sim.run(s.time.steps()));
      double kinetic = 0.0;
      for (std::size_t i = 0; i < sim.scene().spheres.size(); ++i)
        kinetic += 0.5 * sim.scene().spheres.m[i] * sim.scene().spheres.v[i].squaredNorm();
      const double released = sim.scene().spheres.size() * mass * 9.81 * 0.05;
      CHECK(kinetic < released);  // no energy from nowhere
    }
  }
}

TEST_CASE("a sphere fired at a thin facet bounces off it, or the run stops saying why", "[physics][stability]") {
  auto fire = [](double speed) {
    return R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: auto, end: 0.002}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.02]], velocities: [[0, 0, )" + num(-speed) + R"(]]}
  - {type: mesh, material: steel, vertices: [[-0.1, -0.1, 0], [0.1, -0.1, 0], [0, 0.1, 0]], triangles: [[0, 1, 2]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: [{type: sphere_csv, interval: 0.001}]
)";
  };
  Scenario s = scenario(fire(10.0));
  Simulation sim(s, registry(), test_support::scratch_dir("thin_facet"));
  sim.run(s.time.steps());
  CHECK(sim.scene().spheres.x[0].z() > 0.0);  // still above the facet
  CHECK(sim.scene().spheres.v[0].z() > 0.0);  // on its way back
  const CliRun fast = run_cli(fire(2000.0), "thin_facet_fast");
  CHECK(fast.result.exit_code == 3);
  CHECK_THAT(fast.result.output, Contains("sphere 0 moved"));
  CHECK_THAT(fast.result.output, Contains("contacts would be missed"));
}
