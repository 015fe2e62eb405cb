#pragma once
/// Scene data in structure-of-arrays form: spheres, triangle meshes, planes, materials.
#include <millsim/export.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

using Vec3 = Eigen::Vector3d;

struct MILLSIM_API Material {
  std::string name;
  double density = 0.0;  ///< kg/m^3
};

/// Prescribed rigid motion: translation at constant velocity plus rotation about an axis through
/// `point` at constant angular speed `omega` (rad/s, right-handed about `axis`).
struct MILLSIM_API Kinematics {
  Vec3 point = Vec3::Zero();
  Vec3 axis = Vec3::UnitY();  ///< unit vector
  double omega = 0.0;
  Vec3 velocity = Vec3::Zero();

  bool is_static() const { return omega == 0.0 && velocity.isZero(); }
  Vec3 angular_velocity() const { return omega * axis; }
  /// Body frame (= world frame at t = 0) to world frame at time t.
  Eigen::Isometry3d pose(double t) const;
  /// Velocity of the body's material point at world position p at time t.
  Vec3 velocity_at(const Vec3& p, double t) const;
};

/// Spheres as parallel arrays; index i is the same sphere in every array. An index is not a
/// sphere's identity: the kernel reorders the spheres by position now and then (cache locality,
/// detector `reorder_every`), and `id` is what stays - the sphere's index when it was created.
struct MILLSIM_API Spheres {
  std::vector<Vec3> x;       ///< position, m
  std::vector<Vec3> v;       ///< velocity, m/s (leapfrog: at the half step before the current time)
  std::vector<Vec3> w;       ///< angular velocity, rad/s (same staggering as v)
  std::vector<Vec3> f;       ///< force of the current step, N
  std::vector<Vec3> torque;  ///< torque of the current step, N m
  std::vector<double> r;     ///< radius, m
  std::vector<double> m;     ///< mass, kg
  std::vector<double> inertia;  ///< moment of inertia 2/5 m r^2, kg m^2
  std::vector<int> material;    ///< index into Scene::materials
  std::vector<int> id;          ///< persistent identity, 0 .. size() - 1 (outputs list spheres by it)

  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n);
  /// Puts old sphere order[k] at index k, in every array; `scratch` keeps capacity for the next time.
  void permute(const std::vector<std::uint32_t>& order, Spheres& scratch);
  /// The indices of the spheres in the order of their ids (outputs list spheres so).
  std::vector<std::uint32_t> indices_by_id() const;
  /// Appends a sphere at rest with mass and inertia from the density.
  void add(const Vec3& position, double radius, double density, int material_index,
           const Vec3& velocity = Vec3::Zero(), const Vec3& angular_velocity = Vec3::Zero());
};

/// inverse[p[k]] = k for a permutation p of 0 .. p.size() - 1.
template <class Index>
void inverse_permutation(const std::vector<Index>& p, std::vector<std::uint32_t>& inverse) {
  inverse.resize(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) inverse[static_cast<std::size_t>(p[k])] = static_cast<std::uint32_t>(k);
}

/// The sphere indices in Morton (Z-curve) order of the cubic cells of size `cell` (counted from
/// the spheres' bounding box) that their centres lie in; ties in index order. `keys` is scratch.
MILLSIM_API void morton_order(const Spheres& spheres, double cell, std::vector<std::pair<std::uint64_t, std::uint32_t>>& keys,
                              std::vector<std::uint32_t>& order);

/// A rigid triangle mesh. Vertices, normals and areas are stored in the body frame; the world
/// geometry at time t is motion.pose(t) applied to them, so a rotating liner is never moved.
struct MILLSIM_API Mesh {
  std::string name;
  int material = 0;
  bool no_tangential = false;  ///< contacts get only the normal force
  Kinematics motion;
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Vec3> normal;   ///< per facet, unit, (v1 - v0) x (v2 - v0) orientation
  std::vector<double> area;   ///< per facet, m^2
  std::vector<int> plate;     ///< per facet plate index, -1 if the mesh has no plates
  std::vector<int> row;       ///< per facet axial row, -1 if unknown
  std::vector<int> segment;   ///< per facet position along its plate's profile (segment index), -1 if unknown

  // topology, from update_facet_geometry()
  std::vector<Eigen::Vector3i> edge_neighbour;  ///< facet across edge 01, 12, 20 of each facet, -1 if none
  std::vector<std::uint32_t> vertex_facet_begin;  ///< facets around vertex v: vertex_facets[begin[v], begin[v+1])
  std::vector<int> vertex_facets;

  std::size_t facets() const { return triangles.size(); }
  /// Recomputes normals, areas and topology from vertices and triangles; throws InputError on a
  /// degenerate facet or a bad vertex index.
  void update_facet_geometry();
  void update_topology();
};

/// An infinite wall through `point` with unit `normal` (both in the body frame).
struct MILLSIM_API Plane {
  std::string name;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  int material = 0;
  bool no_tangential = false;
  Kinematics motion;
};

/// Optional periodic boundary along one coordinate axis over [low, high).
struct MILLSIM_API Periodicity {
  int axis = -1;  ///< 0, 1, 2 or -1 for none
  double low = 0.0;
  double high = 0.0;
  bool enabled() const { return axis >= 0; }
  double length() const { return high - low; }
};

struct MILLSIM_API Scene {
  std::vector<Material> materials;
  Spheres spheres;
  std::vector<Mesh> meshes;
  std::vector<Plane> planes;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  Periodicity periodic;
  double time = 0.0;
  std::int64_t step = 0;
  /// time = time_origin + (step - step_origin) dt: a run continued from a saved state may use
  /// another dt than the run that saved it
  double time_origin = 0.0;
  std::int64_t step_origin = 0;
  /// Numbers derived while building the scene (a mill's mean diameter, rpm, ball count...),
  /// reported in summary.json.
  std::map<std::string, double> derived;

  std::size_t facet_count() const;
  int material_index(const std::string& name) const;  ///< -1 if unknown
};

}  // namespace millsim
