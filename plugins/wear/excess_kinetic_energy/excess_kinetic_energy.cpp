// Wear model `excess_kinetic_energy`: m v_n^2 on a contact's first step if v_n > 0.1 m/s (the source's excess kinetic energy)
// (docs/wear.md#the-six-measures). The increment is excess_kinetic_energy_formula.hpp's (this folder); IncrementWearModel splits it
// over the contact's facets and accumulates it from record_from on.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include "excess_kinetic_energy_formula.hpp"

namespace millsim_wear_excess_kinetic_energy {

using namespace millsim;

struct ExcessKineticEnergy {
  static constexpr const char* unit = "J";
  static double increment(const WearInputs& w, double /*dt*/) { return excess_kinetic_energy(w); }
};

const PluginInfo& info() {
  static const PluginInfo plugin_info =
      increment_wear_model_info<ExcessKineticEnergy>("excess_kinetic_energy", "m v_n^2 on a contact's first step if v_n > 0.1 m/s (the source's excess kinetic energy)");
  return plugin_info;
}

}  // namespace millsim_wear_excess_kinetic_energy

MILLSIM_PLUGIN(millsim_wear_excess_kinetic_energy::info)
