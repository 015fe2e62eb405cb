#pragma once
/// The wear study's liner geometry (docs/wear-study.md, SPEC 4 stage 6): the master plate of a
/// liner mesh, the wear update of its vertices with its checks, regularisation, tiling the plate
/// back to a ring, the plate file that carries a worn liner into the next run, and the plate's
/// average profile at the measured stations (the exact inverse of the profile import, D47).
#include <millsim/export.hpp>
#include <millsim/plate_surface.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

/// A wear update or a smoother broke the liner (an inverted facet, a vertex moved towards the
/// axis, a volume that does not add up): the study stops with this message.
class MILLSIM_API GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Plate 0 of a plate liner (facets with plate label 0, in their order; the mill axis is y), its
/// topology updated. Throws InputError when the mesh has no plate 0 or its edges do not tile.
MILLSIM_API PlateSurface master_plate_surface(const std::vector<Vec3>& vertices,
                                              const std::vector<Eigen::Vector3i>& triangles,
                                              const std::vector<int>& plate, const std::vector<int>& segment,
                                              const std::vector<int>& row, int plates, bool periodic_ends,
                                              double shell_radius);
MILLSIM_API PlateSurface master_plate_surface(const Mesh& liner, int plates, bool periodic_ends, double shell_radius);

/// Triangles from a flat list of vertex indices, three per triangle (as HDF5 files store them).
MILLSIM_API std::vector<Eigen::Vector3i> triangles_of(const std::vector<std::int32_t>& flat);

/// The ring of `plates` copies of the plate (plate p rotated by p sectors), vertices on plate
/// edges shared with the neighbouring plate, facets labelled with plate, segment and row.
MILLSIM_API Mesh tile_plates(const PlateSurface& plate, int plates);

/// Each vertex's outward unit normal: the mean of the normals of the facets round it across
/// plate edges, reversed (the mesh's normals face the axis; material lies the other way).
MILLSIM_API std::vector<Vec3> outward_vertex_normals(const PlateSurface& plate);

/// Volume between two states of the same plate (same triangles), m^3, > 0 where `after` lies
/// farther from the axis: the prisms between each facet and its moved copy, their side faces
/// split alike for neighbouring facets, so that they partition the space between the surfaces.
MILLSIM_API double volume_between(const PlateSurface& before, const PlateSurface& after);

struct MILLSIM_API WearUpdate {
  int increments = 1;         ///< the update's equal parts (each at most a quarter of a facet's shortest edge)
  double predicted_m3 = 0.0;  ///< sum of facet loss x area (per increment, the area it starts from)
  double removed_m3 = 0.0;    ///< volume_between(before, after)
  double max_move_m = 0.0;    ///< largest vertex displacement
  std::vector<double> vertex_move;  ///< m, per vertex, along its normal
  std::size_t folded_facets = 0;    ///< facets folded over the plate after the update, before smoothing (D55)
};

/// SPEC 4 stage 6: each vertex moves along its outward normal so that the facets round it
/// (across plate edges) recede along their own normals by their area-weighted mean loss (in the
/// least-squares sense: a vertex at a bend moves a little farther than the loss), in equal
/// increments of at most a quarter of a facet's shortest edge, normals and areas taken anew for
/// each (D52). `facet_loss` (m, >= 0) per facet of the plate.
/// Throws GeometryError when a vertex moved towards the axis or off to infinity, or the removed
/// volume differs from the predicted by more than `volume_tolerance` (relative). Facets folded
/// by the update are counted, not refused: the smoother may unfold them, and the surface the
/// DEM gets is checked with worn_surface_problem (D55).
MILLSIM_API WearUpdate apply_wear(PlateSurface& plate, const std::vector<double>& facet_loss,
                                  double volume_tolerance = 0.01);

/// "" or the message when the volume between the surfaces differs from the losses' by more than
/// `tolerance` (relative): the update's volume check.
MILLSIM_API std::string volume_problem(double removed_m3, double predicted_m3, double tolerance = 0.01);

/// SPEC 4 stage 6's regularisation: twins (the same point on opposite plate edges, and on the two
/// ends when periodic) set to their mean, put back on their edge planes (angle 0 and the sector,
/// at their distance from the axis), lateral vertices back on y_low and y_high.
MILLSIM_API void regularise(PlateSurface& plate);

/// "" or what is wrong with `after` against `before` (same triangles): a facet inverted or folded
/// (its triangle in (angle, y) changed orientation or collapsed: the surface is no longer a
/// single sheet over the plate, so it may intersect itself), or a non-finite vertex.
MILLSIM_API std::string surface_problem(const PlateSurface& before, const PlateSurface& after);

/// surface_problem of a worn (updated, smoothed, regularised) plate against its start, with the
/// losses round the first folded facet and over the plate when one folded: why it folded.
MILLSIM_API std::string worn_surface_problem(const PlateSurface& start, const PlateSurface& worn,
                                             const std::vector<double>& loss);

/// The plate's average profile at measured stations x_mm (from -250 to +250 mm over the sector,
/// D49): at each station's angle the mean distance from the axis over the slice's length, as the
/// height z of the measurement file, z = R - sqrt(r^2 - x^2) in mm (R the shell radius): the
/// inverse of tools/liners/make_industrial_liners.py's r = hypot(x, R - z).
MILLSIM_API std::vector<double> profile_z_mm(const PlateSurface& plate, const std::vector<double>& x_mm);
/// The lowest and highest height z (mm, as profile_z_mm) of the plate's section at each station
/// x_mm between y = y_from and y_to (m): their difference is the depth of the axial grooves there.
MILLSIM_API std::vector<std::pair<double, double>> profile_z_range_mm(const PlateSurface& plate,
                                                                      const std::vector<double>& x_mm, double y_from,
                                                                      double y_to);
/// The angle from the plate's start of station x_mm, and back.
MILLSIM_API double station_angle(double x_mm, double sector);

/// The plate file (HDF5, docs/wear-study.md#files): vertices, triangles, segment, row, the
/// sector, ends and shell radius; written atomically and exactly (a continued study reads the
/// same bits back).
MILLSIM_API void write_plate_file(const std::filesystem::path& file, const PlateSurface& plate,
                                  const std::string& provenance);
MILLSIM_API PlateSurface read_plate_file(const std::filesystem::path& file);

/// Mean radius of a liner ring: the circle enclosing the same volume per length, from the
/// divergence theorem over the liner's facets alone (the end caps add nothing for the field
/// (x, 0, z) / 2).
MILLSIM_API double ring_mean_radius(const Mesh& liner, double length);

}  // namespace millsim
