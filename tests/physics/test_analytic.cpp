// docs/physics.md#analytic-checks's analytic cases: trajectories and powers against closed forms, and the order of
// convergence the scheme really has.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace physics;

namespace {

struct ImpactError {
  double position = 0.0;  ///< max |s - s_exact| over the unclamped contact, relative to the max overlap
  double normal_work = 0.0;   ///< integral of P_normal, J
  double exact_normal_work = 0.0;
  double energy_balance = 0.0;  ///< (KE_before - KE_after - dissipated) / KE_before
};

/// docs/physics.md#analytic-checks case 1: two spheres meet head-on at v1 = 2 and v2 = 1 m/s. The contact starts at
/// t0 = (10 + phase) dt, so the phase within a step is the same at every dt.
ImpactError sphere_sphere_impact(double dt, double damping, double phase, const char* data_name = nullptr) {
  const double closing = 3.0, t0 = (10.0 + phase) * dt;
  const double gap = closing * t0;
  Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(dt) + R"(, end: 0.01}
bodies:
  - type: spheres
    material: steel
    radius: 0.0075
    positions: [[0, 0, 0], [)" + num(0.015 + gap) + R"(, 0, 0]]
    velocities: [[2, 0, 0], [-1, 0, 0]]
contact: {type: linear_spring_slider_damper, kn: 1.0e5, cn: )" + num(damping) + R"(, mu: 0.75}
)");
  Simulation sim(s, registry(), test_support::scratch_dir("impact"));
  sim.enable_energy();
  const Oscillator exact{0.5 * mass, kn, damping, closing};
  const double t_clamp = exact.clamp_time();
  const double max_overlap = exact.x(std::atan2(exact.wd(), exact.zeta() * exact.w0()) / exact.wd());
  DataFile data(data_name ? data_name : "", "t_s,overlap_m,overlap_exact_m,p_normal_W,p_normal_exact_W");
  ImpactError error;
  const double ke0 = 0.5 * mass * (4.0 + 1.0);
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    sim.step();
    const Spheres& sp = sim.scene().spheres;
    const double t = sim.scene().time;
    const double overlap = 0.015 - (sp.x[1].x() - sp.x[0].x());
    const double tau = t - t0;
    touched = touched || overlap > 0.0;
    if (touched && overlap <= 0.0 && sim.contacts().size() == 0) break;
    if (tau > 0.0 && tau < t_clamp) {
      error.position = std::max(error.position, std::abs(overlap - exact.x(tau)) / max_overlap);
      // forces at t - dt used the velocity at t - 3 dt / 2
      const double tau_force = tau - dt, tau_velocity = tau - 1.5 * dt;
      if (data_name && tau_velocity > 0.0)
        data.row(tau_force, overlap, exact.x(tau), sim.energy().power.normal,
                 damping * exact.xdot(tau_velocity) * exact.xdot(tau_velocity));
    }
  }
  error.normal_work = sim.energy().work.normal;
  const int n = 20000;  // Simpson's rule for the exact damper work over the unclamped phase
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = t_clamp * i / n, v = exact.xdot(t);
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * damping * v * v;
  }
  error.exact_normal_work = sum * t_clamp / (3.0 * n);
  const Spheres& sp = sim.scene().spheres;
  const double ke1 = 0.5 * mass * (sp.v[0].squaredNorm() + sp.v[1].squaredNorm());
  error.energy_balance = (ke0 - ke1 - sim.energy().work.dissipation()) / ke0;
  return error;
}

double order(double coarse, double fine) { return std::log2(coarse / fine); }

}  // namespace

TEST_CASE("docs/physics.md#analytic-checks case 1: a damped sphere-sphere impact follows the closed form at first order", "[physics]") {
  const ImpactError e1 = sphere_sphere_impact(1e-6, cn, 0.3, "case1_trajectory.csv");
  const ImpactError e2 = sphere_sphere_impact(5e-7, cn, 0.3);
  const ImpactError e4 = sphere_sphere_impact(2.5e-7, cn, 0.3);
  DataFile data("case1_convergence.csv", "dt_s,damped_error,undamped_error");
  for (double dt : {4e-6, 2e-6, 1e-6, 5e-7, 2.5e-7})
    data.row(dt, sphere_sphere_impact(dt, cn, 0.3).position, sphere_sphere_impact(dt, 0.0, 0.3).position);
  INFO("errors " << e1.position << " " << e2.position << " " << e4.position);
  CHECK(e1.position < 5e-3);
  CHECK(order(e1.position, e2.position) == Approx(1.0).margin(0.25));
  CHECK(order(e2.position, e4.position) == Approx(1.0).margin(0.25));
  // P_normal = cn sdot^2: its integral matches the closed form, also at first order
  const double w1 = std::abs(e1.normal_work / e1.exact_normal_work - 1.0);
  const double w4 = std::abs(e4.normal_work / e4.exact_normal_work - 1.0);
  INFO("normal work errors " << w1 << " " << w4);
  CHECK(w1 < 5e-3);
  CHECK(w4 < w1 / 2.5);
  // kinetic energy lost = normal damping + clamp loss, up to the scheme's artificial energy,
  // which is first order too
  INFO("energy balance " << e1.energy_balance << " " << e4.energy_balance);
  CHECK(std::abs(e1.energy_balance) < 2e-3);
  CHECK(std::abs(e4.energy_balance) < std::abs(e1.energy_balance) / 2.5);
}

TEST_CASE("docs/physics.md#analytic-checks case 1 without damping converges at second order", "[physics]") {
  const ImpactError e1 = sphere_sphere_impact(1e-6, 0.0, 0.3);
  const ImpactError e2 = sphere_sphere_impact(5e-7, 0.0, 0.3);
  const ImpactError e4 = sphere_sphere_impact(2.5e-7, 0.0, 0.3);
  INFO("errors " << e1.position << " " << e2.position << " " << e4.position);
  CHECK(e1.position < 1e-4);
  CHECK(order(e1.position, e2.position) == Approx(2.0).margin(0.3));
  CHECK(order(e2.position, e4.position) == Approx(2.0).margin(0.3));
  CHECK(std::abs(e1.energy_balance) < 1e-5);  // no dissipation: the energy comes back
}

namespace {

/// docs/physics.md#analytic-checks case 2: a sphere falls at v0 onto a single large facet (m_eff = m).
double sphere_facet_impact(double dt, const char* data_name = nullptr) {
  const double v0 = 3.0, t0 = 10.3 * dt;
  Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(dt) + R"(, end: 0.01}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0.1, 0.05, )" + num(radius + v0 * t0) + R"(]],
     velocities: [[0, 0, -3]]}
  - {type: mesh, material: steel, vertices: [[-1, -1, 0], [1, -1, 0], [0, 1, 0]], triangles: [[0, 1, 2]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, cn: 18.6, mu: 0.75}
)");
  Simulation sim(s, registry(), test_support::scratch_dir("facet_impact"));
  const Oscillator exact{mass, kn, cn, v0};
  const double t_clamp = exact.clamp_time();
  const double peak = exact.x(std::atan2(exact.wd(), exact.zeta() * exact.w0()) / exact.wd());
  DataFile data(data_name ? data_name : "", "t_s,overlap_m,overlap_exact_m");
  double error = 0.0;
  for (int k = 0; k < 200000; ++k) {
    sim.step();
    const double tau = sim.scene().time - t0;
    const double overlap = radius - sim.scene().spheres.x[0].z();
    if (tau >= t_clamp) break;
    if (tau <= 0.0) continue;
    error = std::max(error, std::abs(overlap - exact.x(tau)) / peak);
    if (data_name) data.row(tau, overlap, exact.x(tau));
  }
  return error;
}

/// A sphere held at 1 mm overlap on a plane, moving along it at 3 m/s (cases 3 and 4).
struct PlaneSlide {
  Scenario scenario;
  Simulation sim;
  double theta = 0.0;
  static constexpr double overlap = 1e-3;
  PlaneSlide(double dt, double kt, double mu)
      : scenario(physics::scenario(R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(dt) + R"(, end: 0.01}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0, 0.0065]], velocities: [[3, 0, 0]]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: )" + num(kt) + R"(, cn: 18.6, ct: 18.6, mu: )" +
                                     num(mu) + R"(}
)")),
        sim(scenario, registry(), test_support::scratch_dir("plane_slide")) {
    sim.enable_energy();
  }
  /// One step with the overlap held (the normal degree of freedom is fixed), optionally no spin
  /// (a huge moment of inertia: the step's own power bookkeeping then sees no spin either).
  void step(bool block_rotation) {
    if (block_rotation) sim.scene().spheres.inertia[0] = 1e300;
    sim.step();
    Spheres& s = sim.scene().spheres;
    s.x[0].z() = radius - overlap;
    s.v[0].z() = 0.0;
    if (block_rotation) s.w[0].setZero();
    theta += s.w[0].y() * scenario.time.dt;
  }
};

struct TangentialErrors {
  double x = 0.0, theta = 0.0, power = 0.0;
};

/// docs/physics.md#analytic-checks case 3: no sliding (mu = 100). u = x - r0 theta obeys a damped oscillator with
/// 1 / m_t = 1 / m + r0^2 / I; x and theta follow from momentum balance.
TangentialErrors tangential_no_sliding(double dt, const char* data_name = nullptr) {
  PlaneSlide run(dt, kn, 100.0);
  const double v0 = 3.0, r0 = radius - 0.5 * PlaneSlide::overlap, inertia = 0.4 * mass * radius * radius;
  const double mt = 1.0 / (1.0 / mass + r0 * r0 / inertia);
  const Oscillator u{mt, kn, cn, v0};
  const double duration = 2.0 * std::numbers::pi / u.wd();
  DataFile data(data_name ? data_name : "", "t_s,x_m,x_exact_m,theta_rad,theta_exact_rad,p_tangential_W,p_exact_W");
  TangentialErrors e;
  double x_scale = 0.0, theta_scale = 0.0, p_scale = 0.0;
  for (int k = 0; run.sim.scene().time < duration; ++k) {
    run.step(false);
    const double t = run.sim.scene().time;
    const double x = run.sim.scene().spheres.x[0].x();
    const double x_exact = v0 * t - mt / mass * (v0 * t - u.x(t));
    const double theta_exact = (x_exact - u.x(t)) / r0;
    // the power reported at step k used the spring after its increment and v(t_k - dt/2)
    const double tf = t - dt, tv = tf - 0.5 * dt;
    const double p_exact = (kn * u.x(tf) + cn * u.xdot(tv)) * u.xdot(tv);
    const double p = run.sim.energy().power.tangential;
    e.x = std::max(e.x, std::abs(x - x_exact));
    e.theta = std::max(e.theta, std::abs(run.theta - theta_exact));
    if (tv > 0.0) e.power = std::max(e.power, std::abs(p - p_exact));
    x_scale = std::max(x_scale, std::abs(x_exact));
    theta_scale = std::max(theta_scale, std::abs(theta_exact));
    p_scale = std::max(p_scale, std::abs(p_exact));
    REQUIRE(run.sim.energy().power.sliding == 0.0);
    if (data_name) data.row(t, x, x_exact, run.theta, theta_exact, p, p_exact);
  }
  return {e.x / x_scale, e.theta / theta_scale, e.power / p_scale};
}

}  // namespace

TEST_CASE("docs/physics.md#analytic-checks case 2: a sphere-facet impact follows the closed form with m_eff = m", "[physics]") {
  const double e1 = sphere_facet_impact(1e-6, "case2_trajectory.csv");
  const double e2 = sphere_facet_impact(5e-7);
  INFO("errors " << e1 << " " << e2);
  CHECK(e1 < 5e-3);
  CHECK(order(e1, e2) == Approx(1.0).margin(0.25));
}

TEST_CASE("docs/physics.md#analytic-checks case 3: tangential contact without sliding follows the 2-DOF closed form", "[physics]") {
  const TangentialErrors e1 = tangential_no_sliding(1e-6, "case3_tangential.csv");
  const TangentialErrors e2 = tangential_no_sliding(5e-7);
  INFO("x " << e1.x << " " << e2.x << ", theta " << e1.theta << " " << e2.theta << ", power " << e1.power << " "
            << e2.power);
  CHECK(e1.x < 1e-3);
  CHECK(e1.theta < 1e-2);
  CHECK(e1.power < 1e-2);
  CHECK(order(e1.x, e2.x) > 0.75);
  CHECK(order(e1.theta, e2.theta) > 0.75);
  CHECK(order(e1.power, e2.power) > 0.75);
}

TEST_CASE("docs/physics.md#analytic-checks case 4: sliding with blocked rotation decelerates at mu kn dx / m", "[physics]") {
  const double dt = 1e-6, v0 = 3.0, mu = 0.75;
  PlaneSlide run(dt, 1e10, mu);
  const double force = mu * kn * PlaneSlide::overlap;
  const double t_stop = mass * v0 / force;
  DataFile data("case4_sliding.csv", "t_s,x_m,x_exact_m,p_sliding_W,p_exact_W");
  double worst_x = 0.0, worst_p = 0.0;
  while (run.sim.scene().time < 0.9 * t_stop) {
    run.step(true);
    const double t = run.sim.scene().time;
    const double x = run.sim.scene().spheres.x[0].x();
    const double x_exact = v0 * t - force * t * t / (2.0 * mass);
    // the power at the forces' time t - dt, booked with the leapfrog's velocity at that time (the
    // mean of the half steps around it): exactly the analytic F v(t - dt)
    const double p_exact = force * (v0 - force * (t - dt) / mass);
    worst_x = std::max(worst_x, std::abs(x - x_exact));
    if (run.sim.scene().step == 1) continue;  // the first step's half kick starts from v(0)
    worst_p = std::max(worst_p, std::abs(run.sim.energy().power.sliding - p_exact) / (force * v0));
    CHECK(run.sim.contacts().sliding[0] == 1);
    data.row(t, x, x_exact, run.sim.energy().power.sliding, p_exact);
  }
  INFO("x error " << worst_x << " m, power error " << worst_p);
  CHECK(worst_x < 1e-12);  // a constant force: leapfrog with a half first kick is exact
  CHECK(worst_p < 1e-9);
}
