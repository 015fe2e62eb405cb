#pragma once
/// The increment of the wear model `tangential_damping_energy` (docs/wear.md#the-six-measures,
/// docs/physics.md#wear-measures).
///
/// What it models: the energy the tangential damper dissipates at a ball-liner contact that
/// sticks (rolls or shears without slipping): the reference's model, the one the multi-step wear
/// study moves the liner with (docs/wear-study.md).
///
///   dW = F_d . v_t dt   while not sliding,  0 while sliding;   F_d = ct v_t
///
/// with v_t the ball's tangential velocity relative to the liner at the contact point, spin
/// included, and F_d the damper part of the tangential force only (WearInputs::tangential_damper,
/// before the Coulomb limit).
///
/// Why so: it is the source study's definition, deliberately not the energy ledger's tangential
/// power F_t . v_t, which also holds the tangential spring's charge and discharge (elastic, given
/// back); while sliding the friction force takes over and sliding_energy counts it. Unit: J.
#include <millsim/wear_kit.hpp>

namespace millsim_wear_tangential_damping_energy {

/// F_d . v_t dt while not sliding, F_d = ct v_t the damper part only (not the ledger's F_t . v_t).
inline double tangential_damping_energy(const millsim::WearInputs& w, double dt) {
  return w.sliding ? 0.0 : w.tangential_damper.dot(w.v_t) * dt;
}

}  // namespace millsim_wear_tangential_damping_energy
