#pragma once
/// One liner plate as the wear study updates and smooths it (docs/wear-study.md): the master
/// plate's triangle mesh with its periodic neighbourhood. Plates are copies of this one rotated
/// about the mill axis (+y) by multiples of the sector, and with periodic ends the slice repeats
/// along y; a vertex on a plate edge is the same point as its twin on the opposite edge in the
/// neighbouring copy, so rings and normals are taken across edges as if the copies were there.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <vector>

namespace millsim {

struct MILLSIM_API PlateSurface {
  /// Where a copy of the plate lies: `plate` sectors round the axis (angle rising from +x to +z,
  /// atan2(z, x)) and `axial` slice lengths along y.
  struct Shift {
    int plate = 0, axial = 0;
    bool operator==(const Shift&) const = default;
  };
  /// A vertex of a copy of the plate: `vertex` moved by `shift`.
  struct Neighbour {
    int vertex;
    Shift shift;
  };

  std::vector<Vec3> vertices;               ///< plate 0, starting at angle 0; normals face the axis
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> segment, row;            ///< per facet, -1 where unknown (as Mesh)
  double sector = 0.0;                      ///< rad per plate
  double y_low = 0.0, y_high = 0.0;         ///< the slice's end planes
  bool periodic_ends = false;               ///< the slice repeats along y (else walls)
  double shell_radius = 0.0;                ///< m, for heights above the shell

  // topology, from update_topology()
  std::vector<int> point;                   ///< per vertex: the physical point it is (twins share one)
  std::vector<Shift> offset;                ///< per vertex: where it lies relative to its point's first vertex
  std::vector<std::vector<int>> twins;      ///< per point: its vertices (first: the reference)
  std::vector<int> end_side;                ///< per vertex: -1 on y_low, +1 on y_high, 0 inside
  std::vector<int> edge_side;               ///< per vertex: -1 on the leading edge (angle 0), +1 on the trailing (the sector), 0 inside
  std::vector<std::vector<Neighbour>> ring; ///< per vertex: its 1-ring across plate edges
  /// per vertex: the facets round it across plate edges (the copy's rotation only matters for normals)
  std::vector<std::vector<Neighbour>> facets_around;

  std::size_t size() const { return vertices.size(); }
  std::size_t facets() const { return triangles.size(); }
  double length() const { return y_high - y_low; }
  /// `p` moved as the copy `shift` is: rotated by shift.plate sectors, translated by shift.axial lengths.
  Vec3 moved(const Vec3& p, const Shift& shift) const;
  Vec3 moved_direction(const Vec3& d, const Shift& shift) const;
  Vec3 position(const Neighbour& n) const { return moved(vertices[static_cast<std::size_t>(n.vertex)], n.shift); }
  Vec3 facet_normal(std::size_t f) const;   ///< unit, towards the axis
  double facet_area(std::size_t f) const;
  double angle(const Vec3& p) const;        ///< rad from the plate's start, in (-pi, pi]
  double height(const Vec3& p) const;       ///< m above the shell: shell_radius - distance from the axis

  /// Finds twins (vertices on opposite plate edges, and on the two ends when periodic, that are
  /// the same point of the ring), the lateral vertices, rings and facets round each vertex.
  /// Throws InputError when the plate has no vertex on an edge, an edge vertex has no twin, or
  /// a triangle is degenerate.
  void update_topology(double tolerance = 1e-7);
};

/// Volume between two states of the same plate (same triangles), m^3, > 0 where `after` lies
/// farther from the axis (metal removed): the prisms between each facet and its moved copy, their
/// side faces split alike for neighbouring facets, so that they partition the space between the
/// surfaces.
MILLSIM_API double volume_between(const PlateSurface& before, const PlateSurface& after);

/// Moves every vertex of `plate` by one uniform radial offset (angle and y kept) so that it
/// encloses the metal `reference` encloses (volume_between(reference, plate) = 0 to rounding):
/// a smoother calls it last, with the plate as it got it, so that smoothing moves metal about the
/// plate but neither adds nor removes any (the study checks the volume after smoothing).
/// Returns the offset, m (> 0: away from the axis). Throws std::invalid_argument when the plates
/// differ in size.
MILLSIM_API double keep_volume(PlateSurface& plate, const PlateSurface& reference);

}  // namespace millsim
