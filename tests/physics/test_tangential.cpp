// The tangential response of the contact laws (docs/physics.md, "Contact laws"):
// (a) the stored tangential spring of a pair in rigid rotation - the normal turning across
//     itself, a twist about the normal, both at once - keeps its magnitude and turns with the
//     pair (both bundled laws share the kit's TangentialSpring);
// (b) Hertz-Mindlin's oblique impact of a sphere on a flat wall: in gross sliding against the
//     impulse solution, in the sticking / partial-slip regime against the published benchmark
//     of Chung & Ooi (2011), Test 4 (tests/physics/data/chung_ooi_2011_test4_rebound_angle.csv).
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace physics;

namespace {

// ---------------------------------------------------------------------------------------------
// (a) The tangential spring under a rotating normal and a twist
// ---------------------------------------------------------------------------------------------

constexpr double pair_dt = 1e-6;
constexpr double pair_overlap = 1e-4;   ///< held constant: the pair moves as one rigid body
constexpr int load_steps = 50;          ///< steps that load the spring before the pair turns
constexpr int quarter_turn_steps = 4000;
/// Velocity of ball b past ball a while the spring is loaded (perpendicular to the normal x):
/// v_t = -u, so F_s = -load_steps k_t dt u, with a component in the plane the normal turns in
/// across z (y) and one along that axis (z).
const Vec3 sliding_velocity = 0.02 * Vec3(0.0, 0.6, 0.8);

/// The stored tangential spring of contact k, from the history columns TangentialSpring declares.
Vec3 stored_spring(const ContactList& c, std::size_t k) {
  const int x = c.history_column("tangential_spring_x");
  const int y = c.history_column("tangential_spring_y");
  const int z = c.history_column("tangential_spring_z");
  REQUIRE(x >= 0);
  REQUIRE(y >= 0);
  REQUIRE(z >= 0);
  return Vec3(c.history(x)[k], c.history(y)[k], c.history(z)[k]);
}

/// A contact law for the pair, without dampers (the tangential force is the spring alone) and
/// with mu = 1000 (it never slides), and the tangential stiffness it must have at the pair's
/// overlap.
struct PairLaw {
  const char* name;
  std::string block;            ///< the scenario's `contact` block
  double tangential_stiffness;  ///< N/m: the spring grows by this times v_t dt a step
};

std::vector<PairLaw> pair_laws() {
  const double e_modulus = 1e8, nu = 0.3;
  // Mindlin, two identical materials: G* = E / (4 (1 + nu) (2 - nu)), S_t = 8 G* sqrt(R* dx),
  // R* = r / 2 for two equal balls. A law with another tangential stiffness fails the load check.
  const double g_star = e_modulus / (4.0 * (1.0 + nu) * (2.0 - nu));
  return {{"linear_spring_slider_damper", "{type: linear_spring_slider_damper, kn: " + num(kn) + ", cn: 0, mu: 1000}",
           kn},  // kt defaults to kn
          {"hertz_mindlin",
           "{type: hertz_mindlin, youngs_modulus: " + num(e_modulus) + ", poisson_ratio: " + num(nu) +
               ", restitution: 1, mu: 1000}",  // e = 1: no dampers
           8.0 * g_star * std::sqrt(0.5 * radius * pair_overlap)}};
}

std::string point_text(const Vec3& p) { return "[" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "]"; }

/// Two 15 mm steel balls overlapping by 0.1 mm, at first along x about `centre`, whose motion is
/// prescribed: positions, velocities and spins are set before every step, so that the law sees
/// exactly the kinematics given, and what it stores is its own doing. No gravity.
struct RigidPair {
  Vec3 centre = Vec3(0.1, 0.05, 0.02);
  double half = radius - 0.5 * pair_overlap;  ///< half the distance between the centres
  Scenario scenario;
  Simulation sim;

  explicit RigidPair(const std::string& law)
      : scenario(physics::scenario(yaml(law))), sim(scenario, registry(), test_support::scratch_dir("rigid_pair")) {}

  std::string yaml(const std::string& law) const {
    return R"(
materials: {steel: {density: 7640}}
gravity: [0, 0, 0]
time: {dt: )" + num(pair_dt) + R"(, end: 1.0}
checks: {max_speed: 1000}
bodies:
  - {type: spheres, material: steel, radius: )" +
           num(radius) + ", positions: [" + point_text(centre - half * Vec3::UnitX()) + ", " +
           point_text(centre + half * Vec3::UnitX()) + R"(]}
contact: )" + law + "\n";
  }

  /// Loads the spring: the pair held along x, ball b moving past ball a at `u` (perpendicular to
  /// the normal), no spins, for `steps` steps. Returns the stored spring.
  Vec3 load(const Vec3& u, int steps) {
    for (int k = 0; k < steps; ++k) {
      Spheres& s = sim.scene().spheres;
      s.x[0] = centre - half * Vec3::UnitX();
      s.x[1] = centre + half * Vec3::UnitX();
      s.v[0].setZero();
      s.v[1] = u;
      s.w[0].setZero();
      s.w[1].setZero();
      sim.step();
      REQUIRE(sim.contacts().size() == 1);
    }
    return stored_spring(sim.contacts(), 0);
  }

  /// One step with the pair turned by `rotation` about the centre from its placement along x,
  /// moving as a rigid body of angular velocity `spin` (v = spin x (x - centre)); the balls spin
  /// at spin_a and spin_b (both `spin` for a rigid motion).
  void rigid_step(const Eigen::Matrix3d& rotation, const Vec3& spin, const Vec3& spin_a, const Vec3& spin_b) {
    Spheres& s = sim.scene().spheres;
    s.x[0] = centre + rotation * Vec3(-half, 0.0, 0.0);
    s.x[1] = centre + rotation * Vec3(half, 0.0, 0.0);
    for (int i = 0; i < 2; ++i) s.v[i] = spin.cross(s.x[i] - centre);
    s.w[0] = spin_a;
    s.w[1] = spin_b;
    sim.step();
  }
};

/// Worst deviations over a turn, relative to the loaded spring's magnitude |F_s0|.
struct SpringTrack {
  double direction = 0.0;  ///< |F_s - R F_s0| / |F_s0|, R the pair's rotation so far
  double magnitude = 0.0;  ///< | |F_s| / |F_s0| - 1 |
  double off_plane = 0.0;  ///< |n . F_s| / |F_s0|
  double force = 0.0;      ///< |F_t - F_s| / |F_s0|, F_t the contact force's tangential part
  double normal = 0.0;     ///< |n - R x|: the contact normal turned as prescribed
  int sliding = 0;         ///< steps flagged sliding
  Vec3 last_normal = Vec3::Zero();
  Vec3 last_spring = Vec3::Zero();
};

std::ostream& operator<<(std::ostream& out, const SpringTrack& t) {
  return out << "worst direction error " << t.direction << ", magnitude error " << t.magnitude << ", off the plane "
             << t.off_plane << ", force - spring " << t.force << ", normal error " << t.normal << ", sliding steps "
             << t.sliding;
}

/// Turns the loaded pair a quarter turn about the unit `axis` through its centre, in `steps`
/// steps: before step k it stands at phi_k = (k + 1) omega dt, so that each step's motion from
/// the previous placement is the rotation by omega dt that its velocities and spins describe
/// (the first from the placement the spring was loaded in). The balls spin at spin_a_factor and
/// spin_b_factor times the pair's angular velocity omega axis (1, 1: rigid). The stored spring
/// must be the loaded one turned with the pair, R(axis, phi_k) F_s0.
SpringTrack turn(RigidPair& pair, const Vec3& loaded, const Vec3& axis, int steps, double spin_a_factor = 1.0,
                 double spin_b_factor = 1.0) {
  const double omega = 0.5 * std::numbers::pi / (steps * pair_dt);
  const Vec3 spin = omega * axis;
  const double scale = loaded.norm();
  SpringTrack t;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Matrix3d rotation = Eigen::AngleAxisd((k + 1) * omega * pair_dt, axis).toRotationMatrix();
    pair.rigid_step(rotation, spin, spin_a_factor * spin, spin_b_factor * spin);
    const ContactList& c = pair.sim.contacts();
    REQUIRE(c.size() == 1);
    const Vec3 n = c.normal[0];
    const Vec3 spring = stored_spring(c, 0);
    const Vec3 expected = rotation * loaded;
    const Vec3 tangential_force = c.force[0] - n.dot(c.force[0]) * n;
    t.direction = std::max(t.direction, (spring - expected).norm() / scale);
    t.magnitude = std::max(t.magnitude, std::abs(spring.norm() / scale - 1.0));
    t.off_plane = std::max(t.off_plane, std::abs(n.dot(spring)) / scale);
    t.force = std::max(t.force, (tangential_force - spring).norm() / scale);
    t.normal = std::max(t.normal, (n - rotation * Vec3::UnitX()).norm());
    t.sliding += c.sliding[0];
    t.last_normal = n;
    t.last_spring = spring;
  }
  return t;
}

/// Loads the pair's spring and checks it against the law's tangential stiffness.
Vec3 load_and_check(RigidPair& pair, const PairLaw& law) {
  const Vec3 loaded = pair.load(sliding_velocity, load_steps);
  const Vec3 expected = -load_steps * law.tangential_stiffness * pair_dt * sliding_velocity;
  INFO("loaded spring " << loaded.transpose() << ", expected " << expected.transpose());
  REQUIRE((loaded - expected).norm() < 1e-10 * expected.norm());
  return loaded;
}

}  // namespace

// Rigid rotation about z through the pair's centre: the normal turns from x to y in the plane
// z = 0, the spins have no component along it (no twist). Each step the kit turns the stored
// spring by the rotation taking the previous normal to the current one - here exactly the
// pair's rotation by omega dt - and v_t is zero, so the spring must follow the pair to rounding.
// Breaking it: without that rotation (only the projection onto the new tangent plane) the
// in-plane part shrinks by cos(omega dt) a step, 1.1e-4 of |F_s| over this quarter turn; a
// first-order rotation (F_s += a x F_s) grows it; a rotation the wrong way turns it backwards.
// All fail the 1e-9 bounds, which leave rounding (some 1e-13) a wide margin.
TEST_CASE("tangential spring: a pair turning rigidly across its normal keeps its spring and turns it along",
          "[physics][tangential]") {
  for (const PairLaw& law : pair_laws()) {
    INFO(law.name);
    RigidPair pair(law.block);
    const Vec3 loaded = load_and_check(pair, law);
    const SpringTrack t = turn(pair, loaded, Vec3::UnitZ(), quarter_turn_steps);
    INFO(t);
    REQUIRE(t.normal < 1e-12);
    REQUIRE(t.last_normal.dot(Vec3::UnitY()) > 1.0 - 1e-12);  // a quarter turn: the normal went from x to y
    CHECK(t.magnitude < 1e-9);
    CHECK(t.direction < 1e-9);
    CHECK(t.off_plane < 1e-12);
    CHECK(t.force < 1e-9);  // no damper, no sliding: the tangential force is the stored spring
    CHECK(t.sliding == 0);
  }
}

// Rigid rotation about the normal itself: the centres and the contact point lie on the axis, so
// v_t = 0 and the normal stays x; only the twist acts, dt n . (w_a + w_b) / 2 a step, and the
// spring must turn about n with the pair. With ball a alone spinning at twice the rate the mean
// spin is the same, and so must be the spring's turn (the law's convention, as YADE's). The fast
// twist (0.0157 rad a step) takes the kit's sin/cos branch instead of its series.
// Breaking it: no twist leaves the spring a quarter turn behind (|error| = sqrt(2) |F_s|); the
// sum of the spins instead of their mean doubles the rate; one ball's spin or the relative spin
// fails the second case.
TEST_CASE("tangential spring: a twist turns it about the normal at the mean spin of the pair",
          "[physics][tangential]") {
  struct Twist {
    const char* what;
    int steps;
    double spin_a, spin_b;  ///< the balls' spins as multiples of the pair's angular velocity
  };
  const Twist twists[] = {{"rigid twist, both balls spinning with the pair", quarter_turn_steps, 1.0, 1.0},
                          {"only ball a spinning, at twice the rate: the same mean spin", quarter_turn_steps, 2.0, 0.0},
                          {"a fast rigid twist, 0.0157 rad a step", 100, 1.0, 1.0}};
  for (const PairLaw& law : pair_laws()) {
    for (const Twist& twist : twists) {
      INFO(law.name << ": " << twist.what);
      RigidPair pair(law.block);
      const Vec3 loaded = load_and_check(pair, law);
      const SpringTrack t = turn(pair, loaded, Vec3::UnitX(), twist.steps, twist.spin_a, twist.spin_b);
      INFO(t);
      REQUIRE(t.normal < 1e-12);  // the normal stays x
      CHECK(t.magnitude < 1e-9);
      CHECK(t.direction < 1e-9);
      CHECK(t.off_plane < 1e-12);
      CHECK(t.force < 1e-9);
      CHECK(t.sliding == 0);
      // after the quarter turn the spring is perpendicular to where it was loaded
      CHECK(std::abs(t.last_spring.dot(loaded)) < 1e-9 * loaded.squaredNorm());
    }
  }
}

// Rigid rotation about an oblique axis (0.48 of it along the normal): every step both turns the
// normal and twists. The kit composes the two as separate rotations, which agrees with the
// pair's rotation to second order in omega dt: the worst error is about 7.5e-9 of |F_s| at 4000
// steps a quarter turn and 3.0e-8 at 2000, while the magnitude is kept to rounding. Breaking it:
// without the swing to the new normal the error is 2.6e-5 at 4000 steps; without the twist or
// with a wrong rate it is of order one.
TEST_CASE("tangential spring: a pair turning about an oblique axis carries its spring along, at second order",
          "[physics][tangential]") {
  const Vec3 axis(0.48, 0.6, 0.64);  // a unit vector
  for (const PairLaw& law : pair_laws()) {
    INFO(law.name);
    double error[2] = {0.0, 0.0};
    for (int fine = 0; fine < 2; ++fine) {
      RigidPair pair(law.block);
      const Vec3 loaded = load_and_check(pair, law);
      const SpringTrack t = turn(pair, loaded, axis, fine ? quarter_turn_steps : quarter_turn_steps / 2);
      INFO(t);
      REQUIRE(t.normal < 1e-12);
      CHECK(t.magnitude < 1e-9);
      CHECK(t.off_plane < 1e-12);
      CHECK(t.force < 1e-9);
      CHECK(t.sliding == 0);
      error[fine] = t.direction;
    }
    INFO("worst direction error at 2000 and 4000 steps a quarter turn: " << error[0] << ", " << error[1]);
    CHECK(error[1] < 1e-7);
    CHECK(std::log2(error[0] / error[1]) == Approx(2.0).margin(0.25));
  }
}

// ---------------------------------------------------------------------------------------------
// (b) Hertz-Mindlin: oblique impact of an elastic sphere on a flat wall
// ---------------------------------------------------------------------------------------------

namespace {

// Chung & Ooi (2011), Test 4: a 5 mm aluminium oxide sphere at 3.9 m/s on a rigid flat wall,
// nu = 0.23, mu = 0.092, e = 0.98. hertz_mindlin takes one material for sphere and wall,
// E* = E / (2 (1 - nu^2)) and G* = E / (4 (1 + nu) (2 - nu)); with E = 2 x 380 GPa these are the
// rigid wall's E* = 380 GPa / (1 - nu^2) and G* = G / (2 - nu) exactly, so the law models that
// test's contact itself (stiffnesses and contact duration, not only their ratio).
constexpr double alumina_radius = 0.0025;
constexpr double alumina_density = 4000.0;
constexpr double alumina_nu = 0.23;
constexpr double alumina_law_modulus = 7.6e11;
constexpr double alumina_mu = 0.092;
constexpr double impact_speed = 3.9;
constexpr double impact_dt = 5e-9;  ///< 1200 to 2000 steps per contact; at 1e-8 the angles move by about 0.01 degrees

/// The sphere after an oblique impact on the wall z = 0, approaching along +x and -z.
struct Rebound {
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();  ///< after the impact
  double v_t0 = 0.0, v_n0 = 0.0;            ///< before it (tangential along x, normal speed)
  double m = 0.0, inertia = 0.0, max_overlap = 0.0;
  int contact_steps = 0, sliding_steps = 0;
  double restitution() const { return v.z() / v_n0; }
  /// The contact patch's rebound angle in degrees, atan((v_x - R w_y) / v_z): the patch's
  /// tangential velocity over the normal rebound velocity (the contact point is at -R z).
  double rebound_deg() const { return std::atan2(v.x() - alumina_radius * w.y(), v.z()) * 180.0 / std::numbers::pi; }
};

Rebound oblique_impact(double incidence_deg, double restitution) {
  const double incidence = incidence_deg * std::numbers::pi / 180.0;
  Rebound r;
  r.v_t0 = impact_speed * std::sin(incidence);
  r.v_n0 = impact_speed * std::cos(incidence);
  const double z0 = alumina_radius + 10.3 * impact_dt * r.v_n0;  // 10.3 steps of travel from the wall
  Scenario s = scenario(R"(
materials: {alumina: {density: )" + num(alumina_density) + R"(}}
gravity: [0, 0, 0]
time: {dt: )" + num(impact_dt) + R"(, end: 1.0e-3}
bodies:
  - {type: spheres, material: alumina, radius: )" + num(alumina_radius) + ", positions: [[0, 0, " + num(z0) +
                        "]], velocities: [[" + num(r.v_t0) + ", 0, " + num(-r.v_n0) + R"(]]}
  - {type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}
contact: {type: hertz_mindlin, youngs_modulus: )" + num(alumina_law_modulus) + ", poisson_ratio: " + num(alumina_nu) +
                        ", restitution: " + num(restitution) + ", mu: " + num(alumina_mu) + "}\n");
  Simulation sim(s, registry(), test_support::scratch_dir("hertz_oblique"));
  bool touched = false, separated = false;
  for (int k = 0; k < 200000 && !separated; ++k) {
    sim.step();
    const ContactList& c = sim.contacts();
    if (c.size() == 0) {
      separated = touched;
      continue;
    }
    REQUIRE(c.size() == 1);
    touched = true;
    ++r.contact_steps;
    r.sliding_steps += c.sliding[0];
    r.max_overlap = std::max(r.max_overlap, c.overlap[0]);
  }
  REQUIRE(separated);
  const Spheres& sp = sim.scene().spheres;
  r.v = sp.v[0];
  r.w = sp.w[0];
  r.m = sp.m[0];
  r.inertia = sp.inertia[0];
  return r;
}

/// (incidence, rebound) angle pairs of a CSV with '#' comment lines and one header line.
std::vector<std::pair<double, double>> read_angle_pairs(const std::filesystem::path& file) {
  std::ifstream in(file);
  INFO("reference data " << file);
  REQUIRE(in.is_open());
  std::vector<std::pair<double, double>> points;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {  // incidence_deg,rebound_deg
      header = true;
      continue;
    }
    const auto comma = line.find(',');
    REQUIRE(comma != std::string::npos);
    points.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  return points;
}

}  // namespace

// Gross sliding: at tan(incidence) >= 1 against mu = 0.092 the contact slides at every step
// (the tangential force is mu F_n throughout), so the impulses satisfy J_t = mu J_n step by step
// and, with e_n = v_n1 / v_n0 measured in the same run, v_t1 = v_t0 - mu (1 + e_n) v_n0 and
// w = mu J_n r / I = 5 mu (1 + e_n) v_n0 / (2 r) (lever arm between r - dx_max / 2 and r). e = 0.5
// makes the normal damper large: a Coulomb limit on the elastic force alone misses v_t1 by
// 9e-4 to 6e-3 of it; a limit on the spring alone (the damper added after) by 17 to 27 %; the
// 1e-9 bound leaves rounding room only. The tangential stiffness does not enter this result
// (the next case tests it).
TEST_CASE("Hertz-Mindlin: an oblique impact that slides throughout gives the impulse solution", "[physics][hertz]") {
  for (double incidence : {45.0, 60.0, 80.0}) {
    const Rebound r = oblique_impact(incidence, 0.5);
    const double e = r.restitution();
    INFO("incidence " << incidence << " degrees: e_n = " << e << ", v = " << r.v.transpose()
                      << ", w = " << r.w.transpose() << ", " << r.sliding_steps << " of " << r.contact_steps
                      << " steps sliding");
    REQUIRE(r.contact_steps > 1000);
    REQUIRE(e > 0.45);
    REQUIRE(e < 0.65);
    CHECK(r.sliding_steps == r.contact_steps);
    CHECK(r.v.x() == Approx(r.v_t0 - alumina_mu * (1.0 + e) * r.v_n0).epsilon(1e-9));
    const double spin_full_arm = alumina_mu * r.m * (1.0 + e) * r.v_n0 * alumina_radius / r.inertia;
    CHECK(r.w.y() <= spin_full_arm * (1.0 + 1e-12));
    CHECK(r.w.y() >= spin_full_arm * (1.0 - 0.5 * r.max_overlap / alumina_radius));
    CHECK(std::abs(r.v.y()) < 1e-15);
    CHECK(std::abs(r.w.x()) + std::abs(r.w.z()) < 1e-12);
  }
}

// Sticking and partial slip: Chung & Ooi's Test 4 (reference points, provenance and parameters
// in the CSV). Below about 28 degrees the contact sticks for part of the impact (here it slides
// throughout from the 30 degree point up, not at 25 degrees and below), and the rebound angle
// depends on the tangential stiffness against the normal one: the contact patch rebounds
// backwards between about 10 and 28 degrees, which a tangentially rigid contact cannot do.
// Tolerances: 2.5 degrees in that regime, where this incremental no-slip Mindlin spring (8 G*
// sqrt(R* dx), capped by Coulomb) differs from the reference by up to 1.7 degrees (it has no
// micro-slip; Kratos' Hertz law differs by 1.5 degrees in its committed Test 4 results); 0.75
// degrees where it slides throughout (at most 0.35 found there: the digitising). Breaking it: S_t
// 25 % off (6 or 10 G* sqrt(R* dx)) moves a partial-slip angle by 3.6 and 3.9 degrees, a constant
// S_t (no sqrt(dx)) by 5.2, G* without the factor 1/2 of two materials (16 G*) by 7.3, a spring
// not scaled with the force when sliding by 9.4 degrees: all fail. A stiffness 12 % off moves them
// by 2.0 to 2.8 degrees, at the resolution of this benchmark; the stiffness itself is checked
// exactly by the pair tests above (load_and_check).
TEST_CASE("Hertz-Mindlin: the rebound angle against the incidence angle follows Chung and Ooi 2011 Test 4",
          "[physics][hertz]") {
  const auto reference = read_angle_pairs(test_support::source_dir / "tests" / "physics" / "data" /
                                          "chung_ooi_2011_test4_rebound_angle.csv");
  REQUIRE(reference.size() == 13);
  DataFile data("hertz_oblique_rebound.csv", "incidence_deg,rebound_deg,reference_deg,sliding_steps,contact_steps");
  int partial_slip = 0;
  for (const auto& [incidence, expected] : reference) {
    const Rebound r = oblique_impact(incidence, 0.98);
    const double angle = r.rebound_deg();
    const bool slides_throughout = r.sliding_steps == r.contact_steps;
    INFO("incidence " << incidence << " degrees: rebound " << angle << ", reference " << expected << ", e_n "
                      << r.restitution() << ", " << r.sliding_steps << " of " << r.contact_steps << " steps sliding");
    data.row(incidence, angle, expected, r.sliding_steps, r.contact_steps);
    if (incidence < 27.5) {
      ++partial_slip;
      CHECK_FALSE(slides_throughout);
      CHECK(std::abs(angle - expected) < 2.5);
      if (incidence > 12.0) CHECK(angle < 0.0);  // the patch rebounds backwards: tangential compliance
    } else {
      CHECK(slides_throughout);
      CHECK(std::abs(angle - expected) < 0.75);
    }
  }
  CHECK(partial_slip == 5);  // the regime the stiffness decides is sampled
}
