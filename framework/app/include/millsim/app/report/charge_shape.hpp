#pragma once
/// The charge's shape from the position density (docs/mills.md#outputs-of-a-mill-run): cell grids,
/// the limit contour, shoulder and toe, balls carried by the liner, a density window.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <vector>

namespace millsim {

/// Values at the centres of a regular grid of cells, row-major (rows along the second axis).
struct MILLSIM_API CellGrid {
  int columns = 0, rows = 0;
  double u_min = 0.0, u_max = 0.0, v_min = 0.0, v_max = 0.0;
  std::vector<double> values;
  double cell_u() const { return (u_max - u_min) / columns; }
  double cell_v() const { return (v_max - v_min) / rows; }
  double u(int column) const { return u_min + (column + 0.5) * cell_u(); }
  double v(int row) const { return v_min + (row + 0.5) * cell_v(); }
  double at(int column, int row) const { return values[static_cast<std::size_t>(row) * columns + column]; }
};

struct Segment {
  double u0, v0, u1, v1;
};

/// The position density limit of docs/mills.md#outputs-of-a-mill-run: the mean over the non-empty cells, divided by 10.
MILLSIM_API double density_limit(const CellGrid& grid);

/// The contour of `grid` at `level` by marching squares between cell centres (saddles resolved
/// by the mean of the four corners), as line segments.
MILLSIM_API std::vector<Segment> contour_segments(const CellGrid& grid, double level);

/// Shoulder and toe angles in degrees from 6 o'clock, positive both ways (docs/mills.md#outputs-of-a-mill-run), where the
/// limit contour leaves the liner: the density is averaged over the cells of a band along the
/// liner (radii band_inner..band_outer from the axis, by default the 5 % of the shell radius
/// just inside the lifter tips, so that balls locked in the liner's valleys and carried round do
/// not count), per degree of angle; walking from 6 o'clock towards the side the liner rises
/// (`rising_sign` * x > 0) and towards the other, the angle where that band density falls below
/// the level is the shoulder and the toe (interpolated between degrees). NaN if the band is
/// below the level at 6 o'clock.
struct ChargeAngles {
  double shoulder_deg = 0.0, toe_deg = 0.0;
};
struct AngleBand {
  double inner = 0.0, outer = 0.0;  ///< m from the axis
  double x_axis = 0.0, z_axis = 0.0;
  double rising_sign = 1.0;
};
MILLSIM_API ChargeAngles charge_angles(const CellGrid& xz, double level, const AngleBand& band);

/// Balls carried round by the liner (a diagnostic for liners whose valleys wedge balls by
/// friction): at one instant, the balls beyond the liner's innermost radius (in its valleys)
/// whose velocity is the liner's rigid rotation within `tolerance`; those above the axis are held
/// against gravity. The mill turns with angular velocity (0, omega_y, 0) about the y axis.
struct CarriedBalls {
  long total = 0, in_valleys = 0, carried = 0, carried_above_axis = 0;
};
MILLSIM_API CarriedBalls count_carried_balls(const std::vector<Vec3>& x, const std::vector<Vec3>& v, double inner_radius,
                                             double omega_y, double tolerance = 0.05);

/// The position density summed over the blocks of a position_density file that lie inside
/// [start, end], per sample.
struct DensityWindow {
  CellGrid xz, xy;
  double start = 0.0, end = 0.0;  ///< the whole blocks used
  long samples = 0;
};
MILLSIM_API DensityWindow read_density_window(const std::filesystem::path& file, double start, double end);
}  // namespace millsim
