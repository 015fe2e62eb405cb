// Liner geometry (docs/mills.md#mill-geometry): mean diameter, discretisations, the ring mesh and profile files.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/io/meshes.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

constexpr double pi = std::numbers::pi;

ProfileCurve sampled(int points, double sector, double (*radius)(double, double)) {
  ProfileCurve p;
  for (int k = 0; k < points; ++k) {
    const double a = sector * k / (points - 1);
    p.angle.push_back(a);
    p.radius.push_back(radius(a, sector));
  }
  return p;
}

double circle(double, double) { return 0.4; }
/// A raised-cosine wave 20 mm high over the sector on a 0.38 m shell.
double wave(double a, double sector) { return 0.38 + 0.01 * (1.0 - std::cos(2.0 * pi * a / sector)); }

/// Largest distance of the dense profile's points from the coarse polyline.
double deviation(const ProfileCurve& dense, const ProfileCurve& coarse) {
  double worst = 0.0;
  for (std::size_t k = 0; k < dense.size(); ++k) {
    double best = 1e300;
    for (std::size_t s = 0; s + 1 < coarse.size(); ++s) {
      const Eigen::Vector2d a = coarse.point(s), b = coarse.point(s + 1), p = dense.point(k);
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST_CASE("the mean diameter is that of the circle with the ring's area", "[liner]") {
  // 40 plates of 10 segments: a regular 400-gon inscribed in the 0.4 m circle, area N/2 R^2 sin(2 pi / N)
  const ProfileCurve polygon = sampled(11, 2 * pi / 40, circle);
  const double area = 400 / 2.0 * 0.16 * std::sin(2 * pi / 400);
  CHECK(ring_area(polygon, 40) == Approx(area).epsilon(1e-12));
  CHECK(mean_diameter(polygon, 40) == Approx(2 * std::sqrt(area / pi)).epsilon(1e-12));
  // a wave: the polar area integral 40 * int 1/2 r^2 dtheta, by hand: r = R0 + h (1 - cos u) / 2 gives
  // 1/2 (R0^2 + R0 h + 3 h^2 / 8) per radian with R0 = 0.38, h = 0.02
  const ProfileCurve fine = sampled(20001, 2 * pi / 40, wave);
  const double expected = 2 * pi * 0.5 * (0.38 * 0.38 + 0.38 * 0.02 + 3.0 / 8.0 * 0.02 * 0.02);
  CHECK(ring_area(fine, 40) == Approx(expected).epsilon(1e-7));
  CHECK(mean_diameter(fine, 40) == Approx(2 * std::sqrt(expected / pi)).epsilon(1e-7));
}

TEST_CASE("a ring needs the plate's sector and matching ends", "[liner]") {
  const ProfileCurve plate = sampled(11, 2 * pi / 40, wave);
  CHECK(ring_problem(plate, 40).empty());
  CHECK_THAT(ring_problem(plate, 20), Contains("spans 9 deg, but 20 plates need 18 deg each"));
  ProfileCurve stepped = plate;
  stepped.radius.back() += 0.001;
  CHECK_THAT(ring_problem(stepped, 40), Contains("ends do not meet"));
  CHECK_THROWS_AS(build_liner_mesh(stepped, {40, 0.0, 0.4, 3}), InputError);
}

TEST_CASE("curvature refinement puts vertices where the profile bends, within the tolerance", "[liner]") {
  const ProfileCurve dense = sampled(2001, 2 * pi / 40, wave);
  for (double tolerance : {1e-3, 1e-4, 1e-5}) {
    const ProfileCurve coarse = refine_by_curvature(dense, tolerance);
    INFO("tolerance " << tolerance << ": " << coarse.size() << " vertices");
    CHECK(deviation(dense, coarse) <= tolerance);
    CHECK(coarse.angle.front() == 0.0);
    CHECK(coarse.angle.back() == dense.angle.back());
  }
  CHECK(refine_by_curvature(dense, 1e-5).size() > refine_by_curvature(dense, 1e-4).size());
  CHECK(refine_by_curvature(dense, 0.0, 15).size() == 15);  // a vertex budget
  // a straight chord needs its two ends only
  ProfileCurve chord;
  for (int k = 0; k <= 100; ++k) {
    const Eigen::Vector2d p = Eigen::Vector2d(0.4, 0.0) + k / 100.0 * Eigen::Vector2d(-0.01, 0.05);
    chord.angle.push_back(std::atan2(p.y(), p.x()));
    chord.radius.push_back(p.norm());
  }
  CHECK(refine_by_curvature(chord, 1e-9).size() == 2);
  // more vertices where it bends: the wave's crest and troughs get more than its flanks
  const ProfileCurve coarse = refine_by_curvature(dense, 1e-5);
  int middle = 0;
  for (double a : coarse.angle) middle += std::abs(a / dense.sector() - 0.5) < 0.1;
  CHECK(middle >= 3);
}

TEST_CASE("equal segments have equal lengths close to the target", "[liner]") {
  const ProfileCurve dense = sampled(4001, 2 * pi / 20, wave);
  const ProfileCurve split = split_equal_segments(dense, 0.015);
  const int segments = static_cast<int>(split.size()) - 1;
  CHECK(segments == std::lround(dense.length() / 0.015));
  const double first = (split.point(1) - split.point(0)).norm();
  CHECK(first == Approx(0.015).epsilon(0.05));
  for (int s = 0; s < segments; ++s) CHECK((split.point(s + 1) - split.point(s)).norm() == Approx(first).epsilon(1e-9));
  CHECK(split.angle.back() == dense.angle.back());
  CHECK(split.radius.front() == dense.radius.front());
}

TEST_CASE("the liner mesh: plates around the axis, rows along it, every facet indexed", "[liner]") {
  const ProfileCurve plate = sampled(7, 2 * pi / 40, wave);  // 6 segments per plate
  const Mesh mesh = build_liner_mesh(plate, {40, -0.2, 0.2, 3});
  REQUIRE(mesh.facets() == 40u * 6 * 3 * 2);
  CHECK(mesh.vertices.size() == 40u * 6 * 4);  // neighbouring plates share their edge vertices
  std::vector<int> per_plate(40, 0);
  for (std::size_t f = 0; f < mesh.facets(); ++f) {
    ++per_plate[mesh.plate[f]];
    CHECK((mesh.segment[f] >= 0 && mesh.segment[f] < 6));
    CHECK((mesh.row[f] >= 0 && mesh.row[f] < 3));
    const auto& t = mesh.triangles[f];
    const Vec3 centre = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    CHECK(mesh.normal[f].dot(Vec3(-centre.x(), 0, -centre.z())) > 0.0);  // towards the axis
    // the facet lies on its plate's sector
    const double theta = std::atan2(centre.z(), centre.x());
    const double start = mesh.plate[f] * 2 * pi / 40;
    CHECK(std::remainder(theta - start - pi / 40, 2 * pi) == Approx(0).margin(pi / 40));
  }
  for (int count : per_plate) CHECK(count == 36);
  // closed around the axis: only the facets along the two ends have an edge without a neighbour
  int open_edges = 0;
  for (const auto& n : mesh.edge_neighbour)
    for (int k = 0; k < 3; ++k) open_edges += n[k] < 0;
  CHECK(open_edges == 2 * 40 * 6);
  // the mesh encloses the ring's area (every cross-section is the profile polygon)
  double area = 0.0;
  for (std::size_t f = 0; f < mesh.facets(); ++f) area += mesh.area[f];
  CHECK(area == Approx(plate.length() * 40 * 0.4).epsilon(1e-9));
}

TEST_CASE("profile files: read back what was written, bad lines named", "[liner]") {
  const fs::path dir = scratch_dir("profiles");
  const ProfileCurve plate = sampled(5, 2 * pi / 40, wave);
  write_profile_csv(dir / "wave.csv", plate, "test wave\nunits: deg, m");
  const ProfileCurve back = read_profile_csv(dir / "wave.csv");
  REQUIRE(back.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(back.angle[k] == Approx(plate.angle[k]).margin(1e-12));
    CHECK(back.radius[k] == Approx(plate.radius[k]).epsilon(1e-11));
  }
  CHECK_THAT(back.provenance, Contains("test wave"));
  write_text(dir / "header.csv", "# x\nangle,radius\n0,0.4\n");
  CHECK_THAT(input_error_of([&] { read_profile_csv(dir / "header.csv"); }),
             Contains("header.csv:2: expected the header 'angle_deg,radius_m'"));
  write_text(dir / "text.csv", "angle_deg,radius_m\n0,0.4\n4.5,abc\n");
  CHECK_THAT(input_error_of([&] { read_profile_csv(dir / "text.csv"); }), Contains("text.csv:3: expected two numbers"));
  write_text(dir / "order.csv", "angle_deg,radius_m\n0,0.4\n4.5,0.41\n3,0.4\n");
  CHECK_THAT(input_error_of([&] { read_profile_csv(dir / "order.csv"); }), Contains("order.csv:4: angles must rise"));
  write_text(dir / "radius.csv", "angle_deg,radius_m\n0,0.4\n4.5,-0.41\n");
  CHECK_THAT(input_error_of([&] { read_profile_csv(dir / "radius.csv"); }), Contains("radius.csv:3: the radius must be"));
}

TEST_CASE("the frozen lab liners have docs/liners.md#the-laboratory-liners' mean diameters", "[liner]") {
  const fs::path liners = source_dir / "scenarios" / "lab-mill" / "liners";
  const ProfileCurve perfecto = read_profile_csv(liners / "perfecto_abab_v2.csv");
  const ProfileCurve perfecto_v1 = read_profile_csv(liners / "perfecto_abab_v1.csv");
  const ProfileCurve duolift = read_profile_csv(liners / "duolift_eu.csv");
  CHECK(ring_problem(perfecto, 40).empty());
  CHECK(ring_problem(perfecto_v1, 40).empty());
  CHECK(ring_problem(duolift, 20).empty());
  CHECK(mean_diameter(perfecto, 40) == Approx(0.772).epsilon(1e-6));
  CHECK(mean_diameter(perfecto_v1, 40) == Approx(0.772).epsilon(1e-6));
  CHECK(mean_diameter(duolift, 20) == Approx(0.7636).epsilon(1e-6));
  CHECK_THAT(perfecto.provenance, Contains("RECONSTRUCTION") && Contains("b = 9.5 mm"));
  // version 2's plates meet 9.5 mm above the 0.400 m shell (its base), version 1's on it
  CHECK(perfecto.radius.front() == Approx(0.400 - 0.0095).epsilon(1e-12));
  CHECK(perfecto_v1.radius.front() == Approx(0.400).epsilon(1e-12));
  // the lab study's coarse / medium / fine meshes: 15 / 30 / 45 vertices per plate, 1120 / 2320 / 3520 facets
  for (int vertices : {15, 30, 45}) {
    const Mesh mesh = build_liner_mesh(refine_by_curvature(perfecto, 0.0, vertices), {40, 0.0, 0.4, 1});
    CHECK(mesh.facets() == 40u * (vertices - 1) * 2);
  }
}

TEST_CASE("the industrial Duolift profiles: 36 plates a ring, tangent-line datum, wearing over the hours", "[liner]") {
  // tools/liners/make_industrial_liners.py from scenarios/industrial-wear/data (docs/decisions.md D47)
  const fs::path liners = source_dir / "scenarios" / "industrial-wear" / "liners";
  std::vector<ProfileCurve> profiles;
  for (const char* hours : {"0h", "2383h", "7060h", "12120h"}) {
    INFO(hours);
    profiles.push_back(read_profile_csv(liners / ("duolift_5p8m_" + std::string(hours) + ".csv")));
    const ProfileCurve& p = profiles.back();
    CHECK(ring_problem(p, 36).empty());
    REQUIRE(p.size() == 27u);  // 25 stations and the two plate ends
    CHECK(p.angle[13] == Approx(5.0 * std::numbers::pi / 180.0));  // x = 0 at the plate's middle
  }
  // (the files hold 10 digits) x = 0: z is the height above the shell (134 mm at 2383 h); x = -240 mm: z = 99 mm less the
  // shell's sagitta there (tangent-line datum): 2.9 m - hypot(0.240, 2.801 m)
  CHECK(profiles[1].radius[13] == Approx(2.9 - 0.134).epsilon(1e-9));
  CHECK(profiles[1].radius[1] == Approx(std::hypot(0.240, 2.9 - 0.099)).epsilon(1e-9));
  // 7060 h: the mean of ridge and valley (130 and 127 mm at x = 0)
  CHECK(profiles[2].radius[13] == Approx(2.9 - 0.1285).epsilon(1e-9));
  for (std::size_t k = 1; k < profiles.size(); ++k)  // the plate's crest wears towards the shell
    CHECK(profiles[k].radius[13] > profiles[k - 1].radius[13]);
}

TEST_CASE("a scenario builds a liner mesh from a profile file", "[liner]") {
  PluginRegistry registry;
  load_plugins(registry);
  const std::string yaml = R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 1.0e-3}
bodies:
  - {type: spheres, material: steel, radius: 0.0075, positions: [[0, 0.2, 0]]}
  - type: mesh
    name: liner
    material: steel
    liner: {profile: scenarios/lab-mill/liners/perfecto_abab_v2.csv, plates: 40, length: 0.4, y_centre: 0.2, rows: 3,
            discretisation: curvature, tolerance: 0, vertices: 30}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.8, mu: 0.75}
)";
  Scenario s = load_scenario_text(yaml, "liner.yaml", {}, registry, source_dir);
  REQUIRE(s.scene.meshes.size() == 1);
  const Mesh& liner = s.scene.meshes[0];
  CHECK(liner.facets() == 40u * 29 * 3 * 2);
  double y_low = 1e9, y_high = -1e9;
  for (const Vec3& v : liner.vertices) {
    y_low = std::min(y_low, v.y());
    y_high = std::max(y_high, v.y());
  }
  CHECK(y_low == Approx(0.0).margin(1e-12));
  CHECK(y_high == Approx(0.4));
  // a plate count that does not fit the profile is named with the file
  const std::string message = input_error_of(
      [&] { load_scenario_text(yaml, "liner.yaml", {"bodies.1.liner.plates=20"}, registry, source_dir); });
  CHECK_THAT(message, Contains("bodies.1.liner.plates") && Contains("perfecto_abab_v2.csv: the profile spans 9 deg"));
}

TEST_CASE("a built liner exported to STL imports as the same mesh", "[liner]") {
  const fs::path dir = scratch_dir("liner_stl");
  const ProfileCurve plate = read_profile_csv(source_dir / "scenarios" / "lab-mill" / "liners" / "perfecto_abab_v2.csv");
  const Mesh liner = build_liner_mesh(refine_by_curvature(plate, 0.0, 15), {40, 0.0, 0.4, 2});
  write_stl(liner, dir / "liner.stl");
  const Mesh back = read_stl(dir / "liner.stl");
  REQUIRE(back.facets() == liner.facets());
  CHECK(back.vertices.size() == liner.vertices.size());  // coincident corners merged again
  double worst = 0.0;  // STL stores 32-bit floats
  for (std::size_t f = 0; f < liner.facets(); ++f)
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, (back.vertices[back.triangles[f][k]] - liner.vertices[liner.triangles[f][k]]).norm());
  CHECK(worst < 1e-7);
  int open_edges = 0;
  for (const auto& n : back.edge_neighbour)
    for (int k = 0; k < 3; ++k) open_edges += n[k] < 0;
  CHECK(open_edges == 2 * 40 * 14);  // still closed around the axis
}
