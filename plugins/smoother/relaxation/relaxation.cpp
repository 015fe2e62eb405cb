// Smoother `relaxation`: `passes` Laplacian passes, every vertex replaced by the mean of its 1-ring
// (across plate edges; the study procedure's step 5, docs/wear-study.md#the-procedure and #smoothers). A pass moves all vertices at
// once (from the previous pass's positions), so the result does not depend on vertex order; a sine
// mode of the surface along a regular stripe mesh shrinks by (1 + 2 cos h cos(k h)) / 3 per pass (h the
// segment angle).
#include <millsim/plugin.hpp>

namespace millsim_smoother_relaxation {

using namespace millsim;

class Relaxation final : public Smoother {
 public:
  explicit Relaxation(const PluginArgs& args) : passes_(static_cast<int>(args.params.integer("passes"))) {}

  void smooth(PlateSurface& plate) override {
    for (int pass = 0; pass < passes_; ++pass) {
      const PlateSurface before = plate;
      for (std::size_t v = 0; v < plate.size(); ++v) {
        if (before.ring[v].empty()) continue;
        Vec3 sum = Vec3::Zero();
        for (const auto& n : before.ring[v]) sum += before.position(n);
        plate.vertices[v] = sum / static_cast<double>(before.ring[v].size());
      }
    }
  }

 private:
  int passes_;
};

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::smoother,
      .name = "relaxation",
      .summary = "N passes of 1-ring averaging (each vertex replaced by the mean of its neighbours, across plate edges)",
      .params = {ParamSpec::integer("passes", "number of averaging passes").with_default("1").at_least(0)},
      .create = &make_plugin<Relaxation>};
  return plugin_info;
}

}  // namespace millsim_smoother_relaxation

MILLSIM_PLUGIN(millsim_smoother_relaxation::info)
