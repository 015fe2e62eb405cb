// Contact law `linear_spring_slider_damper` (SPEC 1.1): linear normal spring and damper without
// attraction, incremental tangential spring rotated with the contact, tangential damper, and a
// Coulomb limit on the total tangential force.
#include <millsim/plugin.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace millsim::plugins {

namespace {

/// Normal damping coefficient for restitution e and effective mass m_eff (SPEC 1.1).
double damping_from_restitution(double e, double m_eff, double kn) {
  const double log_e = std::log(e);
  return -2.0 * log_e * std::sqrt(m_eff * kn) / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

}  // namespace

class LinearSpringSliderDamper final : public ContactLaw {
 public:
  explicit LinearSpringSliderDamper(const PluginArgs& args) {
    const Params& p = args.params;
    kn_ = p.number("kn");
    kt_ = p.has("kt") ? p.number("kt") : kn_;
    mu_ = p.number("mu");
    if (p.has("restitution")) {
      restitution_ = p.number("restitution");
      per_contact_damping_ = p.string("damping_mass") == "per_contact";
      const auto& m = args.scene.spheres.m;
      const double lightest = m.empty() ? 0.0 : *std::min_element(m.begin(), m.end());
      cn_ = restitution_ >= 1.0 ? 0.0 : damping_from_restitution(restitution_, 0.5 * lightest, kn_);
    } else {
      cn_ = p.number("cn");
    }
    ct_given_ = p.has("ct");
    ct_ = ct_given_ ? p.number("ct") : cn_;
  }

  void declare_history(ContactList& contacts) override {
    spring_[0] = contacts.add_history_column("tangential_spring_x");
    spring_[1] = contacts.add_history_column("tangential_spring_y");
    spring_[2] = contacts.add_history_column("tangential_spring_z");
    previous_normal_[0] = contacts.add_history_column("normal_x");
    previous_normal_[1] = contacts.add_history_column("normal_y");
    previous_normal_[2] = contacts.add_history_column("normal_z");
  }

  void compute(const Scene& scene, ContactList& c, const StepContext& step) override {
    const Spheres& s = scene.spheres;
    const double dt = step.dt;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const int i = c.a[k];
      const Vec3& n = c.normal[k];
      const Vec3 c1 = c.point[k] - s.x[i];
      Vec3 v2 = Vec3::Zero(), w2 = Vec3::Zero(), c2 = Vec3::Zero();
      double m_eff = s.m[i];
      bool tangential = true;
      switch (c.kind[k]) {
        case ContactKind::sphere_sphere: {
          const int j = c.b[k];
          c2 = c.point[k] - (s.x[j] + c.shift[k]);
          v2 = s.v[j];
          w2 = s.w[j];
          m_eff = s.m[i] * s.m[j] / (s.m[i] + s.m[j]);
          break;
        }
        case ContactKind::sphere_facet: {
          const Mesh& mesh = scene.meshes[c.body[k]];
          v2 = mesh.motion.velocity_at(c.point[k] - c.shift[k], step.time);
          w2 = mesh.motion.angular_velocity();
          tangential = !mesh.no_tangential;
          break;
        }
        case ContactKind::sphere_plane: {
          const Plane& plane = scene.planes[c.b[k]];
          v2 = plane.motion.velocity_at(c.point[k], step.time);
          w2 = plane.motion.angular_velocity();
          tangential = !plane.no_tangential;
          break;
        }
      }
      const Vec3 v_contact = (s.v[i] + s.w[i].cross(c1)) - (v2 + w2.cross(c2));
      const double v_n = n.dot(v_contact);
      const Vec3 v_t = v_contact - v_n * n;
      const double cn = per_contact_damping_ ? damping_from_restitution(restitution_, m_eff, kn_) : cn_;
      const double unclamped = kn_ * c.overlap[k] + cn * v_n;
      const double normal_force = std::max(0.0, unclamped);  // no attraction

      Vec3 tangential_force = Vec3::Zero();
      if (tangential) {
        Vec3 spring = rotated_spring(c, k, n, s.w[i], w2, dt);
        spring += kt_ * dt * v_t;
        const double ct = ct_given_ ? ct_ : cn;
        tangential_force = spring + ct * v_t;
        const double limit = mu_ * normal_force;
        const double magnitude = tangential_force.norm();
        const bool sliding = magnitude > limit;
        if (sliding) {  // scale the total force and the spring alike
          const double ratio = magnitude > 0.0 ? limit / magnitude : 0.0;
          tangential_force *= ratio;
          spring *= ratio;
        }
        for (int d = 0; d < 3; ++d) c.history(spring_[d])[k] = spring[d];
        c.sliding[k] = sliding;
        if (step.needs.energy) (sliding ? c.power_sliding : c.power_tangential)[k] = tangential_force.dot(v_t);
      }
      if (step.needs.energy) {
        if (unclamped >= 0.0) c.power_normal[k] = cn * v_n * v_n;
        else c.power_clamp[k] = -kn_ * c.overlap[k] * v_n;  // the spring empties without pushing
      }
      for (int d = 0; d < 3; ++d) c.history(previous_normal_[d])[k] = n[d];

      const Vec3 force = normal_force * n + tangential_force;  // on body b
      c.force[k] = force;
      c.torque_a[k] = -c1.cross(force);
      c.torque_b[k] = c2.cross(force);
    }
  }

 private:
  /// The stored spring, turned with the contact: by the change of the normal since the last
  /// step, then by the pair's mean spin about the normal; finally kept in the tangent plane.
  Vec3 rotated_spring(const ContactList& c, std::size_t k, const Vec3& n, const Vec3& w1, const Vec3& w2,
                      double dt) const {
    if (c.is_new[k]) return Vec3::Zero();
    Vec3 spring(c.history(spring_[0])[k], c.history(spring_[1])[k], c.history(spring_[2])[k]);
    const Vec3 old_normal(c.history(previous_normal_[0])[k], c.history(previous_normal_[1])[k],
                          c.history(previous_normal_[2])[k]);
    spring = Eigen::Quaterniond::FromTwoVectors(old_normal, n) * spring;
    const double twist = 0.5 * dt * n.dot(w1 + w2);
    spring = Eigen::AngleAxisd(twist, n) * spring;
    return spring - n.dot(spring) * n;
  }

  double kn_ = 0.0, kt_ = 0.0, cn_ = 0.0, ct_ = 0.0, mu_ = 0.0;
  double restitution_ = 1.0;
  bool ct_given_ = false;
  bool per_contact_damping_ = false;
  int spring_[3] = {-1, -1, -1};
  int previous_normal_[3] = {-1, -1, -1};
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<LinearSpringSliderDamper>(args); }

void check(const Params& p, Diagnostics& diagnostics) {
  if (p.has("cn") == p.has("restitution"))
    diagnostics.add(p.location(p.has("cn") ? "cn" : "kn"), join_path(p.path(), p.has("cn") ? "cn" : "restitution"),
                    "give exactly one of cn (damping coefficient) or restitution");
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version,
      PluginKind::contact_law,
      "linear_spring_slider_damper",
      "linear spring-slider-damper (SPEC 1.1): kn dx + cn v_n without attraction, rotated tangential spring, "
      "Coulomb limit on spring + damper; pair (equivalent) values",
      {ParamSpec::number("kn", "N/m", "normal stiffness of a pair").positive(),
       ParamSpec::number("kt", "N/m", "tangential stiffness of a pair (default: kn)").with_default("null").non_negative(),
       ParamSpec::number("cn", "N s/m", "normal damping coefficient (or give restitution)").with_default("null").non_negative(),
       ParamSpec::number("restitution", "-", "nominal restitution coefficient e; cn from e (SPEC 1.1)")
           .with_default("null").above(0.0).at_most(1.0),
       ParamSpec::choice("damping_mass", {"lightest_sphere_pair", "per_contact"},
                         "m_eff for cn from e: half the lightest sphere's mass for every contact (the thesis' "
                         "convention), or each contact's own m_eff")
           .with_default("lightest_sphere_pair"),
       ParamSpec::number("ct", "N s/m", "tangential damping coefficient (default: equal to cn)").with_default("null").non_negative(),
       ParamSpec::number("mu", "-", "friction coefficient").non_negative()},
      &create,
      &check,
      false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
