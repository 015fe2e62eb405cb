// Detector `brute_force`: tests every pair. O(n^2); the reference that faster detectors are
// checked against, and enough for small scenes.
#include <millsim/geometry.hpp>
#include <millsim/mesh_contacts.hpp>
#include <millsim/plugin.hpp>

#include <cmath>
#include <numbers>

namespace millsim::plugins {

namespace {

MeshContactRules rules_from(const Params& params) {
  MeshContactRules rules;
  rules.mode = params.string("mesh_contacts") == "per_facet" ? MeshContactMode::per_facet : MeshContactMode::unique;
  rules.merge_angle = params.number("merge_angle");
  return rules;
}

}  // namespace

class BruteForce final : public Detector {
 public:
  explicit BruteForce(const PluginArgs& args) : resolver_(rules_from(args.params)) {}

  void detect(const Scene& scene, ContactList& contacts) override {
    contacts.facet_identity_per_mesh = resolver_.rules().mode == MeshContactMode::unique;
    contacts.identity_cos = std::cos(resolver_.rules().merge_angle * std::numbers::pi / 180.0);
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

  void detect_facets(const Scene& scene, int m, ContactList& contacts) {
    const Mesh& mesh = scene.meshes[m];
    const Eigen::Isometry3d pose = mesh.motion.pose(scene.time);
    const Eigen::Isometry3d to_body = pose.inverse();
    const Spheres& s = scene.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      Vec3 shifts[2];
      const int count = images(scene, s.x[i], s.r[i], shifts);
      for (int k = 0; k < count; ++k) {
        const Vec3 q = to_body * (s.x[i] + shifts[k]);  // the mesh never moves: the sphere comes into its frame
        const double r2 = s.r[i] * s.r[i];
        resolver_.begin();
        for (std::size_t f = 0; f < mesh.facets(); ++f) {
          const auto& t = mesh.triangles[f];
          const ClosestPoint c = closest_point_on_triangle(q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
          const double distance2 = (c.point - q).squaredNorm();
          if (distance2 >= r2 || distance2 == 0.0) continue;
          resolver_.add(static_cast<int>(f), c, std::sqrt(distance2));
        }
        resolver_.emit(mesh, m, static_cast<int>(i), q, s.x[i], s.r[i], pose, shifts[k], contacts);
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

  MeshContactResolver resolver_;
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<BruteForce>(args); }

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version, PluginKind::detector, "brute_force",
      "tests every sphere pair, sphere-facet and sphere-plane pair each step (O(n^2): the reference for "
      "other detectors, and enough for small scenes)",
      {ParamSpec::choice("mesh_contacts", {"unique", "per_facet"},
                         "unique: SPEC 2.1 face/edge/vertex rules, near-coplanar contacts merged, one contact per "
                         "sphere and mesh while it slides across facets; per_facet: one contact per touched facet "
                         "with history reset per facet (YADE's behaviour, for comparisons)")
           .with_default("unique"),
       ParamSpec::number("merge_angle", "deg", "contacts of one sphere and mesh whose normals differ by less are merged "
                                              "(unique mode); also the identity angle across facets")
           .with_default("10").non_negative().below(90)},
      &create, nullptr, false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
