#pragma once
/// The time-step advisor (docs/physics.md#time-integration-and-time-step-rules): contact times, restitution, overlaps, the stability bound,
/// and the dt that keeps the artificial energy of the integrator within a budget, with the
/// artificial energy per collision p_n measured by this project's own integrator and law.
#include <millsim/export.hpp>
#include <millsim/params.hpp>
#include <millsim/scene.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace millsim {

class PluginRegistry;

/// Worst-case artificial energy fraction p_n of one collision integrated with n steps per
/// contact time, over where in a step the contact begins.
struct ArtificialEnergyPoint {
  double steps_per_contact;
  double p_n;             ///< max over onset phases of (e_eff(n)^2 / e_eff(converged)^2 - 1)
  double e_eff_worst;     ///< the effective restitution at that worst phase
};

/// Effective restitution of a head-on impact of two equal spheres under the linear law with
/// nominal restitution e, integrated with `steps_per_contact` steps per contact time, the
/// contact beginning at `phase` (0..1) of a step. Uses the registry's linear law plugin and the
/// kernel's integrator.
MILLSIM_API double measure_effective_restitution(const PluginRegistry& registry, double e, double steps_per_contact,
                                                 double phase);

/// The effective restitution at 10,000 steps per contact (the converged reference), measured
/// once per e and process.
MILLSIM_API double converged_restitution(const PluginRegistry& registry, double e);

/// p_n at steps per contact 4 ... 1000 for nominal restitution e. Cached in memory and in
/// $XDG_CACHE_HOME/millsim (or ~/.cache/millsim), keyed by e and the integrator version.
MILLSIM_API const std::vector<ArtificialEnergyPoint>& artificial_energy_table(const PluginRegistry& registry, double e);

/// p_tot = p_n e^2 / (1 - (1 + p_n) e^2): the artificial fraction of endless rebounds (docs/physics.md#time-integration-and-time-step-rules).
MILLSIM_API double total_artificial_fraction(double p_n, double e_eff);

struct MILLSIM_API ContactKindAdvice {
  std::string kind;           ///< "sphere-sphere" or "sphere-wall"
  double m_eff = 0.0;         ///< kg
  double cn = 0.0;            ///< N s/m
  double zeta = 0.0;          ///< damping ratio
  double contact_time = 0.0;  ///< s, pi / wd
  double e_nominal = 0.0;
  double e_effective = 0.0;   ///< with the no-attraction clamp, converged
  double max_overlap = 0.0;   ///< m, at the impact speed (undamped estimate)
  double steps_needed = 0.0;  ///< steps per contact for the energy budget
  double dt_budget = 0.0;     ///< s
};

struct MILLSIM_API TimestepAdvice {
  double kn = 0.0, kt = 0.0;
  double lightest_mass = 0.0;     ///< kg
  double stability_bound = 0.0;   ///< s, 0.22 sqrt(m_min / max(kn, kt))
  double impact_speed = 0.0;      ///< m/s
  double energy_budget = 0.0;
  std::vector<ContactKindAdvice> kinds;
  double dt_budget = 0.0;         ///< s, the smallest over the contact kinds
  double dt = 0.0;                ///< s, min(stability bound, dt_budget)
};

/// Advice for the scene's lightest sphere with the linear law's parameters `law`.
MILLSIM_API TimestepAdvice advise_timestep(const PluginRegistry& registry, const Scene& scene, const Params& law,
                                           double energy_budget, double impact_speed);

MILLSIM_API void print_advice(std::ostream& out, const TimestepAdvice& advice);

}  // namespace millsim
