// The wear study's plate geometry (docs/wear-study.md#the-geometry-update): master plate and
// tiling, the wear update and its checks, regularisation, the plate file, and the measured
// profile's round trip through a plate mesh.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/wear/liner_update.hpp>
#include <millsim/io/csv.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

constexpr double degree = std::numbers::pi / 180.0;

/// A plate of `plates` per ring: radius(angle) at `points` equal angles over the sector.
ProfileCurve plate_profile(int plates, int points, double (*radius)(double fraction)) {
  ProfileCurve p;
  for (int k = 0; k < points; ++k) {
    const double fraction = static_cast<double>(k) / (points - 1);
    p.angle.push_back(fraction * 2.0 * std::numbers::pi / plates);
    p.radius.push_back(radius(fraction));
  }
  return p;
}

double unit_circle(double) { return 1.0; }
double steep(double f) { return 1.0 - 0.3 * (1.0 - std::abs(2.0 * f - 1.0)); }  // a tent: two steep flanks
double bumpy(double f) { return 1.0 - 0.02 * std::sin(std::numbers::pi * f) * std::sin(std::numbers::pi * f); }

PlateSurface plate_of(const ProfileCurve& profile, int plates, int rows, bool periodic) {
  const Mesh liner = build_liner_mesh(profile, {plates, 0.0, 0.3, rows});
  return master_plate_surface(liner, plates, periodic, 1.5);  // plates 0.5 m thick: never worn through here
}

}  // namespace

TEST_CASE("the master plate of a 1D liner finds its twins and tiles back to the liner", "[liner_update]") {
  const ProfileCurve profile = plate_profile(12, 11, bumpy);
  const Mesh liner = build_liner_mesh(profile, {12, 0.0, 0.3, 3});
  for (bool periodic : {false, true}) {
    const PlateSurface plate = master_plate_surface(liner, 12, periodic, 1.0);
    CHECK(plate.size() == 11 * 4);
    CHECK(plate.twins.size() == (periodic ? 10u * 3u : 10u * 4u));
    const Mesh tiled = tile_plates(plate, 12);
    REQUIRE(tiled.vertices.size() == liner.vertices.size());
    REQUIRE(tiled.facets() == liner.facets());
    for (std::size_t f = 0; f < liner.facets(); ++f) {
      CHECK(tiled.plate[f] == liner.plate[f]);
      CHECK(tiled.segment[f] == liner.segment[f]);
      for (int k = 0; k < 3; ++k)
        CHECK((tiled.vertices[static_cast<std::size_t>(tiled.triangles[f][k])] -
               liner.vertices[static_cast<std::size_t>(liner.triangles[f][k])]).norm() < 1e-12);
    }
    // an interior vertex's ring: 6 neighbours; a leading-edge vertex gets its twin's too
    for (std::size_t v = 0; v < plate.size(); ++v)
      if (plate.end_side[v] == 0 || periodic) CHECK(plate.ring[v].size() == 6);
  }
}

TEST_CASE("a uniform loss moves a cylinder's vertices radially and removes the predicted volume", "[liner_update]") {
  PlateSurface plate = plate_of(plate_profile(12, 11, unit_circle), 12, 3, true);
  const PlateSurface before = plate;
  const double loss = 0.001;
  const WearUpdate update = apply_wear(plate, std::vector<double>(plate.facets(), loss));
  // the vertices move radially, each chord by the loss along its own normal: the ring's radius
  // grows by loss / cos(h / 2) (h the angle a chord spans), the prisms widen outward by (1 + loss / 2 R)
  const double h = 30.0 * degree / 10;
  for (std::size_t v = 0; v < plate.size(); ++v) {
    CHECK(std::hypot(plate.vertices[v].x(), plate.vertices[v].z()) == Approx(1.0 + loss / std::cos(0.5 * h)).epsilon(1e-12));
    CHECK(plate.vertices[v].y() == Approx(before.vertices[v].y()).margin(1e-15));
  }
  CHECK(update.removed_m3 == Approx(update.predicted_m3 * (1.0 + 0.5 * loss / std::cos(0.5 * h))).epsilon(1e-9));
  CHECK(volume_between(before, plate) == Approx(update.removed_m3));
  CHECK(volume_between(plate, before) == Approx(-update.removed_m3));
}

TEST_CASE("a vertex moves so that the facets round it recede by their area-weighted mean loss", "[liner_update]") {
  PlateSurface plate = plate_of(plate_profile(12, 11, bumpy), 12, 2, true);
  std::vector<double> loss(plate.facets());
  for (std::size_t f = 0; f < plate.facets(); ++f) loss[f] = 1e-4 * (1 + plate.segment[f]);  // linear along the plate
  const PlateSurface before = plate;
  const std::vector<Vec3> normals = outward_vertex_normals(before);
  const WearUpdate update = apply_wear(plate, loss);
  for (std::size_t v = 0; v < plate.size(); ++v) {
    double weighted = 0.0, area = 0.0, along = 0.0;
    for (const auto& around : plate.facets_around[v]) {
      const auto f = static_cast<std::size_t>(around.vertex);
      weighted += before.facet_area(f) * loss[f];
      area += before.facet_area(f);
      // how far the facet's plane moved at this vertex, along the facet's normal
      along += before.facet_area(f) * (plate.vertices[v] - before.vertices[v]).dot(-before.moved_direction(before.facet_normal(f), around.shift));
    }
    CHECK(along / area == Approx(weighted / area).epsilon(1e-3));  // exact up to the spread of the cosines
    CHECK((plate.vertices[v] - before.vertices[v]).normalized().dot(normals[v]) == Approx(1.0));
  }
  // the leading edge (segment 0, loss 1e-4) and the trailing edge (segment 9, 1e-3) meet: their
  // vertices move alike on both sides of the plate edge, by about the mean, 5.5e-4
  for (std::size_t v = 0; v < plate.size(); ++v)
    if (plate.twins[static_cast<std::size_t>(plate.point[v])].size() > 1 && std::abs(plate.angle(before.vertices[v])) < 1e-9)
      CHECK(update.vertex_move[v] == Approx(5.5e-4).epsilon(0.01));
  CHECK(update.removed_m3 == Approx(update.predicted_m3).epsilon(0.01));
}

TEST_CASE("the update's checks stop a wrong update with a clear message", "[liner_update]") {
  PlateSurface plate = plate_of(plate_profile(12, 11, bumpy), 12, 2, true);
  SECTION("a negative loss") {
    std::vector<double> loss(plate.facets(), 1e-4);
    loss[3] = -1e-4;
    CHECK_THROWS_WITH(apply_wear(plate, loss), Contains("facet 3") && Contains("must be finite and >= 0"));
  }
  SECTION("a loss larger than the plate's height above the shell: worn through") {
    CHECK_THROWS_WITH(apply_wear(plate, std::vector<double>(plate.facets(), 0.6)), Contains("worn through"));
  }
  SECTION("neighbouring facets wearing very differently fold the surface: counted, and the message gives the losses") {
    PlateSurface ramp = plate_of(plate_profile(12, 11, steep), 12, 2, true);
    std::vector<double> loss(ramp.facets(), 1e-4);
    for (std::size_t f = 0; f < loss.size(); f += 2) loss[f] = 0.1;
    const PlateSurface start = ramp;
    const WearUpdate update = apply_wear(ramp, loss);  // counted, not refused: a smoother may unfold it (D55)
    CHECK(update.folded_facets > 0);
    CHECK_THAT(worn_surface_problem(start, ramp, loss), Contains("inverted or folded") && Contains("the largest 100 mm") &&
                                                            Contains("neighbouring facets wear too differently"));
  }
  SECTION("a fold that turns normals out of the liner stops the update, with the losses round the fold") {
    PlateSurface ramp = plate_of(plate_profile(12, 11, steep), 12, 2, true);
    std::vector<double> loss(ramp.facets(), 1e-4);
    for (std::size_t f = 0; f < loss.size(); f += 2) loss[f] = 0.3;
    CHECK_THROWS_WITH(apply_wear(ramp, loss), Contains("towards the mill axis") && Contains("after the update folded facet") &&
                                                  Contains("the largest 300 mm"));
  }
  SECTION("an update that folds nothing counts no folds and passes the worn-surface check") {
    const PlateSurface start = plate;
    const WearUpdate update = apply_wear(plate, std::vector<double>(plate.facets(), 2e-3));
    CHECK(update.folded_facets == 0);
    CHECK(worn_surface_problem(start, plate, std::vector<double>(plate.facets(), 2e-3)).empty());
  }
  SECTION("a loss of the order of the radius still adds up: the update goes in increments") {
    const WearUpdate update = apply_wear(plate, std::vector<double>(plate.facets(), 0.2));
    CHECK(update.increments > 10);
    CHECK(update.removed_m3 == Approx(update.predicted_m3).epsilon(0.01));
  }
  SECTION("a deliberately wrong update fails the volume check: the surface moved twice as far as the losses say") {
    const PlateSurface before = plate;
    const WearUpdate right = apply_wear(plate, std::vector<double>(plate.facets(), 2e-3));
    CHECK(volume_problem(volume_between(before, plate), right.predicted_m3).empty());
    CHECK_THAT(volume_problem(volume_between(before, plate), 0.5 * right.predicted_m3),
               Contains("the wear update removed") && Contains("apart"));
  }
  SECTION("a folded facet") {
    PlateSurface folded = plate;
    const std::size_t v = static_cast<std::size_t>(folded.triangles[4][0]);
    folded.vertices[v] = plate.moved(folded.vertices[v], {0, 0});
    const double a = plate.angle(folded.vertices[v]) + 0.5 * plate.sector;
    const double r = std::hypot(folded.vertices[v].x(), folded.vertices[v].z());
    folded.vertices[v].x() = r * std::cos(a), folded.vertices[v].z() = r * std::sin(a);
    CHECK_THAT(surface_problem(plate, folded), Contains("inverted or folded"));
    CHECK(surface_problem(plate, plate).empty());
  }
}

TEST_CASE("regularisation makes twins the same point and puts lateral vertices back on the end planes", "[liner_update]") {
  for (bool periodic : {false, true}) {
    PlateSurface plate = plate_of(plate_profile(12, 11, bumpy), 12, 3, periodic);
    for (std::size_t v = 0; v < plate.size(); ++v) plate.vertices[v] += 1e-4 * Vec3(std::sin(7.0 * v), std::cos(3.0 * v), std::sin(v));
    regularise(plate);
    for (const auto& members : plate.twins)
      for (int m : members) {
        const Vec3 reference = plate.moved(plate.vertices[static_cast<std::size_t>(members.front())],
                                           plate.offset[static_cast<std::size_t>(m)]);
        CHECK((plate.vertices[static_cast<std::size_t>(m)] - reference).norm() < 1e-15);
      }
    for (std::size_t v = 0; v < plate.size(); ++v) {
      if (plate.end_side[v] < 0) CHECK(plate.vertices[v].y() == 0.0);
      if (plate.end_side[v] > 0) CHECK(plate.vertices[v].y() == 0.3);
    }
    // the tiled ring has no gaps: every inner edge has two facets
    const Mesh ring = tile_plates(plate, 12);
    std::size_t open_edges = 0;
    for (const auto& n : ring.edge_neighbour)
      for (int k = 0; k < 3; ++k) open_edges += n[k] < 0;
    CHECK(open_edges == 2 * 12 * 10);  // only the two ends' edges
  }
}

TEST_CASE("the plate file gives back the same bits", "[liner_update]") {
  PlateSurface plate = plate_of(plate_profile(12, 11, bumpy), 12, 3, true);
  apply_wear(plate, std::vector<double>(plate.facets(), 1.234567e-4));
  const fs::path file = scratch_dir("plate_file") / "plate.h5";
  write_plate_file(file, plate, "test");
  const PlateSurface back = read_plate_file(file);
  REQUIRE(back.size() == plate.size());
  for (std::size_t v = 0; v < plate.size(); ++v) CHECK(back.vertices[v] == plate.vertices[v]);
  CHECK(back.triangles == plate.triangles);
  CHECK(back.segment == plate.segment);
  CHECK(back.periodic_ends);
  CHECK(back.sector == plate.sector);
  CHECK_THROWS_WITH(read_plate_file(file.parent_path() / "none.h5"), Contains("no such plate file"));
}

TEST_CASE("the 2383 h profile round-trips through a plate mesh to the measured stations", "[liner_update]") {
  const fs::path dir = source_dir / "scenarios" / "industrial-wear";
  const ProfileCurve profile = read_profile_csv(dir / "liners" / "duolift_5p8m_2383h.csv");
  const auto columns = read_csv_columns(dir / "data" / "duolift_5p8m_profiles.csv");
  for (int rows : {1, 3}) {
    const Mesh liner = build_liner_mesh(profile, {36, 0.0, 0.25, rows});
    const PlateSurface plate = master_plate_surface(liner, 36, true, 2.9);
    const std::vector<double> z = profile_z_mm(plate, columns["x_mm"]);
    REQUIRE(z.size() == 25);
    for (std::size_t s = 0; s < z.size(); ++s) CHECK(std::abs(z[s] - columns["2383h_avg"][s]) < 0.1);
  }
}

TEST_CASE("a groove cut along the slice shows as the depth of the station's section, where the window holds it", "[liner_update]") {
  const fs::path dir = source_dir / "scenarios" / "industrial-wear";
  const ProfileCurve profile = read_profile_csv(dir / "liners" / "duolift_5p8m_2383h.csv");
  const std::vector<double> x_mm = read_csv_columns(dir / "data" / "duolift_5p8m_profiles.csv")["x_mm"];
  PlateSurface plate = master_plate_surface(build_liner_mesh(profile, {36, 0.0, 0.25, 4}), 36, true, 2.9);
  for (const auto& [low, high] : profile_z_range_mm(plate, x_mm, 0.0, 0.25)) CHECK(high - low < 1e-9);  // no grooves yet
  for (Vec3& v : plate.vertices)
    if (std::abs(v.y() - 0.125) < 1e-9) {
      const double r = std::hypot(v.x(), v.z());
      v.x() *= (r + 0.003) / r;
      v.z() *= (r + 0.003) / r;
    }
  // the middle row sits 3 mm farther from the axis: 3 mm deep (a little more where the section is steep in z)
  for (const auto& [low, high] : profile_z_range_mm(plate, x_mm, 0.0, 0.25)) CHECK(high - low == Approx(3.0).epsilon(0.01));
  for (const auto& [low, high] : profile_z_range_mm(plate, x_mm, 0.0625, 0.1875)) CHECK(high - low == Approx(3.0).epsilon(0.01));
  for (const auto& [low, high] : profile_z_range_mm(plate, x_mm, 0.0, 0.05)) CHECK(high - low < 1e-9);  // beside the groove
  // the section is linear between the rows: 1.8 mm of the 3 at 37.5 of the 62.5 mm towards the groove
  for (const auto& [low, high] : profile_z_range_mm(plate, x_mm, 0.0, 0.1)) CHECK(high - low == Approx(1.8).epsilon(0.01));
  CHECK_THROWS_WITH(profile_z_range_mm(plate, x_mm, 0.3, 0.4), Contains("no section between"));
}

TEST_CASE("a liner ring's mean radius encloses its volume", "[liner_update]") {
  const Mesh cylinder = build_liner_mesh(plate_profile(12, 11, unit_circle), {12, 0.0, 0.3, 2});
  const double n = 120.0;  // chords round the ring
  CHECK(ring_mean_radius(cylinder, 0.3) == Approx(std::sqrt(n * std::sin(2.0 * std::numbers::pi / n) / (2.0 * std::numbers::pi))));
}

TEST_CASE("a uniform 5 mm loss on the industrial slice's 1D plate removes the predicted volume within 1 %", "[liner_update]") {
  const ProfileCurve profile = read_profile_csv(source_dir / "scenarios/industrial-wear/liners/duolift_5p8m_2383h.csv");
  const Mesh liner = build_liner_mesh(split_equal_segments(profile, 0.015, 35), {36, 0.0, 0.25, 3});
  PlateSurface plate = master_plate_surface(liner, 36, true, 2.9);
  const WearUpdate update = apply_wear(plate, std::vector<double>(plate.facets(), 0.005));
  INFO("removed / predicted - 1 = " << update.removed_m3 / update.predicted_m3 - 1.0);
  CHECK(std::abs(update.removed_m3 / update.predicted_m3 - 1.0) < 0.01);
}

namespace {
double lopsided(double f) { return 1.0 - 0.02 * std::sin(std::numbers::pi * f) * std::sin(std::numbers::pi * f) * (1.0 + 0.8 * f); }
}  // namespace

TEST_CASE("a worn, relaxed and regularised lopsided plate keeps its twins through a plate file", "[liner_update]") {
  // edge vertices move along normals with a tangential part; regularisation puts them back on the edge planes
  for (bool periodic : {false, true}) {
    PlateSurface plate = plate_of(plate_profile(12, 11, lopsided), 12, 3, periodic);
    const std::size_t twins = plate.twins.size();
    std::vector<double> loss(plate.facets());
    for (std::size_t f = 0; f < plate.facets(); ++f) loss[f] = 2e-3 * (1.0 + plate.segment[f] % 3);
    apply_wear(plate, loss);
    for (std::size_t v = 0; v < plate.size(); ++v) plate.vertices[v] += 1e-4 * Vec3(std::cos(3.0 * v), 0.0, std::sin(5.0 * v));
    regularise(plate);
    const fs::path file = scratch_dir("plate_twins") / "plate.h5";
    write_plate_file(file, plate, "test");
    const PlateSurface back = read_plate_file(file);
    CHECK(back.twins.size() == twins);
    const Mesh ring = tile_plates(back, 12);
    std::size_t open_edges = 0;
    for (const auto& n : ring.edge_neighbour)
      for (int k = 0; k < 3; ++k) open_edges += n[k] < 0;
    CHECK(open_edges == 2 * 12 * 10);
  }
  PlateSurface off = plate_of(plate_profile(12, 11, lopsided), 12, 3, true);
  for (Vec3& v : off.vertices) v = off.moved(v, {0, 0}) + Vec3(0.0, 0.0, 1e-3);  // edges off their planes
  CHECK_THROWS_WITH(off.update_topology(), Contains("no vertex on its leading edge"));
}
