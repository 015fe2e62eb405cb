// Contact kinematics on request (docs/physics.md#contact-kinematics): the law's relative velocity
// at the contact point, damper forces and clamped flag, filled only when a plugin asks; facet
// shares likewise.
#include "physics_support.hpp"

#include <millsim/wear_kit.hpp>
#include <wear/normal_damping_energy/normal_damping_energy_formula.hpp>

#include <catch2/catch.hpp>

using namespace physics;

namespace {

constexpr double kn_ = 1e5, kt_ = 8e4, cn_ = 7.0, ct_ = 3.0;

/// A sphere pressed 0.1 mm into a floor (a plane, or a one-facet mesh), moving and spinning.
std::string floor_scene(const Vec3& v, const Vec3& w, const std::string& floor, const std::string& wear) {
  return test_plugins_block() + R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: 1.0e-6, end: 1.0}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0.001, 0.002, 0.0074]],
     velocities: [[)" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + R"(]],
     angular_velocities: [[)" + num(w.x()) + ", " + num(w.y()) + ", " + num(w.z()) + R"(]]}
  - )" + floor + R"(
contact: {type: linear_spring_slider_damper, kn: )" + num(kn_) + ", kt: " + num(kt_) + ", cn: " + num(cn_) +
         ", ct: " + num(ct_) + R"(, mu: 100}
wear: )" + wear + "\n";
}

const std::string plane = "{type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}";
const std::string facet =
    "{type: mesh, material: steel, vertices: [[-0.1, -0.1, 0], [0.1, -0.1, 0], [0, 0.1, 0]], triangles: [[0, 1, 2]]}";

}  // namespace

TEST_CASE("a plugin that asks for contact kinematics gets the law's velocities and damper forces", "[physics]") {
  for (const double vz : {-0.2, 2.0}) {  // approaching; leaving fast enough for the clamp
    const Vec3 v0(0.3, 0.1, vz), w0(1.0, -2.0, 3.0);
    Scenario s = scenario(floor_scene(v0, w0, plane, "[{type: test_kinematics}]"));
    Simulation sim(s, registry(), test_support::scratch_dir("kinematics"));
    sim.step();  // the first step kicks half a step: the velocities are v(dt/2) after it
    // the second step's forces use the half-step velocities v(dt/2), w(dt/2): the law's time level
    const Vec3 x = sim.scene().spheres.x[0], v = sim.scene().spheres.v[0], w = sim.scene().spheres.w[0];
    if (vz < 0.0) REQUIRE((v - v0).norm() > 1e-4);  // the half kick changed it measurably (not while clamped)
    sim.step();
    const ContactList& c = sim.contacts();
    REQUIRE(c.size() == 1);
    REQUIRE(c.normal_velocity.size() == 1);
    const Vec3 n(0, 0, -1);  // from the sphere to the floor
    const double overlap = 0.0075 - x.z();
    const Vec3 branch = (0.0075 - 0.5 * overlap) * n;
    const Vec3 v_c = v + w.cross(branch);
    const double v_n = n.dot(v_c);
    const Vec3 v_t = v_c - v_n * n;
    INFO("v_z " << vz << ": v_n " << c.normal_velocity[0] << " expected " << v_n);
    CHECK(c.normal_velocity[0] == Approx(v_n).epsilon(1e-12));
    CHECK((c.tangential_velocity[0] - v_t).norm() < 1e-12 * v_t.norm());
    CHECK(c.normal_damper[0] == Approx(cn_ * v_n).epsilon(1e-12));
    CHECK((c.tangential_damper[0] - ct_ * v_t).norm() < 1e-12 * ct_ * v_t.norm());
    CHECK(static_cast<bool>(c.clamped[0]) == (kn_ * overlap + cn_ * v_n < 0.0));
    CHECK(static_cast<bool>(c.clamped[0]) == (vz > 0.0));
    // consistent with the forces the law applied: the tangential force is spring + damper, or
    // nothing while the normal force is clamped (no friction without a normal force)
    if (c.clamped[0]) CHECK((c.force[0] - n.dot(c.force[0]) * n).norm() == 0.0);
  }
}

TEST_CASE("without a plugin asking, no kinematics and no facet shares are computed", "[physics]") {
  const Vec3 v(0.3, 0.1, -0.2), w(1.0, -2.0, 3.0);
  struct Case {
    std::string wear;
    bool kinematics, shares;
  };
  for (const Case& k : {Case{"[]", false, false}, Case{"[{type: test_kinematics}]", true, false},
                        Case{"[{type: test_wear}]", false, true}}) {
    Scenario s = scenario(floor_scene(v, w, facet, k.wear));
    Simulation sim(s, registry(), test_support::scratch_dir("kinematics_off"));
    sim.step();
    const ContactList& c = sim.contacts();
    INFO("wear " << k.wear);
    REQUIRE(c.size() == 1);
    CHECK(c.normal_velocity.size() == (k.kinematics ? 1u : 0u));
    CHECK(c.share_facet.size() == (k.shares ? 1u : 0u));
    CHECK(c.force[0].z() < 0.0);  // the same contact either way: the floor pushed down
  }
}

TEST_CASE("normal damping wear read from a run's contacts is the ledger's normal damping power", "[physics]") {
  const Vec3 v(0.3, 0.1, -0.2), w(1.0, -2.0, 3.0);
  Scenario s = scenario(floor_scene(v, w, facet, "[{type: test_kinematics}]"));
  Simulation sim(s, registry(), test_support::scratch_dir("kinematics_wear"));
  sim.enable_energy();
  for (int step = 0; step < 3; ++step) {
    sim.step();
    const ContactList& c = sim.contacts();
    REQUIRE(c.size() == 1);
    const WearInputs in = wear_inputs(sim.scene(), c, 0);
    CHECK(in.is_new == (step == 0));
    CHECK(in.normal_force == Approx(-c.force[0].z()).epsilon(1e-12));
    CHECK(millsim_wear_normal_damping_energy::normal_damping_energy(in, 1e-6) / 1e-6 == Approx(c.power_normal[0]).epsilon(1e-12));
  }
}
