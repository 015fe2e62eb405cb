// The energy bookkeeping closes on a whole drum: work supplied by the rotating shell and end
// walls = dissipation + clamp loss + change of kinetic and potential energy, up to the
// integrator's artificial energy, which shrinks with dt.
#include "../support.hpp"

#include <millsim/simulation.hpp>

#include <catch2/catch.hpp>

using namespace millsim;
using namespace test_support;

namespace {

/// (supplied - dissipated - stored) / (supplied + released potential energy) over 0.3 s.
double relative_imbalance(double dt, const std::string& coulomb = "spring_and_damper") {
  PluginRegistry registry;
  load_plugins(registry);
  Scenario s = load_scenario(source_dir / "scenarios" / "examples" / "drum.yaml",
                             {"time.dt=" + std::to_string(dt), "time.end=0.3", "recorders=[]", "contact.coulomb=" + coulomb},
                             registry);
  Simulation sim(s, registry, scratch_dir("energy_balance"));
  sim.enable_energy();
  const double e0 = sim.energy().kinetic + sim.energy().potential;
  sim.run(s.time.steps());
  const EnergyLedger& e = sim.energy();
  const double stored = e.kinetic + e.potential - e0;
  const double imbalance = e.work.drive - e.work.dissipation() - stored;
  INFO(coulomb << ", dt " << dt << ": drive " << e.work.drive << " J, dissipated " << e.work.dissipation() << " J, stored "
             << stored << " J");
  REQUIRE(e.work.drive > 0.0);  // the drum drives the charge
  return imbalance / (e.work.drive + std::abs(stored));
}

}  // namespace

TEST_CASE("a rotating drum's energy balance closes up to artificial energy that falls with dt", "[energy]") {
  const double coarse = relative_imbalance(2e-5);
  const double fine = relative_imbalance(5e-6);
  INFO("relative imbalance " << coarse << " at dt = 2e-5 s, " << fine << " at 5e-6 s");
  // tangential power booked at the forces' time: -0.49 % at 2e-5 s, -0.10 % at 5e-6 s (half-step
  // velocities gave 9.8 % and 2.3 %)
  CHECK(std::abs(coarse) < 0.01);
  CHECK(std::abs(fine) < 0.003);
  CHECK(std::abs(fine) < std::abs(coarse) / 2.5);  // falls with dt
}

TEST_CASE("the energy balance closes as well with the Coulomb limit on the spring alone (coulomb: spring)", "[energy]") {
  const double coarse = relative_imbalance(2e-5, "spring");
  const double fine = relative_imbalance(5e-6, "spring");
  INFO("relative imbalance " << coarse << " at dt = 2e-5 s, " << fine << " at 5e-6 s");
  CHECK(std::abs(coarse) < 0.01);
  CHECK(std::abs(fine) < 0.003);
  CHECK(std::abs(fine) < std::abs(coarse) / 2.5);
}
