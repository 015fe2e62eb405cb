#include <millsim/app/wear/real_wear.hpp>
#include <millsim/error.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace millsim {

namespace {

using Point = Eigen::Vector2d;

Point rotated(const Point& p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

/// Unit normal of segment a-b towards the mill axis (the origin).
Point inward_normal(const Point& a, const Point& b) {
  const Point d = (b - a).normalized();
  Point n(-d.y(), d.x());
  return n.dot(-(a + b)) > 0.0 ? n : Point(-n);
}

/// The point where the line through p along n meets the polyline nearest to p, or NaN.
Point project(const Point& p, const Point& n, const std::vector<Point>& polyline) {
  double best = std::numeric_limits<double>::infinity();
  Point hit = Point::Constant(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k + 1 < polyline.size(); ++k) {
    const Point a = polyline[k], e = polyline[k + 1] - a;
    const double denominator = n.x() * e.y() - n.y() * e.x();  // cross(n, e)
    if (std::abs(denominator) < 1e-15) continue;
    const Point w = a - p;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denominator;  // along n
    const double u = (w.x() * n.y() - w.y() * n.x()) / denominator;  // along the segment
    if (u < -1e-12 || u > 1.0 + 1e-12 || std::abs(t) >= best) continue;
    best = std::abs(t);
    hit = p + t * n;
  }
  return hit;
}

/// Signed area of the polygon (shoelace).
double area(const std::vector<Point>& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point &a = polygon[k], &b = polygon[(k + 1) % polygon.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

}  // namespace

RealWear real_wear(const ProfileCurve& earlier, const ProfileCurve& later, int plates, int segments, double hours) {
  for (const ProfileCurve* p : {&earlier, &later}) {
    const std::string problem = ring_problem(*p, plates);
    if (!problem.empty()) throw InputError("real wear: " + problem);
  }
  if (segments < 1 || !(hours > 0.0)) throw InputError("real wear: need segments >= 1 and hours > 0");
  const double sector = 2.0 * std::numbers::pi / plates;
  const ProfileCurve cut = split_equal_segments(earlier, 0.0, segments);
  std::vector<Point> v;
  for (std::size_t k = 0; k < cut.size(); ++k) v.push_back(cut.point(k));
  // the later plate with its neighbours on both sides, so that normals near the ends meet it
  std::vector<Point> target;
  for (int copy = -1; copy <= 1; ++copy)
    for (std::size_t k = (copy == -1 ? 0 : 1); k < later.size(); ++k) target.push_back(rotated(later.point(k), copy * sector));
  // segment normals, with the neighbouring plates' last and first segments at the two ends
  const std::size_t n = v.size() - 1;
  std::vector<Point> segment_normal(n);
  for (std::size_t s = 0; s < n; ++s) segment_normal[s] = inward_normal(v[s], v[s + 1]);
  const Point before = rotated(segment_normal[n - 1], -sector), after = rotated(segment_normal[0], sector);
  std::vector<Point> moved(v.size());
  for (std::size_t k = 0; k <= n; ++k) {
    const Point left = k == 0 ? before : segment_normal[k - 1], right = k == n ? after : segment_normal[k];
    const Point normal = (left + right).normalized();
    moved[k] = project(v[k], normal, target);
    if (!std::isfinite(moved[k].x()))
      throw InputError("real wear: the normal at vertex " + std::to_string(k) + " of the earlier profile does not meet the later one");
  }
  RealWear wear;
  const double seconds = hours * 3600.0;
  for (std::size_t s = 0; s < n; ++s) {
    // the material between the segment and its projection, signed: the shoelace area of
    // (v_s, v_s+1, p_s+1, p_s) is positive when the projection lies on the left of the segment's
    // direction, so its sign times the side of the outward direction gives wear > 0 (a bow tie,
    // where the profiles cross, nets the two parts)
    const Point d = v[s + 1] - v[s], outward = -segment_normal[s];
    const double side = d.x() * outward.y() - d.y() * outward.x() > 0.0 ? 1.0 : -1.0;
    const double loss = side * area({v[s], v[s + 1], moved[s + 1], moved[s]}) / d.norm();
    wear.angle.push_back(0.5 * (cut.angle[s] + cut.angle[s + 1]));
    wear.loss.push_back(loss);
    wear.rate.push_back(loss / seconds);
  }
  return wear;
}

}  // namespace millsim
