#include "../support.hpp"

#include <millsim/contacts.hpp>
#include <millsim/geometry.hpp>
#include <millsim/io/meshes.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

TEST_CASE("closest point on a triangle in each Voronoi region", "[geometry]") {
  const Vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0, 1, 0);
  auto c = closest_point_on_triangle(Vec3(0.2, 0.2, 1), p0, p1, p2);
  CHECK(c.region == TriangleRegion::face);
  CHECK((c.point - Vec3(0.2, 0.2, 0)).norm() < 1e-15);
  c = closest_point_on_triangle(Vec3(0.5, -1, 0.3), p0, p1, p2);
  CHECK(c.region == TriangleRegion::edge01);
  CHECK((c.point - Vec3(0.5, 0, 0)).norm() < 1e-15);
  c = closest_point_on_triangle(Vec3(1, 1, 0), p0, p1, p2);
  CHECK(c.region == TriangleRegion::edge12);
  CHECK((c.point - Vec3(0.5, 0.5, 0)).norm() < 1e-15);
  c = closest_point_on_triangle(Vec3(-1, 0.5, 0), p0, p1, p2);
  CHECK(c.region == TriangleRegion::edge20);
  CHECK(closest_point_on_triangle(Vec3(-1, -1, 0), p0, p1, p2).region == TriangleRegion::vertex0);
  CHECK(closest_point_on_triangle(Vec3(2, -0.5, 0), p0, p1, p2).region == TriangleRegion::vertex1);
  CHECK(closest_point_on_triangle(Vec3(-0.5, 2, 0), p0, p1, p2).region == TriangleRegion::vertex2);
}

TEST_CASE("a generated cylinder faces its axis and has the right area", "[geometry]") {
  const Mesh mesh = make_cylinder(0.5, 2.0, 64, 3);
  REQUIRE(mesh.facets() == 64 * 3 * 2);
  double area = 0.0;
  for (std::size_t f = 0; f < mesh.facets(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 centre = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    CHECK(mesh.normal[f].dot(Vec3(centre.x(), 0, centre.z())) < 0.0);  // inwards
    area += mesh.area[f];
  }
  const double polygon_perimeter = 64 * 2 * 0.5 * std::sin(std::numbers::pi / 64);
  CHECK(area == Approx(polygon_perimeter * 2.0).epsilon(1e-12));
}

TEST_CASE("STL files round-trip through VTK", "[geometry]") {
  const fs::path dir = scratch_dir("stl");
  const Mesh mesh = make_cylinder(0.3, 0.1, 16, 2);
  write_stl(mesh, dir / "cylinder.stl");
  const Mesh back = read_stl(dir / "cylinder.stl", 1000.0);
  REQUIRE(back.facets() == mesh.facets());
  CHECK(back.vertices.size() == mesh.vertices.size());  // coincident points merged
  for (std::size_t f = 0; f < mesh.facets(); ++f) CHECK(back.area[f] == Approx(mesh.area[f] * 1e6).epsilon(1e-5));
  CHECK_THROWS_AS(read_stl(dir / "missing.stl"), InputError);
}

TEST_CASE("a binary STL shorter than its triangle count is refused before VTK reads it", "[geometry]") {
  // found by tests/fuzz: VTK took bytes 80-83 of such a file as a triangle count and allocated for it
  const fs::path dir = scratch_dir("stl_layout");
  const Mesh mesh = make_cylinder(0.3, 0.1, 8, 1);
  write_stl(mesh, dir / "good.stl");
  std::string bytes = read_text(dir / "good.stl");
  REQUIRE(bytes.size() == 84 + 50 * mesh.facets());
  bytes.resize(bytes.size() - 10);  // a truncated copy
  write_text(dir / "truncated.stl", bytes);
  CHECK_THAT(input_error_of([&] { read_stl(dir / "truncated.stl"); }),
             Contains("a binary STL whose header gives " + std::to_string(mesh.facets()) + " triangles, which take " +
                      std::to_string(84 + 50 * mesh.facets()) + " bytes; the file has " + std::to_string(bytes.size())));
  write_text(dir / "short.stl", std::string(20, '\x01'));
  CHECK_THAT(input_error_of([&] { read_stl(dir / "short.stl"); }), Contains("shorter than a binary STL's 84-byte header"));
  write_text(dir / "padded.stl", read_text(dir / "good.stl") + std::string(16, '\0'));  // longer than needed: read
  CHECK(read_stl(dir / "padded.stl").facets() == mesh.facets());
  write_text(dir / "ascii.stl", "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n");
  CHECK(read_stl(dir / "ascii.stl").facets() == 1);
}

TEST_CASE("kinematics: the velocity field is the time derivative of the pose", "[geometry]") {
  Kinematics k;
  k.point = Vec3(0.1, 0, 0.2);
  k.axis = Vec3(0, -1, 0);
  k.omega = 3.0;
  k.velocity = Vec3(0.01, 0, 0);
  const Vec3 body_point(0.4, 0.1, -0.3);
  const double t = 0.7, h = 1e-6;
  const Vec3 numeric = (k.pose(t + h) * body_point - k.pose(t - h) * body_point) / (2 * h);
  CHECK((numeric - k.velocity_at(k.pose(t) * body_point, t)).norm() < 1e-8);
}

TEST_CASE("contact history is carried to the same pair and reset for new ones", "[geometry]") {
  ContactList previous, current;
  std::vector<std::uint32_t> scratch;
  for (ContactList* list : {&previous, &current}) list->add_history_column("spring");
  previous.add(ContactKind::sphere_sphere, 0, 1, -1, Vec3::UnitX(), 1e-4, Vec3::Zero());
  previous.add(ContactKind::sphere_facet, 0, 5, 0, Vec3::UnitZ(), 1e-4, Vec3::Zero());
  previous.history(0) = {1.5, 2.5};
  current.add(ContactKind::sphere_facet, 0, 5, 0, Vec3::UnitZ(), 1e-4, Vec3::Zero());
  current.add(ContactKind::sphere_facet, 0, 5, 1, Vec3::UnitZ(), 1e-4, Vec3::Zero());  // other mesh
  current.add(ContactKind::sphere_sphere, 0, 1, -1, Vec3::UnitX(), 1e-4, Vec3::Zero());
  current.carry_history_from(previous, scratch);
  CHECK(current.history(0) == std::vector<double>{2.5, 0.0, 1.5});
  CHECK(current.is_new == std::vector<std::uint8_t>{0, 1, 0});
}

TEST_CASE("at a kinked corner no old contact passes its history to two new contacts", "[geometry]") {
  // A sphere in contact with mesh 0 near the kink between facets 3 and 4 (normals 6 degrees
  // apart) touches both now: two contacts, both within identity_cos of the old normal. The one
  // with the closer normal continues the old contact; the other one starts afresh.
  const double tilt = 6.0 * std::acos(-1.0) / 180.0;
  const Vec3 flat = Vec3::UnitZ(), kinked(std::sin(tilt), 0.0, std::cos(tilt));
  const Vec3 between = (flat + 2.0 * kinked).normalized();  // nearer the kinked facet's normal
  for (const int facet_base : {0, 1 << 30}) {  // packed keys, and the by-field fallback for huge indices
    for (const bool other_first : {false, true}) {  // current list in key order, or not
      INFO("facet index base " << facet_base << ", other contact first " << other_first);
      ContactList previous, current;
      std::vector<std::uint32_t> scratch;
      for (ContactList* list : {&previous, &current}) list->add_history_column("spring");
      previous.add(ContactKind::sphere_facet, 0, facet_base + 3, 0, between, 1e-4, Vec3::Zero());
      previous.add(ContactKind::sphere_sphere, 1, 2, -1, Vec3::UnitX(), 1e-4, Vec3::Zero());
      previous.history(0) = {4.0, 7.0};
      if (other_first) current.add(ContactKind::sphere_sphere, 1, 2, -1, Vec3::UnitX(), 1e-4, Vec3::Zero());
      current.add(ContactKind::sphere_facet, 0, facet_base + 3, 0, flat, 1e-4, Vec3::Zero());
      current.add(ContactKind::sphere_facet, 0, facet_base + 4, 0, kinked, 1e-4, Vec3::Zero());
      if (!other_first) current.add(ContactKind::sphere_sphere, 1, 2, -1, Vec3::UnitX(), 1e-4, Vec3::Zero());
      current.carry_history_from(previous, scratch);
      const std::size_t on_flat = other_first ? 1 : 0, on_kink = on_flat + 1, pair = other_first ? 0 : 2;
      CHECK(current.history(0)[on_kink] == 4.0);  // the closest normal keeps the contact
      CHECK(current.is_new[on_kink] == 0);
      CHECK(current.history(0)[on_flat] == 0.0);  // the other one is new
      CHECK(current.is_new[on_flat] == 1);
      CHECK(current.history(0)[pair] == 7.0);
      CHECK(current.is_new[pair] == 0);
    }
  }
}

TEST_CASE("spheres in Morton order of their cells, permuted with their ids", "[geometry]") {
  Spheres s;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> coordinate(-0.3, 0.5);
  for (int i = 0; i < 500; ++i) s.add(Vec3(coordinate(random), coordinate(random), coordinate(random)), 0.01, 7800.0, 0);
  s.add(s.x[17], 0.01, 7800.0, 0);  // a tie: same cell, kept in index order
  const double cell = 0.02;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
  std::vector<std::uint32_t> order;
  morton_order(s, cell, keys, order);
  // the Z-curve key bit by bit: bit b of the cell's x, y, z coordinates at bits 3b, 3b + 1, 3b + 2
  Vec3 low = s.x[0];
  for (const Vec3& x : s.x) low = low.cwiseMin(x);
  auto key = [&](std::uint32_t i) {
    std::uint64_t k = 0;
    for (int d = 0; d < 3; ++d) {
      const auto c = static_cast<std::uint64_t>(std::floor((s.x[i][d] - low[d]) / cell));
      for (int b = 0; b < 21; ++b) k |= ((c >> b) & 1u) << (3 * b + d);
    }
    return k;
  };
  REQUIRE(order.size() == s.size());
  for (std::size_t k = 1; k < order.size(); ++k) {
    INFO("position " << k);
    CHECK((key(order[k - 1]) < key(order[k]) || (key(order[k - 1]) == key(order[k]) && order[k - 1] < order[k])));
  }
  CHECK(std::find(order.begin(), order.end(), 17u) < std::find(order.begin(), order.end(), 500u));

  const Spheres before = s;
  Spheres scratch;
  s.permute(order, scratch);
  const std::vector<std::uint32_t> by_id = s.indices_by_id();
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(s.id[i] == static_cast<int>(order[i]));
    CHECK(s.x[i] == before.x[order[i]]);
    CHECK(s.m[i] == before.m[order[i]]);
    CHECK(by_id[s.id[i]] == i);
  }
}
