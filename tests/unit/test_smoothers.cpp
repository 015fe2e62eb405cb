// The smoother plugins on synthetic plates (docs/wear-study.md#smoothers): relaxation's known
// contraction of a sine mode per pass and, given a radius, the heat kernel's whatever the mesh;
// the thin-plate spline's interpolation at p = 1, least-squares plane at p = 0 and a p that does
// not depend on the length unit; every smoother keeping the plate's metal (a uniformly worn arc
// keeps its shape, a random loss field its volume); the study's check after smoothing; `none`.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/wear/liner_update.hpp>
#include <millsim/registry.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <random>

using namespace millsim;
using namespace test_support;

namespace {

constexpr int plates = 36, segments = 36;
constexpr double sector = 2.0 * std::numbers::pi / plates, shell = 2.9, amplitude = 0.004;
constexpr int mode = 3;  // sine periods per plate

/// A 1D plate (`segment_count` x 3 rows, periodic ends) at 2.8 m plus a sine of `sine_mode`
/// periods per plate along the plate, or, with `axial`, plus a smooth bump along y too; every
/// length times `scale`.
PlateSurface sine_plate(bool axial = false, int segment_count = segments, int sine_mode = mode, double scale = 1.0) {
  ProfileCurve p;
  for (int k = 0; k <= segment_count; ++k) {
    const double a = sector * k / segment_count;
    p.angle.push_back(a);
    p.radius.push_back(scale * (2.8 + amplitude * std::sin(sine_mode * 2.0 * std::numbers::pi * a / sector)));
  }
  Mesh liner = build_liner_mesh(p, {plates, 0.0, scale * 0.25, 3});
  if (axial) {
    for (Vec3& v : liner.vertices) {
      const double bump = 1.0 + 0.001 * std::sin(2.0 * std::numbers::pi * v.y() / (scale * 0.25)) * std::cos(plates * std::atan2(v.z(), v.x()));
      v.x() *= bump, v.z() *= bump;
    }
    liner.update_facet_geometry();
  }
  return master_plate_surface(liner, plates, true, scale * shell);
}

/// An arc plate of `segment_count` segments at `radius` (1D: 3 rows, periodic ends), shell 50 mm behind it.
PlateSurface arc_plate(double radius, int segment_count) {
  ProfileCurve p;
  for (int k = 0; k <= segment_count; ++k) p.angle.push_back(sector * k / segment_count), p.radius.push_back(radius);
  return master_plate_surface(build_liner_mesh(p, {plates, 0.0, 0.25, 3}), plates, true, radius + 0.05);
}

PluginPtr<Smoother> smoother(const std::string& name, const std::string& yaml) {
  static PluginRegistry registry;
  static const bool loaded = (load_plugins(registry), true);
  (void)loaded;
  static YamlContext context;
  Diagnostics diagnostics;
  BlockValidator check(context, diagnostics);
  const Params params = check.validate(YAML::Load(yaml), "smoother", registry.info(PluginKind::smoother, name).params);
  REQUIRE(diagnostics.empty());
  static const Scene scene;
  return registry.create<Smoother>(PluginKind::smoother, name, PluginArgs{params, scene, source_dir, scratch_dir("smoothers")});
}

/// Least-squares amplitude of the sine mode in the plate's heights, at the vertices' own angles.
double sine_amplitude(const PlateSurface& plate, int sine_mode = mode) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(plate.size()), 3);
  Eigen::VectorXd h(static_cast<Eigen::Index>(plate.size()));
  for (std::size_t v = 0; v < plate.size(); ++v) {
    const double a = plate.angle(plate.vertices[v]);
    A.row(static_cast<Eigen::Index>(v)) << 1.0, std::sin(sine_mode * 2.0 * std::numbers::pi * a / sector),
        std::cos(sine_mode * 2.0 * std::numbers::pi * a / sector);
    h[static_cast<Eigen::Index>(v)] = -plate.height(plate.vertices[v]);
  }
  return A.colPivHouseholderQr().solve(h)[1];
}

/// The smoothers (and settings) every volume test runs: each must keep the plate's metal.
const std::vector<std::pair<std::string, std::string>>& every_smoother() {
  static const std::vector<std::pair<std::string, std::string>> all{{"relaxation", "{passes: 5}"},
                                                                    {"relaxation", "{radius: 0.03}"},
                                                                    {"thin_plate_spline", "{p: 0.5}"},
                                                                    {"none", "{}"}};
  return all;
}

/// Heights above the shell, m, per vertex.
std::vector<double> heights(const PlateSurface& plate) {
  std::vector<double> h;
  for (const Vec3& v : plate.vertices) h.push_back(plate.height(v));
  return h;
}

}  // namespace

TEST_CASE("relaxation contracts a sine mode along the plate by (1 + 2 cos h cos k h) / 3 per pass", "[smoothers]") {
  const double h = sector / segments, kh = mode * 2.0 * std::numbers::pi * h / sector;
  const double factor = (1.0 + 2.0 * std::cos(h) * std::cos(kh)) / 3.0;
  for (int passes : {1, 3}) {
    PlateSurface plate = sine_plate();
    REQUIRE(sine_amplitude(plate) == Approx(amplitude).epsilon(1e-9));
    smoother("relaxation", "{passes: " + std::to_string(passes) + "}")->smooth(plate);
    CHECK(sine_amplitude(plate) == Approx(amplitude * std::pow(factor, passes)).epsilon(2e-3));
  }
  PlateSurface plate = sine_plate();
  smoother("relaxation", "{passes: 0}")->smooth(plate);
  CHECK(sine_amplitude(plate) == Approx(amplitude).epsilon(1e-9));
}

TEST_CASE("the thin-plate spline interpolates at p = 1 and gives the least-squares plane at p = 0", "[smoothers]") {
  const PlateSurface original = sine_plate(true);
  SECTION("p = 1") {
    PlateSurface plate = original;
    smoother("thin_plate_spline", "{p: 1}")->smooth(plate);
    for (std::size_t v = 0; v < plate.size(); ++v) CHECK((plate.vertices[v] - original.vertices[v]).norm() < 1e-9);
  }
  SECTION("p = 0, fitted to the plate alone") {
    PlateSurface plate = original;
    smoother("thin_plate_spline", "{p: 0, margin: 0}")->smooth(plate);
    // the plane through the plate's points (each twin once), in (arc length, y)
    Eigen::MatrixXd A(static_cast<Eigen::Index>(original.twins.size()), 3);
    Eigen::VectorXd z(A.rows());
    for (std::size_t i = 0; i < original.twins.size(); ++i) {
      const Vec3& p = original.vertices[static_cast<std::size_t>(original.twins[i].front())];
      A.row(static_cast<Eigen::Index>(i)) << 1.0, shell * original.angle(p), p.y();
      z[static_cast<Eigen::Index>(i)] = original.height(p);
    }
    const Eigen::Vector3d plane = A.colPivHouseholderQr().solve(z);
    auto on_plane = [&](const Vec3& p) { return plane[0] + plane[1] * shell * original.angle(p) + plane[2] * p.y(); };
    // each point (its twins on opposite edges and ends together) at the plane's mean over its
    // twins, all offset by the one uniform radial shift that keeps the plate's metal
    std::vector<double> expected(plate.size());
    for (const std::vector<int>& members : original.twins) {
      double mean = 0.0;
      for (int m : members) mean += on_plane(original.vertices[static_cast<std::size_t>(m)]) / static_cast<double>(members.size());
      for (int m : members) expected[static_cast<std::size_t>(m)] = mean;
    }
    const double offset = plate.height(plate.vertices.front()) - expected.front();
    CHECK(std::abs(offset) < 1e-4);
    for (std::size_t v = 0; v < plate.size(); ++v) {
      const Vec3& p = plate.vertices[v];
      CHECK(plate.height(p) == Approx(offset + expected[v]).margin(1e-12));
      CHECK(plate.angle(p) == Approx(original.angle(original.vertices[v])).margin(1e-14));
      CHECK(p.y() == original.vertices[v].y());
    }
  }
  SECTION("0 < p < 1 smooths: the sine mode shrinks, monotonically in p") {
    double last = amplitude;
    for (const char* p : {"0.999999", "0.99999", "0.9999", "0.5"}) {
      PlateSurface plate = original;
      smoother("thin_plate_spline", std::string("{p: ") + p + "}")->smooth(plate);
      const double now = std::abs(sine_amplitude(plate));
      CHECK(now < last);
      last = now;
    }
  }
}

TEST_CASE("smoother none leaves the plate as it is", "[smoothers]") {
  PlateSurface plate = sine_plate(true);
  const PlateSurface original = plate;
  smoother("none", "{}")->smooth(plate);
  for (std::size_t v = 0; v < plate.size(); ++v) CHECK(plate.vertices[v] == original.vertices[v]);
}

TEST_CASE("relaxation given a radius smooths by the heat kernel's exp(-k^2 radius^2 / 2) whatever the mesh", "[smoothers]") {
  // a sine of 2 periods per plate at 2.8 m: k along the arc; 36 and 72 segments a plate
  constexpr int sine_mode = 2;
  constexpr double radius = 0.03;
  const double k = sine_mode * 2.0 * std::numbers::pi / (2.8 * sector);
  const double expected = std::exp(-0.5 * k * k * radius * radius);  // 0.74: a clear contraction
  for (int segment_count : {36, 72}) {
    PlateSurface plate = sine_plate(false, segment_count, sine_mode);
    REQUIRE(sine_amplitude(plate, sine_mode) == Approx(amplitude).epsilon(1e-9));
    smoother("relaxation", "{radius: " + std::to_string(radius) + "}")->smooth(plate);
    INFO(segment_count << " segments");
    CHECK(sine_amplitude(plate, sine_mode) / amplitude == Approx(expected).epsilon(5e-3));
  }
  PlateSurface plate = sine_plate(false, 36, sine_mode);
  smoother("relaxation", "{radius: 0}")->smooth(plate);
  CHECK(sine_amplitude(plate, sine_mode) == Approx(amplitude).epsilon(1e-9));
}

TEST_CASE("the thin-plate spline's p does not depend on the length unit", "[smoothers]") {
  // the same plate drawn twice as large everywhere (heights too) gets heights twice as large
  PlateSurface small = sine_plate(true), large = sine_plate(true, segments, mode, 2.0);
  smoother("thin_plate_spline", "{p: 0.99999}")->smooth(small);
  smoother("thin_plate_spline", "{p: 0.99999}")->smooth(large);
  const std::vector<double> h_small = heights(small), h_large = heights(large);
  for (std::size_t v = 0; v < small.size(); ++v) CHECK(h_large[v] == Approx(2.0 * h_small[v]).margin(1e-11));
  CHECK(std::abs(sine_amplitude(small)) < 0.6 * amplitude);  // it did smooth, partly
  CHECK(std::abs(sine_amplitude(small)) > 0.3 * amplitude);
}

TEST_CASE("the thin-plate spline shrinks a sine mode by about 1 / (1 + (1 - p) / p a k^4)", "[smoothers]") {
  // the continuous spline's factor: k in radians per plate width, a the fitted area in plate
  // widths squared (1.5 x 0.75 here: the plate and its copies within the margin, 0.25 of the
  // plate's width and length); the plate's edges and the finite data make it approximate
  const double a = 1.5 * 0.75, k = 2.0 * std::numbers::pi * mode;
  for (double p : {0.9999, 0.99999, 0.999999}) {
    PlateSurface plate = sine_plate();
    smoother("thin_plate_spline", "{p: " + std::to_string(p) + "}")->smooth(plate);
    INFO("p = " << p);
    CHECK(sine_amplitude(plate) / amplitude == Approx(1.0 / (1.0 + (1.0 - p) / p * a * std::pow(k, 4))).epsilon(0.1));
  }
}

TEST_CASE("a uniformly worn 2.9 m arc keeps its volume to 0.1 % and its shape to 0.05 mm under every smoother", "[smoothers]") {
  // 35 segments, 10 mm worn from every facet: the worn plate is the arc at 2.91 m, which smoothing
  // should leave where it is (relaxation alone pulls it 0.155 mm towards the axis in 5 passes: measured with keep_volume removed)
  const PlateSurface start = arc_plate(2.9, 35);
  for (const auto& [name, settings] : every_smoother()) {
    INFO(name << " " << settings);
    PlateSurface plate = start;
    const WearUpdate update = apply_wear(plate, std::vector<double>(plate.facets(), 0.010));
    const double worn = volume_between(start, plate);
    smoother(name, settings)->smooth(plate);
    CHECK(volume_between(start, plate) == Approx(worn).epsilon(1e-3));
    CHECK(volume_between(start, plate) == Approx(update.predicted_m3).epsilon(1e-3));
    for (const Vec3& v : plate.vertices) CHECK(std::hypot(v.x(), v.z()) == Approx(2.91).margin(5e-5));
  }
}

TEST_CASE("every smoother keeps the metal of a random loss field to 1e-9", "[smoothers]") {
  const PlateSurface start = sine_plate(true);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> loss_mm(0.0, 3.0);
  std::vector<double> loss(start.facets());
  for (double& l : loss) l = 1e-3 * loss_mm(random);
  for (const auto& [name, settings] : every_smoother()) {
    INFO(name << " " << settings);
    PlateSurface plate = start;
    apply_wear(plate, loss);
    const double worn = volume_between(start, plate);
    const std::vector<double> before = heights(plate);
    smoother(name, settings)->smooth(plate);
    CAPTURE(volume_between(start, plate), worn);
    CHECK(std::abs(volume_between(start, plate) - worn) <= 1e-9 * worn);
    if (name != "none") {  // it smoothed: some point moved by more than a micrometre
      double largest = 0.0;
      const std::vector<double> after = heights(plate);
      for (std::size_t v = 0; v < after.size(); ++v) largest = std::max(largest, std::abs(after[v] - before[v]));
      CHECK(largest > 1e-6);
    }
  }
}

namespace {

/// A smoother that smooths nothing and moves the plate `offset` from the axis (> 0: wears metal off).
class OffsetSmoother final : public Smoother {
 public:
  explicit OffsetSmoother(double offset) : offset_(offset) {}
  void smooth(PlateSurface& plate) override {
    for (Vec3& v : plate.vertices) {
      const double r = std::hypot(v.x(), v.z());
      v.x() *= (r + offset_) / r, v.z() *= (r + offset_) / r;
    }
  }

 private:
  double offset_;
};

}  // namespace

TEST_CASE("the study's check after smoothing stops on a smoother that loses metal and passes one that keeps it", "[smoothers]") {
  const PlateSurface start = arc_plate(2.9, 35);
  PlateSurface plate = start;
  const std::vector<double> loss(plate.facets(), 0.010);
  const WearUpdate update = apply_wear(plate, loss);
  SECTION("a smoother that loses metal, or adds it") {
    OffsetSmoother losing(5e-4), adding(-5e-4), slightly(5e-5);
    CHECK_THROWS_WITH(smooth_worn_plate(plate, start, loss, update, losing, "losing"),
                      Catch::Contains("smoothed by losing") && Catch::Contains("so the smoother removed metal") &&
                          Catch::Contains("more than 0.1 % from what the update removed"));
    PlateSurface again = start;
    apply_wear(again, loss);
    CHECK_THROWS_WITH(smooth_worn_plate(again, start, loss, update, adding, "adding"), Catch::Contains("so the smoother added metal"));
    // 0.05 mm of a 10 mm step: 0.5 %, above the smoother's 0.1 %
    again = start;
    apply_wear(again, loss);
    CHECK_THROWS_WITH(smooth_worn_plate(again, start, loss, update, slightly, "slightly"), Catch::Contains("removed metal"));
  }
  SECTION("relaxation") {
    CHECK(smooth_worn_plate(plate, start, loss, update, *smoother("relaxation", "{passes: 5}"), "relaxation") ==
          Approx(update.predicted_m3).epsilon(1e-3));
  }
}
