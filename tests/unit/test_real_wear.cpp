// Real wear from measured profiles (docs/wear.md#real-wear-from-measured-profiles): a known
// uniform and a known linear loss between synthetic profiles, and the measured 2383-7060 h pair.
#include "../support.hpp"

#include <millsim/app/scene/liner.hpp>
#include <millsim/app/wear/real_wear.hpp>
#include <millsim/app/wear/wear_report.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <numeric>

using namespace millsim;
using namespace test_support;
using Catch::Matchers::Contains;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double sector = 2 * pi / 36;

/// A plate profile r(theta) = radius(theta) over the 10 degree sector, densely sampled.
template <class Radius>
ProfileCurve plate(Radius radius) {
  ProfileCurve p;
  for (int k = 0; k <= 400; ++k) {
    p.angle.push_back(sector * k / 400.0);
    p.radius.push_back(radius(p.angle.back()));
  }
  return p;
}

}  // namespace

TEST_CASE("real wear: a uniform loss between two circles is found on every segment", "[wear]") {
  const double shell = 2.8, loss = 0.005, hours = 4677.0;
  const RealWear w = real_wear(plate([&](double) { return shell; }), plate([&](double) { return shell + loss; }), 36, 35, hours);
  REQUIRE(w.loss.size() == 35);
  for (std::size_t s = 0; s < 35; ++s) {
    INFO("segment " << s);
    CHECK(w.loss[s] == Approx(loss).epsilon(1e-3));  // the chords' trapezoids: (1 + loss / 2R)
    CHECK(w.rate[s] == Approx(w.loss[s] / (hours * 3600.0)).epsilon(1e-12));
  }
  // and none the other way round: material added reads as negative loss
  const RealWear back = real_wear(plate([&](double) { return shell + loss; }), plate([&](double) { return shell; }), 36, 35, hours);
  CHECK(back.loss[10] == Approx(-loss).epsilon(1e-3));
}

TEST_CASE("real wear: a loss rising linearly to the plate's middle and falling again", "[wear]") {
  const double shell = 2.8, ends = 0.002, peak = 0.010;
  auto tent = [&](double a) { return ends + (peak - ends) * (1.0 - std::abs(2.0 * a / sector - 1.0)); };
  const RealWear w = real_wear(plate([&](double) { return shell; }), plate([&](double a) { return shell + tent(a); }), 36, 35, 1000.0);
  for (std::size_t s = 0; s < 35; ++s) {
    if (s == 17) continue;  // the segment over the peak is not linear
    INFO("segment " << s << " at " << w.angle[s] * 180 / pi << " degrees");
    CHECK(w.loss[s] == Approx(tent(w.angle[s])).epsilon(3e-3));
  }
  CHECK(w.loss[17] < peak);
  CHECK(w.loss[17] > tent(w.angle[16]));
}

TEST_CASE("real wear of the measured 2383-7060 h interval: the stations' mean loss, largest on the big wave's leading face",
          "[wear]") {
  const fs::path liners = source_dir / "scenarios/industrial-wear/liners";
  const RealWear w = real_wear(read_profile_csv(liners / "duolift_5p8m_2383h.csv"),
                               read_profile_csv(liners / "duolift_5p8m_7060h.csv"), 36, 35, 7060.0 - 2383.0);
  const MeasuredLoss stations = read_measured_loss(source_dir / "scenarios/industrial-wear/data/duolift_5p8m_profiles.csv");
  const double mean = std::accumulate(w.loss.begin(), w.loss.end(), 0.0) / 35.0;
  const double measured = std::accumulate(stations.loss_mm.begin(), stations.loss_mm.end(), 0.0) / 1e3 / 25.0;
  INFO("mean loss " << mean * 1e3 << " mm, stations' mean " << measured * 1e3 << " mm");
  CHECK(mean == Approx(measured).epsilon(0.15));  // normal against vertical differences, ends extended
  const auto peak = std::max_element(w.loss.begin(), w.loss.end()) - w.loss.begin();
  const double x_peak = -250.0 + 500.0 * w.angle[peak] / sector;
  CHECK(x_peak > 40.0);  // the measured stations peak at +80 mm
  CHECK(x_peak < 120.0);
  CHECK_THAT(input_error_of([&] {
               real_wear(read_profile_csv(liners / "duolift_5p8m_2383h.csv"), read_profile_csv(liners / "duolift_5p8m_7060h.csv"),
                         40, 35, 1.0);
             }),
             Contains("real wear"));
}
