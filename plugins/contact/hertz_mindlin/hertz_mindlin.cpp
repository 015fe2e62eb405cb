// Contact law `hertz_mindlin` (docs/physics.md#contact-laws): Hertz normal force, Mindlin tangential stiffness,
// damping from restitution as EDEM documents it, the same no-attraction rule, rotated spring
// and Coulomb limit on the total tangential force as the linear law.
#include <millsim/contact_law_kit.hpp>
#include <millsim/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim::plugins {

namespace {

/// beta = ln e / sqrt(ln^2 e + pi^2) (negative; 0 for e = 1).
double beta_of(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// E* that gives a pair with mass m_eff and radius r_eff the same maximum overlap at speed v as
/// a linear spring kn: Hertz's dx_max = (15 m v^2 / (16 E* sqrt(R)))^(2/5), linear v sqrt(m / kn).
double equivalent_modulus(double kn, double m_eff, double r_eff, double v) {
  const double dx = v * std::sqrt(m_eff / kn);
  return 15.0 * m_eff * v * v / (16.0 * std::sqrt(r_eff) * std::pow(dx, 2.5));
}

/// The normal force of a contact (without attraction) and the parts the energy ledger books.
struct HertzNormal {
  double elastic, cn, force;
};
MILLSIM_HOT_INLINE HertzNormal hertz_normal(double e_star, double damping_factor, double root, double m_eff,
                                            double overlap, double v_n) {
  const double s_n = 2.0 * e_star * root;  // normal contact stiffness dF/ddx
  const double elastic = 4.0 / 3.0 * e_star * root * overlap;
  const double cn = damping_factor * std::sqrt(s_n * m_eff);
  return {elastic, cn, std::max(0.0, elastic + cn * v_n)};
}

}  // namespace

class HertzMindlin final : public ContactLaw, public TimestepData {
 public:
  explicit HertzMindlin(const PluginArgs& args) {
    const Params& p = args.params;
    const double nu = p.number("poisson_ratio");
    if (p.has("youngs_modulus")) {
      const double e_modulus = p.number("youngs_modulus");
      e_star_ = e_modulus / (2.0 * (1.0 - nu * nu));  // two identical materials
    } else {
      const auto& s = args.scene.spheres;
      const auto lightest = std::min_element(s.m.begin(), s.m.end()) - s.m.begin();
      const double m = s.m.empty() ? 1.0 : s.m[lightest], r = s.r.empty() ? 1.0 : s.r[lightest];
      e_star_ = equivalent_modulus(p.number("equivalent_kn"), 0.5 * m, 0.5 * r, p.number("design_speed"));
    }
    // G = E / (2 (1 + nu)); G* = G / (2 (2 - nu)) for two identical materials
    const double e_modulus = e_star_ * 2.0 * (1.0 - nu * nu);
    g_star_ = e_modulus / (2.0 * (1.0 + nu)) / (2.0 * (2.0 - nu));
    restitution_ = p.number("restitution");
    damping_factor_ = -2.0 * std::sqrt(5.0 / 6.0) * beta_of(restitution_);
    mu_ = p.number("mu");
  }

  void declare_history(ContactList& contacts) override { spring_.declare(contacts); }
  bool provides_kinematics() const override { return true; }

  void compute(const Scene& scene, ContactList& c, const StepContext& step) override {
    const Spheres& s = scene.spheres;
    const double dt = step.dt;
    const double damping_factor = damping_factor_;
    const std::int64_t n = static_cast<std::int64_t>(c.size());
    const TangentialSpring::Bound spring_columns = spring_.bind(c);
    // contacts are independent: each writes only its own row
#pragma omp parallel for schedule(static) if (n > parallel_contacts)
    for (std::int64_t k = 0; k < n; ++k) {
      const PairKinematics p = pair_kinematics(scene, c, k, step.time);
      const double root = std::sqrt(p.r_eff * c.overlap[k]);
      const auto [elastic, cn, normal_force] = hertz_normal(e_star_, damping_factor, root, p.m_eff, c.overlap[k], p.v_n);
      Vec3 tangential_force = Vec3::Zero(), tangential_damper = Vec3::Zero();
      if (p.tangential) {
        const double s_t = 8.0 * g_star_ * root;
        Vec3 spring = spring_columns.rotated(c, k, s.w[c.a[k]], p.w2, dt) + s_t * dt * p.v_t;
        tangential_damper = damping_factor * std::sqrt(s_t * p.m_eff) * p.v_t;
        tangential_force = spring + tangential_damper;
        c.sliding[k] = coulomb_limit(tangential_force, spring, mu_ * normal_force);
        spring_columns.store(c, k, spring);
        if (step.needs.energy) (c.sliding[k] ? c.power_sliding : c.power_tangential)[k] = tangential_force.dot(p.v_t);
      }
      if (step.needs.energy) book_normal_energy(c, k, elastic, cn, p.v_n);
      if (step.needs.contact_kinematics)
        store_kinematics(c, k, p, cn * p.v_n, tangential_damper, elastic + cn * p.v_n < 0.0);
      store_force(c, k, p, normal_force, tangential_force);
    }
  }

  /// Hertz's undamped impact: duration 2.87 (m*^2 / (R* E*^2 v))^(1/5), largest overlap
  /// (15 m* v^2 / (16 E* sqrt(R*)))^(2/5); the stiffest springs are those at that overlap.
  ImpactTiming impact_timing(const ImpactPair& pair) const override {
    const double m = pair.m_eff(), r = pair.r_eff(), v = pair.impact_speed;
    ImpactTiming t;
    t.max_overlap = std::pow(15.0 * m * v * v / (16.0 * e_star_ * std::sqrt(r)), 0.4);
    t.contact_time = 2.8683 * std::pow(m * m / (r * e_star_ * e_star_ * v), 0.2);
    const double root = std::sqrt(r * t.max_overlap);
    const double normal_stiffness = 2.0 * e_star_ * root, tangential_stiffness = 8.0 * g_star_ * root;
    t.stability_bound = 0.22 * std::sqrt(pair.lighter_mass() / std::max(normal_stiffness, tangential_stiffness));
    t.nominal_restitution = restitution_;
    t.details = {{"E* Pa", e_star_},
                 {"G* Pa", g_star_},
                 {"normal stiffness at the largest overlap N/m", normal_stiffness},
                 {"tangential stiffness at the largest overlap N/m", tangential_stiffness}};
    return t;
  }

  double effective_restitution(const ImpactPair& pair, double dt, double phase) const override {
    const double m = pair.m_eff(), r = pair.r_eff();
    const auto force = [&](double overlap, double v_n) {
      return hertz_normal(e_star_, damping_factor_, std::sqrt(r * overlap), m, overlap, v_n).force;
    };
    const auto steps = static_cast<std::int64_t>(20.0 * impact_timing(pair).contact_time / dt) + 100;
    return normal_impact_restitution(force, m, pair.impact_speed, dt, phase, steps);
  }

 private:
  double e_star_ = 0.0, g_star_ = 0.0, mu_ = 0.0, restitution_ = 1.0;
  double damping_factor_ = 0.0;  ///< -2 sqrt(5/6) beta: the damping coefficient is it times sqrt(S m*)
  TangentialSpring spring_;
};

namespace {


void check(const Params& p, const Scene&, Diagnostics& diagnostics) {
  if (p.failed("youngs_modulus") || p.failed("equivalent_kn")) return;  // reported as itself
  if (p.has("youngs_modulus") == p.has("equivalent_kn"))
    diagnostics.add(p.location(p.has("youngs_modulus") ? "youngs_modulus" : "mu"),
                    join_path(p.path(), "youngs_modulus"),
                    "give exactly one of youngs_modulus or equivalent_kn (a reduced modulus matching a linear "
                    "spring's maximum overlap at design_speed)");
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::contact,
      .name = "hertz_mindlin",
      .summary = "Hertz-Mindlin (docs/physics.md#contact-laws): 4/3 E* sqrt(R*) dx^1.5 without attraction, Mindlin tangential stiffness "
      "8 G* sqrt(R* dx), EDEM's damping from restitution, Coulomb limit on spring + damper; one material for all pairs",
      .params = {ParamSpec::number("youngs_modulus", "Pa",
                         "Young's modulus E of the (single) material; steel 210e9, DEM practice uses a reduced value")
           .with_default("null").positive(),
       ParamSpec::number("equivalent_kn", "N/m",
                         "instead of E: the linear stiffness whose maximum overlap at design_speed E* reproduces "
                         "for a pair of the lightest spheres")
           .with_default("null").positive(),
       ParamSpec::number("design_speed", "m/s", "impact speed for equivalent_kn").with_default("5").positive(),
       ParamSpec::number("poisson_ratio", "-", "Poisson's ratio").with_default("0.3").at_least(0).below(0.5),
       ParamSpec::number("restitution", "-", "restitution coefficient e (damping as EDEM)").above(0).at_most(1),
       ParamSpec::number("mu", "-", "friction coefficient").non_negative()},
      .create = &make_plugin<HertzMindlin>,
      .check = &check};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
