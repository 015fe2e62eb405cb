// Wear model `tangential_damping_energy`: F_d . v_t dt (the damper part ct v_t only) per ball-facet contact and step while not sliding
// (docs/wear.md#the-six-measures). The increment is tangential_damping_energy_formula.hpp's (this folder); IncrementWearModel splits it
// over the contact's facets and accumulates it from record_from on.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include "tangential_damping_energy_formula.hpp"

namespace millsim_wear_tangential_damping_energy {

using namespace millsim;

struct TangentialDampingEnergy {
  static constexpr const char* unit = "J";
  static double increment(const WearInputs& w, double dt) { return tangential_damping_energy(w, dt); }
};

const PluginInfo& info() {
  static const PluginInfo plugin_info =
      increment_wear_model_info<TangentialDampingEnergy>("tangential_damping_energy", "F_d . v_t dt (the damper part ct v_t only) per ball-facet contact and step while not sliding");
  return plugin_info;
}

}  // namespace millsim_wear_tangential_damping_energy

MILLSIM_PLUGIN(millsim_wear_tangential_damping_energy::info)
