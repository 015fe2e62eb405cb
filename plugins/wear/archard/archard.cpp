// Wear model `archard`: |F_n| |v_t| dt per ball-facet contact and step (Archard's sliding wear without its constant)
// (docs/wear.md#the-six-measures). The increment is archard_formula.hpp's (this folder); IncrementWearModel splits it
// over the contact's facets and accumulates it from record_from on.
#include <millsim/plugin.hpp>
#include <millsim/wear_kit.hpp>

#include "archard_formula.hpp"

namespace millsim_wear_archard {

using namespace millsim;

struct Archard {
  static constexpr const char* unit = "N m";
  static double increment(const WearInputs& w, double dt) { return archard(w, dt); }
};

const PluginInfo& info() {
  static const PluginInfo plugin_info =
      increment_wear_model_info<Archard>("archard", "|F_n| |v_t| dt per ball-facet contact and step (Archard's sliding wear without its constant)");
  return plugin_info;
}

}  // namespace millsim_wear_archard

MILLSIM_PLUGIN(millsim_wear_archard::info)
