// Wear model `finnie`: f(a) m |v|^2 on a contact's first step (Finnie's erosion, a the impact angle to the surface)
// (docs/wear.md#the-six-measures). The increment is finnie_formula.hpp's (this folder); IncrementWearModel splits it
// over the contact's facets and accumulates it from record_from on.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include "finnie_formula.hpp"

namespace millsim_wear_finnie {

using namespace millsim;

struct Finnie {
  static constexpr const char* unit = "J";
  static double increment(const WearInputs& w, double /*dt*/) { return finnie(w); }
};

const PluginInfo& info() {
  static const PluginInfo plugin_info =
      increment_wear_model_info<Finnie>("finnie", "f(a) m |v|^2 on a contact's first step (Finnie's erosion, a the impact angle to the surface)");
  return plugin_info;
}

}  // namespace millsim_wear_finnie

MILLSIM_PLUGIN(millsim_wear_finnie::info)
