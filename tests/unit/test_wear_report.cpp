// The master plate (docs/wear.md#master-plate-and-convergence): facets mapped onto one plate, on a
// synthetic field with known plate averages, and the convergence measure.
#include "../support.hpp"

#include <millsim/app/liner.hpp>
#include <millsim/app/wear_report.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

constexpr double pi = std::numbers::pi;

/// A 36-plate liner like the industrial 1D mesh: a wave profile in 35 equal segments, 3 rows.
Mesh industrial_like_liner(int rows = 3) {
  ProfileCurve dense;
  for (int k = 0; k <= 200; ++k) {
    const double a = 2 * pi / 36 * k / 200.0;
    dense.angle.push_back(a);
    dense.radius.push_back(2.83 - 0.03 * (1.0 - std::cos(2 * pi * k / 200.0)));
  }
  return build_liner_mesh(split_equal_segments(dense, 0.0, 35), {36, 0.0, 0.25, rows});
}

struct Tables {
  std::vector<double> vertices;
  std::vector<std::int32_t> triangles, plate, segment;
};

Tables tables_of(const Mesh& mesh) {
  Tables t;
  for (const Vec3& v : mesh.vertices) t.vertices.insert(t.vertices.end(), {v.x(), v.y(), v.z()});
  for (const Eigen::Vector3i& f : mesh.triangles) t.triangles.insert(t.triangles.end(), {f[0], f[1], f[2]});
  t.plate.assign(mesh.plate.begin(), mesh.plate.end());
  t.segment.assign(mesh.segment.begin(), mesh.segment.end());
  return t;
}

PlateMap map_of(const Tables& t) { return map_master_plate(t.vertices, t.triangles, t.plate, t.segment); }

}  // namespace

TEST_CASE("a 1D mesh maps onto its segments: 36 plates x 3 rows x 2 triangles each, averages as constructed", "[wear]") {
  const Mesh mesh = industrial_like_liner();
  const PlateMap map = map_of(tables_of(mesh));
  REQUIRE(map.one_dimensional);
  REQUIRE(map.plates == 36);
  REQUIRE(map.masters() == 35);
  for (int count : map.count) CHECK(count == 216);
  // a field = a profile shape + a plate term + a row term whose plate and row means are known
  std::vector<double> field(mesh.facets());
  auto shape = [](int s) { return 1.0 + std::sin(0.3 * s) * s; };
  for (std::size_t f = 0; f < field.size(); ++f)
    field[f] = shape(mesh.segment[f]) + 0.1 * (mesh.plate[f] - 17.5) + 0.05 * (mesh.row[f] - 1) + (f % 2 ? 0.02 : -0.02);
  const MasterStats stats = master_stats(map, field);
  for (int s = 0; s < 35; ++s) {
    INFO("segment " << s);
    CHECK(stats.mean[s] == Approx(shape(s)).epsilon(1e-12));
    CHECK(stats.min[s] == Approx(shape(s) - 1.75 - 0.05 - 0.02).epsilon(1e-12));
    CHECK(stats.max[s] == Approx(shape(s) + 1.75 + 0.05 + 0.02).epsilon(1e-12));
    CHECK(stats.std[s] > 1.0);  // the plate term's spread: 0.1 x std of 0..35 = 1.04
  }
  // master facets run along the plate from its start, at the profile's radii
  for (std::size_t m = 1; m < map.masters(); ++m) CHECK(map.angle[m] > map.angle[m - 1]);
  CHECK(map.angle.front() > 0.0);
  CHECK(map.angle.back() < 2 * pi / 36);
  CHECK(map.radius[17] == Approx(2.77).margin(2e-3));  // the wave's bottom, mid-plate
}

TEST_CASE("a 2D mesh copied to every plate maps facet by facet, and a mesh in another order is refused", "[wear]") {
  Mesh mesh = industrial_like_liner(1);
  std::fill(mesh.segment.begin(), mesh.segment.end(), -1);  // as an unstructured plate mesh
  Tables t = tables_of(mesh);
  const PlateMap map = map_of(t);
  CHECK_FALSE(map.one_dimensional);
  REQUIRE(map.masters() == 70);
  for (int count : map.count) CHECK(count == 36);
  std::vector<double> field(mesh.facets());
  for (std::size_t f = 0; f < field.size(); ++f) field[f] = static_cast<double>(f % 70) + (mesh.plate[f] % 2 ? 0.5 : -0.5);
  const MasterStats stats = master_stats(map, field);
  for (int m = 0; m < 70; ++m) CHECK(stats.mean[m] == Approx(m).margin(1e-12));
  for (int m = 0; m < 70; ++m) CHECK(stats.std[m] == Approx(0.5).epsilon(1e-12));

  std::swap(t.plate[0], t.plate[100]);  // facet 0 now claims plate 1
  CHECK_THAT(input_error_of([&] { map_of(t); }), Contains("not in plate order"));
  t = tables_of(mesh);
  t.plate[5] = -1;
  CHECK_THAT(input_error_of([&] { map_of(t); }), Contains("belongs to no plate"));
}

TEST_CASE("convergence per rotation: sum |R_k - R_(k-1)| / sum R_k over the master facets", "[wear]") {
  const Mesh mesh = industrial_like_liner();
  const PlateMap map = map_of(tables_of(mesh));
  std::vector<double> r1(mesh.facets()), r2(mesh.facets()), r3(mesh.facets());
  for (std::size_t f = 0; f < r1.size(); ++f) {
    r1[f] = 1.0 + mesh.segment[f];
    r2[f] = 1.1 * r1[f];
    r3[f] = r2[f];
  }
  const std::vector<double> c = rate_convergence(map, {r1, r2, r3});
  REQUIRE(c.size() == 2);
  CHECK(c[0] == Approx(0.1 / 1.1).epsilon(1e-12));
  CHECK(c[1] == 0.0);
}
