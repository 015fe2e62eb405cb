// First physics checks of the kernel's integrator and the linear law; the full analytic suite
// of docs/physics.md#analytic-checks lives with the physics issue.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace millsim;
using namespace test_support;

namespace {

using physics::registry;

const char* two_spheres = R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: 1.0e-6, end: 2.0e-3}
bodies:
  - type: spheres
    material: steel
    radius: 0.0075
    positions: [[0, 0, 0], [0.0151, 0.001, 0]]
    velocities: [[2, 0.3, 0], [-1, 0, 0.2]]
    angular_velocities: [[0, 0, 10], [5, 0, 0]]
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.6, mu: 0.3}
)";

}  // namespace

TEST_CASE("free fall is exact: the first kick is half a step", "[physics]") {
  Scenario s = physics::scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-3, end: 0.1}
bodies: [{type: spheres, material: steel, radius: 0.01, positions: [[0, 0, 1]]}]
contact: {type: linear_spring_slider_damper, kn: 1.0e5, cn: 0, mu: 0}
)");
  Simulation sim(s, registry(), scratch_dir("fall"));
  sim.run(100);
  // the scenario's velocity is v(0); after n steps v = v((n - 1/2) dt) and x = x(n dt), exactly
  const double g = 9.81, dt = 1e-3, t = 100 * dt;
  CHECK(sim.scene().spheres.v[0].z() == Approx(-g * (t - 0.5 * dt)).epsilon(1e-12));
  CHECK(sim.scene().spheres.x[0].z() == Approx(1.0 - 0.5 * g * t * t).epsilon(1e-12));
}

TEST_CASE("an oblique frictional sphere-sphere impact conserves linear and angular momentum", "[physics]") {
  Scenario s = physics::scenario(two_spheres);
  Simulation sim(s, registry(), scratch_dir("momentum"));
  auto momenta = [&](Vec3& linear, Vec3& angular) {
    const Spheres& sp = sim.scene().spheres;
    linear.setZero();
    angular.setZero();
    for (std::size_t i = 0; i < sp.size(); ++i) {
      linear += sp.m[i] * sp.v[i];
      // Leapfrog conserves sum(m x_n x v_{n+1/2}) exactly, with x_n the position the forces
      // were computed at, one step before the stored one.
      const Vec3 x_force = sp.x[i] - 1e-6 * sp.v[i];
      angular += sp.m[i] * x_force.cross(sp.v[i]) + sp.inertia[i] * sp.w[i];
    }
  };
  Vec3 p0, l0, p1, l1;
  momenta(p0, l0);
  bool touched = false;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    touched = touched || sim.contacts().size() > 0;
  }
  REQUIRE(touched);
  momenta(p1, l1);
  CHECK((p1 - p0).norm() < 1e-12 * p0.norm());
  CHECK((l1 - l0).norm() < 1e-9 * (l0.norm() + 1e-6));
}

TEST_CASE("a sphere resting on a plane settles at the static overlap m g / kn", "[physics]") {
  Scenario s = physics::scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 0.5}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0076]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.3, damping_mass: per_contact, mu: 0.75}
)");
  Simulation sim(s, registry(), scratch_dir("resting"));
  sim.run(s.time.steps());
  const Spheres& sp = sim.scene().spheres;
  const double overlap = sp.r[0] - sp.x[0].z();
  CHECK(overlap == Approx(sp.m[0] * 9.81 / 1e5).epsilon(1e-6));
  CHECK(std::abs(sp.v[0].z()) < 1e-9);
}

TEST_CASE("the normal force never pulls: a fast separation leaves no attraction", "[physics]") {
  Scenario s = physics::scenario(two_spheres);
  Simulation sim(s, registry(), scratch_dir("attraction"));
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    const ContactList& c = sim.contacts();
    for (std::size_t i = 0; i < c.size(); ++i) CHECK(c.force[i].dot(c.normal[i]) >= 0.0);
  }
}

TEST_CASE("with e = 1 and mu = 0 the total energy is conserved over many bounces", "[physics]") {
  Scenario s = physics::scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: 2.0e-5, end: 3.0}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.02]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 1.0, mu: 0}
)");
  Simulation sim(s, registry(), scratch_dir("elastic_bounces"));
  const Spheres& sp = sim.scene().spheres;
  const double e0 = sp.m[0] * 9.81 * sp.x[0].z();
  int bounces = 0;
  bool touching = false;
  double worst = 0.0;
  for (std::int64_t k = 0; k < s.time.steps(); ++k) {
    sim.step();
    const bool now = sim.contacts().size() > 0;
    if (touching && !now) ++bounces;
    touching = now;
    if (now) continue;
    // out of contact: kinetic (at the mid-step velocity, corrected to the full step) plus potential
    const double v = sp.v[0].z() + 0.5 * 9.81 * 2e-5;
    const double energy = 0.5 * sp.m[0] * v * v + sp.m[0] * 9.81 * sp.x[0].z();
    worst = std::max(worst, std::abs(energy / e0 - 1.0));
  }
  INFO(bounces << " bounces, worst relative energy error " << worst);
  CHECK(bounces >= 20);
  CHECK(worst < 2e-3);
}

TEST_CASE("an oblique impact that slides throughout matches the impulse solution", "[physics]") {
  // v_n = 1 m/s into the plane, v_t = 3 m/s along it, mu = 0.1, no spin: the contact slides the
  // whole time, so the tangential impulse is mu times the normal impulse, step by step.
  Scenario s = physics::scenario(R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: 1.0e-6, end: 0.003}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0076]], velocities: [[3, 0, -1]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, damping_mass: per_contact, mu: 0.1}
)");
  Simulation sim(s, registry(), scratch_dir("oblique"));
  double max_overlap = 0.0;
  for (std::int64_t k = 0; k < s.time.steps(); ++k) {
    sim.step();
    for (std::size_t c = 0; c < sim.contacts().size(); ++c) {
      CHECK(sim.contacts().sliding[c] == 1);
      max_overlap = std::max(max_overlap, sim.contacts().overlap[c]);
    }
  }
  const Spheres& sp = sim.scene().spheres;
  REQUIRE(sp.v[0].z() > 0.0);
  const double normal_impulse = sp.m[0] * (sp.v[0].z() + 1.0);
  const double r = sp.r[0];
  CHECK(sp.v[0].x() == Approx(3.0 - 0.1 * normal_impulse / sp.m[0]).epsilon(1e-9));
  // spin from the friction torque, with the lever arm r - overlap / 2 between r and r - max_overlap / 2
  const double spin_full_arm = 0.1 * normal_impulse * r / sp.inertia[0];
  CHECK(sp.w[0].y() <= spin_full_arm * (1 + 1e-12));
  CHECK(sp.w[0].y() >= spin_full_arm * (1 - 0.5 * max_overlap / r));
  CHECK(std::abs(sp.v[0].y()) < 1e-15);
}

TEST_CASE("per-material elementary values combine in series, friction takes the smaller", "[physics]") {
  const char* yaml = R"(
materials: {steel: {density: 7640}, rubber: {density: 1200}}
time: {dt: 1.0e-5, end: 0.5}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0076]]}
  - {type: plane, material: rubber, point: [0, 0, 0], normal: [0, 0, 1]}
contact:
  type: linear_spring_slider_damper
  restitution: 0.3
  damping_mass: per_contact
  materials:
    steel: {kn: 2.0e5, mu: 0.75}
    rubber: {kn: 6.0e4, mu: 0.4}
)";
  Scenario s = physics::scenario(yaml);
  Simulation sim(s, registry(), scratch_dir("elementary"));
  sim.run(s.time.steps());
  const Spheres& sp = sim.scene().spheres;
  const double pair_kn = 2e5 * 6e4 / (2e5 + 6e4);
  CHECK(sp.r[0] - sp.x[0].z() == Approx(sp.m[0] * 9.81 / pair_kn).epsilon(1e-6));

  // sliding along the rubber: decelerates at the smaller friction coefficient
  Scenario slide = load_scenario_text(yaml, "elementary.yaml", {"bodies.0.velocities=[[1, 0, 0]]"}, registry(),
                                      source_dir);
  Simulation sliding(slide, registry(), scratch_dir("elementary_slide"));
  for (int k = 0; k < 3000; ++k) sliding.step();  // rests on the plane first
  const double v0 = sliding.scene().spheres.v[0].x();
  for (int k = 0; k < 100; ++k) {
    sliding.scene().spheres.w[0].setZero();  // no rolling: pure sliding
    sliding.step();
  }
  const double deceleration = (v0 - sliding.scene().spheres.v[0].x()) / (100 * 1e-5);
  CHECK(deceleration == Approx(0.4 * 9.81).epsilon(0.02));
}

TEST_CASE("elementary values must cover every material and exclude pair values", "[physics]") {
  const std::string message = input_error_of([] {
    physics::scenario(R"(
materials: {steel: {density: 7640}, rubber: {density: 1200}}
time: {dt: 1.0e-5, end: 0.5}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0076]]}
  - {type: plane, material: rubber, point: [0, 0, 0], normal: [0, 0, 1]}
contact:
  type: linear_spring_slider_damper
  kn: 1.0e5
  restitution: 0.3
  materials:
    steel: {kn: 2.0e5, mu: 0.75}
    rubbr: {kn: 6.0e4, mu: 0.4}
)");
  });
  CHECK_THAT(message, Catch::Matchers::Contains("contact.materials.rubbr: unknown key; did you mean 'rubber'?"));
  CHECK_THAT(message, Catch::Matchers::Contains("contact.materials.rubber: missing elementary values"));
  CHECK_THAT(message, Catch::Matchers::Contains("contact.kn: pair values and per-material elementary values"));
}

TEST_CASE("spheres meet across a periodic boundary as they would without it", "[physics]") {
  // Two spheres approach each other through the periodic ends y = -0.05 / 0.05; the same pair in
  // open space, shifted by the period, must collide identically.
  auto run = [](bool periodic) {
    const std::string b_y = periodic ? "-0.0424" : "0.0576";
    std::string yaml = R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: 1.0e-6, end: 0.004}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0.0424, 0], [0.002, )" + b_y + R"(, 0]],
     velocities: [[0, 1, 0], [0, -1, 0.2]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
)";
    if (periodic) yaml += "periodic: {axis: y, low: -0.05, high: 0.05}\n";
    Scenario s = physics::scenario(yaml);
    Simulation sim(s, registry(), scratch_dir("periodic_pair"));
    sim.run(s.time.steps());
    return std::make_pair(sim.scene().spheres.v[0], sim.scene().spheres.v[1]);
  };
  const auto open = run(false), wrapped = run(true);
  REQUIRE(open.first.y() < 0.0);  // they collided and bounced
  CHECK((open.first - wrapped.first).norm() < 1e-12);
  CHECK((open.second - wrapped.second).norm() < 1e-12);
}
