// The wear measures' increments (docs/physics.md#wear-measures) on scripted contacts, by hand:
// each built-in model's own formula (plugins/wear/<name>/<name>_formula.hpp).
#include <millsim/wear_kit.hpp>

#include <wear/archard/archard_formula.hpp>
#include <wear/excess_kinetic_energy/excess_kinetic_energy_formula.hpp>
#include <wear/finnie/finnie_formula.hpp>
#include <wear/normal_damping_energy/normal_damping_energy_formula.hpp>
#include <wear/sliding_energy/sliding_energy_formula.hpp>
#include <wear/tangential_damping_energy/tangential_damping_energy_formula.hpp>

#include <catch2/catch.hpp>

#include <numbers>

using namespace millsim;
using millsim_wear_archard::archard;
using millsim_wear_excess_kinetic_energy::excess_kinetic_energy;
using millsim_wear_finnie::finnie;
using millsim_wear_finnie::finnie_factor;
using millsim_wear_normal_damping_energy::normal_damping_energy;
using millsim_wear_sliding_energy::sliding_energy;
using millsim_wear_tangential_damping_energy::tangential_damping_energy;

namespace {

constexpr double dt = 1e-5, mass = 0.0135;

WearInputs contact(double v_n, const Vec3& v_t, bool is_new) {
  WearInputs w;
  w.v_n = v_n;
  w.v_t = v_t;
  w.is_new = is_new;
  w.mass = mass;
  return w;
}

double degrees(double a) { return a * std::numbers::pi / 180.0; }

}  // namespace

TEST_CASE("Finnie's angle factor: 0.2515 at 10 degrees, 0.3 at tan a = 1/3, 0.1667 at 45", "[wear]") {
  CHECK(finnie_factor(degrees(10.0)) == Approx(0.2515).margin(1e-4));  // 0.25156: the issue quotes 4 digits
  CHECK(finnie_factor(std::atan(1.0 / 3.0)) == Approx(0.3).margin(1e-12));
  CHECK(finnie_factor(std::atan(1.0 / 3.0) * (1 + 1e-9)) == Approx(0.3).margin(1e-8));  // continuous there
  CHECK(finnie_factor(degrees(45.0)) == Approx(1.0 / 6.0).epsilon(1e-12));
  CHECK(finnie_factor(degrees(90.0)) == Approx(0.0).margin(1e-12));  // head-on: no cutting
}

TEST_CASE("a normal impact: damping wear while not clamped, impact measures on the first step only", "[wear]") {
  WearInputs w = contact(2.0, Vec3::Zero(), true);
  w.normal_damper = 5.0 * 2.0;  // cn = 5 N s/m
  w.normal_force = 40.0;
  CHECK(normal_damping_energy(w, dt) == Approx(5.0 * 4.0 * dt));
  CHECK(archard(w, dt) == 0.0);
  CHECK(finnie(w) == Approx(0.0).margin(1e-18));
  CHECK(excess_kinetic_energy(w) == Approx(mass * 4.0));
  w.clamped = true;
  CHECK(normal_damping_energy(w, dt) == 0.0);
  w.is_new = false;
  CHECK(finnie(w) == 0.0);
  CHECK(excess_kinetic_energy(w) == 0.0);
  WearInputs slow = contact(0.05, Vec3::Zero(), true);
  CHECK(excess_kinetic_energy(slow) == 0.0);  // below 0.1 m/s
}

TEST_CASE("an oblique impact at 45 degrees: Finnie's f m |v|^2 and the normal part's m v_n^2", "[wear]") {
  const WearInputs w = contact(1.0, Vec3(1.0, 0.0, 0.0), true);
  CHECK(finnie(w) == Approx(mass * 2.0 / 6.0).epsilon(1e-12));
  CHECK(excess_kinetic_energy(w) == Approx(mass * 1.0));
}

TEST_CASE("a sliding contact wears by sliding energy and Archard, not by tangential damping", "[wear]") {
  WearInputs w = contact(0.0, Vec3(0.3, 0.0, 0.0), false);
  w.sliding = true;
  w.normal_force = 2.0;
  w.tangential_force = Vec3(0.6, 0.0, 0.0);  // mu F_n along v_t
  w.tangential_damper = Vec3(0.9, 0.0, 0.0);
  CHECK(sliding_energy(w, dt) == Approx(0.18 * dt));
  CHECK(archard(w, dt) == Approx(0.6 * dt));
  CHECK(tangential_damping_energy(w, dt) == 0.0);
}

TEST_CASE("a sticking (rolling) contact wears by tangential damping only of the tangential measures", "[wear]") {
  WearInputs w = contact(0.0, Vec3(0.01, -0.02, 0.0), false);
  w.normal_force = 3.0;
  w.tangential_damper = 3.0 * w.v_t;  // ct = 3 N s/m
  w.tangential_force = Vec3(0.5, 0.1, 0.0) + w.tangential_damper;  // spring + damper
  CHECK(tangential_damping_energy(w, dt) == Approx(3.0 * w.v_t.squaredNorm() * dt));
  CHECK(sliding_energy(w, dt) == 0.0);
  CHECK(archard(w, dt) == Approx(3.0 * w.v_t.norm() * dt));
}
