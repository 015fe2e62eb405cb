#pragma once
/// The increment of the wear model `excess_kinetic_energy` (docs/wear.md#the-six-measures,
/// docs/physics.md#wear-measures).
///
/// What it models: the impact energy a ball brings to the liner, counted once per impact, when
/// the contact begins, and only for impacts faster than a threshold (slow touches of a ball
/// resting or rolling on the liner do not wear it by impact):
///
///   dW = m v_n^2   on a contact's first step, if v_n > 0.1 m/s;  0 otherwise
///
/// with m the ball's mass and v_n its normal velocity relative to the liner at the contact point
/// (> 0 approaching).
///
/// Why so: it is the source study's definition as it stands, with no 1/2 and nothing subtracted
/// (not the kinetic energy above a threshold energy, despite the name); keeping it makes the
/// results comparable with the source's. Unit: J.
#include <millsim/wear_kit.hpp>

namespace millsim_wear_excess_kinetic_energy {

/// On a contact's first step only: m v_n^2 if v_n > 0.1 m/s (no 1/2, nothing subtracted).
inline double excess_kinetic_energy(const millsim::WearInputs& w) {
  return w.is_new && w.v_n > 0.1 ? w.mass * w.v_n * w.v_n : 0.0;
}

}  // namespace millsim_wear_excess_kinetic_energy
