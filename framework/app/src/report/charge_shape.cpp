// The charge's shape from the position density (docs/mills.md#outputs-of-a-mill-run): the limit
// contour by marching squares, the shoulder and toe angles, balls carried by the liner, and the
// density summed over a window.
#include <millsim/app/report/charge_shape.hpp>
#include <millsim/app/report/text.hpp>

#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {


}  // namespace

double density_limit(const CellGrid& grid) {
  double sum = 0.0;
  long filled = 0;
  for (double v : grid.values)
    if (v > 0.0) {
      sum += v;
      ++filled;
    }
  return filled > 0 ? sum / filled / 10.0 : 0.0;
}

namespace {

/// Where the contour crosses the edge between two cell centres (linear interpolation).
std::pair<double, double> crossing(double ua, double va, double fa, double ub, double vb, double fb, double level) {
  const double t = (level - fa) / (fb - fa);
  return {ua + t * (ub - ua), va + t * (vb - va)};
}

}  // namespace

std::vector<Segment> contour_segments(const CellGrid& grid, double level) {
  std::vector<Segment> segments;
  for (int row = 0; row + 1 < grid.rows; ++row) {
    for (int column = 0; column + 1 < grid.columns; ++column) {
      // corners counter-clockwise: (c, r), (c+1, r), (c+1, r+1), (c, r+1); edge k joins corner k and k+1
      const int cu[4] = {column, column + 1, column + 1, column};
      const int cv[4] = {row, row, row + 1, row + 1};
      double f[4];
      bool high[4];
      for (int k = 0; k < 4; ++k) {
        f[k] = grid.at(cu[k], cv[k]);
        high[k] = f[k] >= level;
      }
      std::vector<std::pair<double, double>> points;
      std::vector<int> edges;
      for (int k = 0; k < 4; ++k) {
        const int next = (k + 1) % 4;
        if (high[k] == high[next]) continue;
        points.push_back(crossing(grid.u(cu[k]), grid.v(cv[k]), f[k], grid.u(cu[next]), grid.v(cv[next]), f[next], level));
        edges.push_back(k);
      }
      if (points.size() == 2) {
        segments.push_back({points[0].first, points[0].second, points[1].first, points[1].second});
      } else if (points.size() == 4) {
        // saddle: if the centre is on corner 0's side, corner 0's region links across the square and
        // the two other corners are cut off (edges 0-1 and 2-3); otherwise corner 0 is (3-0, 1-2)
        const bool centre_high = 0.25 * (f[0] + f[1] + f[2] + f[3]) >= level;
        const bool link_corner0 = centre_high == high[0];
        const int pairs[2][2] = {{link_corner0 ? 0 : 3, link_corner0 ? 1 : 0}, {link_corner0 ? 2 : 1, link_corner0 ? 3 : 2}};
        for (const auto& pair : pairs)
          segments.push_back({points[pair[0]].first, points[pair[0]].second, points[pair[1]].first, points[pair[1]].second});
      }
    }
  }
  return segments;
}

namespace {

/// The mean band density per degree from 6 o'clock, index 0..359 for -180..180 degrees.
std::vector<double> band_profile(const CellGrid& xz, const AngleBand& band) {
  std::vector<double> sum(360, 0.0), count(360, 0.0);
  for (int row = 0; row < xz.rows; ++row) {
    for (int column = 0; column < xz.columns; ++column) {
      const double dx = xz.u(column) - band.x_axis, dz = xz.v(row) - band.z_axis, r = std::hypot(dx, dz);
      if (r < band.inner || r > band.outer) continue;
      const double degrees = std::atan2(band.rising_sign * dx, -dz) * 180.0 / std::numbers::pi;
      const int bin = std::clamp(static_cast<int>(std::floor(degrees + 180.0)), 0, 359);
      sum[bin] += xz.at(column, row);
      count[bin] += 1.0;
    }
  }
  for (int b = 0; b < 360; ++b) sum[b] = count[b] > 0.0 ? sum[b] / count[b] : 0.0;
  return sum;
}

/// Walks from the bin at 6 o'clock in `step` (+1 or -1) until the profile falls below `level`;
/// returns the angle of the crossing, interpolated between bin centres.
double walk_to_edge(const std::vector<double>& profile, double level, int step) {
  int bin = step > 0 ? 180 : 179;  // the bins just either side of 6 o'clock
  while (true) {
    const int next = bin + step;
    if (next < 0 || next > 359) return 180.0;  // dense all round
    if (profile[next] < level) {
      const double centre = bin - 180 + 0.5, t = (profile[bin] - level) / (profile[bin] - profile[next]);
      return std::abs(centre + step * t);
    }
    bin = next;
  }
}

}  // namespace

ChargeAngles charge_angles(const CellGrid& xz, double level, const AngleBand& band) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> profile = band_profile(xz, band);
  if (profile[180] < level || profile[179] < level) return {nan, nan};
  return {walk_to_edge(profile, level, +1), walk_to_edge(profile, level, -1)};
}

CarriedBalls count_carried_balls(const std::vector<Vec3>& x, const std::vector<Vec3>& v, double inner_radius,
                                 double omega_y, double tolerance) {
  CarriedBalls result;
  result.total = static_cast<long>(x.size());
  const Vec3 omega(0.0, omega_y, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 radial(x[i].x(), 0.0, x[i].z());
    if (radial.norm() <= inner_radius) continue;
    ++result.in_valleys;
    if ((v[i] - omega.cross(radial)).norm() > tolerance) continue;
    ++result.carried;
    if (x[i].z() > 0.0) ++result.carried_above_axis;
  }
  return result;
}

namespace {

CellGrid empty_grid(const H5File& h5, const char* second_axis, const char* rows_key) {
  CellGrid grid;
  grid.columns = static_cast<int>(h5.int_attribute("/", "cells"));
  grid.rows = static_cast<int>(h5.int_attribute("/", rows_key));
  grid.u_min = h5.double_attribute("/", "x_min_m");
  grid.u_max = h5.double_attribute("/", "x_max_m");
  grid.v_min = h5.double_attribute("/", std::string(second_axis) + "_min_m");
  grid.v_max = h5.double_attribute("/", std::string(second_axis) + "_max_m");
  grid.values.assign(static_cast<std::size_t>(grid.columns) * grid.rows, 0.0);
  return grid;
}

void add_block(CellGrid& grid, const std::vector<double>& counts) {
  for (std::size_t i = 0; i < counts.size(); ++i) grid.values[i] += counts[i];
}

}  // namespace

DensityWindow read_density_window(const fs::path& file, double start, double end) {
  H5File h5 = H5File::open(file);
  DensityWindow window;
  window.xz = empty_grid(h5, "z", "cells");
  window.xy = empty_grid(h5, "y", "y_cells");
  window.start = std::numeric_limits<double>::infinity();
  window.end = -window.start;
  const std::size_t columns = static_cast<std::size_t>(window.xz.columns);
  for (const std::string& name : h5.members("/blocks")) {
    const std::string block = "/blocks/" + name;
    const double block_start = h5.double_attribute(block, "start_s"), block_end = h5.double_attribute(block, "end_s");
    if (block_start < start - 1e-9 || block_end > end + 1e-9) continue;
    add_block(window.xz, h5.read_doubles(block + "/xz", columns));
    add_block(window.xy, h5.read_doubles(block + "/xy", columns));
    window.samples += h5.int_attribute(block, "samples");
    window.start = std::min(window.start, block_start);
    window.end = std::max(window.end, block_end);
  }
  if (window.samples == 0)
    throw InputError(file.string() + ": no whole density block of " + short_number(h5.double_attribute("/", "block_s")) +
                     " s lies inside the window " + short_number(start) + "-" + short_number(end) + " s");
  for (CellGrid* grid : {&window.xz, &window.xy})
    for (double& v : grid->values) v /= static_cast<double>(window.samples);
  return window;
}

}  // namespace millsim
