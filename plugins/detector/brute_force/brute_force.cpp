// Detector `brute_force`: tests every pair. O(n^2); the reference that faster detectors are
// checked against, and enough for small scenes.
#include <millsim/geometry.hpp>
#include <millsim/plugin.hpp>

namespace millsim::plugins {

class BruteForce final : public Detector {
 public:
  void detect(const Scene& scene, ContactList& contacts) override {
    detect_sphere_pairs(scene, contacts);
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) detect_facets(scene, static_cast<int>(m), contacts);
    for (std::size_t p = 0; p < scene.planes.size(); ++p) detect_plane(scene, static_cast<int>(p), contacts);
  }

 private:
  /// Shift of b's image closest to a along the periodic axis (zero without periodicity).
  static Vec3 minimum_image(const Scene& scene, const Vec3& d) {
    Vec3 shift = Vec3::Zero();
    if (!scene.periodic.enabled()) return shift;
    const int axis = scene.periodic.axis;
    const double length = scene.periodic.length();
    shift[axis] = -length * std::round(d[axis] / length);
    return shift;
  }

  static void detect_sphere_pairs(const Scene& scene, ContactList& contacts) {
    const Spheres& s = scene.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        Vec3 d = s.x[j] - s.x[i];
        const Vec3 shift = minimum_image(scene, d);
        d += shift;
        const double reach = s.r[i] + s.r[j];
        const double distance2 = d.squaredNorm();
        if (distance2 >= reach * reach) continue;
        const double distance = std::sqrt(distance2);
        if (distance == 0.0) continue;  // coincident centres have no normal; the kernel's checks catch them
        const Vec3 n = d / distance;
        const double overlap = reach - distance;
        contacts.add(ContactKind::sphere_sphere, static_cast<int>(i), static_cast<int>(j), -1, n, overlap,
                     s.x[i] + (s.r[i] - 0.5 * overlap) * n, shift);
      }
    }
  }

  /// Sphere images that may touch a boundary: the sphere itself and, near a periodic end, its
  /// image beyond the other end (as shifts of the sphere).
  static int images(const Scene& scene, const Vec3& x, double r, Vec3 out[2]) {
    out[0] = Vec3::Zero();
    if (!scene.periodic.enabled()) return 1;
    const int axis = scene.periodic.axis;
    Vec3 shift = Vec3::Zero();
    if (x[axis] - r < scene.periodic.low) shift[axis] = scene.periodic.length();
    else if (x[axis] + r > scene.periodic.high) shift[axis] = -scene.periodic.length();
    else return 1;
    out[1] = shift;
    return 2;
  }

  static void detect_facets(const Scene& scene, int m, ContactList& contacts) {
    const Mesh& mesh = scene.meshes[m];
    const Eigen::Isometry3d pose = mesh.motion.pose(scene.time);
    const Eigen::Isometry3d to_body = pose.inverse();
    const Spheres& s = scene.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      Vec3 shifts[2];
      const int count = images(scene, s.x[i], s.r[i], shifts);
      for (int k = 0; k < count; ++k) {
        const Vec3 centre = s.x[i] + shifts[k];
        const Vec3 q = to_body * centre;  // the mesh never moves: the sphere is brought into its frame
        const double r2 = s.r[i] * s.r[i];
        for (std::size_t f = 0; f < mesh.facets(); ++f) {
          const auto& t = mesh.triangles[f];
          const ClosestPoint c = closest_point_on_triangle(q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
          const Vec3 d = c.point - q;
          const double distance2 = d.squaredNorm();
          if (distance2 >= r2 || distance2 == 0.0) continue;
          const double distance = std::sqrt(distance2);
          const Vec3 n = pose.linear() * (d / distance);
          const double overlap = s.r[i] - distance;
          contacts.add(ContactKind::sphere_facet, static_cast<int>(i), static_cast<int>(f), m, n, overlap,
                       s.x[i] + (s.r[i] - 0.5 * overlap) * n, -shifts[k]);
        }
      }
    }
  }

  static void detect_plane(const Scene& scene, int p, ContactList& contacts) {
    const Plane& plane = scene.planes[p];
    const Eigen::Isometry3d pose = plane.motion.pose(scene.time);
    const Vec3 normal = pose.linear() * plane.normal;
    const Vec3 point = pose * plane.point;
    const Spheres& s = scene.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double signed_distance = normal.dot(s.x[i] - point);
      const double distance = std::abs(signed_distance);
      if (distance >= s.r[i]) continue;
      const Vec3 n = signed_distance > 0.0 ? Vec3(-normal) : normal;  // from the sphere to the plane
      const double overlap = s.r[i] - distance;
      contacts.add(ContactKind::sphere_plane, static_cast<int>(i), p, -1, n, overlap,
                   s.x[i] + (s.r[i] - 0.5 * overlap) * n);
    }
  }
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs&) { return std::make_unique<BruteForce>(); }

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version, PluginKind::detector, "brute_force",
      "tests every sphere pair, sphere-facet and sphere-plane pair each step (O(n^2); reference and small scenes); "
      "one contact per touched facet",
      {}, &create, nullptr, false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
