// The `charge` block of a `mill` body (docs/mills.md#the-charge): one ball size (ball_diameter,
// counted by `balls` or a filling ratio) or several (`sizes`, each by its mass share of a total
// mass or filling, or by its count), on the initial lattice with the sizes dealt over its sites.
#include "body_readers.hpp"

#include <millsim/app/scene/mill.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

namespace millsim {

namespace {

const ParamSpecs& charge_specs() {
  static const ParamSpecs specs{
      material_spec(),
      ParamSpec::number("ball_diameter", "m", "ball diameter (one size; or give sizes)").with_default("null").positive(),
      ParamSpec::node("sizes", "several sizes: [{diameter, mass_pct | count}, ...], mass_pct with mass or filling_pct "
                               "and bulk_density").with_default("null"),
      ParamSpec::integer("balls", "number of balls of ball_diameter (or give filling_pct and bulk_density)").with_default("null").positive(),
      ParamSpec::number("mass", "kg", "total mass of a charge of sizes given by mass_pct").with_default("null").positive(),
      ParamSpec::number("filling_pct", "%", "filling ratio of pi r_mean^2 L by balls with their interstices").with_default("null").positive(),
      ParamSpec::number("bulk_density", "kg/m^3", "bulk density of the charge (with filling_pct)").with_default("null").positive(),
      ParamSpec::number("gap", "-", "lattice gap between balls, fraction of the (largest) radius").with_default("0.1").positive(),
      ParamSpec::number("liner_clearance", "-", "gap to the liner's innermost point, in (largest) radii").with_default("4").non_negative(),
      ParamSpec::number("jitter", "-", "seeded uniform offset of each coordinate, fraction of the (largest) radius").with_default("0.04").non_negative(),
      ParamSpec::integer("seed", "seed of the offsets and of the sizes' order").with_default("1").non_negative()};
  return specs;
}

const ParamSpecs& size_specs() {
  static const ParamSpecs specs{
      ParamSpec::number("diameter", "m", "ball diameter").positive(),
      ParamSpec::number("mass_pct", "%", "this size's share of the charge's mass (all sizes' add up to 100)").with_default("null").positive(),
      ParamSpec::integer("count", "number of balls of this size").with_default("null").positive()};
  return specs;
}

/// A size as the block gives it.
struct GivenSize {
  double radius = 0.0;
  double mass_pct = NAN;
  long long count = 0;
};

/// The charge's total mass from a filling ratio: filling x pi r_mean^2 L x bulk density.
double filling_mass(const Params& charge, const ChargeSpace& space) {
  return charge.number("filling_pct") / 100.0 * std::numbers::pi * space.mean_radius * space.mean_radius * space.length *
         charge.number("bulk_density");
}

/// One size: its count, given or from the filling ratio; -1 after reporting an error.
long long one_size_count(const BlockValidator& check, const YAML::Node& where, const Params& charge,
                         const std::string& charge_path, const ChargeSpace& space, double ball_radius, double density) {
  if (charge.failed("balls") || charge.failed("filling_pct") || charge.failed("bulk_density")) return -1;
  if (charge.has("mass")) {
    check.error(where["mass"], join_path(charge_path, "mass"), "mass goes with sizes given by mass_pct; one size is counted by balls or filling_pct");
    return -1;
  }
  if (charge.has("balls") == (charge.has("filling_pct") || charge.has("bulk_density"))) {
    check.error(where, charge_path, "give either balls or filling_pct with bulk_density");
    return -1;
  }
  if (charge.has("balls")) return charge.integer("balls");
  if (!charge.has("filling_pct") || !charge.has("bulk_density")) {
    check.error(where, charge_path, "filling_pct needs bulk_density, and the other way round");
    return -1;
  }
  return ball_count(charge.number("filling_pct") / 100.0, space.mean_radius, space.length, charge.number("bulk_density"),
                    density, ball_radius);
}

/// The `sizes` list, each item validated; empty after reporting an error.
std::vector<GivenSize> read_sizes(const BlockValidator& check, const YAML::Node& list, const std::string& path) {
  if (!check.expect_sequence(list, path)) return {};
  if (list.size() == 0) {
    check.error(list, path, "expected at least one size");
    return {};
  }
  std::vector<GivenSize> sizes;
  bool ok = true;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item_path = join_path(path, std::to_string(i));
    const Params p = check.validate(list[i], item_path, size_specs());
    if (!p.has("diameter") || p.failed("mass_pct") || p.failed("count")) {
      ok = false;
      continue;
    }
    if (p.has("mass_pct") == p.has("count")) {
      check.error(list[i], item_path, "give exactly one of mass_pct or count");
      ok = false;
      continue;
    }
    for (const GivenSize& other : sizes)
      if (other.radius == 0.5 * p.number("diameter")) {
        check.error(list[i]["diameter"], join_path(item_path, "diameter"), "this diameter is given twice: give each size once");
        ok = false;
      }
    sizes.push_back({0.5 * p.number("diameter"), p.has("mass_pct") ? p.number("mass_pct") : NAN,
                     p.has("count") ? p.integer("count") : 0});
  }
  return ok ? sizes : std::vector<GivenSize>{};
}

/// The classes of a `sizes` charge: counts given, or from mass shares of its total mass (`mass`,
/// or the filling ratio); empty after reporting an error.
std::vector<BallClass> size_classes(const BlockValidator& check, const YAML::Node& where, const Params& charge,
                                    const std::string& charge_path, const ChargeSpace& space, double density) {
  if (charge.failed("mass") || charge.failed("filling_pct") || charge.failed("bulk_density") || charge.failed("balls")) return {};
  const std::vector<GivenSize> sizes = read_sizes(check, charge.node("sizes"), join_path(charge_path, "sizes"));
  if (sizes.empty()) return {};
  const bool by_mass = std::isfinite(sizes.front().mass_pct);
  for (const GivenSize& s : sizes)
    if (std::isfinite(s.mass_pct) != by_mass) {
      check.error(where["sizes"], join_path(charge_path, "sizes"), "give every size by mass_pct or every size by count, not a mix");
      return {};
    }
  if (charge.has("balls")) {
    check.error(where["balls"], join_path(charge_path, "balls"), "balls counts one size: with sizes give each size's count, or mass_pct with mass or filling_pct");
    return {};
  }
  std::vector<BallClass> classes;
  if (!by_mass) {
    if (charge.has("mass") || charge.has("filling_pct") || charge.has("bulk_density")) {
      check.error(where, charge_path, "sizes given by count set the charge: give no mass or filling_pct as well");
      return {};
    }
    for (const GivenSize& s : sizes) classes.push_back({s.radius, s.count});
    return classes;
  }
  double total_pct = 0.0;
  for (const GivenSize& s : sizes) total_pct += s.mass_pct;
  if (std::abs(total_pct - 100.0) > 1e-4 * 100.0) {  // shares rounded to 4 digits still add up
    std::ostringstream out;
    out << "the sizes' mass_pct add up to " << total_pct << ", not 100";
    check.error(where["sizes"], join_path(charge_path, "sizes"), out.str());
    return {};
  }
  const bool by_filling = charge.has("filling_pct") && charge.has("bulk_density");
  if (charge.has("mass") == by_filling || (!by_filling && (charge.has("filling_pct") || charge.has("bulk_density")))) {
    check.error(where, charge_path, "sizes by mass_pct need the charge's mass: give mass, or filling_pct with bulk_density");
    return {};
  }
  const double total_kg = charge.has("mass") ? charge.number("mass") : filling_mass(charge, space);
  std::vector<double> fractions, radii;
  for (const GivenSize& s : sizes) fractions.push_back(s.mass_pct / 100.0), radii.push_back(s.radius);
  const std::vector<long long> counts = counts_from_mass(total_kg, fractions, radii, density);
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (counts[k] < 1) {
      std::ostringstream out;
      out << "size " << 2e3 * sizes[k].radius << " mm gets no ball from " << sizes[k].mass_pct << " % of " << total_kg << " kg";
      check.error(where["sizes"][k], join_path(charge_path, "sizes." + std::to_string(k)), out.str());
      return {};
    }
    classes.push_back({sizes[k].radius, counts[k]});
  }
  return classes;
}

}  // namespace

bool add_mill_charge(const BlockValidator& check, const Params& params, const std::string& path,
                     const ChargeSpace& space, Scene& scene, MillFacts& facts) {
  const std::string charge_path = join_path(path, "charge");
  const YAML::Node where = params.node("charge");
  Params charge = check.validate(where, charge_path, charge_specs());
  const int ball_material = find_material(check, charge, where, charge_path, scene);
  if (ball_material < 0 || charge.failed("ball_diameter") || charge.failed("sizes")) return false;
  if (!charge.has("ball_diameter") && !charge.has("sizes")) {
    check.error(where, join_path(charge_path, "ball_diameter"), "missing required key: give ball_diameter (one size) or sizes (several)");
    return false;
  }
  if (charge.has("ball_diameter") && charge.has("sizes")) {
    check.error(where["sizes"], join_path(charge_path, "sizes"), "give ball_diameter (one size) or sizes (several), not both");
    return false;
  }
  const double density = scene.materials[ball_material].density;
  std::vector<BallClass> classes;
  if (charge.has("ball_diameter")) {
    const double radius = 0.5 * charge.number("ball_diameter");
    const long long balls = one_size_count(check, where, charge, charge_path, space, radius, density);
    if (balls < 0) return false;
    classes.push_back({radius, balls});
  } else {
    classes = size_classes(check, where, charge, charge_path, space, density);
    if (classes.empty()) return false;
  }
  LatticeFill fill;
  fill.gap = charge.number("gap");
  fill.liner_clearance = charge.number("liner_clearance");
  fill.inner_radius = space.inner_radius;
  fill.y_low = space.y - 0.5 * space.length;
  fill.y_high = space.y + 0.5 * space.length;
  fill.jitter = charge.number("jitter");
  fill.seed = static_cast<std::uint64_t>(charge.integer("seed"));
  std::vector<ChargeBall> balls;
  try {
    balls = fill_mill_charge(fill, classes);
  } catch (const InputError& e) {
    check.error(where, charge_path, e.what());
    return false;
  }
  for (const ChargeBall& b : balls) scene.spheres.add(b.centre, b.radius, density, ball_material);
  double mass = 0.0;  // per class: count x ball mass, as a one-size charge always had it
  for (const BallClass& c : classes) mass += static_cast<double>(c.count) * ball_mass(c.radius, density);
  const double pi = std::numbers::pi, r = space.mean_radius;
  facts.balls = static_cast<double>(balls.size());
  if (charge.has("bulk_density"))  // the filling the whole numbers of balls give
    facts.filling_pct = 100.0 * mass / charge.number("bulk_density") / (pi * r * r * space.length);
  return true;
}

}  // namespace millsim
