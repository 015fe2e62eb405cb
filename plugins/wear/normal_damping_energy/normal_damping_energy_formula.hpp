#pragma once
/// The increment of the wear model `normal_damping_energy` (docs/wear.md#the-six-measures,
/// docs/physics.md#wear-measures).
///
/// What it models: the energy the normal damper of the contact law dissipates at a ball-liner
/// contact, taken as a measure of impact wear (the liner is worn by what the collision turns into
/// heat and deformation, not by the elastic part it gives back).
///
///   dW = cn v_n^2 dt   while the normal force is not clamped,  0 while it is
///
/// with v_n the ball's normal velocity relative to the liner at the contact point (> 0
/// approaching) and cn v_n the damper's force (WearInputs::normal_damper, before the
/// no-attraction clamp).
///
/// Why so: while kn dx + cn v_n < 0 the law clamps the normal force to 0, so the damper does no
/// work and nothing is counted; otherwise this is exactly the ledger's normal damping power
/// times dt (tests/physics/test_kinematics.cpp checks that equality). Unit: J.
#include <millsim/wear_kit.hpp>

namespace millsim_wear_normal_damping_energy {

/// cn v_n^2 dt while the normal force is not clamped.
inline double normal_damping_energy(const millsim::WearInputs& w, double dt) {
  return w.clamped ? 0.0 : w.normal_damper * w.v_n * dt;
}

}  // namespace millsim_wear_normal_damping_energy
