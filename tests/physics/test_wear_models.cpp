// The six wear-model plugins (docs/wear.md#the-six-measures) on scripted contact histories - a
// normal impact, oblique impacts, a sustained sliding contact, a rolling contact - against hand
// computations, and over a tumbling drum against the energy ledger.
#include "physics_support.hpp"

#include <millsim/wear_kit.hpp>

#include <catch2/catch.hpp>

#include <map>

using namespace physics;

namespace {

const std::string all_six =
    "[{type: normal_damping_energy}, {type: tangential_damping_energy}, {type: sliding_energy}, {type: archard}, "
    "{type: finnie}, {type: excess_kinetic_energy}]";

/// One ball of the physics.md#analytic-checks set over a flat square of two facets at z = 0
/// (`floor_motion`: further keys of the floor's mesh, e.g. ", motion: {...}").
std::string floor_scene(const Vec3& x, const Vec3& v, const Vec3& w, double mu, double gravity, double dt,
                        const std::string& wear, const std::string& floor_motion = "",
                        const std::string& coulomb = "spring_and_damper") {
  return R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, )" + num(-gravity) + R"(]
time: {dt: )" + num(dt) + R"(, end: 1.0}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[)" + num(x.x()) + ", " + num(x.y()) + ", " +
         num(x.z()) + R"(]],
     velocities: [[)" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + R"(]],
     angular_velocities: [[)" + num(w.x()) + ", " + num(w.y()) + ", " + num(w.z()) + R"(]]}
  - {type: mesh, name: floor, material: steel, vertices: [[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]],
     triangles: [[0, 1, 2], [0, 2, 3]])" + floor_motion + R"(}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: 1.0e5, cn: 18.6, ct: 18.6, mu: )" + num(mu) +
         ", coulomb: " + coulomb + R"(}
wear: )" + wear + "\n";
}

/// Each model's sum over every facet, by its type name (the first of a type; later ones get _2, ...).
std::map<std::string, double> totals(const Simulation& sim, const char* field = "value") {
  std::map<std::string, double> sums;
  for (const auto& [key, model] : sim.wear_models()) {
    std::string name = key.substr(key.rfind('.') + 1);
    while (sums.count(name)) name += "_2";
    const FacetWear wear = model->facet_wear();
    const auto& values = std::string(field) == "value" ? wear.value
                         : std::string(field) == "contacts" ? wear.contacts : wear.new_contacts;
    double sum = 0.0;
    for (const auto& mesh : values)
      for (double value : mesh) sum += value;
    sums[name] = sum;
  }
  return sums;
}

/// Normal damping energy of an undamped-clamp-free linear impact at v0 on a wall, by quadrature of
/// the closed-form motion x(t) = v0 / wd exp(-zeta w0 t) sin(wd t) up to the moment the force
/// kn x + cn x' would turn attractive (physics.md#linear-spring-slider-damper-contact-law).
double analytic_normal_damping(double v0, double m, double k, double c) {
  const double w0 = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(m * k)), wd = w0 * std::sqrt(1.0 - zeta * zeta);
  auto velocity = [&](double t) {
    return v0 / wd * std::exp(-zeta * w0 * t) * (wd * std::cos(wd * t) - zeta * w0 * std::sin(wd * t));
  };
  auto position = [&](double t) { return v0 / wd * std::exp(-zeta * w0 * t) * std::sin(wd * t); };
  const int n = 200000;
  const double h = std::numbers::pi / wd / n;
  double energy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * h;
    if (k * position(t) + c * velocity(t) < 0.0) break;
    energy += c * velocity(t) * velocity(t) * h;
  }
  return energy;
}

}  // namespace

TEST_CASE("a normal impact on the liner: damping energy as the damped oscillator gives it, m v_n^2 once, no tangential wear",
          "[physics][wear]") {
  const double v0 = 3.0;
  Scenario s = scenario(floor_scene({0.1, -0.2, radius + 1e-4}, {0, 0, -v0}, Vec3::Zero(), 0.75, 0.0, 1e-6, all_six));
  Simulation sim(s, registry(), test_support::scratch_dir("wear_normal_impact"));
  sim.enable_energy();
  step_through_impact(sim, 10000);
  const auto sum = totals(sim);
  const double m = sim.scene().spheres.m[0];
  CHECK(sum.at("excess_kinetic_energy") == Approx(m * v0 * v0).epsilon(1e-12));  // no 1/2: the source's definition
  CHECK(sum.at("normal_damping_energy") == Approx(analytic_normal_damping(v0, m, kn, cn)).epsilon(2e-3));
  CHECK(sum.at("normal_damping_energy") == Approx(sim.energy().mesh_work.normal).epsilon(1e-12));
  CHECK(std::abs(sum.at("finnie")) < 1e-12 * m * v0 * v0);  // f(90 degrees) = cos^2 / 3 = 0
  for (const char* tangential : {"archard", "sliding_energy", "tangential_damping_energy"})  // v_t is rounding only
    CHECK(std::abs(sum.at(tangential)) < 1e-12 * m * v0 * v0);
  CHECK(totals(sim, "new_contacts").at("finnie") == 1.0);  // one contact, on one facet
  CHECK(totals(sim, "contacts").at("finnie") > 1000.0);    // a contact time of about 1150 steps
}

TEST_CASE("oblique impacts: Finnie's f(a) m |v|^2 and m v_n^2 above 0.1 m/s, on the first step only", "[physics][wear]") {
  const double v0 = 2.0, m = mass;
  for (const double degrees : {10.0, std::atan(1.0 / 3.0) * 180.0 / std::numbers::pi, 30.0, 60.0, 1.0}) {
    const double a = degrees * std::numbers::pi / 180.0;
    const Vec3 v(v0 * std::cos(a), 0.0, -v0 * std::sin(a));
    Scenario s = scenario(floor_scene({0.1, -0.2, radius + 1e-5}, v, Vec3::Zero(), 0.75, 0.0, 1e-6, all_six));
    Simulation sim(s, registry(), test_support::scratch_dir("wear_oblique"));
    step_through_impact(sim, 20000);
    const auto sum = totals(sim);
    INFO("impact at " << degrees << " degrees");
    const double f = std::tan(a) > 1.0 / 3.0 ? std::cos(a) * std::cos(a) / 3.0 : std::sin(2 * a) - 3 * std::sin(a) * std::sin(a);
    CHECK(sum.at("finnie") == Approx(f * m * v0 * v0).epsilon(1e-9));
    const double v_n = v0 * std::sin(a);  // 0.035 m/s at 1 degree: below the threshold
    CHECK(sum.at("excess_kinetic_energy") == Approx(v_n > 0.1 ? m * v_n * v_n : 0.0).epsilon(1e-9).margin(1e-15));
    CHECK(sum.at("archard") > 0.0);
  }
}

TEST_CASE("a sustained sliding contact: sliding energy and Archard until it rolls, no tangential damping while it slides",
          "[physics][wear]") {
  // A ball resting on the floor, thrown along it without spin: it slides until v = 5/7 v0 and then
  // rolls; sliding friction takes 2/7 of its kinetic energy, (1/7) m v0^2. The same with either
  // Coulomb limit: a slide's force is mu F_n in both.
  const std::string coulomb = GENERATE("spring_and_damper", "spring");
  INFO("coulomb: " << coulomb);
  const double v0 = 1.0, mu = 0.3, g = 9.81, dt = 5e-6;
  const double rest = mass * g / kn;
  const double t_roll = 2.0 * v0 / (7.0 * mu * g);  // 0.097 s
  Scenario s = scenario(floor_scene({0.1, -0.2, radius - rest}, {v0, 0, 0}, Vec3::Zero(), mu, g, dt,
                                    "[{type: sliding_energy}, {type: archard}, {type: tangential_damping_energy}, "
                                    "{type: sliding_energy, record_from: 0.05}]",
                                    "", coulomb));
  Simulation sim(s, registry(), test_support::scratch_dir("wear_sliding"));
  sim.run(static_cast<std::int64_t>(0.05 / dt));
  const double sliding_at_005 = totals(sim).at("sliding_energy");
  sim.run(static_cast<std::int64_t>((0.9 * t_roll - 0.05) / dt));
  CHECK(totals(sim).at("tangential_damping_energy") == 0.0);  // sliding all the way: no damper wear
  sim.run(static_cast<std::int64_t>(0.1 / dt));               // well into rolling
  const auto rolled = totals(sim);
  const double sliding = rolled.at("sliding_energy");
  CHECK(sliding == Approx(mass * v0 * v0 / 7.0).epsilon(0.01));
  CHECK(rolled.at("archard") == Approx(sliding / mu).epsilon(0.01));  // F_t = mu F_n while sliding
  // the window from 0.05 s holds what accumulated after 0.05 s
  CHECK(rolled.at("sliding_energy_2") == Approx(sliding - sliding_at_005).epsilon(1e-9));
  CHECK(sim.wear_models().back().second->facet_wear().recorded == Approx(sim.scene().time - 0.05).margin(0.5 * dt));
  sim.run(static_cast<std::int64_t>(0.02 / dt));
  CHECK(totals(sim).at("sliding_energy") == sliding);  // rolling: no more sliding
}

TEST_CASE("a rolling (sticking) contact: no sliding energy, tangential damping only", "[physics][wear]") {
  const double v0 = 0.5, g = 9.81, dt = 5e-6;
  const double rest = mass * g / kn;
  const double arm = radius - 0.5 * rest;  // centre to the contact point, the middle of the overlap
  Scenario s = scenario(floor_scene({0.1, -0.2, radius - rest}, {v0, 0, 0}, {0, v0 / arm, 0}, 0.75, g, dt, all_six));
  Simulation sim(s, registry(), test_support::scratch_dir("wear_rolling"));
  sim.run(static_cast<std::int64_t>(0.05 / dt));
  const auto sum = totals(sim);
  CHECK(sum.at("sliding_energy") == 0.0);
  CHECK(sum.at("tangential_damping_energy") < 1e-6 * mass * v0 * v0);  // rolls without slip: hardly any
  CHECK(sum.at("archard") < 1e-6 * mass * v0 * v0);
  CHECK(sum.at("normal_damping_energy") < 1e-6 * mass * v0 * v0);
  CHECK(sum.at("excess_kinetic_energy") == 0.0);  // it began at rest on the floor
}

TEST_CASE("a spinning ball on a moving liner: the wear models see v + w x r less the liner's surface velocity there",
          "[physics][wear]") {
  // A floor that slides in its plane at V and turns at W about a vertical axis through P (at P0
  // at t = 0), and a ball pressed 0.1 mm into it, moving and spinning. At the contact point p, the
  // middle of the overlap, r = p - x from the ball's centre, the velocity relative to the liner is
  // v + w x r - (V + W z x (p - (P0 + V t))); the law takes the ball's v, w of the half step
  // before the force time t and the liner's velocity at t (physics.md#contact-kinematics).
  const Vec3 x0(0.1, -0.2, radius - 1e-4), v0(0.3, 0.1, -0.05), w0(40.0, -60.0, 10.0);
  const Vec3 V(0.2, -0.1, 0.0), P0(-0.2, 0.3, 0.0);
  const double W = 3.0, dt = 1e-6;
  Scenario s = scenario(floor_scene(x0, v0, w0, 0.75, 0.0, dt, "[{type: archard}, {type: sliding_energy}]",
                                    ", motion: {axis: [0, 0, 1], point: [-0.2, 0.3, 0], omega: 3, velocity: [0.2, -0.1, 0]}"));
  Simulation sim(s, registry(), test_support::scratch_dir("wear_moving_liner"));
  const Vec3 n(0, 0, -1);  // from the ball to the floor, which stays in z = 0: it moves in its plane
  double archard = 0.0, sliding = 0.0;
  int sliding_steps = 0;
  for (int step = 0; step < 5; ++step) {
    const Vec3 x = sim.scene().spheres.x[0], v = sim.scene().spheres.v[0], w = sim.scene().spheres.w[0];
    const double t = sim.scene().time;
    sim.step();
    const ContactList& c = sim.contacts();
    REQUIRE(c.size() == 1);
    const Vec3 r = (radius - 0.5 * (radius - x.z())) * n;
    const Vec3 surface = V + (W * Vec3::UnitZ()).cross(x + r - (P0 + V * t));
    const Vec3 v_c = v + w.cross(r) - surface;
    const double v_n = n.dot(v_c);
    const Vec3 v_t = v_c - v_n * n;
    // the liner's motion and the spin each change v_t by far more than the tolerances below
    REQUIRE(surface.norm() > 0.5 * v_t.norm());
    REQUIRE(w.cross(r).norm() > 0.2 * v_t.norm());
    const WearInputs in = wear_inputs(sim.scene(), c, 0);  // what the wear models read
    INFO("step " << step << ": v_t " << in.v_t.transpose() << ", expected " << v_t.transpose());
    CHECK(in.v_n == Approx(v_n).epsilon(1e-12));
    CHECK((in.v_t - v_t).norm() < 1e-12 * v_t.norm());
    const double f_n = std::abs(n.dot(c.force[0]));
    archard += f_n * v_t.norm() * dt;
    if (c.sliding[0]) sliding += (c.force[0] - n.dot(c.force[0]) * n).dot(v_t) * dt, ++sliding_steps;
  }
  REQUIRE(sliding_steps > 0);  // it slides: the liner drags it
  const auto sum = totals(sim);
  CHECK(sum.at("archard") == Approx(archard).epsilon(1e-12));
  CHECK(sum.at("sliding_energy") == Approx(sliding).epsilon(1e-12));
}

TEST_CASE("over a tumbling drum, normal damping and sliding wear on the liner match the ledger's ball-liner dissipation",
          "[physics][wear]") {
  Scenario s = load_scenario(test_support::source_dir / "scenarios/examples/drum.yaml",
                             {"time.end=0.6", "recorders=[]",
                              "wear=[{type: normal_damping_energy, meshes: shell}, {type: sliding_energy}]"},
                             registry());
  Simulation sim(s, registry(), test_support::scratch_dir("wear_drum"));
  sim.enable_energy();
  // The sliding energy by its definition, F_t . v_t dt over the sliding ball-liner contacts, with
  // v_t recomputed here from the scene at the law's time level: each ball's v and w before the
  // step (the half step t - dt/2) at the contact point, less the turning shell's surface velocity
  // at that point at the force time t, from its rigid motion. Only the contact geometry and the
  // forces are taken from the run.
  double sliding_by_hand = 0.0;
  std::vector<Vec3> x(sim.scene().spheres.size()), v(x.size()), w(x.size());  // by sphere id
  for (std::int64_t step = 0; step < s.time.steps(); ++step) {
    const Spheres& before = sim.scene().spheres;
    for (std::size_t i = 0; i < before.size(); ++i) {
      x[before.id[i]] = before.x[i];
      v[before.id[i]] = before.v[i];
      w[before.id[i]] = before.w[i];
    }
    const double t = sim.scene().time;
    sim.step();  // reorders the spheres, if at all, before it lists the contacts: index by id after it
    const ContactList& c = sim.contacts();
    const Spheres& after = sim.scene().spheres;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.kind[k] != ContactKind::sphere_facet || !c.sliding[k]) continue;
      const int id = after.id[c.a[k]];
      const Kinematics& shell = sim.scene().meshes[c.body[k]].motion;
      const Vec3 p = c.point[k];
      const Vec3 surface = shell.velocity + (shell.omega * shell.axis).cross(p - (shell.point + shell.velocity * t));
      const Vec3 v_c = v[id] + w[id].cross(p - x[id]) - surface;
      const Vec3& n = c.normal[k];
      const Vec3 v_t = v_c - n.dot(v_c) * n;
      const Vec3 f_t = c.force[k] - n.dot(c.force[k]) * n;
      sliding_by_hand += f_t.dot(v_t) * sim.step_context().dt;
    }
  }
  const auto sum = totals(sim);
  const PowerTerms& liner = sim.energy().mesh_work;
  INFO("normal: wear " << sum.at("normal_damping_energy") << " J, ledger " << liner.normal << " J; sliding: wear "
                       << sum.at("sliding_energy") << " J, by hand " << sliding_by_hand << " J, ledger "
                       << liner.sliding << " J");
  CHECK(liner.sliding > 0.01 * sim.energy().work.dissipation());
  // the same cn v_n^2 at the same velocities: equal but for the order of the sums
  CHECK(sum.at("normal_damping_energy") == Approx(liner.normal).epsilon(1e-9));
  // the wear measure takes the law's half-step velocities (physics.md#wear-measures): what the
  // hand sum gives, but for rounding and the order of the sums
  CHECK(sum.at("sliding_energy") == Approx(sliding_by_hand).epsilon(1e-9));
  // the ledger books sliding with the velocity at the forces' time: close
  CHECK(sum.at("sliding_energy") == Approx(liner.sliding).epsilon(0.03));
}
