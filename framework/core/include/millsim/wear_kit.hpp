#pragma once
/// Pieces wear-model plugins share (docs/physics.md#wear-measures): one contact's kinematics and
/// forces as the wear measures read them (WearInputs), the per-facet sums split by facet shares
/// (FacetTally), the `record_from` and `meshes` parameters, and a whole model from one increment
/// function (IncrementWearModel). The measures themselves are their plugins' own: each built-in
/// model's increment is in plugins/wear/<name>/<name>_formula.hpp.
#include <millsim/contacts.hpp>
#include <millsim/error.hpp>
#include <millsim/params.hpp>
#include <millsim/plugin.hpp>
#include <millsim/scene.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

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

/// Per-facet sums of one wear measure over every mesh of a scene: the measure's value split over
/// a contact's facets by their shares (an edge or vertex contact wears each of its facets by its
/// share), and per facet the contact-steps and the contacts that began there.
class FacetTally {
 public:
  explicit FacetTally(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes) {
      value_.emplace_back(mesh.facets(), 0.0);
      contacts_.emplace_back(mesh.facets(), 0.0);
      new_contacts_.emplace_back(mesh.facets(), 0.0);
    }
  }
  /// Adds facet contact k's `value` (the contact list must list facet shares, Needs::facet_shares).
  void add(const ContactList& c, std::size_t k, double value) {
    const auto mesh = static_cast<std::size_t>(c.body[k]);
    for (std::size_t s = c.share_begin[k]; s < c.share_end(k); ++s) {
      const auto facet = static_cast<std::size_t>(c.share_facet[s]);
      value_[mesh][facet] += value * c.share_weight[s];
      contacts_[mesh][facet] += 1.0;
      if (c.is_new[k]) new_contacts_[mesh][facet] += 1.0;
    }
  }
  void add_recorded_time(double seconds) { recorded_ += seconds; }
  /// The sums as a wear model hands them to the application.
  FacetWear facet_wear(const std::string& unit, double record_from) const {
    return {unit, record_from, recorded_, value_, contacts_, new_contacts_};
  }

  const std::vector<std::vector<double>>& value() const { return value_; }  ///< [mesh][facet]
  const std::vector<std::vector<double>>& contacts() const { return contacts_; }
  const std::vector<std::vector<double>>& new_contacts() const { return new_contacts_; }
  double recorded() const { return recorded_; }  ///< s of recording
  double total() const {
    double sum = 0.0;
    for (const auto& mesh : value_)
      for (double v : mesh) sum += v;
    return sum;
  }

  /// The sums, to continue them after a restart (Plugin::save_state).
  PluginState save_state() const {
    PluginState state{{"recorded_s", {recorded_}}};
    for (std::size_t m = 0; m < value_.size(); ++m) {
      state["value_" + std::to_string(m)] = value_[m];
      state["contacts_" + std::to_string(m)] = contacts_[m];
      state["new_contacts_" + std::to_string(m)] = new_contacts_[m];
    }
    return state;
  }
  /// Takes them back; throws InputError when they do not fit this scene's meshes.
  void restore_state(const PluginState& state) {
    auto take = [&](const std::string& name, std::vector<double>& into) {
      const auto it = state.find(name);
      if (it == state.end() || it->second.size() != into.size())
        throw InputError("the saved wear data '" + name + "' do not fit this scene's meshes (" +
                         std::to_string(into.size()) + " facets): the state was saved with another liner");
      into = it->second;
    };
    std::vector<double> recorded(1);
    take("recorded_s", recorded);
    recorded_ = recorded[0];
    for (std::size_t m = 0; m < value_.size(); ++m) {
      take("value_" + std::to_string(m), value_[m]);
      take("contacts_" + std::to_string(m), contacts_[m]);
      take("new_contacts_" + std::to_string(m), new_contacts_[m]);
    }
  }

 private:
  std::vector<std::vector<double>> value_, contacts_, new_contacts_;
  double recorded_ = 0.0;
};

/// The `record_from` parameter of wear models.
inline ParamSpec record_from_spec() {
  return ParamSpec::node("record_from",
                         "when accumulation starts: simulated seconds (absolute: a continued run continues the "
                         "clock), or {rotations: N} of the scene's turning mesh counted from t = 0")
      .with_default("0");
}

/// `record_from` in seconds: a number, or {rotations: N} times the rotation period of the first
/// mesh that turns. Throws InputError naming the parameter otherwise.
inline double recording_start(const Params& params, const Scene& scene) {
  const YAML::Node node = params.node("record_from");
  const std::string key = join_path(params.path(), "record_from");
  auto fail = [&](const std::string& what) {
    Diagnostics diagnostics;
    diagnostics.add(params.location("record_from"), key, what);
    diagnostics.throw_if_any();
  };
  if (node.IsScalar()) {
    double seconds = 0.0;
    if (!YAML::convert<double>::decode(node, seconds) || !std::isfinite(seconds) || seconds < 0.0)
      fail("expected seconds >= 0 or {rotations: N}, got " + describe(node));
    return seconds;
  }
  if (!node.IsMap() || node.size() != 1 || !node["rotations"])
    fail("expected seconds >= 0 or {rotations: N}, got " + describe(node));
  double rotations = 0.0;
  if (!YAML::convert<double>::decode(node["rotations"], rotations) || !std::isfinite(rotations) || rotations < 0.0)
    fail("expected {rotations: N} with N >= 0, got " + describe(node));
  for (const Mesh& mesh : scene.meshes)
    if (mesh.motion.omega != 0.0) return rotations * 2.0 * std::numbers::pi / std::abs(mesh.motion.omega);
  fail("{rotations: N} needs a turning mesh (a mill's liner); this scene has none: give seconds");
  return 0.0;
}

/// The `meshes` parameter of wear models: which meshes accumulate.
inline ParamSpec wear_meshes_spec() {
  return ParamSpec::node("meshes", "names of the meshes that accumulate wear (a name or a list); null: every mesh")
      .with_default("null");
}

/// Per mesh of the scene, whether `meshes` (wear_meshes_spec) selects it. Reports an unknown name,
/// a scene without meshes, or a malformed value to `diagnostics` (at the parameter's location).
inline std::vector<char> selected_meshes(const Params& params, const Scene& scene, Diagnostics* diagnostics) {
  const YAML::Node node = params.has("meshes") ? params.node("meshes") : YAML::Node();
  const std::string key = join_path(params.path(), "meshes");
  auto report = [&](const std::string& what) {
    if (diagnostics) diagnostics->add(params.location("meshes"), key, what);
  };
  std::vector<std::string> names;
  for (const Mesh& mesh : scene.meshes) names.push_back(mesh.name);
  if (scene.meshes.empty())
    report("a wear model needs a mesh (a liner) to accumulate on, and this scene has none");
  if (!node.IsDefined() || node.IsNull()) return std::vector<char>(names.size(), 1);
  std::vector<char> selected(names.size(), 0);
  std::vector<std::string> wanted;
  if (node.IsScalar()) wanted.push_back(node.Scalar());
  else if (node.IsSequence())
    for (const auto& item : node) wanted.push_back(item.IsScalar() ? item.Scalar() : describe(item));
  else report("expected a mesh name or a list of mesh names, got " + describe(node));
  for (const std::string& name : wanted) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) {
      selected[static_cast<std::size_t>(it - names.begin())] = 1;
      continue;
    }
    std::string message = "unknown mesh '" + name + "'";
    const std::string suggestion = closest_match(name, names);
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    report(message + " (meshes: " + (list.empty() ? "none" : list) + ")");
  }
  return selected;
}

/// One wear measure per ball-facet contact and step (docs/wear.md): `Measure` gives
/// `static constexpr const char* unit` and `static double increment(const WearInputs&, double dt)`.
/// Parameters: record_from_spec(), wear_meshes_spec(); checks: wear_model_check.
template <class Measure>
class IncrementWearModel final : public WearModel {
 public:
  explicit IncrementWearModel(const PluginArgs& args)
      : tally_(args.scene),
        record_from_(recording_start(args.params, args.scene)),
        selected_(selected_meshes(args.params, args.scene, nullptr)) {}
  Needs needs() const override { return {.facet_shares = true, .contact_kinematics = true}; }
  /// Nothing before record_from: the steps before it spare the kinematics and facet shares.
  Needs needs_at(const StepContext& step) const override { return recording(step) ? needs() : Needs{}; }
  void accumulate(const Scene& scene, const ContactList& c, const StepContext& step) override {
    if (!recording(step)) return;
    tally_.add_recorded_time(step.dt);
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.kind[k] == ContactKind::sphere_facet && selected_[static_cast<std::size_t>(c.body[k])])
        tally_.add(c, k, Measure::increment(wear_inputs(scene, c, k), step.dt));
  }
  FacetWear facet_wear() const override { return tally_.facet_wear(Measure::unit, record_from_); }
  PluginState save_state() const override { return tally_.save_state(); }
  void restore_state(const PluginState& state) override { tally_.restore_state(state); }

 private:
  /// The step's velocities stand for [t - dt/2, t + dt/2]: it counts when its middle, the force
  /// time t, is not before record_from (to a rounding margin).
  bool recording(const StepContext& step) const { return step.time >= record_from_ - 1e-9 * step.dt; }

  FacetTally tally_;
  double record_from_;
  std::vector<char> selected_;
};

/// PluginInfo::check of the kit's wear models: the meshes exist, record_from is well-formed.
inline void wear_model_check(const Params& params, const Scene& scene, Diagnostics& diagnostics) {
  selected_meshes(params, scene, &diagnostics);
  if (scene.meshes.empty()) return;
  try {
    recording_start(params, scene);
  } catch (const InputError& e) {
    for (const Diagnostic& d : e.diagnostics()) diagnostics.add(d.where, d.key, d.message);
  }
}

/// The PluginInfo of an IncrementWearModel<Measure> plugin named `name`.
template <class Measure>
PluginInfo increment_wear_model_info(std::string name, std::string summary) {
  return {.kind = PluginKind::wear,
          .name = std::move(name),
          .summary = std::move(summary) + " (" + Measure::unit + ")",
          .params = {record_from_spec(), wear_meshes_spec()},
          .create = &make_plugin<IncrementWearModel<Measure>>,
          .check = &wear_model_check};
}

}  // namespace millsim
