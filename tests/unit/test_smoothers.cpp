// The smoother plugins on synthetic plates (docs/wear-study.md#smoothers): relaxation's known
// contraction of a sine mode, the thin-plate spline's interpolation at p = 1 and least-squares
// plane at p = 0, and `none`.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/wear/liner_update.hpp>
#include <millsim/registry.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>

using namespace millsim;
using namespace test_support;

namespace {

constexpr int plates = 36, segments = 36;
constexpr double sector = 2.0 * std::numbers::pi / plates, shell = 2.9, amplitude = 0.004;
constexpr int mode = 3;  // sine periods per plate

/// A 1D plate (segments x 3 rows, periodic ends) at 2.8 m plus a sine of `mode` periods per plate
/// along the plate, or, with `axial`, plus a smooth bump along y too.
PlateSurface sine_plate(bool axial = false) {
  ProfileCurve p;
  for (int k = 0; k <= segments; ++k) {
    const double a = sector * k / segments;
    p.angle.push_back(a);
    p.radius.push_back(2.8 + amplitude * std::sin(mode * 2.0 * std::numbers::pi * a / sector));
  }
  Mesh liner = build_liner_mesh(p, {plates, 0.0, 0.25, 3});
  if (axial) {
    for (Vec3& v : liner.vertices) {
      const double scale = 1.0 + 0.001 * std::sin(2.0 * std::numbers::pi * v.y() / 0.25) * std::cos(plates * std::atan2(v.z(), v.x()));
      v.x() *= scale, v.z() *= scale;
    }
    liner.update_facet_geometry();
  }
  return master_plate_surface(liner, plates, true, shell);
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
double sine_amplitude(const PlateSurface& plate) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(plate.size()), 3);
  Eigen::VectorXd h(static_cast<Eigen::Index>(plate.size()));
  for (std::size_t v = 0; v < plate.size(); ++v) {
    const double a = plate.angle(plate.vertices[v]);
    A.row(static_cast<Eigen::Index>(v)) << 1.0, std::sin(mode * 2.0 * std::numbers::pi * a / sector),
        std::cos(mode * 2.0 * std::numbers::pi * a / sector);
    h[static_cast<Eigen::Index>(v)] = -plate.height(plate.vertices[v]);
  }
  return A.colPivHouseholderQr().solve(h)[1];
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
    for (std::size_t v = 0; v < plate.size(); ++v) {
      const Vec3& p = plate.vertices[v];
      CHECK(plate.height(p) == Approx(plane[0] + plane[1] * shell * plate.angle(p) + plane[2] * p.y()).margin(1e-12));
      CHECK(plate.angle(p) == Approx(original.angle(original.vertices[v])).margin(1e-14));
      CHECK(p.y() == original.vertices[v].y());
    }
  }
  SECTION("0 < p < 1 smooths: the sine mode shrinks, monotonically in p") {
    double last = amplitude;
    for (const char* p : {"0.999999", "0.99", "0.5"}) {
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
