#pragma once
/// Pieces wear-model plugins share: one contact's kinematics and forces as the wear measures read
/// them, and each measure's increment (docs/physics.md#wear-measures). The increments are the
/// source study's definitions, deliberately, also where they differ from the energy ledger's
/// power terms; every one is an energy (J; Archard's N m).
#include <millsim/contacts.hpp>
#include <millsim/scene.hpp>

#include <algorithm>
#include <cmath>

namespace millsim {

/// Contact k on this step, from a contact list with kinematics (Needs::contact_kinematics).
struct WearInputs {
  double v_n = 0.0;             ///< normal velocity of the ball relative to the other body, > 0 approaching
  Vec3 v_t = Vec3::Zero();      ///< tangential velocity, spin included
  double normal_damper = 0.0;   ///< cn v_n
  Vec3 tangential_damper = Vec3::Zero();  ///< ct v_t
  double normal_force = 0.0;    ///< |F_n|, after the no-attraction clamp
  Vec3 tangential_force = Vec3::Zero();   ///< F_t on the other body (spring + damper, after the Coulomb limit)
  bool clamped = false, sliding = false, is_new = false;
  double mass = 0.0;            ///< the ball's (body a)
};

inline WearInputs wear_inputs(const Scene& scene, const ContactList& c, std::size_t k) {
  WearInputs w;
  w.v_n = c.normal_velocity[k];
  w.v_t = c.tangential_velocity[k];
  w.normal_damper = c.normal_damper[k];
  w.tangential_damper = c.tangential_damper[k];
  const Vec3& n = c.normal[k];
  w.normal_force = std::abs(n.dot(c.force[k]));
  w.tangential_force = c.force[k] - n.dot(c.force[k]) * n;
  w.clamped = c.clamped[k] != 0;
  w.sliding = c.sliding[k] != 0;
  w.is_new = c.is_new[k] != 0;
  w.mass = scene.spheres.m[c.a[k]];
  return w;
}

namespace wear_increment {

/// cn v_n^2 dt while the normal force is not clamped.
inline double normal_damping_energy(const WearInputs& w, double dt) {
  return w.clamped ? 0.0 : w.normal_damper * w.v_n * dt;
}
/// F_d . v_t dt while not sliding, F_d = ct v_t the damper part only (not the ledger's F_t . v_t).
inline double tangential_damping_energy(const WearInputs& w, double dt) {
  return w.sliding ? 0.0 : w.tangential_damper.dot(w.v_t) * dt;
}
/// F_t . v_t dt while sliding.
inline double sliding_energy(const WearInputs& w, double dt) {
  return w.sliding ? w.tangential_force.dot(w.v_t) * dt : 0.0;
}
/// |F_n| |v_t| dt (N m).
inline double archard(const WearInputs& w, double dt) { return w.normal_force * w.v_t.norm() * dt; }

/// Finnie's angle factor for an impact at angle a to the surface (rad): cos^2(a) / 3 above
/// tan(a) = 1/3, sin(2a) - 3 sin^2(a) below (the two meet at 0.3).
inline double finnie_factor(double a) {
  const double s = std::sin(a), c = std::cos(a);
  return std::tan(a) > 1.0 / 3.0 ? c * c / 3.0 : std::sin(2.0 * a) - 3.0 * s * s;
}
/// On a contact's first step only: f(a) m |v|^2, v the ball's velocity relative to the surface at
/// the contact point, sin a = |v_n| / |v|.
inline double finnie(const WearInputs& w) {
  if (!w.is_new) return 0.0;
  const double speed2 = w.v_n * w.v_n + w.v_t.squaredNorm();
  if (!(speed2 > 0.0)) return 0.0;
  return finnie_factor(std::asin(std::min(1.0, std::abs(w.v_n) / std::sqrt(speed2)))) * w.mass * speed2;
}
/// On a contact's first step only: m v_n^2 if v_n > 0.1 m/s (no 1/2, nothing subtracted).
inline double excess_kinetic_energy(const WearInputs& w) {
  return w.is_new && w.v_n > 0.1 ? w.mass * w.v_n * w.v_n : 0.0;
}

}  // namespace wear_increment

}  // namespace millsim
