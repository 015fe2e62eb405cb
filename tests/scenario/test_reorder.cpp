// Reordering the spheres by position (detector `reorder_every`) is a change of memory layout
// only: the same run, sphere by sphere (by id), up to the rounding of sums taken in another order.
#include "../support.hpp"

#include <millsim/simulation.hpp>

#include <catch2/catch.hpp>

#include <algorithm>

using namespace test_support;
using namespace millsim;

namespace {

const fs::path packed_drum = source_dir / "scenarios" / "examples" / "packed-drum.yaml";

struct Outcome {
  std::vector<Vec3> x_by_id, w_by_id;
  std::vector<int> ids;
  double sliding_work = 0.0, drive_work = 0.0;
  std::size_t contacts = 0;
};

Outcome run_drum(PluginRegistry& registry, const std::string& reorder_every, int steps) {
  Scenario scenario = load_scenario(packed_drum, {"recorders=[]", "detector.reorder_every=" + reorder_every}, registry);
  Simulation simulation(scenario, registry, scratch_dir("reorder_" + reorder_every));
  simulation.enable_energy();
  simulation.run(steps);
  const Spheres& s = simulation.scene().spheres;
  Outcome out;
  for (const std::uint32_t i : s.indices_by_id()) {
    out.x_by_id.push_back(s.x[i]);
    out.w_by_id.push_back(s.w[i]);
  }
  out.ids = s.id;
  out.sliding_work = simulation.energy().work.sliding;
  out.drive_work = simulation.energy().work.drive;
  out.contacts = simulation.contacts().size();
  return out;
}

}  // namespace

TEST_CASE("reordering the spheres by position leaves the run unchanged but for rounding", "[reorder]") {
  PluginRegistry registry;
  load_plugins(registry);
  // 5000 balls packed touching in the turning drum: thousands of contacts from the first step
  // carry their tangential springs across 12 reorderings; a spring lost or given to the wrong
  // pair changes the run far above the rounding (which grows chaotically: 300 steps keep it small)
  const Outcome plain = run_drum(registry, "0", 300);
  const Outcome reordered = run_drum(registry, "23", 300);
  CHECK(std::is_sorted(plain.ids.begin(), plain.ids.end()));
  CHECK_FALSE(std::is_sorted(reordered.ids.begin(), reordered.ids.end()));
  REQUIRE(plain.x_by_id.size() == reordered.x_by_id.size());
  double dx = 0.0, dw = 0.0;
  for (std::size_t i = 0; i < plain.x_by_id.size(); ++i) {
    dx = std::max(dx, (plain.x_by_id[i] - reordered.x_by_id[i]).norm());
    dw = std::max(dw, (plain.w_by_id[i] - reordered.w_by_id[i]).norm());
  }
  INFO("largest difference: position " << dx << " m, spin " << dw << " rad/s");
  CHECK(dx < 1e-9);
  CHECK(dw < 1e-6);
  CHECK(reordered.contacts == plain.contacts);
  CHECK(reordered.sliding_work == Approx(plain.sliding_work).epsilon(1e-9));
  CHECK(reordered.drive_work == Approx(plain.drive_work).epsilon(1e-9));
}
