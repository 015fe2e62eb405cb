#pragma once
/// Closest-point queries shared by collision detectors (inline: they sit in hot loops).
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <cmath>
#include <cstdint>

namespace millsim {

/// Which part of a triangle holds the closest point.
enum class TriangleRegion : std::uint8_t { face, edge01, edge12, edge20, vertex0, vertex1, vertex2 };

struct ClosestPoint {
  Vec3 point;
  TriangleRegion region;
};

/// Closest point of triangle (p0, p1, p2) to q, by the Voronoi regions of its vertices, edges
/// and face (barycentric tests; no square roots).
MILLSIM_HOT_INLINE ClosestPoint closest_point_on_triangle(const Vec3& q, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3 e01 = p1 - p0, e02 = p2 - p0, d0 = q - p0;
  const double s1 = e01.dot(d0), s2 = e02.dot(d0);
  if (s1 <= 0.0 && s2 <= 0.0) return {p0, TriangleRegion::vertex0};

  const Vec3 d1 = q - p1;
  const double s3 = e01.dot(d1), s4 = e02.dot(d1);
  if (s3 >= 0.0 && s4 <= s3) return {p1, TriangleRegion::vertex1};

  const double vc = s1 * s4 - s3 * s2;
  if (vc <= 0.0 && s1 >= 0.0 && s3 <= 0.0) return {p0 + s1 / (s1 - s3) * e01, TriangleRegion::edge01};

  const Vec3 d2 = q - p2;
  const double s5 = e01.dot(d2), s6 = e02.dot(d2);
  if (s6 >= 0.0 && s5 <= s6) return {p2, TriangleRegion::vertex2};

  const double vb = s5 * s2 - s1 * s6;
  if (vb <= 0.0 && s2 >= 0.0 && s6 <= 0.0) return {p0 + s2 / (s2 - s6) * e02, TriangleRegion::edge20};

  const double va = s3 * s6 - s5 * s4;
  if (va <= 0.0 && (s4 - s3) >= 0.0 && (s5 - s6) >= 0.0) {
    const double t = (s4 - s3) / ((s4 - s3) + (s5 - s6));
    return {p1 + t * (p2 - p1), TriangleRegion::edge12};
  }
  const double denominator = 1.0 / (va + vb + vc);
  return {p0 + vb * denominator * e01 + vc * denominator * e02, TriangleRegion::face};
}

/// Wraps a coordinate into the periodic interval [low, high).
inline double wrap_periodic(double x, double low, double length) {
  double shifted = x - low;
  shifted -= length * std::floor(shifted / length);
  return low + shifted;
}

}  // namespace millsim
