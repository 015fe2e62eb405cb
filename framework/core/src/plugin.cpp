#include <millsim/plugin.hpp>

namespace millsim {

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::detector: return "detector";
    case PluginKind::contact: return "contact";
    case PluginKind::wear: return "wear";
    case PluginKind::smoother: return "smoother";
    case PluginKind::recorder: return "recorder";
  }
  return "?";
}

const std::vector<PluginKind>& all_plugin_kinds() {
  static const std::vector<PluginKind> kinds{PluginKind::detector, PluginKind::contact,
                                             PluginKind::wear, PluginKind::smoother,
                                             PluginKind::recorder};
  return kinds;
}

std::optional<PluginKind> plugin_kind_from_string(const std::string& text) {
  for (PluginKind kind : all_plugin_kinds())
    if (text == to_string(kind)) return kind;
  return std::nullopt;
}

std::optional<PluginKind> plugin_kind_from_old_spelling(const std::string& text) {
  if (text == "contact_law") return PluginKind::contact;
  if (text == "wear_model") return PluginKind::wear;
  return std::nullopt;
}

Needs& Needs::operator|=(const Needs& other) {
  energy = energy || other.energy;
  facet_shares = facet_shares || other.facet_shares;
  contact_kinematics = contact_kinematics || other.contact_kinematics;
  return *this;
}

// Out-of-line destructors anchor each interface's type information in the kernel library, so
// dynamic_cast works across plugin libraries.
Plugin::~Plugin() = default;
Needs Plugin::needs() const { return {}; }
Needs Plugin::needs_at(const StepContext& /*step*/) const { return needs(); }
PluginState Plugin::save_state() const { return {}; }
void Plugin::restore_state(const PluginState&) {}
Detector::~Detector() = default;
ContactLaw::~ContactLaw() = default;
TimestepData::~TimestepData() = default;
WearModel::~WearModel() = default;
Smoother::~Smoother() = default;
Recorder::~Recorder() = default;
void Recorder::finish() {}

}  // namespace millsim
