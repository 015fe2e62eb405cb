#include <millsim/plugin.hpp>

namespace millsim {

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::detector: return "detector";
    case PluginKind::contact_law: return "contact_law";
    case PluginKind::wear_model: return "wear_model";
    case PluginKind::smoother: return "smoother";
    case PluginKind::recorder: return "recorder";
  }
  return "?";
}

const std::vector<PluginKind>& all_plugin_kinds() {
  static const std::vector<PluginKind> kinds{PluginKind::detector, PluginKind::contact_law,
                                             PluginKind::wear_model, PluginKind::smoother,
                                             PluginKind::recorder};
  return kinds;
}

std::optional<PluginKind> plugin_kind_from_string(const std::string& text) {
  for (PluginKind kind : all_plugin_kinds())
    if (text == to_string(kind)) return kind;
  return std::nullopt;
}

Needs& Needs::operator|=(const Needs& other) {
  energy = energy || other.energy;
  facet_sampling = facet_sampling || other.facet_sampling;
  return *this;
}

// Out-of-line destructors anchor each interface's type information in the kernel library, so
// dynamic_cast works across plugin libraries.
Plugin::~Plugin() = default;
Needs Plugin::needs() const { return {}; }
Detector::~Detector() = default;
ContactLaw::~ContactLaw() = default;
WearModel::~WearModel() = default;
Smoother::~Smoother() = default;
Recorder::~Recorder() = default;
void Recorder::finish() {}

}  // namespace millsim
