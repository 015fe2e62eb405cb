// The Hertz-Mindlin law: static overlap, maximum overlap matched to a linear spring, and
// restitution that hardly depends on the impact speed.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace physics;
using Catch::Matchers::Contains;

namespace {

std::string pair_impact(double speed, const std::string& law, double dt) {
  return R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(dt) + R"(, end: 0.01}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0], [0.01501, 0, 0]],
     velocities: [[)" + num(0.5 * speed) + ", 0, 0], [" + num(-0.5 * speed) + R"(, 0, 0]]}
contact: )" + law + "\n";
}

struct Impact {
  double restitution = 0.0, max_overlap = 0.0;
};

Impact collide(const std::string& yaml) {
  Scenario s = scenario(yaml);
  Simulation sim(s, registry(), test_support::scratch_dir("hertz_impact"));
  Impact result;
  result.max_overlap = step_through_impact(sim, s.time.steps());
  const Spheres& sp = sim.scene().spheres;
  result.restitution = sp.v[1].x() - sp.v[0].x();  // separation speed; divide by the closing speed
  return result;
}

}  // namespace

TEST_CASE("Hertz-Mindlin: a resting sphere has the Hertz static overlap", "[physics][hertz]") {
  const double e_modulus = 1e8, nu = 0.3;
  Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: 2.0e-6, end: 0.3}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0075]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: hertz_mindlin, youngs_modulus: )" + num(e_modulus) + R"(, restitution: 0.3, mu: 0.5}
)");
  Simulation sim(s, registry(), test_support::scratch_dir("hertz_rest"));
  sim.run(s.time.steps());
  const double e_star = e_modulus / (2 * (1 - nu * nu));
  const double expected = std::pow(3 * mass * 9.81 / (4 * e_star * std::sqrt(radius)), 2.0 / 3.0);
  CHECK(radius - sim.scene().spheres.x[0].z() == Approx(expected).epsilon(1e-6));
}

TEST_CASE("Hertz-Mindlin with equivalent_kn overlaps as deep as the linear law at the design speed",
          "[physics][hertz]") {
  const Impact linear = collide(pair_impact(5.0, "{type: linear_spring_slider_damper, kn: 1.0e5, restitution: 1, mu: 0}", 1e-6));
  const Impact hertz = collide(pair_impact(
      5.0, "{type: hertz_mindlin, equivalent_kn: 1.0e5, design_speed: 5, restitution: 1, mu: 0}", 1e-6));
  INFO("linear " << linear.max_overlap << ", hertz " << hertz.max_overlap);
  CHECK(hertz.max_overlap == Approx(linear.max_overlap).epsilon(2e-3));
  CHECK(hertz.restitution / 5.0 == Approx(1.0).epsilon(1e-3));  // elastic: all energy returns
}

TEST_CASE("Hertz-Mindlin restitution barely depends on the impact speed", "[physics][hertz]") {
  const std::string law = "{type: hertz_mindlin, youngs_modulus: 1.0e8, restitution: 0.5, mu: 0}";
  const double slow = collide(pair_impact(0.5, law, 2e-7)).restitution / 0.5;
  const double fast = collide(pair_impact(5.0, law, 2e-7)).restitution / 5.0;
  INFO("e_eff at 0.5 m/s " << slow << ", at 5 m/s " << fast);
  CHECK(slow == Approx(fast).epsilon(0.01));
  CHECK(slow > 0.5);  // the clamp makes it a little bouncier than e, as for the linear law
  CHECK(slow < 0.6);
}

TEST_CASE("the Hertz-Mindlin law needs exactly one way to set its modulus", "[physics][hertz]") {
  const std::string message = test_support::input_error_of(
      [] { scenario(pair_impact(1.0, "{type: hertz_mindlin, restitution: 0.5, mu: 0}", 1e-6)); });
  CHECK_THAT(message, Contains("give exactly one of youngs_modulus or equivalent_kn"));
}

TEST_CASE("dt: auto with Hertz-Mindlin: the law's contact time at the impact speed, and a run within budget",
          "[physics][hertz]") {
  const std::string law = "{type: hertz_mindlin, youngs_modulus: 1.0e8, restitution: 0.5, mu: 0}";
  for (double speed : {0.5, 4.0}) {
    std::string yaml = pair_impact(speed, law, 1e-6);
    const auto at = yaml.find("dt: ");
    yaml.replace(at, yaml.find(',', at) - at, "dt: auto, impact_speed: " + num(speed));
    Scenario s = scenario(yaml);
    INFO("impact speed " << speed << " m/s, dt " << s.time.dt);
    const LawOf hertz(s);
    const ImpactTiming timing = hertz.data().impact_timing(sphere_pair(s.scene, speed));
    // the largest overlap the law reports is Hertz's undamped one: an impact without damping reaches it
    const Impact undamped = collide(pair_impact(speed, "{type: hertz_mindlin, youngs_modulus: 1.0e8, restitution: 1, mu: 0}",
                                                timing.contact_time / 4000.0));
    CHECK(undamped.max_overlap == Approx(timing.max_overlap).epsilon(1e-3));
    const Impact fine = collide(pair_impact(speed, law, timing.contact_time / 4000.0));
    const Impact coarse = collide(yaml);  // at the advised dt
    CHECK(s.time.dt > 0.0);
    CHECK(s.time.dt <= timing.stability_bound);
    // this impact's artificial energy at the advised dt, as endless rebounds, is within the 1 % budget
    const double p_n = coarse.restitution * coarse.restitution / (fine.restitution * fine.restitution) - 1.0;
    CHECK(total_artificial_fraction(p_n, fine.restitution / speed) <= 1.02 * 0.01);
  }
  // a faster impact is shorter: the advice follows the speed (Hertz: t_c ~ v^-1/5)
  auto dt_at = [&](double speed) {
    std::string yaml = pair_impact(speed, law, 1e-6);
    const auto at = yaml.find("dt: ");
    yaml.replace(at, yaml.find(',', at) - at, "dt: auto, impact_speed: " + num(speed));
    return scenario(yaml).time.dt;
  };
  CHECK(dt_at(4.0) / dt_at(0.5) == Approx(std::pow(8.0, -0.2)).epsilon(0.05));
}
