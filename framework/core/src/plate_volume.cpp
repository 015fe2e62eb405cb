// The volume between two states of a plate, and the uniform radial offset that makes a smoothed
// plate enclose the metal of the plate it smoothed (docs/wear-study.md#smoothers): smoothers call
// keep_volume so that smoothing moves metal about the plate but neither adds nor removes any.
#include <millsim/plate_surface.hpp>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace millsim {

namespace {

const Vec3& vertex_of(const PlateSurface& plate, std::size_t f, int k) {
  return plate.vertices[static_cast<std::size_t>(plate.triangles[f][k])];
}

/// Signed volume of a closed triangulated surface given as outward triangles, about `origin`.
double signed_volume(const std::vector<std::array<Vec3, 3>>& faces, const Vec3& origin) {
  double six_v = 0.0;
  for (const auto& t : faces) six_v += (t[0] - origin).dot((t[1] - origin).cross(t[2] - origin));
  return six_v / 6.0;
}

/// The plate with every vertex moved `offset` away from the axis (angle and y kept): twins stay
/// twins, since the offset commutes with the copies' rotations and axial shifts.
void offset_radially(PlateSurface& plate, const PlateSurface& from, double offset) {
  for (std::size_t v = 0; v < plate.size(); ++v) {
    const Vec3& p = from.vertices[v];
    const double r = std::hypot(p.x(), p.z());
    plate.vertices[v].x() = p.x() * (r + offset) / r;
    plate.vertices[v].z() = p.z() * (r + offset) / r;
    plate.vertices[v].y() = p.y();
  }
}

/// The plate's area seen from the axis (facets projected on the cylinder through them): the rate
/// at which volume_between grows with a radial offset.
double radial_area(const PlateSurface& plate) {
  double area = 0.0;
  for (std::size_t f = 0; f < plate.facets(); ++f) {
    const Vec3 centre = (vertex_of(plate, f, 0) + vertex_of(plate, f, 1) + vertex_of(plate, f, 2)) / 3.0;
    const Vec3 radial = Vec3(centre.x(), 0.0, centre.z()).normalized();
    area += plate.facet_area(f) * std::abs(plate.facet_normal(f).dot(radial));
  }
  return area;
}

}  // namespace

double volume_between(const PlateSurface& before, const PlateSurface& after) {
  double volume = 0.0;
  for (std::size_t f = 0; f < before.facets(); ++f) {
    const Eigen::Vector3i& t = before.triangles[f];
    std::vector<std::array<Vec3, 3>> faces{{vertex_of(before, f, 0), vertex_of(before, f, 1), vertex_of(before, f, 2)},
                                           {vertex_of(after, f, 0), vertex_of(after, f, 2), vertex_of(after, f, 1)}};
    for (int k = 0; k < 3; ++k) {
      const int p = t[k], q = t[(k + 1) % 3];
      const Vec3 &P = before.vertices[static_cast<std::size_t>(p)], &Q = before.vertices[static_cast<std::size_t>(q)],
                 &P1 = after.vertices[static_cast<std::size_t>(p)], &Q1 = after.vertices[static_cast<std::size_t>(q)];
      // the side quad Q P P' Q', split by the diagonal its neighbour (and the twin edge) uses too
      if (before.point[static_cast<std::size_t>(p)] < before.point[static_cast<std::size_t>(q)])
        faces.push_back({Q, P, Q1}), faces.push_back({P, P1, Q1});
      else
        faces.push_back({Q, P, P1}), faces.push_back({Q, P1, Q1});
    }
    volume += signed_volume(faces, (faces[0][0] + faces[0][1] + faces[0][2]) / 3.0);
  }
  return volume;
}

double keep_volume(PlateSurface& plate, const PlateSurface& reference) {
  if (plate.size() != reference.size() || plate.facets() != reference.facets())
    throw std::invalid_argument("keep_volume: the smoothed plate has " + std::to_string(plate.size()) + " vertices, the plate it smoothed " +
                        std::to_string(reference.size()));
  const PlateSurface smoothed = plate;
  const double area = radial_area(smoothed);
  if (!(area > 0.0)) throw std::invalid_argument("keep_volume: the plate has no area seen from the axis");
  // volume_between(reference, offset plate) grows by about `area` per metre of offset (exactly
  // so for a flat plate; a curved one adds a term in offset^2): Newton's method on the offset
  double offset = 0.0, scale = 0.0;
  for (std::size_t f = 0; f < reference.facets(); ++f) scale += reference.facet_area(f);
  for (int iteration = 0; iteration < 20; ++iteration) {
    const double gained = volume_between(reference, plate);
    const double step = -gained / area;
    if (std::abs(gained) <= 1e-15 * scale || std::abs(step) < 1e-15) return offset;  // below rounding
    offset += step;
    offset_radially(plate, smoothed, offset);
  }
  return offset;
}

}  // namespace millsim
