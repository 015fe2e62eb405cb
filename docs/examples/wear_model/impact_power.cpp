// Wear model `impact_power`: on each new ball-liner contact, V += K m |v_n|^n, split over the
// facets the contact touches - the tutorial of docs/writing-wear-models.md, built out of tree.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include <cmath>

namespace impact_power {

using namespace millsim;

class ImpactPower final : public WearModel {
 public:
  explicit ImpactPower(const PluginArgs& args)
      : k_(args.params.number("k")),
        exponent_(args.params.number("exponent")),
        tally_(args.scene),                                    // sums per facet of every mesh
        record_from_(recording_start(args.params, args.scene)),  // seconds or {rotations: N}
        selected_(selected_meshes(args.params, args.scene, nullptr)) {}

  // The contact law fills v_n per contact (kinematics); the detector lists each contact's
  // facets with their shares. Without a plugin asking, neither is computed.
  Needs needs() const override { return {.facet_shares = true, .contact_kinematics = true}; }

  // Once per step, the whole contact list.
  void accumulate(const Scene& scene, const ContactList& c, const StepContext& step) override {
    if (step.time < record_from_ - 1e-9 * step.dt) return;  // the step's force time t counts
    tally_.add_recorded_time(step.dt);
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.kind[k] != ContactKind::sphere_facet || !selected_[static_cast<std::size_t>(c.body[k])]) continue;
      const double v_n = c.normal_velocity[k];  // > 0 approaching
      const double increment = c.is_new[k] ? k_ * scene.spheres.m[c.a[k]] * std::pow(std::abs(v_n), exponent_) : 0.0;
      tally_.add(c, k, increment);  // split by the facet shares; counts contacts and new contacts
    }
  }

  // millsim writes these (wear.h5, wear_<mesh>.vtp) and maps them with `millsim wear`.
  FacetWear facet_wear() const override { return tally_.facet_wear("J", record_from_); }

  // The sums continue when a run continues from its saved state.
  PluginState save_state() const override { return tally_.save_state(); }
  void restore_state(const PluginState& state) override { tally_.restore_state(state); }

 private:
  double k_, exponent_;
  FacetTally tally_;
  double record_from_;
  std::vector<char> selected_;
};

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::wear,
      .name = "impact_power",
      .summary = "K m |v_n|^n on each new ball-liner contact (tutorial wear model, docs/writing-wear-models.md)",
      .params = {ParamSpec::number("k", "J s^n/(kg m^n)", "the constant K").with_default("1").non_negative(),
                 ParamSpec::number("exponent", "-", "the exponent n of the normal impact speed").with_default("2").positive(),
                 record_from_spec(), wear_meshes_spec()},
      .create = &make_plugin<ImpactPower>,
      .check = &wear_model_check};  // meshes exist, record_from well-formed
  return plugin_info;
}

}  // namespace impact_power

MILLSIM_PLUGIN(impact_power::info)
