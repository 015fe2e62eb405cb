// Detector `brute_force`: tests every pair. O(n^2); the reference that faster detectors are
// checked against, and enough for small scenes.
#include <millsim/detection.hpp>
#include <millsim/plugin.hpp>

namespace millsim::plugins {

class BruteForce final : public Detector {
 public:
  explicit BruteForce(const PluginArgs& args) : resolver_(mesh_contact_rules(args.params)) {}

  void detect(const Scene& scene, ContactList& contacts) override {
    set_contact_identity(contacts, resolver_.rules());
    const int n = static_cast<int>(scene.spheres.size());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (pair_first(scene.spheres, i, j)) add_sphere_pair_contact(scene, i, j, contacts);
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) detect_facets(scene, static_cast<int>(m), contacts);
    for (std::size_t p = 0; p < scene.planes.size(); ++p) add_plane_contacts(scene, static_cast<int>(p), contacts);
  }

 private:
  void detect_facets(const Scene& scene, int m, ContactList& contacts) {
    const Mesh& mesh = scene.meshes[m];
    const Eigen::Isometry3d pose = mesh.motion.pose(scene.time);
    const Eigen::Isometry3d to_body = pose.inverse();
    const Spheres& s = scene.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      Vec3 shifts[2];
      const int count = boundary_images(scene.periodic, s.x[i], s.r[i], shifts);
      for (int k = 0; k < count; ++k) {
        const Vec3 q = to_body * (s.x[i] + shifts[k]);  // the mesh never moves: the sphere comes into its frame
        resolver_.begin();
        for (std::size_t f = 0; f < mesh.facets(); ++f) offer_facet(mesh, static_cast<int>(f), q, s.r[i], resolver_);
        resolver_.emit(mesh, m, static_cast<int>(i), q, s.x[i], s.r[i], pose, shifts[k], contacts);
      }
    }
  }

  MeshContactResolver resolver_;
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::detector,
      .name = "brute_force",
      .summary = "tests every sphere pair, sphere-facet and sphere-plane pair each step (O(n^2): the reference for "
      "other detectors, and enough for small scenes)",
      .params = mesh_contact_param_specs(),
      .create = &make_plugin<BruteForce>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
