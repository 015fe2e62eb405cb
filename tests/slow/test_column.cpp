// The settling check of docs/physics.md#further-validation: 1000 spheres in a square column (5 x 5 stacks of 40) settle under
// gravity to the static overlaps, with the kinetic energy a millionth of what was released.
#include "../physics/physics_support.hpp"

#include <catch2/catch.hpp>

using namespace physics;

TEST_CASE("a column of 1,000 spheres settles to the static overlaps", "[physics][slow]") {
  const int side = 5, layers = 40;
  const double pitch = 2.1 * radius;  // no contact between neighbouring stacks
  std::string positions;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
        positions += std::string(positions.empty() ? "[" : ", [") + num(i * pitch) + ", " + num(j * pitch) + ", " +
                     num(radius + 2 * radius * k) + "]";  // stacked touching, no overlap
  Scenario s = scenario(R"(
materials: {steel: {density: 7640}}
time: {dt: auto, end: 4.0}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [)" + positions + R"(]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.1, mu: 0.75}
)");
  REQUIRE(s.scene.spheres.size() == 1000);
  std::vector<double> z0;
  for (const Vec3& x : s.scene.spheres.x) z0.push_back(x.z());
  Simulation sim(s, registry(), test_support::scratch_dir("column"));
  sim.run(s.time.steps());
  const Spheres& sp = sim.scene().spheres;
  double released = 0.0, kinetic = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < sp.size(); ++i) {
    released += sp.m[i] * 9.81 * (z0[i] - sp.x[i].z());
    kinetic += 0.5 * (sp.m[i] * sp.v[i].squaredNorm() + sp.inertia[i] * sp.w[i].squaredNorm());
  }
  for (int j = 0; j < side * side; ++j) {
    for (int k = 0; k < layers; ++k) {
      const std::size_t i = static_cast<std::size_t>(k * side * side + j);
      const double below = k == 0 ? 0.0 : sp.x[i - side * side].z();
      const double overlap = k == 0 ? radius - sp.x[i].z() : 2 * radius - (sp.x[i].z() - below);
      const double estimate = (layers - k) * mass * 9.81 / kn;  // the weight of the spheres above
      worst = std::max(worst, std::abs(overlap / estimate - 1.0));
    }
  }
  INFO("worst overlap error " << worst << ", kinetic / released " << kinetic / released);
  CHECK(released > 0.0);
  CHECK(worst < 0.02);
  CHECK(kinetic < 1e-6 * released);
}
