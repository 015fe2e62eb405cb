#pragma once
/// The increment of the wear model `finnie` (docs/wear.md#the-six-measures,
/// docs/physics.md#wear-measures).
///
/// What it models: Finnie's erosion of a ductile surface by a particle striking it at angle a to
/// the surface (the particle cuts a chip whose volume depends on the angle), on a contact's first
/// step only:
///
///   dW = f(a) m |v|^2,   sin a = |v_n| / |v|,
///   f(a) = cos^2(a) / 3             if tan a > 1/3,
///          sin(2a) - 3 sin^2(a)     otherwise
///
/// with m the ball's mass and v its velocity relative to the liner at the contact point (v_n
/// normal, v_t tangential, spin included).
///
/// Why so: Finnie's two branches meet at tan a = 1/3 (f = 0.3, the largest cut); a head-on
/// impact (a = 90 degrees) cuts nothing (f = 0) and a grazing one little (f = 0.2516 at 10
/// degrees, 1/6 at 45). It counts each impact once, when the contact begins (WearInputs::is_new),
/// as the source study does; the velocity is the one the contact law sees on that step. Unit: J
/// (no 1/2: the source's definition).
#include <millsim/wear_kit.hpp>

#include <algorithm>
#include <cmath>

namespace millsim_wear_finnie {

/// Finnie's angle factor for an impact at angle a to the surface (rad): cos^2(a) / 3 above
/// tan(a) = 1/3, sin(2a) - 3 sin^2(a) below (the two meet at 0.3).
inline double finnie_factor(double a) {
  const double s = std::sin(a), c = std::cos(a);
  return std::tan(a) > 1.0 / 3.0 ? c * c / 3.0 : std::sin(2.0 * a) - 3.0 * s * s;
}
/// On a contact's first step only: f(a) m |v|^2, v the ball's velocity relative to the surface at
/// the contact point, sin a = |v_n| / |v|.
inline double finnie(const millsim::WearInputs& w) {
  if (!w.is_new) return 0.0;
  const double speed2 = w.v_n * w.v_n + w.v_t.squaredNorm();
  if (!(speed2 > 0.0)) return 0.0;
  return finnie_factor(std::asin(std::min(1.0, std::abs(w.v_n) / std::sqrt(speed2)))) * w.mass * speed2;
}

}  // namespace millsim_wear_finnie
