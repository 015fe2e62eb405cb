#include <millsim/error.hpp>
#include <millsim/app/scene/mill.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace millsim {

double critical_speed_rpm(double radius, double gravity) {
  return std::sqrt(gravity / radius) * 60.0 / (2.0 * std::numbers::pi);
}

long long ball_count(double filling, double mean_radius, double length, double bulk_density, double ball_density,
                     double ball_radius) {
  const double pi = std::numbers::pi;
  const double charge_volume = filling * pi * mean_radius * mean_radius * length;
  const double ball_volume = 4.0 / 3.0 * pi * ball_radius * ball_radius * ball_radius;
  return static_cast<long long>(std::floor(charge_volume * bulk_density / ball_density / ball_volume));
}

std::vector<Vec3> fill_mill_lattice(const LatticeFill& f) {
  const double r = f.ball_radius, spacing = (2.0 + f.gap) * r, jitter = f.jitter * r;
  if (!(jitter < 0.5 * f.gap * r) && jitter > 0.0)
    throw InputError("the jitter (" + std::to_string(f.jitter) + " r) must stay below half the gap (" +
                     std::to_string(0.5 * f.gap) + " r), or balls start in contact");
  // centres within this radius keep the clearance to the liner even after the jitter (whose
  // radial reach is at most sqrt(2) jitter in the x-z plane)
  const double reach = f.inner_radius - r - f.liner_clearance * r - std::sqrt(2.0) * jitter;
  const double first_y = f.y_low + r + 0.5 * f.gap * r;
  const int layers = static_cast<int>(std::floor((f.y_high - f.y_low - 2.0 * r - f.gap * r) / spacing + 1e-9)) + 1;
  const double y0 = 0.5 * (f.y_low + f.y_high) - 0.5 * (layers - 1) * spacing;  // centred axially
  std::vector<Vec3> sites;
  const int across = static_cast<int>(std::floor(reach / spacing));
  for (int k = -across; k <= across && static_cast<long long>(sites.size()) < f.count; ++k) {
    const double z = k * spacing;
    for (int j = 0; j < layers && static_cast<long long>(sites.size()) < f.count; ++j)
      for (int i = -across; i <= across && static_cast<long long>(sites.size()) < f.count; ++i) {
        const double x = i * spacing;
        if (x * x + z * z <= reach * reach) sites.emplace_back(x, y0 + j * spacing, z);
      }
  }
  if (layers < 1 || y0 < first_y - 1e-12 || static_cast<long long>(sites.size()) < f.count) {
    std::ostringstream out;
    out << "the mill holds only " << sites.size() << " lattice sites (spacing " << spacing << " m, " << layers
        << " axial layers, " << f.liner_clearance << " r to the liner), not the " << f.count << " balls asked for";
    throw InputError(out.str());
  }
  std::mt19937_64 random(f.seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  if (jitter > 0.0)
    for (Vec3& p : sites) p += Vec3(offset(random), offset(random), offset(random));
  return sites;
}

std::vector<ChargeBall> fill_mill_charge(LatticeFill fill, const std::vector<BallClass>& classes) {
  if (classes.empty()) throw InputError("a charge needs at least one ball size");
  double largest = 0.0;
  long long total = 0;
  for (const BallClass& c : classes) {
    if (!(c.radius > 0.0) || c.count < 1) throw InputError("a ball size needs a radius > 0 and at least one ball");
    if (c.count > max_charge_balls - total)
      throw InputError("a charge of more than " + std::to_string(max_charge_balls) + " balls: not a mill scene");
    largest = std::max(largest, c.radius);
    total += c.count;
  }
  fill.ball_radius = largest;
  fill.count = total;
  const std::vector<Vec3> sites = fill_mill_lattice(fill);  // refuses a count the mill cannot hold, before any allocation of it
  std::vector<double> radius_of_ball;
  radius_of_ball.reserve(sites.size());
  for (const BallClass& c : classes) radius_of_ball.insert(radius_of_ball.end(), static_cast<std::size_t>(c.count), c.radius);
  if (classes.size() > 1) {  // one size: nothing to deal (and the same balls as a one-size charge)
    // Fisher-Yates with the generator's own integers: the same deal with any standard library
    std::mt19937_64 deal(fill.seed ^ 0x9e3779b97f4a7c15ULL);
    for (std::size_t i = radius_of_ball.size() - 1; i > 0; --i) std::swap(radius_of_ball[i], radius_of_ball[deal() % (i + 1)]);
  }
  std::vector<ChargeBall> balls(sites.size());
  for (std::size_t k = 0; k < sites.size(); ++k) balls[k] = {sites[k], radius_of_ball[k]};
  return balls;
}

double ball_mass(double radius, double density) { return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }

std::vector<long long> counts_from_mass(double total_kg, const std::vector<double>& fractions,
                                        const std::vector<double>& radii, double density) {
  std::vector<long long> counts;
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    const double balls = total_kg * fractions[k] / ball_mass(radii[k], density);
    counts.push_back(balls < static_cast<double>(max_charge_balls) ? std::llround(balls) : max_charge_balls + 1);
  }
  return counts;
}

namespace {

/// The facts and their keys, in one table for writing and reading.
struct MillFactKey {
  const char* key;
  double MillFacts::*value;
};

const MillFactKey mill_fact_keys[] = {
    {"mean_diameter_m", &MillFacts::mean_diameter_m},       {"shell_diameter_m", &MillFacts::shell_diameter_m},
    {"inner_diameter_m", &MillFacts::inner_diameter_m},     {"length_m", &MillFacts::length_m},
    {"y_centre_m", &MillFacts::y_centre_m},                 {"critical_speed_rpm", &MillFacts::critical_speed_rpm},
    {"rpm", &MillFacts::rpm},                               {"critical_pct", &MillFacts::critical_pct},
    {"balls", &MillFacts::balls}};
constexpr const char* filling_key = "filling_pct";

}  // namespace

void MillFacts::write_to(std::map<std::string, double>& derived) const {
  for (const MillFactKey& fact : mill_fact_keys) derived[name + "." + fact.key] = this->*fact.value;
  if (filling_pct) derived[name + "." + filling_key] = *filling_pct;
}

std::vector<MillFacts> MillFacts::read_from(const std::map<std::string, double>& derived) {
  const std::string marker = std::string(".") + mill_fact_keys[0].key;
  std::vector<MillFacts> mills;
  for (const auto& [key, value] : derived) {
    if (key.size() <= marker.size() || key.compare(key.size() - marker.size(), marker.size(), marker) != 0) continue;
    MillFacts facts;
    facts.name = key.substr(0, key.size() - marker.size());
    bool complete = true;
    for (const MillFactKey& fact : mill_fact_keys) {
      const auto it = derived.find(facts.name + "." + fact.key);
      if (it == derived.end()) complete = false;
      else facts.*fact.value = it->second;
    }
    const auto filling = derived.find(facts.name + "." + filling_key);
    if (filling != derived.end()) facts.filling_pct = filling->second;
    if (complete) mills.push_back(facts);
  }
  return mills;
}

}  // namespace millsim
