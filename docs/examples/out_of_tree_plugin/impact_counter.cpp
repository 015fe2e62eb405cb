// Wear model `impact_counter`: counts, per facet, the contacts that start on it; millsim writes
// the counts (wear.h5, wear_<mesh>.vtp). A complete plugin in one file: interface, parameters,
// factory, registration.
#include <millsim/plugin.hpp>

#include <vector>

namespace impact_counter {

using namespace millsim;

class ImpactCounter final : public WearModel {
 public:
  explicit ImpactCounter(const PluginArgs& args)
      : start_time_(args.params.number("start_time")) {
    for (const Mesh& mesh : args.scene.meshes) counts_.emplace_back(mesh.facets(), 0.0);
  }

  // Ask the kernel for per-facet contact data; it skips that work when nobody asks.
  Needs needs() const override { return {.facet_shares = true}; }

  // Called once per step with the whole contact list: loop over it here, not per contact.
  void accumulate(const Scene&, const ContactList& contacts, const StepContext& step) override {
    if (step.time < start_time_) return;
    recorded_ += step.dt;
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (contacts.kind[k] == ContactKind::sphere_facet && contacts.is_new[k])
        ++counts_[contacts.body[k]][contacts.b[k]];
  }

  // What millsim writes: one value per facet of every mesh, in the unit given here.
  FacetWear facet_wear() const override {
    return {.unit = "impacts", .record_from = start_time_, .recorded = recorded_, .value = counts_};
  }

 private:
  double start_time_;
  double recorded_ = 0.0;
  std::vector<std::vector<double>> counts_;
};


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::wear,
      .name = "impact_counter",
      .summary = "counts the contacts that start on each facet (example out-of-tree plugin)",
      .params = {ParamSpec::number("start_time", "s", "count only from this time on").with_default("0").non_negative()},
      .create = &make_plugin<ImpactCounter>};
  return plugin_info;
}

}  // namespace impact_counter

MILLSIM_PLUGIN(impact_counter::info)
