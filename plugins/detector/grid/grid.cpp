// Detector `grid`: Verlet lists whose sphere pairs are listed through a uniform cell grid
// (counting sort, rebuilt at each listing, no allocation once running), and whose facets are
// listed through a static facet grid per mesh in the mesh's own frame, built once, queried with
// sphere centres brought into that frame.
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>
#include <millsim/verlet_detector.hpp>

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

class Grid final : public VerletDetector {
 public:
  explicit Grid(const PluginArgs& args) : VerletDetector(args) {
    for (const Mesh& mesh : args.scene.meshes) build_facet_grid(mesh);
  }

 protected:
  /// Each pair of neighbouring cells is swept once (a sphere's own cell and the 13 cells after
  /// it), which tests half the candidates that sweeping all 27 cells around every sphere would;
  /// the pairs found then go to the rows of their smaller-id spheres. A periodic axis of fewer
  /// than three cells wraps a cell onto its own neighbours: there every sphere sweeps all of them.
  void list_pairs(const Scene& scene, int threads, CandidateTable& pairs) override {
    bin_spheres(scene);
    const int axis = scene.periodic.enabled() ? scene.periodic.axis : -1;
    if (axis >= 0 && spheres_.dims[axis] < 3) list_pairs_each_way(scene, threads, pairs);
    else list_pairs_half_way(scene, threads, pairs);
  }

  void list_pairs_each_way(const Scene& scene, int threads, CandidateTable& pairs) {
    const Spheres& s = scene.spheres;
    const int n = static_cast<int>(s.size());
    parts_.resize(std::max<std::size_t>(parts_.size(), threads));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      CandidatePart& part = parts_[t];
      part.clear();
      std::array<int, 27> cells{};
      for (int i = equal_range_begin(n, t, threads); i < equal_range_begin(n, t + 1, threads); ++i) {
        const int count = neighbour_cells(scene, spheres_.coordinates(s.x[i]), cells);
        std::size_t candidates = 0;
        for (int k = 0; k < count; ++k) candidates += spheres_.start[cells[k] + 1] - spheres_.start[cells[k]];
        // every candidate is written and kept only if it qualifies: about half fail the id order
        // and most of the rest the distance, at random - a branch per candidate would be mispredicted
        const std::size_t before = part.items.size();
        part.items.resize(before + candidates);
        int* const out = part.items.data() + before;
        std::size_t kept = 0;
        for (int k = 0; k < count; ++k)
          for (std::uint32_t q = spheres_.start[cells[k]]; q < spheres_.start[cells[k] + 1]; ++q) {
            const int j = spheres_.items[q];
            Vec3 d = s.x[j] - s.x[i];
            d += minimum_image(scene.periodic, d);
            const double reach = s.r[i] + s.r[j] + skin();
            out[kept] = j;
            kept += static_cast<std::size_t>(pair_first(s, i, j) & (d.squaredNorm() < reach * reach));
          }
        part.items.resize(before + kept);
        std::sort(out, out + kept);
        part.count.push_back(static_cast<int>(kept));
      }
      keep_headroom(part.items);
    }
    join_candidate_parts(n, parts_, threads, pairs);
  }


  void list_pairs_half_way(const Scene& scene, int threads, CandidateTable& pairs) {
    const Spheres& s = scene.spheres;
    const int n = static_cast<int>(s.size());
    found_.resize(std::max<std::size_t>(found_.size(), threads));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      std::vector<std::pair<int, int>>& found = found_[t];  // (row, partner)
      found.clear();
      std::array<int, 13> cells{};
      for (int i = equal_range_begin(n, t, threads); i < equal_range_begin(n, t + 1, threads); ++i) {
        const int count = forward_cells(scene, spheres_.coordinates(s.x[i]), cells);
        const int own = cell_of_[i];
        std::size_t candidates = spheres_.start[own + 1] - spheres_.start[own];
        for (int k = 0; k < count; ++k) candidates += spheres_.start[cells[k] + 1] - spheres_.start[cells[k]];
        // every candidate is written and kept only if it qualifies (most fail the distance, at
        // random: a branch per candidate would be mispredicted)
        const std::size_t before = found.size();
        found.resize(before + candidates);
        std::pair<int, int>* const out = found.data() + before;
        std::size_t kept = 0;
        auto offer = [&](int j, bool wanted) {
          Vec3 d = s.x[j] - s.x[i];
          d += minimum_image(scene.periodic, d);
          const double reach = s.r[i] + s.r[j] + skin();
          const bool first = pair_first(s, i, j);
          out[kept] = {first ? i : j, first ? j : i};
          kept += static_cast<std::size_t>(wanted & (d.squaredNorm() < reach * reach));
        };
        for (std::uint32_t q = spheres_.start[own]; q < spheres_.start[own + 1]; ++q) offer(spheres_.items[q], spheres_.items[q] > i);
        for (int k = 0; k < count; ++k)
          for (std::uint32_t q = spheres_.start[cells[k]]; q < spheres_.start[cells[k] + 1]; ++q) offer(spheres_.items[q], true);
        found.resize(before + kept);
      }
      keep_headroom(found);
    }
    join_found_pairs(n, found_, threads, pairs, fill_);
  }

 private:
  void build_facet_grid(const Mesh& mesh) {
    CellGrid grid;
    const double reach = std::max(max_radius() + skin(), 1e-12);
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
    const double size = 2.0 * max_radius() + skin();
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

  /// The flat index of the cell at offset (dx, dy, dz) from cell c (wrapping along a periodic
  /// axis), or -1 outside the grid.
  int cell_at(const Scene& scene, const Eigen::Vector3i& c, int dx, int dy, int dz) const {
    Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
    for (int d = 0; d < 3; ++d) {
      if (scene.periodic.axis == d) n[d] = (n[d] + spheres_.dims[d]) % spheres_.dims[d];
      if (n[d] < 0 || n[d] >= spheres_.dims[d]) return -1;
    }
    return spheres_.flat(n.x(), n.y(), n.z());
  }

  /// The distinct cells around cell c (wrapping along a periodic axis).
  int neighbour_cells(const Scene& scene, const Eigen::Vector3i& c, std::array<int, 27>& out) const {
    int count = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (const int cell = cell_at(scene, c, dx, dy, dz); cell >= 0) out[count++] = cell;
    // a periodic axis of one or two cells wraps onto cells already listed
    if (!scene.periodic.enabled() || spheres_.dims[scene.periodic.axis] >= 3) return count;
    std::sort(out.begin(), out.begin() + count);
    return static_cast<int>(std::unique(out.begin(), out.begin() + count) - out.begin());
  }

  /// The 13 cells after cell c in the half of its neighbourhood that comes later in z, then y,
  /// then x (wrapping along a periodic axis of at least three cells): with c itself, every pair
  /// of neighbouring cells is one cell's and the other's forward neighbour exactly once.
  int forward_cells(const Scene& scene, const Eigen::Vector3i& c, std::array<int, 13>& out) const {
    int count = 0;
    for (int dz = 0; dz <= 1; ++dz)
      for (int dy = dz ? -1 : 0; dy <= 1; ++dy)
        for (int dx = dz || dy ? -1 : 1; dx <= 1; ++dx)
          if (const int cell = cell_at(scene, c, dx, dy, dz); cell >= 0) out[count++] = cell;
    return count;
  }

  /// Appends sphere i's candidate facets of mesh m (centre q in the mesh frame); returns how many.
  int facets_near(const Scene& scene, int m, int i, const Vec3& q, CandidatePart& part) const override {
    const Mesh& mesh = scene.meshes[m];
    const CellGrid& grid = facet_grids_[m];
    const Spheres& s = scene.spheres;
    const double reach = s.r[i] + skin();
    std::int8_t codes[2];
    const int images = image_codes(scene.periodic, s.x[i], reach, codes);
    int count = 0;
    for (int k = 0; k < images; ++k) {
      const Vec3 image = image_in_mesh(scene, m, i, codes[k], q);
      if (!inside(grid, image)) continue;
      const Eigen::Vector3i c = grid.coordinates(image);
      const int cell = grid.flat(c.x(), c.y(), c.z());
      for (std::uint32_t p = grid.start[cell]; p < grid.start[cell + 1]; ++p) {
        const int f = grid.items[p];
        const auto& t = mesh.triangles[f];
        const ClosestPoint cp =
            closest_point_on_triangle(image, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
        if ((cp.point - image).squaredNorm() >= reach * reach) continue;
        part.items.push_back(f);
        part.image.push_back(codes[k]);
        ++count;
      }
    }
    return count;
  }

  static bool inside(const CellGrid& grid, const Vec3& q) {
    for (int d = 0; d < 3; ++d)
      if (q[d] < grid.origin[d] || q[d] > grid.origin[d] + grid.cell[d] * grid.dims[d]) return false;
    return true;
  }

  std::vector<CandidatePart> parts_;
  std::vector<std::vector<std::pair<int, int>>> found_;  // per thread: pairs found, (row, partner)
  CellGrid spheres_;
  std::vector<int> cell_of_;
  std::vector<std::uint32_t> fill_;
  std::vector<CellGrid> facet_grids_;
};

namespace {



const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::detector,
      .name = "grid",
      .summary = "cell grid with Verlet lists (pairs within a skin, listed again when the two spheres that moved farthest "
      "have moved a skin together; a sphere's facets within a skin, listed again when it has moved a skin in the mesh's "
      "frame), and a static facet grid per mesh in the mesh's own frame; O(n), threads over sphere ranges",
      .params = VerletDetector::verlet_param_specs(),
      .create = &make_plugin<Grid>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
