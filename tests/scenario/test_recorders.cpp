// Recorders against analytic values.
#include "../support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace test_support;

namespace {

std::vector<std::vector<double>> read_csv_rows(const fs::path& file) {
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("centre_of_gravity_csv follows two spheres in free fall", "[recorders]") {
  // masses 1 : 8 (radii 1 : 2): x_cog = (0 + 8 * 0.9) / 9; z_cog(t) = z_cog(0) - g t^2 / 2, which
  // the leapfrog with its half first kick reproduces exactly
  const fs::path dir = scratch_dir("cog");
  write_text(dir / "fall.yaml", R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-4, end: 0.2}
bodies:
  - {type: spheres, material: steel, radius: 0.01, positions: [[0, 0, 1]]}
  - {type: spheres, material: steel, radius: 0.02, positions: [[0.9, 0.3, 2]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: [{type: centre_of_gravity_csv, interval: 0.05, precision: 17}]
)");
  auto r = run(cli + " run '" + (dir / "fall.yaml").string() + "' -q -o '" + (dir / "out").string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto rows = read_csv_rows(dir / "out" / "centre_of_gravity.csv");
  REQUIRE(rows.size() == 5);  // t = 0, 0.05, ..., 0.2
  const double mass = 4.0 / 3.0 * M_PI * 7640 * (std::pow(0.01, 3) + std::pow(0.02, 3));
  for (const auto& row : rows) {
    const double t = row[0];
    CHECK(row[1] == Approx(8.0 * 0.9 / 9.0).epsilon(1e-12));
    CHECK(row[2] == Approx(8.0 * 0.3 / 9.0).epsilon(1e-12));
    CHECK(row[3] == Approx((1.0 + 8.0 * 2.0) / 9.0 - 0.5 * 9.81 * t * t).epsilon(1e-12));
    CHECK(row[4] == Approx(mass).epsilon(1e-12));
  }
  CHECK(rows.back()[0] == Approx(0.2));
}
