#pragma once
/// Shell liners from profile curves (docs/mills.md#mill-geometry): a plate's profile r(theta) over its angular
/// sector, its mean diameter (the equal-area circle of the closed ring), discretisations
/// (curvature-refined or equal segments), and the mesh of plates copied around the axis and
/// extruded along it, every facet knowing its plate, its segment along the profile and its row.
/// See docs/liners.md.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

/// One plate's profile in the mill's x-z plane: points (r cos theta, r sin theta) with theta
/// rising from 0 to the plate's sector, which for a mill turning negatively about +y (docs/mills.md#coordinates-and-rotation-sense) is
/// the direction the liner's surface moves in.
struct MILLSIM_API ProfileCurve {
  std::vector<double> angle;   ///< rad, from 0 (first point) to the sector (last point), rising
  std::vector<double> radius;  ///< m, distance from the mill axis
  std::string provenance;      ///< the file's comment header, for reports

  std::size_t size() const { return angle.size(); }
  double sector() const { return angle.empty() ? 0.0 : angle.back() - angle.front(); }
  Eigen::Vector2d point(std::size_t k) const;  ///< (x, z) of point k
  double length() const;                       ///< arc length of the polyline, m
};

/// Reads a profile CSV: '#' comment lines (provenance, units), a header `angle_deg,radius_m`,
/// then one point per line. Throws InputError naming the file and line of a bad entry, angles
/// that do not rise, or a non-positive radius.
MILLSIM_API ProfileCurve read_profile_csv(const std::filesystem::path& file);
MILLSIM_API void write_profile_csv(const std::filesystem::path& file, const ProfileCurve& profile, const std::string& header);

/// Checks that `plates` copies of the profile close a ring: the sector is 360 / plates degrees
/// and both ends have the same radius. Returns "" or what is wrong.
MILLSIM_API std::string ring_problem(const ProfileCurve& profile, int plates);

/// Area enclosed by the ring of `plates` plates (polygon through the profile points), m^2.
MILLSIM_API double ring_area(const ProfileCurve& profile, int plates);
/// Diameter of the circle with the ring's area (docs/mills.md#mill-geometry), m.
MILLSIM_API double mean_diameter(const ProfileCurve& profile, int plates);

/// A subset of the profile's points, few where it is straight and many where it bends: points
/// are added where the polyline deviates most from the dense profile until the deviation is at
/// most `tolerance` (m) or `max_vertices` are used (0: no limit). Keeps both ends.
MILLSIM_API ProfileCurve refine_by_curvature(const ProfileCurve& dense, double tolerance, int max_vertices = 0);
/// The profile cut into `segment_count` equal straight segments (chords), or, with a count of 0, a
/// whole number of them as close to `segment_length` (m) as the profile's length allows; the
/// points lie on the dense profile.
MILLSIM_API ProfileCurve split_equal_segments(const ProfileCurve& dense, double segment_length, int segment_count = 0);

struct MILLSIM_API LinerLayout {
  int plates = 1;        ///< plates per ring
  double y_low = 0.0;    ///< axial extent, m
  double y_high = 1.0;
  int rows = 1;          ///< facet rows along the axis (2 triangles per segment and row)
};

/// The liner mesh: the plate profile copied `plates` times around +y (plate p starts at angle
/// p * sector), extruded over [y_low, y_high] in `rows` rows; neighbouring plates share their
/// edge vertices, normals point towards the axis. Facet order: plate, then segment, then row.
MILLSIM_API Mesh build_liner_mesh(const ProfileCurve& plate, const LinerLayout& layout);

/// The 2D liner mesh: one unstructured triangulation (gmsh, triangles of about `size` m) of the
/// plate surface, the profile extruded over [y_low, y_high], copied to every plate; vertices on
/// opposite plate edges (and on the two ends) match, so plates tile without gaps and the mesh
/// can be continued periodically. Facets in plate order, the same order in every plate (plate
/// set, segment and row -1); normals point towards the axis; `layout.rows` is not used.
MILLSIM_API Mesh build_unstructured_liner_mesh(const ProfileCurve& plate, const LinerLayout& layout, double size);

}  // namespace millsim
