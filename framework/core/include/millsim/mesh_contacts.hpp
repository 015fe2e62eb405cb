#pragma once
/// Turning the facets a sphere touches into contacts, with docs/mills.md#mill-geometry's rules for triangle walls.
#include <millsim/contacts.hpp>
#include <millsim/export.hpp>
#include <millsim/geometry.hpp>
#include <millsim/scene.hpp>

#include <vector>

namespace millsim {

enum class MeshContactMode {
  unique,     ///< docs/mills.md#mill-geometry: faces, then edges, then vertices, counted once; near-coplanar contacts merged
  per_facet,  ///< YADE: one contact per touched facet, history reset per facet
};

struct MILLSIM_API MeshContactRules {
  MeshContactMode mode = MeshContactMode::unique;
  double merge_angle = 10.0;  ///< degrees: contacts of one sphere and mesh closer than this merge
};

/// Collects the facets one sphere touches on one mesh and emits the resulting contacts. Reuses
/// its buffers, so a detector keeps one per thread and calls begin / add / emit per sphere.
class MILLSIM_API MeshContactResolver {
 public:
  explicit MeshContactResolver(MeshContactRules rules = {});

  /// Starts a new sphere.
  void begin() { candidates_.clear(); }
  /// Whether no facet was added since begin(): emit() would append nothing.
  bool empty() const { return candidates_.empty(); }
  /// A facet whose closest point (in the mesh frame) is closer than the sphere radius.
  void add(int facet, const ClosestPoint& closest, double distance) {
    candidates_.push_back({facet, closest.point, distance, closest.region});
  }
  /// Appends the contacts of sphere `sphere` (centre `q` in the mesh frame, radius r) with mesh
  /// `mesh_index`, converted to the world frame by `pose`. `image_shift` is the periodic shift
  /// that brought the sphere's image next to the mesh (zero without periodicity).
  void emit(const Mesh& mesh, int mesh_index, int sphere, const Vec3& q, const Vec3& centre_world, double r,
            const Eigen::Isometry3d& pose, const Vec3& image_shift, ContactList& contacts);

  const MeshContactRules& rules() const { return rules_; }

 private:
  struct Candidate {
    int facet;
    Vec3 point;
    double distance;
    TriangleRegion region;
  };
  struct Kept {
    int candidate;
    Vec3 normal;  // mesh frame, from the sphere centre to the contact
    double overlap;
    std::uint32_t share_begin, share_end;  // into share_facets_
  };
  bool has_region(int facet, bool face, bool edge) const;
  void keep(int candidate, const Vec3& q, double r, std::initializer_list<int> facets);
  void keep_vertex(int candidate, int vertex, const Mesh& mesh, const Vec3& q, double r);
  void emit_merged(int mesh_index, int sphere, const Vec3& centre_world, double r,
                   const Eigen::Isometry3d& pose, const Vec3& image_shift, ContactList& contacts);

  MeshContactRules rules_;
  double merge_cos_;
  bool shares_ = true;  ///< list facet shares (the target list's with_facet_shares)
  std::vector<Candidate> candidates_;
  std::vector<Kept> kept_;
  std::vector<int> share_facets_;
  std::vector<long long> seen_features_;
  std::vector<int> merged_facets_;
  std::vector<std::uint8_t> used_;
};

/// Edge index (0: v0-v1, 1: v1-v2, 2: v2-v0) of an edge region; -1 for a face or vertex.
inline int edge_of(TriangleRegion region) {
  switch (region) {
    case TriangleRegion::edge01: return 0;
    case TriangleRegion::edge12: return 1;
    case TriangleRegion::edge20: return 2;
    default: return -1;
  }
}

/// Local vertex index (0, 1, 2) of a vertex region; -1 otherwise.
inline int vertex_of(TriangleRegion region) {
  switch (region) {
    case TriangleRegion::vertex0: return 0;
    case TriangleRegion::vertex1: return 1;
    case TriangleRegion::vertex2: return 2;
    default: return -1;
  }
}

}  // namespace millsim
