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
    skin_ = args.params.has("skin") ? args.params.number("skin") : 0.25 * max_radius_;
    for (const Mesh& mesh : args.scene.meshes) build_facet_grid(mesh);
  }

  /// Verlet lists: candidate pairs and facets within the skin are listed when some sphere has
  /// moved more than half the skin (in the world or in a mesh's frame) since the last listing;
  /// each step tests only the candidates. Spheres are split into one contiguous range per
  /// thread and the per-thread lists are appended in range order, so the contact list is the
  /// same for any number of threads.
  void detect(const Scene& scene, ContactList& contacts) override {
    set_contact_identity(contacts, resolver_.rules());
    const int n = static_cast<int>(scene.spheres.size());
    if (n == 0) return;
    update_frames(scene);
    const int threads = n >= 4096 ? omp_get_max_threads() : 1;
    if (static_cast<int>(parts_.size()) < threads) {
      parts_.resize(threads);
      resolvers_.resize(threads, resolver_);
      lists_.resize(threads);
    }
    const Relist relist = listed_ ? what_to_relist(scene) : Relist::all;
    if (relist != Relist::none) list_candidates(scene, threads, relist == Relist::all);
    if (work_begin_.size() != static_cast<std::size_t>(threads) + 1) balance_work(n, threads, scene.meshes.size());
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      ContactList& part = parts_[t];
      part.clear();
      for (int i = work_begin_[t]; i < work_begin_[t + 1]; ++i) contacts_of(scene, i, resolvers_[t], part);
    }
    contacts.append_parts(parts_.data(), threads);
  }

 private:
  /// Candidates of a range of spheres, as one thread lists them.
  struct CandidateLists {
    std::vector<int> pair_count, pair_j;                 // per sphere: count; then partners
    std::vector<std::vector<int>> facet_count, facet;    // per mesh
    std::vector<std::vector<std::int8_t>> image;         // per mesh: periodic image of each facet entry
  };

  static int range_begin(int n, int t, int threads) {
    return static_cast<int>(static_cast<long long>(n) * t / threads);
  }

  void update_frames(const Scene& scene) {
    mesh_poses_.clear();
    to_mesh_.clear();
    for (const Mesh& mesh : scene.meshes) {
      mesh_poses_.push_back(mesh.motion.pose(scene.time));
      to_mesh_.push_back(mesh_poses_.back().inverse());
    }
    planes_.clear();
    for (const Plane& plane : scene.planes) planes_.push_back(world_plane(plane, scene.time));
  }

  enum class Relist { none, facets, all };

  /// Pairs: two spheres may close the skin once each has moved half of it. Facets do not move in
  /// their mesh's frame: a sphere closes the skin to an unlisted facet only after moving a whole
  /// skin in that frame - which a turning liner makes every sphere do, so facets alone are
  /// listed again far more often than pairs.
  Relist what_to_relist(const Scene& scene) const {
    const Spheres& s = scene.spheres;
    const double half2 = 0.25 * skin_ * skin_, whole2 = skin_ * skin_;
    const std::int64_t n = static_cast<std::int64_t>(s.size());
    int pairs = 0, facets = 0;
#pragma omp parallel for reduction(max : pairs, facets) schedule(static) if (n > 4096)
    for (std::int64_t i = 0; i < n; ++i) {
      Vec3 d = s.x[i] - x_listed_[i];
      d += minimum_image(scene.periodic, d);
      if (d.squaredNorm() > half2) pairs = 1;
      for (std::size_t m = 0; m < to_mesh_.size(); ++m)
        if ((to_mesh_[m] * s.x[i] - q_listed_[m][i]).squaredNorm() > whole2) facets = 1;
    }
    return pairs ? Relist::all : facets ? Relist::facets : Relist::none;
  }

  void build_facet_grid(const Mesh& mesh) {
    CellGrid grid;
    const double reach = std::max(max_radius_ + skin_, 1e-12);
    Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300);
    for (const Vec3& v : mesh.vertices) {
      low = low.cwiseMin(v);
      high = high.cwiseMax(v);
    }
    low -= Vec3::Constant(reach);
    high += Vec3::Constant(reach);
    shape_grid(grid, low, high, 2.0 * reach, 1u << 22);
    // each facet goes to every cell its box, grown by the reach, overlaps: the cell of a
    // sphere's centre then lists every facet the sphere can touch before the next listing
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
    const double size = 2.0 * max_radius_ + skin_;
    if (scene.periodic.enabled()) {
      low[scene.periodic.axis] = scene.periodic.low;
      high[scene.periodic.axis] = scene.periodic.high;
    }
    const std::size_t max_cells = std::max<std::size_t>(64, 8 * s.size());
    shape_grid(spheres_, low, high, size, max_cells);
    spheres_.start.reserve(max_cells + 1);  // the grid's box changes as spheres move: no allocation
    fill_.reserve(max_cells);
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

  /// Image shift codes of sphere i near the periodic ends: 0, and +1 or -1 (times the period).
  static int image_codes(const Scene& scene, const Vec3& x, double reach, std::int8_t out[2]) {
    out[0] = 0;
    Vec3 shifts[2];
    const int count = boundary_images(scene.periodic, x, reach, shifts);
    if (count == 2) out[1] = shifts[1][scene.periodic.axis] > 0.0 ? 1 : -1;
    return count;
  }

  void list_candidates(const Scene& scene, int threads, bool with_pairs) {
    const Spheres& s = scene.spheres;
    const int n = static_cast<int>(s.size());
    const std::size_t meshes = scene.meshes.size();
    if (with_pairs) bin_spheres(scene);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      CandidateLists& l = lists_[t];
      l.pair_count.clear();
      l.pair_j.clear();
      l.facet_count.resize(meshes);
      l.facet.resize(meshes);
      l.image.resize(meshes);
      for (std::size_t m = 0; m < meshes; ++m) {
        l.facet_count[m].clear();
        l.facet[m].clear();
        l.image[m].clear();
      }
      std::array<int, 27> cells{};
      for (int i = range_begin(n, t, threads); i < range_begin(n, t + 1, threads); ++i) {
        for (std::size_t m = 0; m < meshes; ++m) list_facets(scene, static_cast<int>(m), i, l);
        if (!with_pairs) continue;
        const std::size_t before = l.pair_j.size();
        const int count = neighbour_cells(scene, spheres_.coordinates(s.x[i]), cells);
        for (int k = 0; k < count; ++k)
          for (std::uint32_t q = spheres_.start[cells[k]]; q < spheres_.start[cells[k] + 1]; ++q) {
            const int j = spheres_.items[q];
            if (j <= i) continue;
            Vec3 d = s.x[j] - s.x[i];
            d += minimum_image(scene.periodic, d);
            const double reach = s.r[i] + s.r[j] + skin_;
            if (d.squaredNorm() < reach * reach) l.pair_j.push_back(j);
          }
        std::sort(l.pair_j.begin() + static_cast<std::ptrdiff_t>(before), l.pair_j.end());
        l.pair_count.push_back(static_cast<int>(l.pair_j.size() - before));
      }
    }
    for (int t = 0; t < threads; ++t) {
      CandidateLists& l = lists_[t];
      keep_headroom(l.pair_j);
      for (std::size_t m = 0; m < meshes; ++m) {
        keep_headroom(l.facet[m]);
        keep_headroom(l.image[m]);
      }
    }
    gather_lists(n, threads, meshes, with_pairs);
    balance_work(n, threads, meshes);
    keep_headroom(pair_j_);
    for (std::size_t m = 0; m < meshes; ++m) {
      keep_headroom(facet_[m]);
      keep_headroom(image_[m]);
    }
    if (with_pairs) x_listed_ = s.x;
    q_listed_.resize(meshes);
    for (std::size_t m = 0; m < meshes; ++m) {
      q_listed_[m].resize(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) q_listed_[m][i] = to_mesh_[m] * s.x[i];
    }
    listed_ = true;
  }

  void list_facets(const Scene& scene, int m, int i, CandidateLists& l) const {
    const Mesh& mesh = scene.meshes[m];
    const CellGrid& grid = facet_grids_[m];
    const Spheres& s = scene.spheres;
    const double reach = s.r[i] + skin_;
    std::int8_t codes[2];
    const int images = image_codes(scene, s.x[i], reach, codes);
    int count = 0;
    for (int k = 0; k < images; ++k) {
      Vec3 shift = Vec3::Zero();
      if (codes[k] != 0) shift[scene.periodic.axis] = codes[k] * scene.periodic.length();
      const Vec3 q = to_mesh_[m] * (s.x[i] + shift);
      if (!inside(grid, q)) continue;
      const Eigen::Vector3i c = grid.coordinates(q);
      const int cell = grid.flat(c.x(), c.y(), c.z());
      for (std::uint32_t p = grid.start[cell]; p < grid.start[cell + 1]; ++p) {
        const int f = grid.items[p];
        const auto& t = mesh.triangles[f];
        const ClosestPoint cp = closest_point_on_triangle(q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
        if ((cp.point - q).squaredNorm() >= reach * reach) continue;
        l.facet[m].push_back(f);
        l.image[m].push_back(codes[k]);
        ++count;
      }
    }
    l.facet_count[m].push_back(count);
  }

  static bool inside(const CellGrid& grid, const Vec3& q) {
    for (int d = 0; d < 3; ++d)
      if (q[d] < grid.origin[d] || q[d] > grid.origin[d] + grid.cell[d] * grid.dims[d]) return false;
    return true;
  }

  /// Joins the per-thread lists into per-sphere ranges (CSR), in thread order.
  void gather_lists(int n, int threads, std::size_t meshes, bool with_pairs) {
    if (with_pairs) {
      pair_begin_.assign(static_cast<std::size_t>(n) + 1, 0);
      pair_j_.clear();
    }
    // resized and cleared in place: the buffers keep their capacity from listing to listing
    facet_begin_.resize(meshes);
    facet_.resize(meshes);
    image_.resize(meshes);
    for (std::size_t m = 0; m < meshes; ++m) {
      facet_begin_[m].assign(static_cast<std::size_t>(n) + 1, 0);
      facet_[m].clear();
      image_[m].clear();
    }
    int i = 0;
    for (int t = 0; t < threads; ++t) {
      const CandidateLists& l = lists_[t];
      if (with_pairs) pair_j_.insert(pair_j_.end(), l.pair_j.begin(), l.pair_j.end());
      for (std::size_t m = 0; m < meshes; ++m) {
        facet_[m].insert(facet_[m].end(), l.facet[m].begin(), l.facet[m].end());
        image_[m].insert(image_[m].end(), l.image[m].begin(), l.image[m].end());
      }
      const int spheres = range_begin(n, t + 1, threads) - range_begin(n, t, threads);
      for (int k = 0; k < spheres; ++k, ++i) {
        if (with_pairs) pair_begin_[i + 1] = pair_begin_[i] + l.pair_count[k];
        for (std::size_t m = 0; m < meshes; ++m) facet_begin_[m][i + 1] = facet_begin_[m][i] + l.facet_count[m][k];
      }
    }
  }

  /// Sphere ranges of equal work for the per-step tests: a charge lies in the lower part of a mill,
  /// so equal counts of spheres would give one thread most of the candidates. The contact list
  /// is the same for any split (ranges are appended in sphere order).
  void balance_work(int n, int threads, std::size_t meshes) {
    auto work_before = [&](int i) {  // candidates of spheres [0, i), plus one per sphere for planes
      double w = static_cast<double>(pair_begin_[i]) + i;
      for (std::size_t m = 0; m < meshes; ++m) w += 4.0 * facet_begin_[m][i];  // a facet test costs more
      return w;
    };
    const double total = work_before(n);
    work_begin_.assign(static_cast<std::size_t>(threads) + 1, n);
    work_begin_[0] = 0;
    int i = 0;
    for (int t = 1; t < threads; ++t) {
      while (i < n && work_before(i) < total * t / threads) ++i;
      work_begin_[t] = i;
    }
  }

  void contacts_of(const Scene& scene, int i, MeshContactResolver& resolver, ContactList& contacts) const {
    for (std::uint32_t k = pair_begin_[i]; k < pair_begin_[i + 1]; ++k) add_sphere_pair_contact(scene, i, pair_j_[k], contacts);
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) facet_contacts_of(scene, static_cast<int>(m), i, resolver, contacts);
    for (std::size_t p = 0; p < scene.planes.size(); ++p)
      add_plane_contact(scene, static_cast<int>(p), planes_[p], i, contacts);
  }

  void facet_contacts_of(const Scene& scene, int m, int i, MeshContactResolver& resolver, ContactList& contacts) const {
    const std::uint32_t begin = facet_begin_[m][i], end = facet_begin_[m][i + 1];
    if (begin == end) return;
    const Mesh& mesh = scene.meshes[m];
    const Spheres& s = scene.spheres;
    // entries come grouped by image: one resolver pass per image
    for (std::uint32_t k = begin; k < end;) {
      const std::int8_t code = image_[m][k];
      Vec3 shift = Vec3::Zero();
      if (code != 0) shift[scene.periodic.axis] = code * scene.periodic.length();
      const Vec3 q = to_mesh_[m] * (s.x[i] + shift);  // the sphere comes into the mesh's frame
      resolver.begin();
      for (; k < end && image_[m][k] == code; ++k) offer_facet(mesh, facet_[m][k], q, s.r[i], resolver);
      resolver.emit(mesh, m, i, q, s.x[i], s.r[i], mesh_poses_[m], shift, contacts);
    }
  }

  MeshContactResolver resolver_;  // the rules; each thread works with a copy
  std::vector<MeshContactResolver> resolvers_;
  std::vector<ContactList> parts_;
  std::vector<CandidateLists> lists_;
  std::vector<Eigen::Isometry3d> mesh_poses_;  // mesh frame to world, this step
  std::vector<Eigen::Isometry3d> to_mesh_;     // world to mesh frame
  std::vector<WorldPlane> planes_;
  double max_radius_ = 0.0;
  double skin_ = 0.0;
  bool listed_ = false;
  CellGrid spheres_;
  std::vector<int> cell_of_;
  std::vector<std::uint32_t> fill_;
  std::vector<CellGrid> facet_grids_;
  // Verlet lists: partners j > i of sphere i in pair_j_[pair_begin_[i], pair_begin_[i + 1]),
  // candidate facets of mesh m in facet_[m][facet_begin_[m][i] ...] with their periodic image
  std::vector<int> work_begin_;  // sphere ranges of the threads' per-step tests
  std::vector<std::uint32_t> pair_begin_;
  std::vector<int> pair_j_;
  std::vector<std::vector<std::uint32_t>> facet_begin_;
  std::vector<std::vector<int>> facet_;
  std::vector<std::vector<std::int8_t>> image_;
  std::vector<Vec3> x_listed_;               // positions at the last listing
  std::vector<std::vector<Vec3>> q_listed_;  // and in each mesh's frame
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<Grid>(args); }

ParamSpecs grid_params() {
  ParamSpecs specs = mesh_contact_param_specs();
  specs.push_back(ParamSpec::number("skin", "m",
                                    "Verlet skin: candidates within this distance beyond touching are listed; 0 lists "
                                    "every step (default: a quarter of the largest radius)")
                      .with_default("null")
                      .non_negative());
  return specs;
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version, PluginKind::detector, "grid",
      "cell grid with Verlet lists (pairs and facets within a skin, listed again when a sphere has moved half the "
      "skin), and a static facet grid per mesh in the mesh's own frame; O(n), threads over sphere ranges",
      grid_params(), &create, nullptr, false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
