#pragma once
/// Building blocks shared by collision detectors (inline: they run in the inner loops).
#include <millsim/contacts.hpp>
#include <millsim/geometry.hpp>
#include <millsim/mesh_contacts.hpp>
#include <millsim/params.hpp>
#include <millsim/scene.hpp>

#include <cmath>

namespace millsim {

/// The `mesh_contacts` and `merge_angle` parameters every detector offers.
MILLSIM_API ParamSpecs mesh_contact_param_specs();
MILLSIM_API MeshContactRules mesh_contact_rules(const Params& params);
/// Tells the kernel how facet contacts keep their identity under these rules.
MILLSIM_API void set_contact_identity(ContactList& contacts, const MeshContactRules& rules);

/// Keeps a quarter of spare capacity above a buffer's size (reserving half when less is left):
/// buffers refilled every listing then stop allocating once the scene's sizes settle, instead
/// of reallocating whenever a count creeps past the last capacity.
template <class Vector>
void keep_headroom(Vector& v) {
  if (v.capacity() < v.size() + v.size() / 4) v.reserve(v.size() + v.size() / 2);
}

/// Shift that brings b's image closest to a, given d = x_b - x_a (zero without periodicity).
inline Vec3 minimum_image(const Periodicity& periodic, const Vec3& d) {
  Vec3 shift = Vec3::Zero();
  if (!periodic.enabled()) return shift;
  // most pairs are nearer than half a period along the axis: two comparisons, no division (a
  // division per listed pair and step showed in a periodic slice's profile). nearbyint, not round:
  // one instruction where round is a library call; they differ only at exactly half a period,
  // where both images are as near
  const double length = periodic.length(), along = d[periodic.axis];
  if (std::abs(along) <= 0.5 * length) return shift;
  shift[periodic.axis] = -length * std::nearbyint(along / length);
  return shift;
}

/// Whether a pair of spheres i, j is listed as (a = i, b = j): a is the sphere with the smaller
/// id, so that a pair keeps its orientation (and its history its meaning) when the kernel
/// reorders the spheres. Every detector lists sphere pairs by this rule.
inline bool pair_first(const Spheres& s, int i, int j) { return s.id[i] < s.id[j]; }

/// Adds the contact of spheres i, j (pair_first(i, j)) if they overlap (nearest periodic image).
inline void add_sphere_pair_contact(const Scene& scene, int i, int j, ContactList& contacts) {
  const Spheres& s = scene.spheres;
  Vec3 d = s.x[j] - s.x[i];
  const Vec3 shift = minimum_image(scene.periodic, d);
  d += shift;
  const double reach = s.r[i] + s.r[j];
  const double distance2 = d.squaredNorm();
  if (distance2 >= reach * reach || distance2 == 0.0) return;  // coincident centres have no normal
  const double distance = std::sqrt(distance2);
  const Vec3 n = d / distance;
  const double overlap = reach - distance;
  contacts.add(ContactKind::sphere_sphere, i, j, -1, n, overlap, s.x[i] + (s.r[i] - 0.5 * overlap) * n, shift);
}

/// Shifts of the sphere images that may touch a boundary: none, and near a periodic end the
/// image beyond the other end. Returns how many of `out` are set.
inline int boundary_images(const Periodicity& periodic, const Vec3& x, double r, Vec3 out[2]) {
  out[0] = Vec3::Zero();
  if (!periodic.enabled()) return 1;
  Vec3 shift = Vec3::Zero();
  if (x[periodic.axis] - r < periodic.low) shift[periodic.axis] = periodic.length();
  else if (x[periodic.axis] + r > periodic.high) shift[periodic.axis] = -periodic.length();
  else return 1;
  out[1] = shift;
  return 2;
}

/// A plane's point and normal in the world frame at one time.
struct WorldPlane {
  Vec3 point;
  Vec3 normal;
};

inline WorldPlane world_plane(const Plane& plane, double time) {
  const Eigen::Isometry3d pose = plane.motion.pose(time);
  return {pose * plane.point, pose.linear() * plane.normal};
}

/// Adds sphere i's contact with plane p, if they touch.
inline void add_plane_contact(const Scene& scene, int p, const WorldPlane& plane, int i, ContactList& contacts) {
  const Spheres& s = scene.spheres;
  const double signed_distance = plane.normal.dot(s.x[i] - plane.point);
  const double distance = std::abs(signed_distance);
  if (distance >= s.r[i]) return;
  const Vec3 n = signed_distance > 0.0 ? Vec3(-plane.normal) : plane.normal;  // from the sphere to the plane
  const double overlap = s.r[i] - distance;
  contacts.add(ContactKind::sphere_plane, i, p, -1, n, overlap, s.x[i] + (s.r[i] - 0.5 * overlap) * n);
}

/// Adds every sphere's contact with plane p.
inline void add_plane_contacts(const Scene& scene, int p, ContactList& contacts) {
  const WorldPlane plane = world_plane(scene.planes[p], scene.time);
  for (std::size_t i = 0; i < scene.spheres.size(); ++i) add_plane_contact(scene, p, plane, static_cast<int>(i), contacts);
}

/// Offers facet f to the resolver if sphere centre q (mesh frame) is within r of it.
inline void offer_facet(const Mesh& mesh, int f, const Vec3& q, double r, MeshContactResolver& resolver) {
  const auto& t = mesh.triangles[f];
  // no triangle point is nearer than the triangle's plane: most listed facets that a sphere does
  // not touch are dismissed by one dot product instead of a closest-point search
  const double height = mesh.normal[f].dot(q - mesh.vertices[t[0]]);
  if (height * height >= r * r) return;
  const ClosestPoint c = closest_point_on_triangle(q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  const double distance2 = (c.point - q).squaredNorm();
  if (distance2 >= r * r || distance2 == 0.0) return;
  resolver.add(f, c, std::sqrt(distance2));
}

}  // namespace millsim
