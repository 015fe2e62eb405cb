#pragma once
// Shared set-up of the physics tests: the docs/physics.md#analytic-checks parameters, scenes built from YAML text, and
// optional CSV output of the validation data (MILLSIM_PHYSICS_DATA=<folder>; tools/plot_physics.py
// turns it into the plots of docs/physics.md).
#include "../support.hpp"

#include <millsim/simulation.hpp>
#include <millsim/app/scene/timestep.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace physics {

using namespace millsim;

// docs/physics.md#analytic-checks: 15 mm steel balls, kn = kt = 1e5 N/m, cn = ct = 18.6 N s/m, mu = 0.75.
inline constexpr double rho = 7640.0;
inline constexpr double radius = 0.0075;
inline constexpr double kn = 1e5;
inline constexpr double cn = 18.6;
inline const double mass = 4.0 / 3.0 * std::numbers::pi * rho * radius * radius * radius;

inline PluginRegistry& registry() {
  static PluginRegistry r;
  static bool loaded = false;
  if (!loaded) {
    test_support::load_plugins(r);
    loaded = true;
  }
  return r;
}

inline Scenario scenario(const std::string& yaml) {
  return load_scenario_text(yaml, "physics.yaml", {}, registry(), test_support::source_dir);
}

/// A scenario's contact law object, for its time-step data (TimestepData).
struct LawOf {
  PluginPtr<ContactLaw> law;
  explicit LawOf(const Scenario& s)
      : law(registry().create<ContactLaw>(PluginKind::contact, s.contact_law.name,
                                          {s.contact_law.params, s.scene, s.dir, {}})) {}
  const TimestepData& data() const { return dynamic_cast<const TimestepData&>(*law); }
};

/// The head-on impact of the scene's spheres 0 and 1 at `speed`.
inline ImpactPair sphere_pair(const Scene& scene, double speed) {
  const Spheres& s = scene.spheres;
  return {s.material[0], s.m[0], s.r[0], false, s.material[1], s.m[1], s.r[1], speed};
}

/// A scenario's `plugins` block that loads the test plugins of the `kinds` set (test_wear,
/// test_kinematics, ...).
inline std::string test_plugins_block() {
  return "plugins: {paths: [\"" + std::string(MILLSIM_TEST_PLUGIN_SETS) + "/kinds\"]}\n";
}

/// Steps a scene of one impact until its contact, once begun, has ended (at most `max_steps`);
/// returns the largest overlap it had.
inline double step_through_impact(Simulation& sim, std::int64_t max_steps) {
  double max_overlap = 0.0;
  bool touched = false;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    sim.step();
    const bool touching = sim.contacts().size() > 0;
    if (touching) max_overlap = std::max(max_overlap, sim.contacts().overlap[0]);
    if (touched && !touching) break;
    touched = touched || touching;
  }
  return max_overlap;
}

inline std::string num(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

/// A damped oscillator's response x(t) = v0/wd exp(-zeta w0 t) sin(wd t) and its derivative,
/// for effective mass m, stiffness k and damping c (docs/physics.md#contact-laws).
struct Oscillator {
  double m, k, c, v0;
  double w0() const { return std::sqrt(k / m); }
  double zeta() const { return c / (2.0 * std::sqrt(m * k)); }
  double wd() const { return w0() * std::sqrt(1.0 - zeta() * zeta()); }
  double x(double t) const { return v0 / wd() * std::exp(-zeta() * w0() * t) * std::sin(wd() * t); }
  double xdot(double t) const {
    const double a = zeta() * w0();
    return v0 / wd() * std::exp(-a * t) * (wd() * std::cos(wd() * t) - a * std::sin(wd() * t));
  }
  /// Time at which k x + c xdot first becomes negative (the no-attraction clamp engages).
  double clamp_time() const {
    const double h = 1e-4 * std::numbers::pi / wd();
    double t = h;
    while (k * x(t) + c * xdot(t) >= 0.0) t += h;
    double lo = t - h, hi = t;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (k * x(mid) + c * xdot(mid) >= 0.0 ? lo : hi) = mid;
    }
    return lo;
  }
};

/// Writes validation data when MILLSIM_PHYSICS_DATA names a folder; otherwise does nothing.
class DataFile {
 public:
  DataFile(const std::string& name, const std::string& header) {
    if (const char* dir = std::getenv("MILLSIM_PHYSICS_DATA")) {
      std::filesystem::create_directories(dir);
      out_.open(std::filesystem::path(dir) / name);
      out_.precision(12);
      out_ << header << "\n";
    }
  }
  template <class... T>
  void row(const T&... values) {
    if (!out_.is_open()) return;
    std::size_t i = 0;
    ((out_ << (i++ ? "," : "") << values), ...);
    out_ << "\n";
  }

 private:
  std::ofstream out_;
};

}  // namespace physics
