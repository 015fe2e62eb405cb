// The linear law's two Coulomb limits (docs/physics.md#linear-spring-slider-damper): on the total
// tangential force (`coulomb: spring_and_damper`) and on the spring alone, the damper only while
// sticking (`coulomb: spring`). A sphere held at 1 mm overlap on a plane, its rotation blocked,
// launched along it: it sticks as a damped oscillator m x'' = -kt x - ct x' until the limited
// force reaches mu F_n, then slides at the constant force mu F_n. The closed forms of both phases
// and of each limit's slip onset are computed here, not read from the law. With the damper inside
// the limit the slide holds only while the spring grows faster than the damper's force falls,
// kt v > ct a with a = mu F_n / m; below that speed the contact sticks again and chatters.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace physics;

namespace {

constexpr double overlap = 1e-3, v0 = 5.0, mu = 0.75, kt = 1e5, ct = 9.3, dt = 1e-7;
const double friction = mu * kn * overlap;  // mu F_n: 75 N (v_n = 0, so no normal damper force)

/// The stick phase's first time at which the limited force reaches mu F_n: kt x for the spring
/// alone, kt x + ct x' for spring and damper (bisection on the closed form).
double slip_onset(const Oscillator& stick, bool spring_only) {
  auto limited = [&](double t) { return kt * stick.x(t) + (spring_only ? 0.0 : ct * stick.xdot(t)); };
  const double h = 1e-3 * std::numbers::pi / stick.wd();
  double t = 0.0;
  while (limited(t + h) < friction) t += h;
  double lo = t, hi = t + h;
  for (int i = 0; i < 80; ++i) (limited(0.5 * (lo + hi)) < friction ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

struct StickSlip {
  double onset = -1.0;           ///< the forces' time of the first sliding step
  double exact_onset = 0.0;
  double stick_error = 0.0;      ///< max |x - x_exact| before the onset (m)
  double slide_error = 0.0;      ///< max |x - x_exact| while sliding (m)
  double slide_power_error = 0.0;  ///< max |P_sliding - mu F_n v| / (mu F_n v0), above `slide_until`
  bool slid_throughout = true;     ///< above the speed `slide_until`
  double restick_speed = -1.0;     ///< the speed at the first sticking step after the onset (-1: none)
  double sliding_damper = 0.0;     ///< max |tangential_damper| of the contact kinematics while sliding (N)
  double sticking_damper_error = 0.0;  ///< max |tangential_damper - ct v_t| while sticking (N)
};

/// The speed below which spring and damper together fall under mu F_n while sliding decelerates.
const double chatter_speed = ct * (mu * kn * overlap) / (mass * kt);

/// The stick and the slide down to a tenth of the slip's speed at onset; sliding checked while the
/// speed exceeds `slide_until`.
StickSlip stick_then_slide(const std::string& coulomb, double slide_until) {
  // test_kinematics asks for the contact kinematics that wear models read
  Scenario scenario = physics::scenario(test_plugins_block() + R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(dt) + R"(, end: 0.01}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0065]], velocities: [[)" + num(v0) + R"(, 0, 0]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: )" + num(kt) + ", cn: 18.6, ct: " + num(ct) +
                                        ", mu: " + num(mu) + ", coulomb: " + coulomb + R"(}
wear: [{type: test_kinematics}]
)");
  Simulation sim(scenario, registry(), test_support::scratch_dir("coulomb_" + coulomb));
  sim.enable_energy();
  const Oscillator stick{mass, kt, ct, v0};
  StickSlip r;
  r.exact_onset = slip_onset(stick, coulomb == "spring");
  const double x1 = stick.x(r.exact_onset), v1 = stick.xdot(r.exact_onset);
  const double t_stop = r.exact_onset + mass * v1 / friction;
  while (sim.scene().time < r.exact_onset + 0.9 * (t_stop - r.exact_onset)) {
    Spheres& s = sim.scene().spheres;
    s.inertia[0] = 1e300;  // no spin: the slip is the sphere's displacement
    sim.step();
    s.x[0].z() = radius - overlap;  // the normal degree of freedom held
    s.v[0].z() = 0.0;
    s.w[0].setZero();
    const double t = sim.scene().time, x = s.x[0].x();
    const bool sliding = sim.contacts().size() == 1 && sim.contacts().sliding[0] == 1;
    if (sliding && r.onset < 0.0) r.onset = t - dt;
    if (sim.contacts().size() == 1) {
      const ContactList& c = sim.contacts();
      if (sliding) r.sliding_damper = std::max(r.sliding_damper, c.tangential_damper[0].norm());
      else r.sticking_damper_error = std::max(r.sticking_damper_error, (c.tangential_damper[0] - ct * c.tangential_velocity[0]).norm());
    }
    if (t < r.exact_onset - 2.0 * dt) {
      r.stick_error = std::max(r.stick_error, std::abs(x - stick.x(t)));
    } else if (t > r.exact_onset + 2.0 * dt) {
      const double tau = t - r.exact_onset;
      r.slide_error = std::max(r.slide_error, std::abs(x - (x1 + v1 * tau - friction * tau * tau / (2.0 * mass))));
      const double v_force = v1 - friction * (tau - dt) / mass;  // the velocity at the forces' time
      if (v_force > slide_until) {
        r.slide_power_error = std::max(r.slide_power_error, std::abs(sim.energy().power.sliding - friction * v_force) / (friction * v0));
        r.slid_throughout = r.slid_throughout && sliding;
      }
      if (!sliding && r.restick_speed < 0.0) r.restick_speed = v_force;
    }
  }
  return r;
}

}  // namespace

TEST_CASE("coulomb: the limit on spring and damper slips when kt x + ct x' reaches mu F_n, then slides at mu F_n",
          "[physics]") {
  const StickSlip r = stick_then_slide("spring_and_damper", 1.1 * chatter_speed);
  INFO("chatter speed " << chatter_speed << " m/s, sticks again at " << r.restick_speed << " m/s, onset " << r.onset << " s (closed form " << r.exact_onset << " s), stick error " << r.stick_error
                << " m, slide error " << r.slide_error << " m, sliding power error " << r.slide_power_error);
  CHECK(r.onset == Approx(r.exact_onset).margin(3.0 * dt));
  CHECK(r.stick_error < 2e-7);   // of a 0.3 mm stick: the damper's half-step velocity, first order
  CHECK(r.slide_error < 2e-6);   // of a 2 mm slide
  CHECK(r.slide_power_error < 1e-3);
  CHECK(r.slid_throughout);
  CHECK(r.restick_speed == Approx(chatter_speed).epsilon(0.05));  // at kt v = ct a it sticks again
  CHECK(r.sliding_damper > 0.5 * ct * v0);  // the kinematics' damper: ct v_t, sliding or not
  CHECK(r.sticking_damper_error < 1e-9);
}

TEST_CASE("coulomb: spring: the spring alone slips at mu F_n, later than spring and damper, then slides without the damper",
          "[physics]") {
  const StickSlip spring = stick_then_slide("spring", 0.0);
  const StickSlip both = stick_then_slide("spring_and_damper", 1.1 * chatter_speed);
  INFO("onset " << spring.onset << " s (closed form " << spring.exact_onset << " s), stick error " << spring.stick_error
                << " m, slide error " << spring.slide_error << " m, sliding power error " << spring.slide_power_error);
  CHECK(spring.onset == Approx(spring.exact_onset).margin(3.0 * dt));
  // while it sticks past the other limit's onset, its total force kt x + ct x' exceeds mu F_n
  CHECK(spring.exact_onset > both.exact_onset + 500.0 * dt);
  CHECK(spring.stick_error < 2e-7);
  // sliding at mu F_n exactly: a damper added while sliding would make the force mu F_n + ct v
  CHECK(spring.slide_error < 2e-6);
  CHECK(spring.slide_power_error < 1e-3);
  CHECK(spring.slid_throughout);  // down to a tenth of its speed: the spring alone never falls under mu F_n
  CHECK(spring.restick_speed == -1.0);
  CHECK(spring.sliding_damper == 0.0);  // the damper does not act on a slide, and the kinematics say so
  CHECK(spring.sticking_damper_error < 1e-9);
}
