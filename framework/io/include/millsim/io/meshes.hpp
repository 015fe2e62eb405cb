#pragma once
/// Building and reading triangle meshes.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

/// Reads an ASCII or binary STL file (through VTK), merging coincident points; coordinates are
/// multiplied by `scale` (0.001 for a file in mm). Throws InputError if unreadable or empty.
MILLSIM_API Mesh read_stl(const std::filesystem::path& file, double scale = 1.0);

/// Writes a mesh's body-frame geometry as binary STL (through VTK).
MILLSIM_API void write_stl(const Mesh& mesh, const std::filesystem::path& file);

/// A per-facet field for write_vtp.
struct MILLSIM_API FacetField {
  std::string name;
  std::vector<double> values;  ///< one per facet
};

/// Writes a mesh as VTK XML PolyData (.vtp, VTK's writer, binary) with its per-facet plate,
/// segment, row and area and any extra fields, its vertices placed by `placement`.
MILLSIM_API void write_vtp(const Mesh& mesh, const std::filesystem::path& file,
                           const Eigen::Isometry3d& placement = Eigen::Isometry3d::Identity(),
                           const std::vector<FacetField>& fields = {});

/// The inner surface of a cylinder about the y axis, centred on the origin: `segments` around,
/// `rows` along y, facet normals pointing to the axis. Facet `row` and `plate` (segment) are set.
MILLSIM_API Mesh make_cylinder(double radius, double length, int segments, int rows);

}  // namespace millsim
