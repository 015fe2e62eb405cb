// Wear model `impact_counter`: counts, per facet, the contacts that start on it, and writes
// the counts per square metre. A complete plugin in one file: interface, parameters, factory,
// registration.
#include <millsim/plugin.hpp>

#include <fstream>
#include <vector>

namespace impact_counter {

using namespace millsim;

class ImpactCounter final : public WearModel {
 public:
  explicit ImpactCounter(const PluginArgs& args)
      : start_time_(args.params.number("start_time")), file_(args.params.string("file")) {
    for (const Mesh& mesh : args.scene.meshes) counts_.emplace_back(mesh.facets(), 0);
    for (const Mesh& mesh : args.scene.meshes) areas_.push_back(mesh.area);
  }

  // Ask the kernel for per-facet contact data; it skips that work when nobody asks.
  Needs needs() const override { return {.facet_shares = true}; }

  // Called once per step with the whole contact list: loop over it here, not per contact.
  void accumulate(const Scene&, const ContactList& contacts, const StepContext& step) override {
    if (step.time < start_time_) return;
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (contacts.kind[k] == ContactKind::sphere_facet && contacts.is_new[k])
        ++counts_[contacts.body[k]][contacts.b[k]];
  }

  void write(const std::filesystem::path& output_dir) override {
    std::ofstream out(output_dir / file_);
    out << "mesh,facet,impacts,impacts_per_m2\n";
    for (std::size_t m = 0; m < counts_.size(); ++m)
      for (std::size_t f = 0; f < counts_[m].size(); ++f)
        out << m << ',' << f << ',' << counts_[m][f] << ',' << counts_[m][f] / areas_[m][f] << '\n';
  }

 private:
  double start_time_;
  std::string file_;
  std::vector<std::vector<long>> counts_;
  std::vector<std::vector<double>> areas_;
};


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::wear,
      .name = "impact_counter",
      .summary = "counts the contacts that start on each facet (example out-of-tree plugin)",
      .params = {ParamSpec::number("start_time", "s", "count only from this time on").with_default("0").non_negative(),
       ParamSpec::string("file", "output file name").with_default("impact_counter.csv")},
      .create = &make_plugin<ImpactCounter>};
  return plugin_info;
}

}  // namespace impact_counter

MILLSIM_PLUGIN(impact_counter::info)
