#pragma once
/// Pieces every contact law of docs/physics.md#contact-laws's family shares, inline for the per-contact loop:
/// relative kinematics at the contact point, the rotated tangential spring history, the Coulomb
/// limit on the total tangential force, energy terms, and forces and torques on both bodies.
#include <millsim/contacts.hpp>
#include <millsim/plugin.hpp>
#include <millsim/scene.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace millsim {

/// Relative motion at contact k: velocity of body a relative to body b at the contact point.
struct PairKinematics {
  Vec3 c1, c2;     ///< branch vectors from the centres (c2 only moves a boundary's point)
  Vec3 w2;         ///< angular velocity of body b
  double v_n;      ///< normal velocity, > 0 while approaching
  Vec3 v_t;        ///< tangential velocity
  double m_eff;    ///< m1 m2 / (m1 + m2), or m for a boundary
  double r_eff;    ///< r1 r2 / (r1 + r2), or r for a boundary
  bool tangential; ///< false against a boundary flagged no_tangential
};

MILLSIM_HOT_INLINE PairKinematics pair_kinematics(const Scene& scene, const ContactList& c, std::size_t k, double time) {
  const Spheres& s = scene.spheres;
  const int i = c.a[k];
  PairKinematics p{c.point[k] - s.x[i], Vec3::Zero(), Vec3::Zero(), 0.0, Vec3::Zero(), s.m[i], s.r[i], true};
  Vec3 v2 = Vec3::Zero();
  switch (c.kind[k]) {
    case ContactKind::sphere_sphere: {
      const int j = c.b[k];
      p.c2 = c.point[k] - (s.x[j] + c.shift[k]);
      v2 = s.v[j];
      p.w2 = s.w[j];
      p.m_eff = s.m[i] * s.m[j] / (s.m[i] + s.m[j]);
      p.r_eff = s.r[i] * s.r[j] / (s.r[i] + s.r[j]);
      break;
    }
    case ContactKind::sphere_facet: {
      const Mesh& mesh = scene.meshes[c.body[k]];
      v2 = mesh.motion.velocity_at(c.point[k] - c.shift[k], time);
      p.w2 = mesh.motion.angular_velocity();
      p.tangential = !mesh.no_tangential;
      break;
    }
    case ContactKind::sphere_plane: {
      const Plane& plane = scene.planes[c.b[k]];
      v2 = plane.motion.velocity_at(c.point[k], time);
      p.w2 = plane.motion.angular_velocity();
      p.tangential = !plane.no_tangential;
      break;
    }
  }
  const Vec3 v_contact = (s.v[i] + s.w[i].cross(p.c1)) - (v2 + p.w2.cross(p.c2));
  p.v_n = c.normal[k].dot(v_contact);
  p.v_t = v_contact - p.v_n * c.normal[k];
  return p;
}

/// The tangential spring F_s kept per contact, with the normal it was last stored in: a law
/// declares its history columns once, then binds them to the contact list at the start of each
/// compute() and works through the bound columns.
class TangentialSpring {
 public:
  /// The columns' addresses for one compute() (the list is not resized meanwhile): held in
  /// registers or on the stack, where `c.history(column)[k]` would load three addresses per access
  /// and reload them after every byte the law stores (a byte store may alias anything).
  class Bound {
   public:
    /// The stored spring turned with the contact (docs/physics.md#contact-laws, as YADE's ScGeom): by the change of
    /// the normal since the last step, then by the pair's mean spin about the normal; kept in the
    /// tangent plane. Zero for a new contact.
    MILLSIM_HOT_INLINE Vec3 rotated(const ContactList& c, std::size_t k, const Vec3& w1, const Vec3& w2, double dt) const {
      if (c.is_new[k]) return Vec3::Zero();
      const Vec3& n = c.normal[k];
      Vec3 spring(spring_[0][k], spring_[1][k], spring_[2][k]);
      const Vec3 old_normal(normal_[0][k], normal_[1][k], normal_[2][k]);
      // Rodrigues' rotation taking old_normal to n: a = old x n (sin times axis), c = cos
      const Vec3 a = old_normal.cross(n);
      const double cosine = old_normal.dot(n);
      if (cosine > -0.999999) spring = cosine * spring + a.cross(spring) + a * (a.dot(spring) / (1.0 + cosine));
      // the pair's mean spin about the normal
      const double twist = 0.5 * dt * n.dot(w1 + w2);
      double sin_t, cos_t;
      if (std::abs(twist) < 1e-2) {  // the usual case: series exact to rounding (next terms < 1e-18)
        const double t2 = twist * twist;
        sin_t = twist * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0));
        cos_t = 1.0 - 0.5 * t2 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0));
      } else {
        sin_t = std::sin(twist);
        cos_t = std::cos(twist);
      }
      spring = cos_t * spring + sin_t * n.cross(spring) + (1.0 - cos_t) * n.dot(spring) * n;
      return spring - n.dot(spring) * n;
    }
    MILLSIM_HOT_INLINE void store(const ContactList& c, std::size_t k, const Vec3& spring) const {
      for (int d = 0; d < 3; ++d) {
        spring_[d][k] = spring[d];
        normal_[d][k] = c.normal[k][d];
      }
    }

   private:
    friend class TangentialSpring;
    double* spring_[3] = {};
    double* normal_[3] = {};
  };

  void declare(ContactList& contacts) {
    const char* names[6] = {"tangential_spring_x", "tangential_spring_y", "tangential_spring_z",
                            "normal_x",            "normal_y",            "normal_z"};
    for (int d = 0; d < 6; ++d) column_[d] = contacts.add_history_column(names[d]);
  }
  Bound bind(ContactList& contacts) const {
    Bound bound;
    for (int d = 0; d < 3; ++d) {
      bound.spring_[d] = contacts.history(column_[d]).data();
      bound.normal_[d] = contacts.history(column_[3 + d]).data();
    }
    return bound;
  }

 private:
  int column_[6] = {-1, -1, -1, -1, -1, -1};
};

/// Coulomb limit on the total tangential force (spring + damper): when it is exceeded the
/// contact slides, and force and spring are scaled by the same ratio. Returns whether it slides.
MILLSIM_HOT_INLINE bool coulomb_limit(Vec3& tangential_force, Vec3& spring, double limit) {
  const double magnitude2 = tangential_force.squaredNorm();  // no square root while sticking
  if (magnitude2 <= limit * limit) return false;
  const double magnitude = std::sqrt(magnitude2);
  const double ratio = magnitude > 0.0 ? limit / magnitude : 0.0;
  tangential_force *= ratio;
  spring *= ratio;
  return true;
}

/// Coulomb limit on the spring alone (LIGGGHTS' tangential history, YADE's viscoelastic law):
/// when |spring| exceeds the limit the contact slides and the spring is set to the limit along
/// itself; the caller adds its damper only while it sticks. Returns whether it slides.
MILLSIM_HOT_INLINE bool coulomb_limit_on_spring(Vec3& spring, double limit) {
  const double magnitude2 = spring.squaredNorm();
  if (magnitude2 <= limit * limit) return false;
  spring *= limit / std::sqrt(magnitude2);  // magnitude2 > limit^2 >= 0: no division by 0
  return true;
}

/// Normal energy terms of docs/physics.md#power-and-energy-bookkeeping: damper power while the force is not clamped, otherwise the
/// elastic energy released without pushing (clamp loss). `elastic` is the spring force.
MILLSIM_HOT_INLINE void book_normal_energy(ContactList& c, std::size_t k, double elastic, double damping, double v_n) {
  if (elastic + damping * v_n >= 0.0) c.power_normal[k] = damping * v_n * v_n;
  else c.power_clamp[k] = -elastic * v_n;
}

/// Stores contact k's kinematics (ContactList::with_kinematics): the law's relative velocity and
/// damper forces, and whether the normal force was clamped.
MILLSIM_HOT_INLINE void store_kinematics(ContactList& c, std::size_t k, const PairKinematics& p, double normal_damper,
                                         const Vec3& tangential_damper, bool clamped) {
  c.normal_velocity[k] = p.v_n;
  c.tangential_velocity[k] = p.v_t;
  c.normal_damper[k] = normal_damper;
  c.tangential_damper[k] = tangential_damper;
  c.clamped[k] = clamped;
}

/// Stores the total force on body b and the torques on both bodies (docs/physics.md#contact-laws signs).
MILLSIM_HOT_INLINE void store_force(ContactList& c, std::size_t k, const PairKinematics& p, double normal_force,
                        const Vec3& tangential_force) {
  const Vec3 force = normal_force * c.normal[k] + tangential_force;
  c.force[k] = force;
  c.torque_a[k] = -p.c1.cross(force);
  c.torque_b[k] = p.c2.cross(force);
}

/// The rebound of a head-on impact integrated as a run integrates it, reduced to the relative
/// normal motion: leapfrog with the forces at x(t) and the damper at v(t - dt/2), the bodies
/// approaching at `speed` and touching `phase` (0..1) of a step before the third force
/// evaluation (as two spheres released (2 + phase) dt * speed apart). `normal_force(overlap, v_n)`
/// is the law's normal force, clamped as in its compute(). Returns rebound over approach speed;
/// 0 if the bodies are still together after `max_steps`.
template <class NormalForce>
double normal_impact_restitution(NormalForce&& normal_force, double m_eff, double speed, double dt, double phase,
                                 std::int64_t max_steps) {
  double overlap = -(2.0 + phase) * speed * dt;
  double v_n = speed;  // approach velocity at the half step before the force
  bool touched = false;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    const bool touching = overlap > 0.0;
    if (touched && !touching) return -v_n / speed;
    touched = touched || touching;
    if (touching) v_n -= normal_force(overlap, v_n) / m_eff * dt;
    overlap += v_n * dt;
  }
  return 0.0;
}

}  // namespace millsim
