// The master plate (docs/wear.md#master-plate-and-convergence): facets mapped onto one plate, on a
// synthetic field with known plate averages, and the convergence measure.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/wear/wear_report.hpp>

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
  std::vector<Vec3> vertices;
  std::vector<std::int32_t> triangles, plate, segment;
};

Tables tables_of(const Mesh& mesh) {
  Tables t;
  t.vertices = mesh.vertices;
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
  const std::vector<double> c =
      rate_convergence({master_stats(map, r1).mean, master_stats(map, r2).mean, master_stats(map, r3).mean});
  REQUIRE(c.size() == 2);
  CHECK(c[0] == Approx(0.1 / 1.1).epsilon(1e-12));
  CHECK(c[1] == 0.0);
}

TEST_CASE("the axial spectrum finds a field's lanes: amplitude and wavelength of a cosine along the axis", "[wear]") {
  PlateMap map;
  map.y_low = 0.0;
  map.y_high = 0.25;
  std::vector<double> field;
  for (int i = 0; i < 1000; ++i) {  // master facets spread evenly along the axis
    map.y.push_back(0.25 * (i + 0.5) / 1000.0);
    map.angle.push_back(0.0);
    field.push_back(10.0 + 3.0 * std::cos(2 * pi * 4 * map.y.back() / 0.25));  // 4 lanes: 62.5 mm apart
  }
  const AxialSpectrum s = axial_spectrum(map, field, 50);
  REQUIRE(s.amplitude.size() == 25);
  CHECK(s.mean == Approx(10.0).epsilon(1e-12));
  CHECK(s.wavelength[3] == Approx(0.0625).epsilon(1e-12));
  const double bin_average = std::sin(pi * 4 / 50) / (pi * 4 / 50);  // a bin of 5 mm averages the cosine
  CHECK(s.amplitude[3] == Approx(3.0 * bin_average).epsilon(1e-4));
  for (std::size_t k = 0; k < s.amplitude.size(); ++k)
    if (k != 3) CHECK(s.amplitude[k] < 1e-9);
  CHECK_THAT(input_error_of([&] { axial_spectrum(map, std::vector<double>(1000, 1.0), 2000); }), Contains("holds no facet"));
}

TEST_CASE("the 2D liner mesh: one gmsh triangulation of about 15 mm per plate, tiling the ring without gaps", "[wear]") {
  ProfileCurve dense;
  for (int k = 0; k <= 200; ++k) {
    dense.angle.push_back(2 * pi / 36 * k / 200.0);
    dense.radius.push_back(2.83 - 0.03 * (1.0 - std::cos(2 * pi * k / 200.0)));
  }
  const Mesh mesh = build_unstructured_liner_mesh(dense, {36, 0.0, 0.25, 1}, 0.015);
  const std::size_t per_plate = mesh.facets() / 36;
  INFO(per_plate << " triangles per plate");
  CHECK(mesh.facets() % 36 == 0);
  CHECK(per_plate > 900);   // 0.5 m x 0.25 m in triangles of about 15 mm: about 1,300
  CHECK(per_plate < 2000);
  for (std::size_t f = 0; f < mesh.facets(); ++f) REQUIRE(mesh.plate[f] == static_cast<int>(f / per_plate));
  // plates tile: every edge has a neighbour but those on the two ends y = 0 and y = 0.25
  for (std::size_t f = 0; f < mesh.facets(); ++f)
    for (int e = 0; e < 3; ++e)
      if (mesh.edge_neighbour[f][e] < 0) {
        const double y0 = mesh.vertices[mesh.triangles[f][e]].y(), y1 = mesh.vertices[mesh.triangles[f][(e + 1) % 3]].y();
        REQUIRE(((std::abs(y0) < 1e-12 && std::abs(y1) < 1e-12) || (std::abs(y0 - 0.25) < 1e-12 && std::abs(y1 - 0.25) < 1e-12)));
      }
  // the ends' vertices match, so the mesh can be continued periodically along the axis
  std::vector<double> low, high;
  for (const Vec3& v : mesh.vertices) {
    if (std::abs(v.y()) < 1e-12) low.push_back(std::atan2(v.z(), v.x()));
    if (std::abs(v.y() - 0.25) < 1e-12) high.push_back(std::atan2(v.z(), v.x()));
  }
  std::sort(low.begin(), low.end());
  std::sort(high.begin(), high.end());
  REQUIRE(low.size() == high.size());
  for (std::size_t k = 0; k < low.size(); ++k) CHECK(low[k] == Approx(high[k]).margin(1e-9));
  double area = 0.0;
  for (std::size_t f = 0; f < mesh.facets(); ++f) {
    area += mesh.area[f];
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Vec3 c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    REQUIRE(mesh.normal[f].dot(Vec3(c.x(), 0.0, c.z())) < 0.0);  // towards the axis
  }
  CHECK(area == Approx(36 * dense.length() * 0.25).epsilon(2e-3));  // developable: flat triangles, chords of the profile
  const PlateMap map = map_of(tables_of(mesh));
  CHECK_FALSE(map.one_dimensional);
  CHECK(map.masters() == per_plate);
}
