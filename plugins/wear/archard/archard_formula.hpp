#pragma once
/// The increment of the wear model `archard` (docs/wear.md#the-six-measures,
/// docs/physics.md#wear-measures).
///
/// What it models: Archard's law of sliding wear, the worn volume proportional to the normal load
/// times the distance slid, V = K |F_n| s / H, here without its material constant K / H:
///
///   dW = |F_n| |v_t| dt   on every contact-step, sticking or sliding
///
/// with |F_n| the normal force (after the no-attraction clamp) and v_t the ball's tangential
/// velocity relative to the liner at the contact point, spin included.
///
/// Why so: the constant is a property of the liner's material, fitted to measured wear (the wear
/// study's K, docs/wear-study.md#calibration-wear_constant-calibrate), so the model accumulates
/// load times distance and K scales it. While sliding |F_t| = mu |F_n|, so there Archard is sliding energy / mu.
/// Unit: N m.
#include <millsim/wear_kit.hpp>

namespace millsim_wear_archard {

/// |F_n| |v_t| dt (N m).
inline double archard(const millsim::WearInputs& w, double dt) { return w.normal_force * w.v_t.norm() * dt; }

}  // namespace millsim_wear_archard
