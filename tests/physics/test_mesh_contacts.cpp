// docs/mills.md#mill-geometry's rules for contacts with triangle meshes: a sphere feels the same force on a face,
// an edge or a vertex of a flat mesh, keeps one contact while it crosses facets, and a real
// corner keeps two contacts.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace physics;

namespace {

/// A flat square mesh z = 0 over [-half, half]^2 with n x n squares, two triangles each.
std::string flat_mesh(int n, double half, const std::string& extra = "") {
  std::string vertices, triangles;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      vertices += (vertices.empty() ? "[" : ", [") + num(-half + 2 * half * i / n) + ", " + num(-half + 2 * half * j / n) + ", 0]";
  auto id = [n](int i, int j) { return std::to_string(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      triangles += (triangles.empty() ? "[" : ", [") + id(i, j) + ", " + id(i + 1, j) + ", " + id(i + 1, j + 1) + "]";
      triangles += ", [" + id(i, j) + ", " + id(i + 1, j + 1) + ", " + id(i, j + 1) + "]";
    }
  return "  - {type: mesh, material: steel, vertices: [" + vertices + "], triangles: [" + triangles + "]" + extra + "}\n";
}

const std::string plane_body = "  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}\n";

std::string scene(const std::string& boundary, const std::string& sphere, const std::string& detector = "grid",
                  const std::string& mode = "unique", double end = 0.05) {
  return R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: )" + num(end) + R"(}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, )" + sphere + R"(}
)" + boundary + R"(detector: {type: )" + detector + ", mesh_contacts: " + mode + R"(}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
)";
}

/// Normal force on a sphere whose centre is at (x, y, r - overlap) above the mesh, at rest.
std::vector<double> normal_forces(double x, double y, const std::string& mode) {
  const double overlap = 1e-4;
  Scenario s = physics::scenario(scene(flat_mesh(8, 0.1), "positions: [[" + num(x) + ", " + num(y) + ", " +
                                                              num(radius - overlap) + "]]",
                                       "grid", mode));
  Simulation sim(s, registry(), test_support::scratch_dir("mesh_force"));
  sim.step();
  std::vector<double> forces;
  for (std::size_t k = 0; k < sim.contacts().size(); ++k)
    forces.push_back(sim.contacts().force[k].dot(sim.contacts().normal[k]));
  return forces;
}

}  // namespace

TEST_CASE("on a flat mesh a sphere feels the same normal force on faces, edges and vertices", "[physics][mesh]") {
  const double expected = kn * 1e-4, cell = 0.2 / 8;
  struct Spot {
    const char* where;
    double x, y;
  };
  const Spot spots[] = {{"face", 0.3 * cell, 0.1 * cell},  {"diagonal edge", 0.5 * cell, 0.5 * cell},
                        {"axis edge", 0.5 * cell, 0.0},     {"vertex", 0.0, 0.0},
                        {"vertex", cell, -cell},            {"near vertex", 1e-7, -1e-7}};
  for (const auto& spot : spots) {
    INFO(spot.where << " at (" << spot.x << ", " << spot.y << ")");
    const auto forces = normal_forces(spot.x, spot.y, "unique");
    REQUIRE(forces.size() == 1);
    CHECK(std::abs(forces[0] / expected - 1.0) < 1e-9);
  }
  // A sweep across the mesh crosses faces, edges and vertices alike.
  for (int k = 0; k <= 200; ++k) {
    const double t = -0.06 + 0.12 * k / 200.0;
    const auto forces = normal_forces(t, 0.37 * t, "unique");
    REQUIRE(forces.size() == 1);
    CHECK(std::abs(forces[0] / expected - 1.0) < 1e-9);
  }
  // YADE's per-facet counting pushes twice as hard on an edge and k times on a vertex.
  CHECK(normal_forces(0.5 * cell, 0.5 * cell, "per_facet").size() == 2);
  CHECK(normal_forces(0.0, 0.0, "per_facet").size() == 6);
}

TEST_CASE("a sphere rolling across a triangulated floor moves as on a plane and keeps one contact", "[physics][mesh]") {
  const double resting = radius - mass * 9.81 / kn;  // static overlap: no bounce
  const std::string sphere = "positions: [[-0.05, -0.013, " + num(resting) + "]], velocities: [[1.0, 0.3, 0]], "
                             "angular_velocities: [[0, 0, 0]]";
  Scenario on_plane = physics::scenario(scene(plane_body, sphere));
  Scenario on_mesh = physics::scenario(scene(flat_mesh(8, 0.1), sphere));
  Simulation a(on_plane, registry(), test_support::scratch_dir("roll_plane"));
  Simulation b(on_mesh, registry(), test_support::scratch_dir("roll_mesh"));
  int new_contacts = 0;
  for (int k = 0; k < 8000; ++k) {
    a.step();
    b.step();
    REQUIRE(b.contacts().size() == a.contacts().size());
    for (std::size_t c = 0; c < b.contacts().size(); ++c) new_contacts += b.contacts().is_new[c];
  }
  const Vec3 xa = a.scene().spheres.x[0], xb = b.scene().spheres.x[0];
  INFO("plane " << xa.transpose() << ", mesh " << xb.transpose());
  CHECK(xa.x() > 0.0);  // it crossed two cells of facets, over faces, edges and vertices
  CHECK((xa - xb).norm() < 1e-9 * xa.norm());
  CHECK((a.scene().spheres.w[0] - b.scene().spheres.w[0]).norm() < 1e-9 * a.scene().spheres.w[0].norm());
  CHECK(new_contacts == 1);  // history and "not new" carried across every facet
}

TEST_CASE("a sphere dropped onto a facet edge bounces like one dropped on a plane", "[physics][mesh]") {
  const double cell = 0.2 / 8;
  const std::string sphere = "positions: [[" + num(0.5 * cell) + ", " + num(0.5 * cell) + ", 0.01]], "
                             "velocities: [[0, 0, -2]]";
  auto rebound = [&](const std::string& boundary, const std::string& mode) {
    Scenario s = physics::scenario(scene(boundary, sphere, "grid", mode, 0.004));
    Simulation sim(s, registry(), test_support::scratch_dir("edge_drop"));
    sim.run(s.time.steps());
    return sim.scene().spheres.v[0];
  };
  const Vec3 plane = rebound(plane_body, "unique");
  const Vec3 edge = rebound(flat_mesh(8, 0.1), "unique");
  const Vec3 yade = rebound(flat_mesh(8, 0.1), "per_facet");
  INFO("plane " << plane.transpose() << ", edge " << edge.transpose() << ", per-facet " << yade.transpose());
  REQUIRE(plane.z() > 0.5);
  CHECK((edge - plane).norm() < 1e-9 * plane.norm());
  CHECK(std::abs(yade.z() - plane.z()) > 1e-3 * plane.norm());  // double stiffness: another bounce
}

TEST_CASE("near-coplanar contacts merge into one and a real corner keeps two", "[physics][mesh]") {
  auto corner = [](double kink_degrees) {
    // floor z = 0 for x > 0, and a second face rising at the kink angle for x < 0
    const double a = kink_degrees * std::numbers::pi / 180.0, l = 0.05;
    const std::string vertices = "[[0, -0.05, 0], [0, 0.05, 0], [" + num(l) + ", -0.05, 0], [" + num(l) + ", 0.05, 0], [" +
                                 num(-l * std::cos(a)) + ", -0.05, " + num(l * std::sin(a)) + "], [" +
                                 num(-l * std::cos(a)) + ", 0.05, " + num(l * std::sin(a)) + "]]";
    const std::string mesh = "  - {type: mesh, material: steel, vertices: " + vertices +
                             ", triangles: [[0, 2, 3], [0, 3, 1], [0, 1, 5], [0, 5, 4]]}\n";
    // the sphere sits in the concave corner, at depth 0.1 mm in both faces: on the bisector of
    // the face normals (0, 0, 1) and (sin a, 0, cos a), at h / cos(a/2) from the crease
    const double h = radius - 1e-4, d = h / std::cos(0.5 * a);
    const Vec3 c = d * Vec3(std::sin(0.5 * a), 0, std::cos(0.5 * a));
    // a plugin that asks for the facet shares (they are listed only then)
    const std::string shares = test_plugins_block() + "wear: [{type: test_wear}]\n";
    Scenario s = physics::scenario(scene(mesh, "positions: [[" + num(c.x()) + ", 0, " + num(c.z()) + "]]") + shares);
    Simulation sim(s, registry(), test_support::scratch_dir("corner"));
    sim.step();
    return sim.contacts();
  };
  const ContactList shallow = corner(5.0);
  REQUIRE(shallow.size() == 1);
  REQUIRE(shallow.share_end(0) - shallow.share_begin[0] == 2);  // a facet of each face shares it
  CHECK(shallow.share_weight[shallow.share_begin[0]] == 0.5);
  const ContactList lifter = corner(60.0);
  CHECK(lifter.size() == 2);
}
