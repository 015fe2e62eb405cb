// Detector `grid`: a uniform cell grid for sphere pairs, rebuilt every step (counting sort, no
// allocation once running), and for each mesh a static facet grid in the mesh's own frame,
// built once, queried with sphere centres brought into that frame.
#include <millsim/detection.hpp>
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>

#include <omp.h>

#include <algorithm>
#include <array>

namespace millsim::plugins {

namespace {

/// Cells of a box; each holds a list of items (counting-sorted into one array).
struct CellGrid {
  Vec3 origin = Vec3::Zero();
  Vec3 cell = Vec3::Ones();
  Eigen::Vector3i dims = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> start;  // items of cell c: items[start[c], start[c + 1])
  std::vector<int> items;

  std::size_t cells() const { return static_cast<std::size_t>(dims.x()) * dims.y() * dims.z(); }
  int flat(int x, int y, int z) const { return (z * dims.y() + y) * dims.x() + x; }
  Eigen::Vector3i coordinates(const Vec3& p) const {
    Eigen::Vector3i c;
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(std::floor((p[d] - origin[d]) / cell[d])), 0, dims[d] - 1);
    return c;
  }
};

/// Sets origin, cell and dims so that the box [low, high] is covered with cells >= size.
void shape_grid(CellGrid& grid, const Vec3& low, const Vec3& high, double size, std::size_t max_cells) {
  grid.origin = low;
  for (int d = 0; d < 3; ++d) {
    const double extent = std::max(high[d] - low[d], size);
    grid.dims[d] = std::max(1, static_cast<int>(extent / size));
    grid.cell[d] = extent / grid.dims[d];
  }
  while (grid.cells() > max_cells) {  // far-flung spheres: coarsen rather than allocate without bound
    int widest = 0;
    for (int d = 1; d < 3; ++d)
      if (grid.dims[d] > grid.dims[widest]) widest = d;
    grid.cell[widest] *= 2.0;
    grid.dims[widest] = std::max(1, (grid.dims[widest] + 1) / 2);
  }
}

}  // namespace

class Grid final : public Detector {
 public:
  explicit Grid(const PluginArgs& args) : resolver_(mesh_contact_rules(args.params)) {
    const auto& r = args.scene.spheres.r;
    max_radius_ = r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
    for (const Mesh& mesh : args.scene.meshes) build_facet_grid(mesh);
  }

  /// Spheres are split into one contiguous range per thread; each thread lists the contacts of
  /// its spheres (pairs, facets, planes, sphere by sphere) and the lists are appended in range
  /// order, so the contact list is the same for any number of threads.
  void detect(const Scene& scene, ContactList& contacts) override {
    set_contact_identity(contacts, resolver_.rules());
    const int n = static_cast<int>(scene.spheres.size());
    if (n == 0) return;
    bin_spheres(scene);
    mesh_poses_.clear();
    to_mesh_.clear();
    for (const Mesh& mesh : scene.meshes) {
      mesh_poses_.push_back(mesh.motion.pose(scene.time));
      to_mesh_.push_back(mesh_poses_.back().inverse());
    }
    planes_.clear();
    for (const Plane& plane : scene.planes) planes_.push_back(world_plane(plane, scene.time));
    const int threads = n >= 4096 ? omp_get_max_threads() : 1;
    if (static_cast<int>(parts_.size()) < threads) {
      parts_.resize(threads);
      resolvers_.resize(threads, resolver_);
    }
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      ContactList& part = parts_[t];
      part.clear();
      const int begin = static_cast<int>(static_cast<long long>(n) * t / threads);
      const int end = static_cast<int>(static_cast<long long>(n) * (t + 1) / threads);
      for (int i = begin; i < end; ++i) contacts_of(scene, i, resolvers_[t], part);
    }
    for (int t = 0; t < threads; ++t) contacts.append(parts_[t]);
  }

 private:
  void build_facet_grid(const Mesh& mesh) {
    CellGrid grid;
    const double reach = std::max(max_radius_, 1e-12);
    Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300);
    for (const Vec3& v : mesh.vertices) {
      low = low.cwiseMin(v);
      high = high.cwiseMax(v);
    }
    low -= Vec3::Constant(reach);
    high += Vec3::Constant(reach);
    shape_grid(grid, low, high, 2.0 * reach, 1u << 22);
    // each facet goes to every cell its box, grown by the largest radius, overlaps: the cell of
    // a sphere's centre then lists every facet the sphere can touch
    std::vector<std::pair<int, int>> pairs;  // (cell, facet)
    for (std::size_t f = 0; f < mesh.facets(); ++f) {
      const auto& t = mesh.triangles[f];
      Vec3 a = mesh.vertices[t[0]].cwiseMin(mesh.vertices[t[1]]).cwiseMin(mesh.vertices[t[2]]);
      Vec3 b = mesh.vertices[t[0]].cwiseMax(mesh.vertices[t[1]]).cwiseMax(mesh.vertices[t[2]]);
      const Eigen::Vector3i c0 = grid.coordinates(a - Vec3::Constant(reach));
      const Eigen::Vector3i c1 = grid.coordinates(b + Vec3::Constant(reach));
      for (int z = c0.z(); z <= c1.z(); ++z)
        for (int y = c0.y(); y <= c1.y(); ++y)
          for (int x = c0.x(); x <= c1.x(); ++x) pairs.emplace_back(grid.flat(x, y, z), static_cast<int>(f));
    }
    std::sort(pairs.begin(), pairs.end());
    grid.start.assign(grid.cells() + 1, 0);
    for (const auto& p : pairs) ++grid.start[p.first + 1];
    for (std::size_t c = 0; c < grid.cells(); ++c) grid.start[c + 1] += grid.start[c];
    grid.items.reserve(pairs.size());
    for (const auto& p : pairs) grid.items.push_back(p.second);
    facet_grids_.push_back(std::move(grid));
  }

  void bin_spheres(const Scene& scene) {
    const Spheres& s = scene.spheres;
    Vec3 low = s.x[0], high = s.x[0];
    for (const Vec3& x : s.x) {
      low = low.cwiseMin(x);
      high = high.cwiseMax(x);
    }
    const double size = 2.0 * max_radius_;
    if (scene.periodic.enabled()) {
      low[scene.periodic.axis] = scene.periodic.low;
      high[scene.periodic.axis] = scene.periodic.high;
    }
    shape_grid(spheres_, low, high, size, std::max<std::size_t>(64, 8 * s.size()));
    cell_of_.resize(s.size());
    spheres_.start.assign(spheres_.cells() + 1, 0);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Eigen::Vector3i c = spheres_.coordinates(s.x[i]);
      cell_of_[i] = spheres_.flat(c.x(), c.y(), c.z());
      ++spheres_.start[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < spheres_.cells(); ++c) spheres_.start[c + 1] += spheres_.start[c];
    spheres_.items.resize(s.size());
    fill_.assign(spheres_.start.begin(), spheres_.start.end() - 1);
    for (std::size_t i = 0; i < s.size(); ++i) spheres_.items[fill_[cell_of_[i]]++] = static_cast<int>(i);
  }

  /// The distinct cells around cell c (wrapping along a periodic axis).
  int neighbour_cells(const Scene& scene, const Eigen::Vector3i& c, std::array<int, 27>& out) const {
    int count = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          bool inside = true;
          for (int d = 0; d < 3; ++d) {
            if (scene.periodic.axis == d) n[d] = (n[d] + spheres_.dims[d]) % spheres_.dims[d];
            inside = inside && n[d] >= 0 && n[d] < spheres_.dims[d];
          }
          if (inside) out[count++] = spheres_.flat(n.x(), n.y(), n.z());
        }
    std::sort(out.begin(), out.begin() + count);
    return static_cast<int>(std::unique(out.begin(), out.begin() + count) - out.begin());
  }

  void contacts_of(const Scene& scene, int i, MeshContactResolver& resolver, ContactList& contacts) const {
    const Spheres& s = scene.spheres;
    std::array<int, 27> cells{};
    const int count = neighbour_cells(scene, spheres_.coordinates(s.x[i]), cells);
    for (int k = 0; k < count; ++k)
      for (std::uint32_t q = spheres_.start[cells[k]]; q < spheres_.start[cells[k] + 1]; ++q) {
        const int j = spheres_.items[q];
        if (j > i) add_sphere_pair_contact(scene, i, j, contacts);
      }
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) facet_contacts_of(scene, static_cast<int>(m), i, resolver, contacts);
    for (std::size_t p = 0; p < scene.planes.size(); ++p)
      add_plane_contact(scene, static_cast<int>(p), planes_[p], i, contacts);
  }

  void facet_contacts_of(const Scene& scene, int m, int i, MeshContactResolver& resolver, ContactList& contacts) const {
    const Mesh& mesh = scene.meshes[m];
    const CellGrid& grid = facet_grids_[m];
    const Eigen::Isometry3d& pose = mesh_poses_[m];
    const Spheres& s = scene.spheres;
    Vec3 shifts[2];
    const int images = boundary_images(scene.periodic, s.x[i], s.r[i], shifts);
    for (int k = 0; k < images; ++k) {
      const Vec3 q = to_mesh_[m] * (s.x[i] + shifts[k]);  // the sphere comes into the mesh's frame
      bool outside = false;
      for (int d = 0; d < 3; ++d)
        outside = outside || q[d] < grid.origin[d] || q[d] > grid.origin[d] + grid.cell[d] * grid.dims[d];
      if (outside) continue;
      const Eigen::Vector3i c = grid.coordinates(q);
      const int cell = grid.flat(c.x(), c.y(), c.z());
      resolver.begin();
      for (std::uint32_t p = grid.start[cell]; p < grid.start[cell + 1]; ++p) offer_facet(mesh, grid.items[p], q, s.r[i], resolver);
      resolver.emit(mesh, m, i, q, s.x[i], s.r[i], pose, shifts[k], contacts);
    }
  }

  MeshContactResolver resolver_;  // the rules; each thread works with a copy
  std::vector<MeshContactResolver> resolvers_;
  std::vector<ContactList> parts_;
  std::vector<Eigen::Isometry3d> mesh_poses_;  // mesh frame to world, this step
  std::vector<Eigen::Isometry3d> to_mesh_;     // world to mesh frame
  std::vector<WorldPlane> planes_;
  double max_radius_ = 0.0;
  CellGrid spheres_;
  std::vector<int> cell_of_;
  std::vector<std::uint32_t> fill_;
  std::vector<CellGrid> facet_grids_;
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<Grid>(args); }

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version, PluginKind::detector, "grid",
      "uniform cell grid for sphere pairs (rebuilt each step) and a static facet grid per mesh in the mesh's frame; "
      "O(n). Verlet lists come with the speed work",
      mesh_contact_param_specs(), &create, nullptr, false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
