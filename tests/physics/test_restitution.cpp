// Effective restitution of the linear law with the no-attraction clamp, its dependence on the
// number of steps per contact, and the time-step advisor built on it (docs/physics.md#time-integration-and-time-step-rules).
#include "physics_support.hpp"

#include <millsim/timestep.hpp>

#include <catch2/catch.hpp>

using namespace physics;

namespace {

/// e_eff of m x'' = -max(0, k x + c x'), by RK4 with 200,000 steps per contact time.
double exact_clamped_restitution(double e) {
  const double l = std::log(e), zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  const double m = 1.0, k = 1.0, c = 2.0 * zeta, v0 = 1.0;
  const double h = std::numbers::pi / 200000.0;
  auto accel = [&](double x, double v) { return -std::max(0.0, k * x + c * v) / m; };
  double x = 0.0, v = v0;
  for (long i = 0; i < 10000000; ++i) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double x_next = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double v_next = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (i > 0 && x_next <= 0.0) return -v_next / v0;  // clamped: the velocity is constant near x = 0
    x = x_next;
    v = v_next;
  }
  return -1.0;
}

}  // namespace

TEST_CASE("effective restitution at 10,000 steps per contact matches the clamped law", "[physics]") {
  DataFile data("restitution_effective.csv", "e_nominal,e_effective_measured,e_effective_exact");
  for (double e : {0.3, 0.6, 0.8, 0.9}) {
    const double measured = measure_effective_restitution(registry(), e, 10000.0, 0.5);
    const double exact = exact_clamped_restitution(e);
    INFO("e = " << e << ": measured " << measured << ", exact " << exact);
    CHECK(measured == Approx(exact).epsilon(2e-4));
    CHECK(measured > e);  // the clamp makes the law bouncier than its nominal e
    data.row(e, measured, exact);
  }
  CHECK(exact_clamped_restitution(0.3) == Approx(0.4).margin(0.01));  // docs/physics.md#contact-laws: "about 0.4"
}

TEST_CASE("the worst-case restitution rises as the steps per contact fall", "[physics]") {
  DataFile data("restitution_vs_steps.csv", "e_nominal,steps_per_contact,p_n,e_eff_worst");
  for (double e : {0.3, 0.8}) {
    const auto& table = artificial_energy_table(registry(), e);
    double previous = std::numeric_limits<double>::infinity();
    for (const auto& p : table) {
      data.row(e, p.steps_per_contact, p.p_n, p.e_eff_worst);
      if (p.steps_per_contact < 10 || p.steps_per_contact > 200) continue;
      INFO("e = " << e << ", n = " << p.steps_per_contact << ": p_n = " << p.p_n);
      CHECK(p.p_n < previous);  // more steps per contact, less artificial energy
      CHECK(p.p_n > 0.0);       // the worst phase creates energy
      previous = p.p_n;
    }
    const auto at = [&](double n) {
      for (const auto& p : table)
        if (p.steps_per_contact == n) return p.p_n;
      return -1.0;
    };
    // first order: ten times the steps, a tenth of the artificial energy (the damper jumps at onset)
    CHECK(at(1000) / at(100) == Approx(0.1).margin(0.03));
  }
}

TEST_CASE("the advisor reproduces the thesis' dt for kn = 1e5 and e = 0.3", "[physics]") {
  Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: auto, end: 1.0, energy_budget: 0.01}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.1]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.3, mu: 0.75}
)");
  const TimestepAdvice a = advise_timestep(registry(), s.scene, s.contact_law.params, 0.01, 5.0);
  REQUIRE(a.kinds.size() == 2);
  const ContactKindAdvice& ss = a.kinds[0];
  CHECK(ss.cn == Approx(18.6).epsilon(2e-3));            // docs/physics.md#contact-laws's example
  CHECK(ss.contact_time == Approx(8.7e-4).epsilon(5e-3));  // docs/physics.md#time-integration-and-time-step-rules
  CHECK(ss.e_effective == Approx(0.4).margin(0.01));
  CHECK(ss.steps_needed > 25.0);  // docs/physics.md#time-integration-and-time-step-rules: about 27-28 steps per contact, dt = 3e-5 s
  CHECK(ss.steps_needed < 32.0);
  CHECK(a.dt == Approx(3e-5).epsilon(0.1));
  CHECK(a.stability_bound == Approx(0.22 * std::sqrt(mass / 1e5)).epsilon(1e-12));
  CHECK(ss.max_overlap == Approx(5.0 * std::sqrt(0.5 * mass / 1e5)).epsilon(1e-12));
  CHECK(s.time.dt == Approx(a.dt).epsilon(1e-12));  // dt: auto took the advice
  CHECK(s.root["time"]["dt"].as<double>() == Approx(a.dt).epsilon(1e-12));
  // p_tot of docs/physics.md#time-integration-and-time-step-rules at the chosen number of steps is the budget
  CHECK(total_artificial_fraction(0.0, 0.5) == 0.0);
  CHECK(std::isinf(total_artificial_fraction(4.0, 0.5)));
}

