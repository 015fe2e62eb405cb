// The 2D liner mesh (docs/liners.md#discretisations): one unstructured triangulation of the plate
// surface by gmsh, copied to every plate. The plate is the profile extruded along y, a developable
// surface, so it is meshed flat in (arc length s, y) and mapped onto the profile without stretching.
#include <millsim/app/scene/liner.hpp>
#include <millsim/error.hpp>

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

namespace millsim {

namespace {

/// (s, y) triangles of the flat plate [0, length] x [0, width], with nodes on opposite edges
/// matching (gmsh's periodic constraints), so that plates and rows tile without gaps.
struct FlatMesh {
  std::vector<double> s, y;            ///< per node
  std::vector<std::array<int, 3>> triangles;
};

FlatMesh mesh_flat_plate(double length, double width, double size) {
  static std::mutex gmsh_lock;  // gmsh keeps one global model
  std::lock_guard<std::mutex> guard(gmsh_lock);
  gmsh::initialize(0, nullptr, false);
  FlatMesh flat;
  try {
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.NumThreads", 1);
    gmsh::model::add("plate");
    namespace geo = gmsh::model::geo;
    const int p1 = geo::addPoint(0, 0, 0, size), p2 = geo::addPoint(length, 0, 0, size);
    const int p3 = geo::addPoint(length, width, 0, size), p4 = geo::addPoint(0, width, 0, size);
    const int bottom = geo::addLine(p1, p2), right = geo::addLine(p2, p3);
    const int top = geo::addLine(p4, p3), left = geo::addLine(p1, p4);
    const int loop = geo::addCurveLoop({bottom, right, -top, -left});
    geo::addPlaneSurface({loop});
    geo::synchronize();
    gmsh::model::mesh::setPeriodic(1, {right}, {left}, {1, 0, 0, length, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    gmsh::model::mesh::setPeriodic(1, {top}, {bottom}, {1, 0, 0, 0, 0, 1, 0, width, 0, 0, 1, 0, 0, 0, 0, 1});
    gmsh::model::mesh::generate(2);
    std::vector<std::size_t> tags, element_tags, element_nodes;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(tags, coords, parametric, -1, -1, true, false);
    std::map<std::size_t, int> index;
    for (std::size_t k = 0; k < tags.size(); ++k) {
      index[tags[k]] = static_cast<int>(k);
      flat.s.push_back(coords[3 * k]);
      flat.y.push_back(coords[3 * k + 1]);
    }
    gmsh::model::mesh::getElementsByType(2, element_tags, element_nodes);  // 3-node triangles
    for (std::size_t e = 0; e + 2 < element_nodes.size(); e += 3)
      flat.triangles.push_back({index.at(element_nodes[e]), index.at(element_nodes[e + 1]), index.at(element_nodes[e + 2])});
  } catch (...) {
    gmsh::finalize();
    throw;
  }
  gmsh::finalize();
  if (flat.triangles.empty()) throw InputError("liner: gmsh made no triangles for the plate");
  return flat;
}

/// Points along the plate's profile by arc length.
class ArcLength {
 public:
  explicit ArcLength(const ProfileCurve& profile) {
    for (std::size_t k = 0; k < profile.size(); ++k) points_.push_back(profile.point(k));
    along_.push_back(0.0);
    for (std::size_t k = 1; k < points_.size(); ++k) along_.push_back(along_.back() + (points_[k] - points_[k - 1]).norm());
  }
  double length() const { return along_.back(); }
  Eigen::Vector2d at(double s) const {
    const auto k = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(std::upper_bound(along_.begin(), along_.end(), s) - along_.begin() - 1, 0,
                                   static_cast<std::ptrdiff_t>(points_.size()) - 2));
    const double t = (s - along_[k]) / (along_[k + 1] - along_[k]);
    return points_[k] + t * (points_[k + 1] - points_[k]);
  }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> along_;
};

}  // namespace

Mesh build_unstructured_liner_mesh(const ProfileCurve& plate, const LinerLayout& layout, double size) {
  const std::string problem = ring_problem(plate, layout.plates);
  if (!problem.empty()) throw InputError("liner: " + problem);
  if (!(layout.y_high > layout.y_low) || !(size > 0.0)) throw InputError("liner: need y_high > y_low and size > 0");
  const ArcLength profile(plate);
  const double width = layout.y_high - layout.y_low, length = profile.length();
  const FlatMesh flat = mesh_flat_plate(length, width, size);
  const double tolerance = 1e-9 * (length + width);
  // a node on the far edge (s = length) is the next plate's node on s = 0 with the same y
  std::vector<int> next_plate_node(flat.s.size(), -1), own_index(flat.s.size(), -1);
  int per_plate = 0;
  for (std::size_t n = 0; n < flat.s.size(); ++n)
    if (flat.s[n] < length - tolerance) own_index[n] = per_plate++;
  for (std::size_t n = 0; n < flat.s.size(); ++n) {
    if (own_index[n] >= 0) continue;
    for (std::size_t m = 0; m < flat.s.size(); ++m)
      if (flat.s[m] < tolerance && std::abs(flat.y[m] - flat.y[n]) < tolerance) next_plate_node[n] = own_index[m];
    if (next_plate_node[n] < 0) throw InputError("liner: the plate mesh's edges do not match (gmsh periodicity)");
  }
  const double sector = 2.0 * std::numbers::pi / layout.plates;
  Mesh mesh;
  for (int p = 0; p < layout.plates; ++p) {
    const double c = std::cos(p * sector), s = std::sin(p * sector);
    for (std::size_t n = 0; n < flat.s.size(); ++n) {
      if (own_index[n] < 0) continue;
      const Eigen::Vector2d q = profile.at(flat.s[n]);
      mesh.vertices.emplace_back(c * q.x() - s * q.y(), layout.y_low + flat.y[n], s * q.x() + c * q.y());
    }
  }
  auto vertex = [&](int p, int n) {
    return own_index[n] >= 0 ? p * per_plate + own_index[n] : ((p + 1) % layout.plates) * per_plate + next_plate_node[n];
  };
  for (int p = 0; p < layout.plates; ++p)
    for (const auto& t : flat.triangles) {
      mesh.triangles.emplace_back(vertex(p, t[0]), vertex(p, t[1]), vertex(p, t[2]));
      mesh.plate.push_back(p);
      mesh.segment.push_back(-1);
      mesh.row.push_back(-1);
    }
  mesh.update_facet_geometry();
  // normals towards the axis, as the 1D mesh's (the flat triangles' orientation decides)
  const Eigen::Vector3i& first = mesh.triangles[0];
  const Vec3 centre = (mesh.vertices[first[0]] + mesh.vertices[first[1]] + mesh.vertices[first[2]]) / 3.0;
  if (mesh.normal[0].dot(Vec3(centre.x(), 0.0, centre.z())) > 0.0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
    mesh.update_facet_geometry();
  }
  return mesh;
}

}  // namespace millsim
