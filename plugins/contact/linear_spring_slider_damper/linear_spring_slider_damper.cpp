// Contact law `linear_spring_slider_damper` (docs/physics.md#contact-laws): linear normal spring and damper without
// attraction, incremental tangential spring rotated with the contact, tangential damper, and a
// Coulomb limit on the total tangential force (`coulomb: spring_and_damper`, the source's) or on
// the spring alone with the damper only while sticking (`coulomb: spring`, as LIGGGHTS and YADE).
// Pair values are given directly, or as elementary values per material combined in series
// (friction: the smaller).
#include <millsim/contact_law_kit.hpp>
#include <millsim/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim::plugins {

namespace {

/// Normal damping coefficient for restitution e and effective mass m_eff (docs/physics.md#contact-laws).
double damping_from_restitution(double e, double m_eff, double kn) {
  if (e >= 1.0) return 0.0;
  const double log_e = std::log(e);
  return -2.0 * log_e * std::sqrt(m_eff * kn) / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

/// The normal force without attraction: the damper may not pull the bodies together.
MILLSIM_HOT_INLINE double clamped_normal_force(double elastic, double cn, double v_n) {
  return std::max(0.0, elastic + cn * v_n);
}

/// Two elementary springs or dampers in series; 0 if either is 0.
double series(double a, double b) { return a > 0.0 && b > 0.0 ? a * b / (a + b) : 0.0; }

struct PairValues {
  double kn = 0.0, kt = 0.0, cn = 0.0, ct = 0.0, mu = 0.0;
  bool ct_follows_cn = true;  ///< no ct given: the tangential damper equals the normal one
};

const std::vector<std::string> pair_keys{"kn", "kt", "cn", "ct", "mu"};

const ParamSpecs& elementary_specs() {
  static const ParamSpecs specs{
      ParamSpec::number("kn", "N/m", "elementary normal stiffness (a pair of equal materials has half)").positive(),
      ParamSpec::number("kt", "N/m", "elementary tangential stiffness (default: kn)").with_default("null").non_negative(),
      ParamSpec::number("cn", "N s/m", "elementary normal damping (ignored with restitution)").with_default("0").non_negative(),
      ParamSpec::number("ct", "N s/m", "elementary tangential damping (default: cn)").with_default("null").non_negative(),
      ParamSpec::number("mu", "-", "friction coefficient; a pair takes the smaller").non_negative()};
  return specs;
}

/// Elementary values of every scene material from the `materials` block (reporting problems).
std::vector<PairValues> read_elementary(const Params& p, const Scene& scene, Diagnostics& diagnostics) {
  std::vector<PairValues> values(scene.materials.size());
  const YAML::Node block = p.node("materials");
  const std::string path = join_path(p.path(), "materials");
  BlockValidator check(p.context(), diagnostics);
  if (!check.expect_map(block, path)) return values;
  std::vector<std::string> names;
  for (const auto& m : scene.materials) names.push_back(m.name);
  check.reject_unknown_keys(block, path, names);
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const std::string& name = scene.materials[m].name;
    if (!block[name].IsDefined()) {
      check.error(block, join_path(path, name), "missing elementary values {kn, kt, cn, ct, mu} of this material");
      continue;
    }
    Params e = check.validate(block[name], join_path(path, name), elementary_specs());
    if (!e.has("kn") || !e.has("mu")) continue;
    values[m].kn = e.number("kn");
    values[m].kt = e.has("kt") ? e.number("kt") : values[m].kn;
    values[m].cn = e.number("cn");
    values[m].ct = e.has("ct") ? e.number("ct") : values[m].cn;
    values[m].ct_follows_cn = !e.has("ct");
    values[m].mu = e.number("mu");
  }
  return values;
}

}  // namespace

class LinearSpringSliderDamper final : public ContactLaw, public TimestepData {
 public:
  explicit LinearSpringSliderDamper(const PluginArgs& args) : materials_(args.scene.materials.size()) {
    const Params& p = args.params;
    const auto& m = args.scene.spheres.m;
    const double lightest = m.empty() ? 0.0 : *std::min_element(m.begin(), m.end());
    restitution_ = p.has("restitution") ? p.number("restitution") : -1.0;
    per_contact_damping_ = restitution_ > 0.0 && p.string("damping_mass") == "per_contact";
    limit_spring_only_ = p.string("coulomb") == "spring";
    Diagnostics diagnostics;
    std::vector<PairValues> elementary;
    if (p.has("materials")) elementary = read_elementary(p, args.scene, diagnostics);
    diagnostics.throw_if_any();
    pairs_.resize(materials_ * materials_);
    for (std::size_t a = 0; a < materials_; ++a) {
      for (std::size_t b = 0; b < materials_; ++b) {
        PairValues& v = pairs_[a * materials_ + b];
        if (p.has("materials")) {
          const PairValues &x = elementary[a], &y = elementary[b];
          v = {series(x.kn, y.kn), series(x.kt, y.kt), series(x.cn, y.cn), series(x.ct, y.ct), std::min(x.mu, y.mu),
               x.ct_follows_cn && y.ct_follows_cn};
        } else {
          v.kn = p.number("kn");
          v.kt = p.has("kt") ? p.number("kt") : v.kn;
          v.cn = p.has("cn") ? p.number("cn") : 0.0;
          v.ct = p.has("ct") ? p.number("ct") : 0.0;
          v.ct_follows_cn = !p.has("ct");
          v.mu = p.number("mu");
        }
        if (restitution_ > 0.0) v.cn = damping_from_restitution(restitution_, 0.5 * lightest, v.kn);
        if (v.ct_follows_cn) v.ct = v.cn;
      }
    }
  }

  void declare_history(ContactList& contacts) override { spring_.declare(contacts); }
  bool provides_kinematics() const override { return true; }

  void compute(const Scene& scene, ContactList& c, const StepContext& step) override {
    const Spheres& s = scene.spheres;
    const double dt = step.dt;
    const std::int64_t n = static_cast<std::int64_t>(c.size());
    const TangentialSpring::Bound spring_columns = spring_.bind(c);
    // contacts are independent: each writes only its own row
#pragma omp parallel for schedule(static) if (n > parallel_contacts)
    for (std::int64_t k = 0; k < n; ++k) {
      const PairKinematics p = pair_kinematics(scene, c, k, step.time);
      const PairValues& v = pairs_[s.material[c.a[k]] * materials_ + other_material(scene, c, k)];
      const double cn = damping(v, p.m_eff);
      const double ct = v.ct_follows_cn ? cn : v.ct;
      const double elastic = v.kn * c.overlap[k];
      const double normal_force = clamped_normal_force(elastic, cn, p.v_n);
      Vec3 tangential_force = Vec3::Zero(), tangential_damper = Vec3::Zero();
      if (p.tangential) {
        Vec3 spring = spring_columns.rotated(c, k, s.w[c.a[k]], p.w2, dt) + v.kt * dt * p.v_t;
        tangential_damper = ct * p.v_t;
        if (limit_spring_only_) {
          c.sliding[k] = coulomb_limit_on_spring(spring, v.mu * normal_force);
          if (c.sliding[k]) tangential_damper.setZero();  // a sliding contact has no damper
          tangential_force = spring + tangential_damper;
        } else {
          tangential_force = spring + tangential_damper;
          c.sliding[k] = coulomb_limit(tangential_force, spring, v.mu * normal_force);
        }
        spring_columns.store(c, k, spring);
        if (step.needs.energy) (c.sliding[k] ? c.power_sliding : c.power_tangential)[k] = tangential_force.dot(p.v_t);
      }
      if (step.needs.energy) book_normal_energy(c, k, elastic, cn, p.v_n);
      if (step.needs.contact_kinematics)
        store_kinematics(c, k, p, cn * p.v_n, tangential_damper, elastic + cn * p.v_n < 0.0);
      store_force(c, k, p, normal_force, tangential_force);
    }
  }

  ImpactTiming impact_timing(const ImpactPair& pair) const override {
    const PairValues& v = values(pair);
    const double m_eff = pair.m_eff(), cn = damping(pair);
    const double zeta = cn / (2.0 * std::sqrt(m_eff * v.kn));
    const double w0 = std::sqrt(v.kn / m_eff);
    ImpactTiming t;
    // overdamped (zeta >= 1): no oscillation; the undamped half period is the contact's time scale
    t.contact_time = zeta < 1.0 ? std::numbers::pi / (w0 * std::sqrt(1.0 - zeta * zeta)) : std::numbers::pi / w0;
    t.stability_bound = 0.22 * std::sqrt(pair.lighter_mass() / std::max(v.kn, v.kt));
    t.nominal_restitution = zeta >= 1.0 ? 0.0 : std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
    t.max_overlap = pair.impact_speed / w0;
    t.details = {{"kn N/m", v.kn}, {"kt N/m", v.kt}, {"cn N s/m", cn}, {"damping ratio", zeta}};
    return t;
  }

  double effective_restitution(const ImpactPair& pair, double dt, double phase) const override {
    const PairValues& v = values(pair);
    const double cn = damping(pair);
    const auto force = [&](double overlap, double v_n) { return clamped_normal_force(v.kn * overlap, cn, v_n); };
    const double contact_time = impact_timing(pair).contact_time;
    const auto steps = static_cast<std::int64_t>(20.0 * contact_time / dt) + 100;
    return normal_impact_restitution(force, pair.m_eff(), pair.impact_speed, dt, phase, steps);
  }

 private:
  const PairValues& values(const ImpactPair& pair) const {
    return pairs_[static_cast<std::size_t>(pair.sphere_material) * materials_ + static_cast<std::size_t>(pair.other_material)];
  }
  /// cn of a contact: the pair's value, or from the restitution and the contact's own m_eff.
  MILLSIM_HOT_INLINE double damping(const PairValues& v, double m_eff) const {
    return per_contact_damping_ ? damping_from_restitution(restitution_, m_eff, v.kn) : v.cn;
  }
  double damping(const ImpactPair& pair) const { return damping(values(pair), pair.m_eff()); }

  static int other_material(const Scene& scene, const ContactList& c, std::size_t k) {
    switch (c.kind[k]) {
      case ContactKind::sphere_sphere: return scene.spheres.material[c.b[k]];
      case ContactKind::sphere_facet: return scene.meshes[c.body[k]].material;
      case ContactKind::sphere_plane: return scene.planes[c.b[k]].material;
    }
    return 0;
  }

  std::size_t materials_;
  std::vector<PairValues> pairs_;  ///< [material a * materials_ + material b]
  double restitution_ = -1.0;      ///< > 0: cn from restitution
  bool per_contact_damping_ = false;
  bool limit_spring_only_ = false;  ///< coulomb: spring
  TangentialSpring spring_;
};

namespace {


/// `coulomb: spring` limits the spring alone: without one (kt = 0) nothing would bound the damper.
/// `elementary`: the per-material values when the block gives them (empty for pair values).
void check_spring_limit(const Params& p, const Scene& scene, const std::vector<PairValues>& elementary,
                        Diagnostics& diagnostics) {
  if (p.string("coulomb") != "spring") return;
  const std::string why = "coulomb: spring limits the tangential spring alone, and with kt = 0 nothing would limit the "
                          "damper's force: give kt > 0, or coulomb: spring_and_damper";
  if (!p.has("materials")) {
    if (p.has("kt") && p.number("kt") == 0.0) diagnostics.add(p.location("kt"), join_path(p.path(), "kt"), why);
    return;
  }
  for (std::size_t m = 0; m < elementary.size(); ++m)
    if (elementary[m].kt == 0.0 && elementary[m].kn > 0.0)
      diagnostics.add(p.location("materials"), join_path(p.path(), "materials." + scene.materials[m].name + ".kt"), why);
}

void check(const Params& p, const Scene& scene, Diagnostics& diagnostics) {
  if (p.has("cn") && p.has("restitution"))
    diagnostics.add(p.location("cn"), join_path(p.path(), "cn"), "give exactly one of cn (damping coefficient) or restitution");
  if (p.has("materials")) {
    for (const auto& key : pair_keys)
      if (p.has(key))
        diagnostics.add(p.location(key), join_path(p.path(), key),
                        "pair values and per-material elementary values (materials) exclude each other");
    check_spring_limit(p, scene, read_elementary(p, scene, diagnostics), diagnostics);
    return;
  }
  check_spring_limit(p, scene, {}, diagnostics);
  for (const char* key : {"kn", "mu"})
    if (!p.has(key))
      diagnostics.add(p.location(key), join_path(p.path(), key),
                      std::string("missing required key (") +
                          (key[0] == 'k' ? "number in N/m: normal stiffness of a pair" : "number: friction coefficient") +
                          "), or give per-material values in `materials`");
  if (!p.has("cn") && !p.has("restitution"))
    diagnostics.add(p.location("restitution"), join_path(p.path(), "restitution"),
                    "give exactly one of cn (damping coefficient) or restitution");
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::contact,
      .name = "linear_spring_slider_damper",
      .summary = "linear spring-slider-damper (docs/physics.md#contact-laws): kn dx + cn v_n without attraction, rotated tangential spring, "
      "Coulomb limit on spring + damper (or on the spring alone: coulomb: spring); pair values, or elementary values per "
      "material in series",
      .params = {ParamSpec::number("kn", "N/m", "normal stiffness of a pair (required unless `materials` is given)")
           .with_default("null").positive(),
       ParamSpec::number("kt", "N/m", "tangential stiffness of a pair (default: kn)").with_default("null").non_negative(),
       ParamSpec::number("cn", "N s/m", "normal damping coefficient of a pair (or give restitution)")
           .with_default("null").non_negative(),
       ParamSpec::number("restitution", "-", "nominal restitution coefficient e; cn from e (docs/physics.md#contact-laws)")
           .with_default("null").above(0.0).at_most(1.0),
       ParamSpec::choice("damping_mass", {"lightest_sphere_pair", "per_contact"},
                         "m_eff for cn from e: half the lightest sphere's mass for every contact (the thesis' "
                         "convention), or each contact's own m_eff (m for a wall)")
           .with_default("lightest_sphere_pair"),
       ParamSpec::number("ct", "N s/m", "tangential damping coefficient of a pair (default: equal to cn)")
           .with_default("null").non_negative(),
       ParamSpec::choice("coulomb", {"spring_and_damper", "spring"},
                         "what the Coulomb limit mu F_n bounds: the total tangential force, spring and damper "
                         "scaled together on slip (the source's law), or the spring alone, set to mu F_n on slip, "
                         "with the damper added only while sticking (LIGGGHTS' tangential history, YADE)")
           .with_default("spring_and_damper"),
       ParamSpec::number("mu", "-", "friction coefficient of a pair (required unless `materials` is given)")
           .with_default("null").non_negative(),
       ParamSpec::node("materials", "instead of pair values: material name -> elementary {kn, kt, cn, ct, mu}; a "
                                    "pair's springs and dampers act in series, its friction is the smaller mu")
           .with_default("null")},
      .create = &make_plugin<LinearSpringSliderDamper>,
      .check = &check};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
