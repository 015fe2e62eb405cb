// Wear model `sliding_energy`: F_t . v_t dt per ball-facet contact and step while sliding
// (docs/wear.md#the-six-measures). The increment is sliding_energy_formula.hpp's (this folder); IncrementWearModel splits it
// over the contact's facets and accumulates it from record_from on.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include "sliding_energy_formula.hpp"

namespace millsim_wear_sliding_energy {

using namespace millsim;

struct SlidingEnergy {
  static constexpr const char* unit = "J";
  static double increment(const WearInputs& w, double dt) { return sliding_energy(w, dt); }
};

const PluginInfo& info() {
  static const PluginInfo plugin_info =
      increment_wear_model_info<SlidingEnergy>("sliding_energy", "F_t . v_t dt per ball-facet contact and step while sliding");
  return plugin_info;
}

}  // namespace millsim_wear_sliding_energy

MILLSIM_PLUGIN(millsim_wear_sliding_energy::info)
