#pragma once
/// The numbers a ball mill is set up from (docs/mills.md#mill-geometry): critical speed, ball count from a filling
/// ratio, and the initial lattice fill with its seeded perturbation. The `mill` body of a
/// scenario uses them (docs/mills.md).
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace millsim {

/// Critical speed omega_c = sqrt(g / r) of a mill of (mean) radius r, in rpm.
MILLSIM_API double critical_speed_rpm(double radius, double gravity);

/// Balls of a charge filling `filling` (fraction) of pi r_mean^2 L with balls and interstices:
/// floor(filling pi r^2 L (bulk density / ball density) / ball volume) (docs/mills.md#mill-geometry).
MILLSIM_API long long ball_count(double filling, double mean_radius, double length, double bulk_density,
                                 double ball_density, double ball_radius);

struct MILLSIM_API LatticeFill {
  double ball_radius = 0.0075;
  double gap = 0.1;              ///< between neighbouring balls, fraction of the radius (spacing 2r + gap r)
  double liner_clearance = 4.0;  ///< gap to the liner's innermost point, in radii
  double inner_radius = 0.4;     ///< the liner's innermost radius, m
  double y_low = 0.0, y_high = 1.0;  ///< axial extent; balls keep half a gap from both ends
  long long count = 0;
  double jitter = 0.04;          ///< uniform offset of each coordinate within +-jitter r
  std::uint64_t seed = 1;
};

/// Lattice sites in horizontal layers from the bottom up (z, then y, then x), each coordinate
/// perturbed by the seeded offset; no two balls touch and none touches the liner. Throws
/// InputError when the mill cannot hold `count` balls this way.
MILLSIM_API std::vector<Vec3> fill_mill_lattice(const LatticeFill& fill);

/// One ball size of a charge: the balls' radius and how many there are.
struct MILLSIM_API BallClass {
  double radius = 0.0;
  long long count = 0;
};

/// A ball of a mixed charge: where it starts and its radius.
struct MILLSIM_API ChargeBall {
  Vec3 centre;
  double radius = 0.0;
};

/// The most balls a charge may have (a larger count is a unit mistake, not a mill).
inline constexpr long long max_charge_balls = 1'000'000'000;

/// A charge of several sizes (docs/mills.md#the-charge): fill_mill_lattice's sites for the
/// largest ball (`fill.ball_radius` is set to it, `fill.count` to the total), then the classes'
/// balls dealt over the sites in a seeded random order (seed `fill.seed`, a stream of its own, so
/// the sites' offsets are those of a one-size charge), so that the sizes are mixed with no layering.
/// Every ball fits its site, none larger than the lattice's. Throws InputError as
/// fill_mill_lattice, or for no class or an empty one.
MILLSIM_API std::vector<ChargeBall> fill_mill_charge(LatticeFill fill, const std::vector<BallClass>& classes);

/// The mass of a ball of `radius` and `density`: density x 4/3 pi r^3.
MILLSIM_API double ball_mass(double radius, double density);

/// Ball counts per class from a total mass and mass fractions (summing to 1): the nearest whole
/// number of balls of mass density x 4/3 pi r^3 for each fraction of the total (max_charge_balls
/// + 1 for a count beyond it, which fill_mill_charge refuses).
MILLSIM_API std::vector<long long> counts_from_mass(double total_kg, const std::vector<double>& fractions,
                                                    const std::vector<double>& radii, double density);

/// What a `mill` body is, as built (docs/mills.md#outputs-of-a-mill-run): what the report and
/// the study need of it. `millsim check` and `run` print it and summary.json carries it in its
/// `derived` map as "<name>.<key>" numbers; these two functions are the only ones that spell the keys.
struct MILLSIM_API MillFacts {
  std::string name;                 ///< the liner mesh's name (the body's `name`)
  double mean_diameter_m = 0.0;     ///< of the circle of the liner's area
  double shell_diameter_m = 0.0;    ///< of the liner's outermost point: the density plot's extent
  double inner_diameter_m = 0.0;    ///< of the liner's innermost point (the lifter tips)
  double length_m = 0.0, y_centre_m = 0.0;
  double critical_speed_rpm = 0.0, rpm = 0.0, critical_pct = 0.0;
  double balls = 0.0;
  std::optional<double> filling_pct;  ///< the filling the whole number of balls gives, when given as a filling

  /// Adds "<name>.<key>" entries for every fact to `derived` (Scene::derived).
  void write_to(std::map<std::string, double>& derived) const;
  /// Every mill whose facts `derived` holds (none for a scene without a mill body), by name.
  static std::vector<MillFacts> read_from(const std::map<std::string, double>& derived);
};

}  // namespace millsim
