#pragma once
/// The increment of the wear model `sliding_energy` (docs/wear.md#the-six-measures,
/// docs/physics.md#wear-measures).
///
/// What it models: the work of friction while a ball slips on the liner (abrasion by sliding).
///
///   dW = F_t . v_t dt   while sliding (the tangential force at its Coulomb limit mu |F_n|),  0 otherwise
///
/// with F_t the tangential force on the liner (spring + damper, after the Coulomb limit) and v_t
/// the ball's tangential velocity relative to the liner at the contact point, spin included.
///
/// Why so: while sliding, F_t is parallel to the slip, so this is the energy friction dissipates;
/// a ball thrown along the floor loses (1/7) m v0^2 this way until it rolls
/// (tests/physics/test_wear_models.cpp). The velocity is the contact law's (the half step before
/// the force time), where the ledger re-books sliding power with the average of the half steps
/// around the kick (docs/physics.md#contact-kinematics). Unit: J.
#include <millsim/wear_kit.hpp>

namespace millsim_wear_sliding_energy {

/// F_t . v_t dt while sliding.
inline double sliding_energy(const millsim::WearInputs& w, double dt) {
  return w.sliding ? w.tangential_force.dot(w.v_t) * dt : 0.0;
}

}  // namespace millsim_wear_sliding_energy
