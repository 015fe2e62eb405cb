// Smoother `none`: leaves the worn plate as the wear update made it (docs/wear-study.md#smoothers).
#include <millsim/plugin.hpp>

namespace millsim_smoother_none {

using namespace millsim;

class NoSmoothing final : public Smoother {
 public:
  explicit NoSmoothing(const PluginArgs&) {}
  void smooth(PlateSurface&) override {}
};

const PluginInfo& info() {
  static const PluginInfo plugin_info{.kind = PluginKind::smoother,
                                      .name = "none",
                                      .summary = "no smoothing: the plate as the wear update left it",
                                      .params = {},
                                      .create = &make_plugin<NoSmoothing>};
  return plugin_info;
}

}  // namespace millsim_smoother_none

MILLSIM_PLUGIN(millsim_smoother_none::info)
