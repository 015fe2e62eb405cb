// Contact law `linear_spring_slider_damper` (SPEC 1.1): linear normal spring and damper without
// attraction, incremental tangential spring rotated with the contact, tangential damper, and a
// Coulomb limit on the total tangential force.
#include <millsim/contact_law_kit.hpp>
#include <millsim/plugin.hpp>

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

  void declare_history(ContactList& contacts) override { spring_.declare(contacts); }

  void compute(const Scene& scene, ContactList& c, const StepContext& step) override {
    const Spheres& s = scene.spheres;
    const double dt = step.dt;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const PairKinematics p = pair_kinematics(scene, c, k, step.time);
      const double cn = per_contact_damping_ ? damping_from_restitution(restitution_, p.m_eff, kn_) : cn_;
      const double elastic = kn_ * c.overlap[k];
      const double normal_force = std::max(0.0, elastic + cn * p.v_n);  // no attraction
      Vec3 tangential_force = Vec3::Zero();
      if (p.tangential) {
        Vec3 spring = spring_.rotated(c, k, s.w[c.a[k]], p.w2, dt) + kt_ * dt * p.v_t;
        tangential_force = spring + (ct_given_ ? ct_ : cn) * p.v_t;
        c.sliding[k] = coulomb_limit(tangential_force, spring, mu_ * normal_force);
        spring_.store(c, k, spring);
        if (step.needs.energy) (c.sliding[k] ? c.power_sliding : c.power_tangential)[k] = tangential_force.dot(p.v_t);
      }
      if (step.needs.energy) book_normal_energy(c, k, elastic, cn, p.v_n);
      store_force(c, k, p, normal_force, tangential_force);
    }
  }

 private:
  double kn_ = 0.0, kt_ = 0.0, cn_ = 0.0, ct_ = 0.0, mu_ = 0.0;
  double restitution_ = 1.0;
  bool ct_given_ = false;
  bool per_contact_damping_ = false;
  TangentialSpring spring_;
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
