#pragma once
/// The time-step advisor (docs/physics.md#time-step-advisor): for every kind of impact a scene
/// can have, the contact law's own time-step data (TimestepData: contact time, stability bound,
/// restitution) and the dt that keeps the integrator's artificial energy within a budget, with
/// the artificial energy per collision p_n measured through the law's effective restitution.
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>
#include <millsim/scenario.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace millsim {

class PluginRegistry;

/// Onset phases of a contact within a step over which the worst p_n is taken.
inline constexpr int advisor_phases = 256;
/// Steps per contact time of the converged reference restitution.
inline constexpr double converged_steps_per_contact = 10000.0;

/// Worst-case artificial energy of one collision integrated with `steps_per_contact` steps per
/// contact time: p_n = max over onset phases of e_eff(n)^2 / e_eff(converged)^2 - 1.
struct ArtificialEnergy {
  double steps_per_contact = 0.0;
  double p_n = 0.0;
  double e_eff_worst = 0.0;  ///< the effective restitution at the worst phase
  double worst_phase = 0.0;
};

/// The law's effective restitution at `converged_steps_per_contact` (onset phase 0.5).
MILLSIM_API double converged_restitution(const TimestepData& law, const ImpactPair& pair, double contact_time);

/// p_n over `phases` onset phases (k + 0.5) / phases.
MILLSIM_API ArtificialEnergy artificial_energy(const TimestepData& law, const ImpactPair& pair, double contact_time,
                                               double converged, double steps_per_contact,
                                               int phases = advisor_phases);

/// p_tot = p_n e^2 / (1 - (1 + p_n) e^2): the artificial fraction of endless rebounds; infinite
/// when the rebounds do not die out.
MILLSIM_API double total_artificial_fraction(double p_n, double e_eff);

/// The advice for one kind of impact (a material pair, sphere-sphere or sphere-wall).
struct MILLSIM_API ImpactAdvice {
  std::string kind;       ///< e.g. "sphere-sphere steel/steel", "sphere-wall steel/liner"
  ImpactPair pair;        ///< with the lightest spheres of the materials
  ImpactTiming timing;    ///< the law's
  double e_effective = 0.0;   ///< converged, with the law's no-attraction clamp
  double steps_needed = 0.0;  ///< steps per contact for the energy budget
  double p_total = 0.0;       ///< p_tot at steps_needed, worst onset phase (p_n when per_collision)
  bool per_collision = false; ///< the budget bounds one collision's p_n: rebounds do not die out (e_eff near 1)
  bool budget_met = true;     ///< false: not even most_steps per contact meet the budget
  double dt_budget = 0.0;     ///< s, contact time / steps_needed
  std::string note;           ///< how the budget was applied, when not plainly by p_tot
};

struct MILLSIM_API TimestepAdvice {
  std::string law;               ///< the contact law's name
  double impact_speed = 0.0;     ///< m/s
  double energy_budget = 0.0;
  std::vector<ImpactAdvice> impacts;
  double stability_bound = 0.0;  ///< s, the smallest over the impacts
  double dt_budget = 0.0;        ///< s, the smallest over the impacts
  double dt = 0.0;               ///< s, min(stability bound, dt_budget)
};

/// Advice for the scenario's scene and contact law. Throws InputError (at time.dt where the
/// scenario has it) when the law does not provide TimestepData or the scene has no sphere.
MILLSIM_API TimestepAdvice advise_timestep(const Scenario& scenario, const PluginRegistry& registry,
                                           double energy_budget, double impact_speed);

/// `dt: auto`: sets the scenario's dt (and the resolved YAML's) from the advice with the
/// scenario's own budget and impact speed; nothing for a scenario with a number as dt. Throws
/// InputError at time.dt when the budget cannot be met.
MILLSIM_API void resolve_auto_timestep(Scenario& scenario, const PluginRegistry& registry);

MILLSIM_API void print_advice(std::ostream& out, const TimestepAdvice& advice);

}  // namespace millsim
