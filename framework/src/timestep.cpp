#include <millsim/registry.hpp>
#include <millsim/scenario.hpp>
#include <millsim/simulation.hpp>
#include <millsim/timestep.hpp>
#include <millsim/version.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

constexpr const char* integrator_version = "leapfrog-half-first-kick-1";
constexpr double reference_radius = 0.0075, reference_density = 7640.0, reference_kn = 1e5;

double sphere_mass(double r, double density) { return 4.0 / 3.0 * std::numbers::pi * density * r * r * r; }

double damping_ratio(double cn, double m_eff, double kn) { return cn / (2.0 * std::sqrt(m_eff * kn)); }

double contact_time(double m_eff, double kn, double zeta) {
  return std::numbers::pi / (std::sqrt(kn / m_eff) * std::sqrt(std::max(1e-300, 1.0 - zeta * zeta)));
}

double restitution_of(double zeta) {
  if (zeta >= 1.0) return 0.0;
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

double zeta_of(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

std::string text(double x) {
  std::ostringstream out;
  out << std::setprecision(17) << x;
  return out.str();
}

fs::path cache_folder() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "millsim";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "millsim";
  return {};
}

const std::vector<double>& table_steps() {
  static const std::vector<double> n{4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 40, 50, 70, 100, 150, 200, 300, 500, 1000};
  return n;
}

}  // namespace

double measure_effective_restitution(const PluginRegistry& registry, double e, double steps_per_contact,
                                     double phase) {
  const double m = sphere_mass(reference_radius, reference_density);
  const double zeta = zeta_of(e);
  const double dt = contact_time(0.5 * m, reference_kn, zeta) / steps_per_contact;
  const double closing = 1.0, gap = closing * (2.0 + phase) * dt;
  const std::string yaml = R"(
materials: {steel: {density: )" + text(reference_density) + R"(}}
gravity: [0, 0, 0]
time: {dt: )" + text(dt) + R"(, end: 1.0}
bodies:
  - {type: spheres, material: steel, radius: )" + text(reference_radius) + R"(,
     positions: [[0, 0, 0], [)" + text(2 * reference_radius + gap) + R"(, 0, 0]],
     velocities: [[0.5, 0, 0], [-0.5, 0, 0]]}
contact: {type: linear_spring_slider_damper, kn: )" + text(reference_kn) + R"(, restitution: )" + text(e) +
                           R"(, damping_mass: per_contact, mu: 0}
)";
  // The registry is only read; load_scenario_text needs a mutable one for scenario plugin paths.
  Scenario scenario = load_scenario_text(yaml, "restitution-probe", {}, const_cast<PluginRegistry&>(registry));
  Simulation sim(scenario, registry, fs::temp_directory_path());
  bool touched = false;
  const long limit = static_cast<long>(20 * steps_per_contact) + 100;
  for (long k = 0; k < limit; ++k) {
    sim.step();
    const bool touching = sim.contacts().size() > 0;
    if (touched && !touching) break;
    touched = touched || touching;
  }
  const Spheres& s = sim.scene().spheres;
  return (s.v[1].x() - s.v[0].x()) / closing;
}

double converged_restitution(const PluginRegistry& registry, double e) {
  static std::mutex mutex;
  static std::map<std::string, double> values;
  std::lock_guard lock(mutex);
  const std::string key = text(e);
  if (auto it = values.find(key); it != values.end()) return it->second;
  return values[key] = measure_effective_restitution(registry, e, 10000.0, 0.5);
}

const std::vector<ArtificialEnergyPoint>& artificial_energy_table(const PluginRegistry& registry, double e) {
  static std::mutex mutex;
  static std::map<std::string, std::vector<ArtificialEnergyPoint>> tables;
  std::lock_guard lock(mutex);
  const std::string key = text(e);
  if (auto it = tables.find(key); it != tables.end()) return it->second;

  const fs::path folder = cache_folder();
  const fs::path file = folder.empty() ? fs::path()
                                       : folder / ("restitution-" + std::string(MILLSIM_VERSION) + "-" +
                                                   integrator_version + "-e" + key + ".csv");
  std::vector<ArtificialEnergyPoint> table;
  if (!file.empty()) {
    std::ifstream in(file);
    ArtificialEnergyPoint p{};
    char comma = 0;
    while (in >> p.steps_per_contact >> comma >> p.p_n >> comma >> p.e_eff_worst) table.push_back(p);
    if (table.size() != table_steps().size()) table.clear();
  }
  if (table.empty()) {
    const double converged = converged_restitution(registry, e);
    for (double n : table_steps()) {
      ArtificialEnergyPoint worst{n, -1e300, converged};
      for (int k = 0; k < 16; ++k) {
        const double e_eff = measure_effective_restitution(registry, e, n, (k + 0.5) / 16.0);
        const double p = converged > 0.0 ? e_eff * e_eff / (converged * converged) - 1.0 : 0.0;
        if (p > worst.p_n) worst = {n, p, e_eff};
      }
      table.push_back(worst);
    }
    if (!file.empty()) {  // written aside, then renamed: concurrent runs never read half a file
      std::error_code error;
      fs::create_directories(folder, error);
      const fs::path partial = file.string() + "." + std::to_string(::getpid()) + ".tmp";
      {
        std::ofstream out(partial);
        out << std::setprecision(17);
        for (const auto& p : table) out << p.steps_per_contact << ',' << p.p_n << ',' << p.e_eff_worst << '\n';
      }
      fs::rename(partial, file, error);
      if (error) fs::remove(partial, error);
    }
  }
  return tables.emplace(key, std::move(table)).first->second;
}

double total_artificial_fraction(double p_n, double e_eff) {
  const double denominator = 1.0 - (1.0 + p_n) * e_eff * e_eff;
  if (denominator <= 0.0) return std::numeric_limits<double>::infinity();
  return p_n * e_eff * e_eff / denominator;
}

namespace {

/// Smallest steps per contact from which p_tot stays within the budget (log-interpolated).
double steps_for_budget(const std::vector<ArtificialEnergyPoint>& table, double e_eff, double budget) {
  std::size_t first_ok = table.size();
  for (std::size_t i = table.size(); i-- > 0;) {
    if (total_artificial_fraction(table[i].p_n, e_eff) > budget) break;
    first_ok = i;
  }
  if (first_ok == table.size()) return table.back().steps_per_contact * 2.0;  // beyond the table
  if (first_ok == 0) return table.front().steps_per_contact;
  const auto& a = table[first_ok - 1];
  const auto& b = table[first_ok];
  const double pa = total_artificial_fraction(a.p_n, e_eff), pb = total_artificial_fraction(b.p_n, e_eff);
  if (!std::isfinite(pa)) return b.steps_per_contact;
  const double f = (pa - budget) / (pa - pb);
  return std::exp(std::log(a.steps_per_contact) + f * (std::log(b.steps_per_contact) - std::log(a.steps_per_contact)));
}

}  // namespace

TimestepAdvice advise_timestep(const PluginRegistry& registry, const Scene& scene, const Params& law,
                               double energy_budget, double impact_speed) {
  if (scene.spheres.size() == 0) throw InputError("timestep advice needs at least one sphere");
  TimestepAdvice advice;
  advice.kn = law.number("kn");
  advice.kt = law.has("kt") ? law.number("kt") : advice.kn;
  advice.energy_budget = energy_budget;
  advice.impact_speed = impact_speed;
  const auto& m = scene.spheres.m;
  advice.lightest_mass = *std::min_element(m.begin(), m.end());
  advice.stability_bound = 0.22 * std::sqrt(advice.lightest_mass / std::max(advice.kn, advice.kt));

  const bool per_contact = law.has("restitution") && law.string("damping_mass") == "per_contact";
  const double pair_cn = law.has("restitution")
                             ? 2.0 * zeta_of(law.number("restitution")) * std::sqrt(0.5 * advice.lightest_mass * advice.kn)
                             : law.number("cn");
  std::vector<std::pair<std::string, double>> kinds{{"sphere-sphere", 0.5 * advice.lightest_mass}};
  if (!scene.meshes.empty() || !scene.planes.empty()) kinds.emplace_back("sphere-wall", advice.lightest_mass);

  advice.dt_budget = std::numeric_limits<double>::infinity();
  for (const auto& [name, m_eff] : kinds) {
    ContactKindAdvice k;
    k.kind = name;
    k.m_eff = m_eff;
    k.cn = per_contact ? 2.0 * zeta_of(law.number("restitution")) * std::sqrt(m_eff * advice.kn) : pair_cn;
    k.zeta = damping_ratio(k.cn, m_eff, advice.kn);
    k.contact_time = contact_time(m_eff, advice.kn, k.zeta);
    k.e_nominal = restitution_of(k.zeta);
    k.max_overlap = impact_speed * std::sqrt(m_eff / advice.kn);
    if (k.e_nominal > 0.0) {
      const auto& table = artificial_energy_table(registry, k.e_nominal);
      k.e_effective = converged_restitution(registry, k.e_nominal);
      k.steps_needed = steps_for_budget(table, k.e_effective, energy_budget);
    } else {
      k.steps_needed = table_steps().front();  // overdamped: no rebound, no growth
    }
    k.dt_budget = k.contact_time / k.steps_needed;
    advice.dt_budget = std::min(advice.dt_budget, k.dt_budget);
    advice.kinds.push_back(k);
  }
  advice.dt = std::min(advice.stability_bound, advice.dt_budget);
  return advice;
}

void print_advice(std::ostream& out, const TimestepAdvice& a) {
  out << std::setprecision(4);
  out << "linear spring-slider-damper: kn = " << a.kn << " N/m, kt = " << a.kt << " N/m, lightest sphere "
      << a.lightest_mass * 1e3 << " g\n";
  for (const auto& k : a.kinds) {
    out << "  " << k.kind << " (m_eff = " << k.m_eff * 1e3 << " g):\n"
        << "    damping coefficient cn      " << k.cn << " N s/m\n"
        << "    damping ratio               " << k.zeta << "\n"
        << "    contact time                " << k.contact_time << " s\n"
        << "    restitution nominal         " << k.e_nominal << "\n"
        << "    restitution effective       " << k.e_effective << " (no-attraction clamp)\n"
        << "    max overlap (" << a.impact_speed << " m/s)   " << k.max_overlap * 1e3 << " mm\n"
        << "    steps per contact for " << a.energy_budget * 100 << " % artificial energy: " << k.steps_needed
        << " (dt = " << k.dt_budget << " s)\n";
  }
  out << "  stability bound 0.22 sqrt(m/k)  " << a.stability_bound << " s\n"
      << "  energy-budget dt                " << a.dt_budget << " s\n"
      << "recommended dt " << a.dt << " s\n";
}

}  // namespace millsim
