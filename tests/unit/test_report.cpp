// The report's pieces against hand calculations: batch means, the steady-state criterion, the
// limit contour of a known density, shoulder and toe angles, CSV errors.
#include <millsim/error.hpp>
#include <millsim/app/report/report.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

using namespace millsim;

TEST_CASE("batch means: mean, and the standard error of the batch means", "[unit][report]") {
  // 10 batches of 2: batch means 0, 1, ..., 9
  std::vector<double> values;
  for (int b = 0; b < 10; ++b) values.insert(values.end(), {b - 0.5, b + 0.5});
  const MeanError m = batch_mean(values);
  CHECK(m.mean == Approx(4.5));
  // sample standard deviation of 0..9 is sqrt(55/6)
  CHECK(m.error == Approx(std::sqrt(55.0 / 6.0) / std::sqrt(10.0)));
  CHECK(std::isnan(batch_mean({1.0, 2.0}).error));
}

namespace {

struct Series {
  std::vector<double> t, x, z;
};

/// A charge settling exponentially onto a steady value with noise: x -> 0.15 m, z -> -0.12 m.
Series settling(double tau, double end, double noise, unsigned seed) {
  Series s;
  std::mt19937 random(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (int i = 0; i <= static_cast<int>(std::lround(end / 0.01)); ++i) {
    const double t = 0.01 * i, decay = std::exp(-t / tau);
    s.t.push_back(t);
    s.x.push_back(0.15 * (1.0 - decay) + n(random));
    s.z.push_back(-0.12 - 0.03 * decay + n(random));
  }
  return s;
}

}  // namespace

TEST_CASE("steady state: found where the exponential transient falls below the noise", "[unit][report]") {
  const Series s = settling(0.3, 5.0, 1e-4, 7);
  const SteadyState steady = detect_steady_state(s.t, s.x, s.z);
  REQUIRE(steady.found);
  // tolerance: 1 % of |(0.15, -0.12)| = 1.92 mm (more than 4 x the blocks' scatter of about
  // 1e-4 / sqrt(10)); the transient 0.15 exp(-t / 0.3) falls below it at t = 1.31 s
  CHECK(steady.tolerance_x == Approx(0.01 * std::hypot(0.15, 0.12)).epsilon(0.01));
  CHECK(steady.start >= 1.2);
  CHECK(steady.start <= 1.4);
  CHECK(steady.reference_x == Approx(0.15).margin(1e-4));
  CHECK(steady.reference_z == Approx(-0.12).margin(1e-4));
}

TEST_CASE("steady state: none in a run that still drifts or is too short", "[unit][report]") {
  Series drift = settling(20.0, 5.0, 1e-5, 3);  // a slow drift over the whole run: 16 mm in its last half
  CHECK_FALSE(detect_steady_state(drift.t, drift.x, drift.z).found);
  const Series short_run = settling(0.3, 0.5, 1e-4, 3);
  const SteadyState steady = detect_steady_state(short_run.t, short_run.x, short_run.z);
  CHECK_FALSE(steady.found);
  CHECK(steady.reason.find("too short") != std::string::npos);
}

namespace {

/// A disc of density 1 of radius `radius` in a 150 x 150 grid over [-0.4, 0.4]^2.
CellGrid disc(double radius) {
  CellGrid g;
  g.columns = g.rows = 150;
  g.u_min = g.v_min = -0.4;
  g.u_max = g.v_max = 0.4;
  g.values.resize(150 * 150);
  for (int r = 0; r < 150; ++r)
    for (int c = 0; c < 150; ++c) g.values[r * 150 + c] = std::hypot(g.u(c), g.v(r)) < radius ? 1.0 : 0.0;
  return g;
}

}  // namespace

TEST_CASE("limit contour: mean of the non-empty cells / 10, traced round a disc", "[unit][report]") {
  CellGrid g = disc(0.3);
  g.values[0] = 9.0;  // one dense cell outside raises the mean of the non-empty cells
  long filled = 0;
  double sum = 0.0;
  for (double v : g.values) filled += v > 0, sum += v;
  CHECK(density_limit(g) == Approx(sum / filled / 10.0));
  g.values[0] = 0.0;
  const auto segments = contour_segments(g, 0.5);
  REQUIRE(segments.size() > 100);
  double total = 0.0;
  for (const Segment& s : segments) {
    // every contour point lies between the cell centres just inside and just outside the circle
    CHECK(std::hypot(s.u0, s.v0) == Approx(0.3).margin(0.8 / 150));
    total += std::hypot(s.u1 - s.u0, s.v1 - s.v0);
  }
  // a staircase of diagonal cuts: within 8 % of the circumference (the octagon-like error bound)
  CHECK(total == Approx(2 * std::numbers::pi * 0.3).epsilon(0.08));
}

TEST_CASE("limit contour: a saddle is resolved by the mean of its corners", "[unit][report]") {
  CellGrid g;
  g.columns = g.rows = 2;
  g.u_min = g.v_min = 0.0;
  g.u_max = g.v_max = 2.0;
  g.values = {1.0, 0.0, 0.0, 1.0};  // cell centres (0.5, 0.5) and (1.5, 1.5) high, the other two low
  // each segment cuts off one corner: the one its midpoint is nearest
  auto cut_corners = [&](double level) {
    std::vector<std::pair<double, double>> corners;
    for (const Segment& s : contour_segments(g, level)) {
      const double u = 0.5 * (s.u0 + s.u1), v = 0.5 * (s.v0 + s.v1);
      corners.emplace_back(u < 1.0 ? 0.5 : 1.5, v < 1.0 ? 0.5 : 1.5);
    }
    std::sort(corners.begin(), corners.end());
    return corners;
  };
  using Corners = std::vector<std::pair<double, double>>;
  // centre mean 0.5 >= 0.5: the high cells link across the middle, the low corners are cut off
  CHECK(cut_corners(0.5) == Corners{{0.5, 1.5}, {1.5, 0.5}});
  // centre mean 0.5 < 0.6: the high corners are islands
  CHECK(cut_corners(0.6) == Corners{{0.5, 0.5}, {1.5, 1.5}});
}

TEST_CASE("shoulder and toe: where the charge leaves the band along the liner, locked balls ignored", "[unit][report]") {
  // a charge from 40 deg on the toe side to 60 deg on the rising side inside r = 0.36 m, a ring of
  // balls locked in the liner's valleys all round (0.375-0.395 m, outside the band), and sparse
  // flights above the charge
  CellGrid g = disc(0.0);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.columns; ++c) {
      const double x = g.u(c), z = g.v(r), radius = std::hypot(x, z);
      const double from_bottom = std::atan2(x, -z) * 180.0 / std::numbers::pi;
      double& v = g.values[r * 150 + c];
      if (radius < 0.36 && from_bottom > -40.0 && from_bottom < 60.0) v = 2.0;
      if (radius > 0.375 && radius < 0.395) v = 3.0;
      if (radius < 0.3 && from_bottom > 60.0 && from_bottom < 120.0) v = 0.01;
    }
  }
  const AngleBand band{0.34, 0.36, 0.0, 0.0, +1.0};
  const ChargeAngles angles = charge_angles(g, density_limit(g), band);
  CHECK(angles.shoulder_deg == Approx(60.0).margin(1.0));
  CHECK(angles.toe_deg == Approx(40.0).margin(1.0));
  AngleBand mirrored = band;
  mirrored.rising_sign = -1.0;  // a mill turning the other way
  const ChargeAngles other = charge_angles(g, density_limit(g), mirrored);
  CHECK(other.shoulder_deg == Approx(40.0).margin(1.0));
  CHECK(other.toe_deg == Approx(60.0).margin(1.0));
  // a band that includes the locked ring sees the charge all round
  CHECK(charge_angles(g, density_limit(g), {0.37, 0.39, 0.0, 0.0, 1.0}).shoulder_deg == Approx(180.0));
  // an empty bottom has no shoulder
  CHECK(std::isnan(charge_angles(disc(0.0), 0.1, band).shoulder_deg));
}

TEST_CASE("report CSV reader: names the file, line and column of a bad value", "[unit][report]") {
  const auto file = std::filesystem::temp_directory_path() / "millsim_report_bad.csv";
  std::ofstream(file) << "time_s,x_m\n0,1\n0.01,oops\n";
  try {
    read_csv_columns(file);
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find(":3:") != std::string::npos);
    CHECK(what.find("'x_m'") != std::string::npos);
    CHECK(what.find("oops") != std::string::npos);
  }
  std::ofstream(file) << "time_s,x_m\n0,1\n0.01,2\n";
  const CsvColumns table = read_csv_columns(file);
  CHECK(table["x_m"] == std::vector<double>{1.0, 2.0});
  CHECK_THROWS_AS(table["y_m"], InputError);
}

TEST_CASE("carried balls: beyond the lifter tips and moving with the liner", "[unit][report]") {
  const double omega_y = -3.5, inner = 0.36;  // turning negatively about +y: the top moves towards -x
  std::vector<Vec3> x{{0.0, 0.1, 0.38}, {0.0, 0.2, -0.38}, {0.0, 0.1, 0.30}, {0.38, 0.1, 0.0}};
  // the liner's velocity omega x r: (0, -3.5, 0) x (0, 0, 0.38) = (-1.33, 0, 0) at the top,
  // (0, -3.5, 0) x (0.38, 0, 0) = (0, 0, 1.33) at 3 o'clock
  std::vector<Vec3> v{{-1.33, 0.0, 0.0}, {0.0, 0.0, 0.0}, {-1.05, 0.0, 0.0}, {0.0, 0.0, 1.33}};
  const CarriedBalls c = count_carried_balls(x, v, inner, omega_y);
  CHECK(c.total == 4);
  CHECK(c.in_valleys == 3);          // the ball at r = 0.30 is inside the tips
  CHECK(c.carried == 2);             // the resting ball at the bottom is not moving with the liner
  CHECK(c.carried_above_axis == 1);  // the one at the top
}
