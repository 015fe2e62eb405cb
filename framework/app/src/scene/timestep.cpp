#include <millsim/registry.hpp>
#include <millsim/app/scene/timestep.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <set>

namespace millsim {

double converged_restitution(const TimestepData& law, const ImpactPair& pair, double contact_time) {
  return law.effective_restitution(pair, contact_time / converged_steps_per_contact, 0.5);
}

ArtificialEnergy artificial_energy(const TimestepData& law, const ImpactPair& pair, double contact_time,
                                   double converged, double steps_per_contact, int phases) {
  ArtificialEnergy worst{steps_per_contact, -std::numeric_limits<double>::infinity(), converged, 0.0};
  const double dt = contact_time / steps_per_contact;
  for (int k = 0; k < phases; ++k) {
    const double phase = (k + 0.5) / phases;
    const double e_eff = law.effective_restitution(pair, dt, phase);
    const double p = converged > 0.0 ? e_eff * e_eff / (converged * converged) - 1.0 : 0.0;
    if (p > worst.p_n) worst = {steps_per_contact, p, e_eff, phase};
  }
  return worst;
}

double total_artificial_fraction(double p_n, double e_eff) {
  const double denominator = 1.0 - (1.0 + p_n) * e_eff * e_eff;
  if (denominator <= 0.0) return std::numeric_limits<double>::infinity();
  return p_n * e_eff * e_eff / denominator;
}

namespace {

constexpr double fewest_steps = 4.0, most_steps = 2000.0, grid_factor = 1.1;

/// The fewest steps per contact from which `fraction(n)` stays within the budget on a geometric
/// grid up to most_steps (p_n oscillates with n, so every grid point above must pass), then
/// refined by bisection below the lowest passing point. Returns most_steps when even that fails.
template <class Fraction>
std::pair<double, double> steps_for_budget(Fraction fraction, double budget) {
  std::vector<double> grid;
  for (double n = fewest_steps; n < most_steps; n *= grid_factor) grid.push_back(n);
  grid.push_back(most_steps);
  std::size_t lowest_ok = grid.size();
  double lowest_ok_fraction = std::numeric_limits<double>::infinity();
  for (std::size_t i = grid.size(); i-- > 0;) {
    const double f = fraction(grid[i]);
    if (!(f <= budget)) break;
    lowest_ok = i;
    lowest_ok_fraction = f;
  }
  if (lowest_ok == grid.size()) return {most_steps, fraction(most_steps)};
  if (lowest_ok == 0) return {grid[0], lowest_ok_fraction};
  double failing = grid[lowest_ok - 1], passing = grid[lowest_ok];
  for (int iteration = 0; iteration < 12; ++iteration) {
    const double middle = std::sqrt(failing * passing);
    const double f = fraction(middle);
    if (f <= budget) {
      passing = middle;
      lowest_ok_fraction = f;
    } else {
      failing = middle;
    }
  }
  return {passing, lowest_ok_fraction};
}

/// The spheres that stand for each material's sizes: one of every distinct mass, or the lightest
/// and the heaviest when a material has more than `most` (a continuous size distribution).
std::map<int, std::vector<std::size_t>> size_classes(const Spheres& s, std::size_t most = 8) {
  std::map<int, std::map<double, std::size_t>> by_mass;  // material -> mass -> a sphere of it
  for (std::size_t i = 0; i < s.size(); ++i) by_mass[s.material[i]].try_emplace(s.m[i], i);
  std::map<int, std::vector<std::size_t>> classes;
  for (const auto& [material, masses] : by_mass) {
    std::vector<std::size_t>& chosen = classes[material];
    if (masses.size() <= most) {
      for (const auto& [mass, i] : masses) chosen.push_back(i);
    } else {
      chosen = {masses.begin()->second, masses.rbegin()->second};
    }
  }
  return classes;
}

/// Every kind of impact the scene can have: every pair of its size classes (size_classes) and
/// each class against every wall material. A material of one size is named by itself, one of
/// several by itself and the diameter.
std::vector<std::pair<std::string, ImpactPair>> impact_kinds(const Scene& scene, double impact_speed) {
  const Spheres& s = scene.spheres;
  const std::map<int, std::vector<std::size_t>> classes = size_classes(s);
  std::vector<std::pair<int, std::size_t>> members;  // (material, sphere), lightest first per material
  for (const auto& [material, spheres] : classes)
    for (std::size_t i : spheres) members.emplace_back(material, i);
  std::set<int> walls;
  for (const Mesh& mesh : scene.meshes) walls.insert(mesh.material);
  for (const Plane& plane : scene.planes) walls.insert(plane.material);
  auto material_name = [&](int material) { return scene.materials[static_cast<std::size_t>(material)].name; };
  auto name = [&](int material, std::size_t i) {
    if (classes.at(material).size() == 1) return material_name(material);
    std::ostringstream out;
    out << material_name(material) << " " << std::setprecision(4) << 2e3 * s.r[i] << " mm";
    return out.str();
  };
  std::vector<std::pair<std::string, ImpactPair>> kinds;
  for (std::size_t a = 0; a < members.size(); ++a) {
    const auto [ma, i] = members[a];
    for (std::size_t b = a; b < members.size(); ++b) {
      const auto [mb, j] = members[b];
      kinds.emplace_back("sphere-sphere " + name(ma, i) + "/" + name(mb, j),
                         ImpactPair{ma, s.m[i], s.r[i], false, mb, s.m[j], s.r[j], impact_speed});
    }
    for (int wall : walls)
      kinds.emplace_back("sphere-wall " + name(ma, i) + "/" + material_name(wall),
                         ImpactPair{ma, s.m[i], s.r[i], true, wall, 0.0, 0.0, impact_speed});
  }
  return kinds;
}

ImpactAdvice advise_impact(const TimestepData& law, const std::string& kind, const ImpactPair& pair, double budget) {
  ImpactAdvice advice;
  advice.kind = kind;
  advice.pair = pair;
  advice.timing = law.impact_timing(pair);
  const double tc = advice.timing.contact_time;
  if (!(tc > 0.0 && std::isfinite(tc)) || !(advice.timing.stability_bound > 0.0) ||
      !std::isfinite(advice.timing.stability_bound))
    throw InputError("the contact law's time-step data for " + kind + " are not finite and positive (contact time " +
                     std::to_string(tc) + " s, stability bound " + std::to_string(advice.timing.stability_bound) +
                     " s): check its parameters, or give dt in seconds");
  advice.e_effective = converged_restitution(law, pair, tc);
  if (!(advice.e_effective > 0.0)) {  // no rebound: nothing for the integrator to amplify
    advice.steps_needed = fewest_steps;
    advice.note = "no rebound (overdamped)";
  } else {
    const double e = advice.e_effective;
    auto p_n = [&](double n) { return artificial_energy(law, pair, tc, e, n).p_n; };
    auto [steps, fraction] = steps_for_budget([&](double n) { return total_artificial_fraction(p_n(n), e); }, budget);
    if (!std::isfinite(fraction)) {  // e_eff near 1: every p_n > 0 adds up without bound
      std::tie(steps, fraction) = steps_for_budget(p_n, budget);
      advice.per_collision = true;
      advice.note = "rebounds do not die out (e_eff " + std::to_string(e) + "): the budget bounds one collision's p_n";
    }
    if (!(fraction <= budget)) {
      advice.budget_met = false;
      advice.note += std::string(advice.note.empty() ? "" : "; ") + "the budget is not met within " +
                     std::to_string(static_cast<int>(most_steps)) + " steps per contact";
    }
    advice.steps_needed = steps;
    advice.p_total = fraction;
  }
  advice.dt_budget = tc / advice.steps_needed;
  return advice;
}

[[noreturn]] void fail_at_dt(const Scenario& scenario, const std::string& message) {
  Diagnostics diagnostics;
  BlockValidator check(scenario.context, diagnostics);
  check.error(scenario.root["time"]["dt"], "time.dt", message);
  diagnostics.throw_if_any();
  throw InputError(message);
}

}  // namespace

TimestepAdvice advise_timestep(const Scenario& scenario, const PluginRegistry& registry, double energy_budget,
                               double impact_speed) {
  const Scene& scene = scenario.scene;
  if (scene.spheres.size() == 0) fail_at_dt(scenario, "time-step advice needs at least one sphere");
  const PluginSelection& law_selection = scenario.contact_law;
  const PluginPtr<ContactLaw> law =
      registry.create<ContactLaw>(PluginKind::contact, law_selection.name, {law_selection.params, scene, scenario.dir, {}});
  const auto* data = dynamic_cast<const TimestepData*>(law.get());
  if (data == nullptr)
    fail_at_dt(scenario, "the contact law '" + law_selection.name +
                             "' provides no time-step data (it does not implement TimestepData, "
                             "docs/writing-plugins.md); give dt in seconds");
  TimestepAdvice advice;
  advice.law = law_selection.name;
  advice.energy_budget = energy_budget;
  advice.impact_speed = impact_speed;
  advice.stability_bound = advice.dt_budget = std::numeric_limits<double>::infinity();
  for (const auto& [kind, pair] : impact_kinds(scene, impact_speed)) {
    advice.impacts.push_back(advise_impact(*data, kind, pair, energy_budget));
    advice.stability_bound = std::min(advice.stability_bound, advice.impacts.back().timing.stability_bound);
    advice.dt_budget = std::min(advice.dt_budget, advice.impacts.back().dt_budget);
  }
  advice.dt = std::min(advice.stability_bound, advice.dt_budget);
  return advice;
}

void resolve_auto_timestep(Scenario& scenario, const PluginRegistry& registry) {
  if (!scenario.time.dt_auto) return;
  const TimestepAdvice advice = advise_timestep(scenario, registry, scenario.time.energy_budget, scenario.time.impact_speed);
  for (const ImpactAdvice& impact : advice.impacts)
    if (!impact.budget_met)
      fail_at_dt(scenario, "dt: auto cannot meet the energy budget " + std::to_string(scenario.time.energy_budget) +
                               " for " + impact.kind + " (" + impact.note +
                               "); give dt in seconds or a larger time.energy_budget (see millsim timestep)");
  scenario.time.dt = advice.dt;
  scenario.root["time"]["dt"] = advice.dt;  // the resolved scenario states the number that was used
}

void print_advice(std::ostream& out, const TimestepAdvice& a) {
  out << std::setprecision(4);
  out << "contact law " << a.law << ", impact speed " << a.impact_speed << " m/s, energy budget "
      << a.energy_budget * 100 << " %\n";
  for (const auto& k : a.impacts) {
    out << "  " << k.kind << " (m_eff = " << k.pair.m_eff() * 1e3 << " g):\n";
    for (const auto& [name, value] : k.timing.details) out << "    " << std::left << std::setw(28) << name << value << "\n";
    out << "    contact time                " << k.timing.contact_time << " s\n"
        << "    restitution nominal         " << k.timing.nominal_restitution << "\n"
        << "    restitution effective       " << k.e_effective << " (no-attraction clamp)\n"
        << "    max overlap (" << a.impact_speed << " m/s)   " << k.timing.max_overlap * 1e3 << " mm\n"
        << "    stability bound             " << k.timing.stability_bound << " s\n"
        << "    steps per contact for " << a.energy_budget * 100 << " % artificial energy: " << k.steps_needed
        << " (" << (k.per_collision ? "p_n " : "p_tot ") << k.p_total * 100 << " %, dt = " << k.dt_budget << " s)\n";
    if (!k.note.empty()) out << "    note: " << k.note << "\n";
  }
  out << "  stability bound 0.22 sqrt(m/k)  " << a.stability_bound << " s\n"
      << "  energy-budget dt                " << a.dt_budget << " s\n"
      << "recommended dt " << a.dt << " s\n";
}

}  // namespace millsim
