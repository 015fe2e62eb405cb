// Wear model `normal_damping_energy`: cn v_n^2 dt per ball-facet contact and step while the normal force is not clamped
// (docs/wear.md#the-six-measures). The increment is normal_damping_energy_formula.hpp's (this folder); IncrementWearModel splits it
// over the contact's facets and accumulates it from record_from on.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include "normal_damping_energy_formula.hpp"

namespace millsim_wear_normal_damping_energy {

using namespace millsim;

struct NormalDampingEnergy {
  static constexpr const char* unit = "J";
  static double increment(const WearInputs& w, double dt) { return normal_damping_energy(w, dt); }
};

const PluginInfo& info() {
  static const PluginInfo plugin_info =
      increment_wear_model_info<NormalDampingEnergy>("normal_damping_energy", "cn v_n^2 dt per ball-facet contact and step while the normal force is not clamped");
  return plugin_info;
}

}  // namespace millsim_wear_normal_damping_energy

MILLSIM_PLUGIN(millsim_wear_normal_damping_energy::info)
