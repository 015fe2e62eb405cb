#pragma once
/// The master plate of a plate liner (docs/wear-study.md): plate 0 of a liner mesh with its
/// periodic neighbourhood, the ring tiled back from it, its vertex normals, the volume between two
/// states of it (millsim/plate_surface.hpp), its average profile at the measured stations (the exact inverse of the profile
/// import, D47), and the plate file that carries a worn liner into the next run.
#include <millsim/export.hpp>
#include <millsim/plate_surface.hpp>
#include <millsim/scene.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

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
/// The measured stations' frame (docs/decisions.md D49): x from -250 to +250 mm over the plate's
/// sector, at the measurement's 20 mm spacing.
inline constexpr double nominal_plate_width_mm = 500.0;
inline constexpr double measured_station_spacing_mm = 20.0;
/// The angle from the plate's start of station x_mm.
MILLSIM_API double station_angle(double x_mm, double sector);
/// Stations at the middles of that spacing across the width (-240, -220, ..., 240 mm): where a
/// study without measured profiles writes its profiles.
MILLSIM_API std::vector<double> default_stations_mm();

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
