// Effective restitution of the linear law with the no-attraction clamp, its dependence on the
// number of steps per contact, and the time-step advisor built on it (docs/physics.md#time-integration-and-time-step-rules).
#include "physics_support.hpp"

#include <millsim/app/scene/timestep.hpp>

#include <catch2/catch.hpp>

using namespace physics;
using Catch::Matchers::Contains;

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

/// Two equal spheres closing at 1 m/s under the linear law with restitution e, as a scenario.
std::string pair_yaml(double e, double dt, double phase) {
  const double gap = (2.0 + phase) * dt;  // they touch (2 + phase) steps after the start
  return R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(dt) + R"(, end: 1.0}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0], [)" + num(2 * radius + gap) + R"(, 0, 0]],
     velocities: [[0.5, 0, 0], [-0.5, 0, 0]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: )" + num(e) + R"(, damping_mass: per_contact, mu: 0}
)";
}

/// The same impact run through the kernel: detector, law and integrator of a real run.
double kernel_restitution(double e, double dt, double phase) {
  Scenario s = scenario(pair_yaml(e, dt, phase));
  Simulation sim(s, registry(), test_support::scratch_dir("restitution_probe"));
  step_through_impact(sim, 200000);
  const Spheres& sp = sim.scene().spheres;
  return sp.v[1].x() - sp.v[0].x();
}

/// The law's account of that impact (its TimestepData), with its contact time.
struct LawImpact {
  Scenario s;
  LawOf law;
  ImpactPair pair;
  double contact_time;
  explicit LawImpact(double e)
      : s(scenario(pair_yaml(e, 1e-6, 0.5))), law(s), pair(sphere_pair(s.scene, 1.0)),
        contact_time(law.data().impact_timing(pair).contact_time) {}
};

}  // namespace

TEST_CASE("effective restitution at 10,000 steps per contact matches the clamped law", "[physics]") {
  DataFile data("restitution_effective.csv", "e_nominal,e_effective_measured,e_effective_exact");
  for (double e : {0.3, 0.6, 0.8, 0.9}) {
    const LawImpact impact(e);
    const double measured = converged_restitution(impact.law.data(), impact.pair, impact.contact_time);
    const double exact = exact_clamped_restitution(e);
    INFO("e = " << e << ": measured " << measured << ", exact " << exact);
    CHECK(measured == Approx(exact).epsilon(2e-4));
    CHECK(measured > e);  // the clamp makes the law bouncier than its nominal e
    data.row(e, measured, exact);
  }
  CHECK(exact_clamped_restitution(0.3) == Approx(0.4).margin(0.01));  // docs/physics.md#contact-laws: "about 0.4"
}

TEST_CASE("the law's time-step probe integrates an impact as a run does", "[physics]") {
  // TimestepData::effective_restitution reduces the impact to the relative normal motion; the
  // kernel integrates both spheres in 3D. The same leapfrog: equal up to rounding.
  for (double e : {0.3, 0.8}) {
    const LawImpact impact(e);
    for (double n : {6.0, 17.0, 40.0}) {
      for (double phase : {0.05, 0.5, 0.93}) {
        const double dt = impact.contact_time / n;
        INFO("e = " << e << ", " << n << " steps per contact, phase " << phase);
        CHECK(impact.law.data().effective_restitution(impact.pair, dt, phase) ==
              Approx(kernel_restitution(e, dt, phase)).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("the worst-case restitution rises as the steps per contact fall", "[physics]") {
  DataFile data("restitution_vs_steps.csv", "e_nominal,steps_per_contact,p_n,e_eff_worst");
  for (double e : {0.3, 0.8}) {
    const LawImpact impact(e);
    const double converged = converged_restitution(impact.law.data(), impact.pair, impact.contact_time);
    auto p_n = [&](double n) {
      const ArtificialEnergy a = artificial_energy(impact.law.data(), impact.pair, impact.contact_time, converged, n);
      data.row(e, n, a.p_n, a.e_eff_worst);
      return a.p_n;
    };
    double previous = std::numeric_limits<double>::infinity();
    for (double n : {10.0, 12.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 70.0, 100.0, 150.0, 200.0}) {
      const double p = p_n(n);
      INFO("e = " << e << ", n = " << n << ": p_n = " << p);
      CHECK(p < previous);  // more steps per contact, less artificial energy
      CHECK(p > 0.0);       // the worst phase creates energy
      previous = p;
    }
    // first order: ten times the steps, a tenth of the artificial energy (the damper jumps at onset)
    CHECK(p_n(1000) / p_n(100) == Approx(0.1).margin(0.03));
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
  const TimestepAdvice a = advise_timestep(s, registry(), 0.01, 5.0);
  REQUIRE(a.impacts.size() == 2);
  const ImpactAdvice& ss = a.impacts[0];
  CHECK(ss.kind == "sphere-sphere steel/steel");
  CHECK(a.impacts[1].kind == "sphere-wall steel/steel");
  const auto detail = [&](const std::string& name) {
    for (const auto& [key, value] : ss.timing.details)
      if (key == name) return value;
    return -1.0;
  };
  CHECK(detail("cn N s/m") == Approx(18.6).epsilon(2e-3));       // docs/physics.md#damping-from-restitution's example
  CHECK(ss.timing.contact_time == Approx(8.7e-4).epsilon(5e-3));  // docs/physics.md#time-step-rules
  CHECK(ss.e_effective == Approx(0.4).margin(0.01));
  CHECK(ss.steps_needed > 25.0);  // docs/physics.md#time-step-rules: about 27-28 steps per contact, dt = 3e-5 s
  CHECK(ss.steps_needed < 32.0);
  CHECK(a.dt == Approx(3e-5).epsilon(0.1));
  CHECK(a.stability_bound == Approx(0.22 * std::sqrt(mass / 1e5)).epsilon(1e-12));
  CHECK(ss.timing.max_overlap == Approx(5.0 * std::sqrt(0.5 * mass / 1e5)).epsilon(1e-12));
  CHECK(s.time.dt == Approx(a.dt).epsilon(1e-12));  // dt: auto took the advice
  CHECK(s.root["time"]["dt"].as<double>() == Approx(a.dt).epsilon(1e-12));
  CHECK(total_artificial_fraction(0.0, 0.5) == 0.0);
  CHECK(std::isinf(total_artificial_fraction(4.0, 0.5)));
}

TEST_CASE("at the advisor's dt a run's artificial energy is within the budget, at e = 0.3 and 0.8", "[physics]") {
  // p_tot measured through the kernel (a real run of the impact) at 1024 onset phases, four
  // times the advisor's 256: the advisor's worst case must hold between its phases too.
  DataFile data("advisor_budget.csv", "e_nominal,budget,steps_per_contact,p_total_kernel");
  for (double e : {0.3, 0.8}) {
    for (double budget : {0.01, 0.002}) {
      const LawImpact impact(e);
      const TimestepAdvice a = advise_timestep(impact.s, registry(), budget, 1.0);
      REQUIRE(a.impacts.size() == 1);
      const ImpactAdvice& advice = a.impacts[0];
      const double dt = advice.dt_budget;
      const double converged = kernel_restitution(e, impact.contact_time / converged_steps_per_contact, 0.5);
      double worst = -1.0;
      for (int k = 0; k < 1024; ++k) {
        const double e_eff = kernel_restitution(e, dt, (k + 0.5) / 1024.0);
        worst = std::max(worst, e_eff * e_eff / (converged * converged) - 1.0);
      }
      const double p_total = total_artificial_fraction(worst, converged);
      INFO("e = " << e << ", budget " << budget << ": " << advice.steps_needed << " steps per contact, p_tot "
                  << p_total << " (advisor's " << advice.p_total << ")");
      CHECK(p_total <= 1.02 * budget);
      CHECK(p_total >= 0.9 * budget);  // and not needlessly small: dt is as long as the budget allows
      data.row(e, budget, advice.steps_needed, p_total);
    }
  }
}

TEST_CASE("dt: auto says where the budget cannot be met, and takes an overdamped pair in its stride", "[physics]") {
  const std::string yaml = R"(
materials: {steel: {density: 7640}}
time: {dt: auto, end: 1.0, energy_budget: 1.0e-9}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.1]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.8, mu: 0.75}
)";
  const std::string message = test_support::input_error_of([&] { scenario(yaml); });
  CHECK_THAT(message, Contains("physics.yaml:3:") && Contains("time.dt") &&
                          Contains("cannot meet the energy budget") && Contains("sphere-sphere steel/steel"));
  // cn far above critical damping: no oscillation, a finite advice (it was 1e146 s)
  std::string overdamped = yaml;
  overdamped.replace(overdamped.find("energy_budget: 1.0e-9"), 21, "energy_budget: 0.01");
  overdamped.replace(overdamped.find("restitution: 0.8"), 16, "cn: 500");
  Scenario s = scenario(overdamped);
  const TimestepAdvice a = advise_timestep(s, registry(), 0.01, 5.0);
  REQUIRE(a.impacts.size() == 1);
  CHECK(a.impacts[0].timing.nominal_restitution == 0.0);
  CHECK(std::isfinite(a.impacts[0].timing.contact_time));
  CHECK(std::isfinite(a.dt_budget));
  CHECK(a.impacts[0].e_effective < 0.1);
  CHECK(s.time.dt > 0.0);
  CHECK(s.time.dt <= a.stability_bound);
}
