// Detector `sweep_and_prune`: Verlet lists whose sphere pairs are found by sweep and prune, as
// YADE's InsertionSortCollider: the spheres' boxes (grown by half the skin) are kept sorted
// along one axis by insertion sort - nearly sorted from one listing to the next, so O(n) - and
// swept, pruning on the other two axes. Facets are static in their mesh's frame: their boxes are
// sorted once along the mesh's best axis, and each sphere's box is swept against them there.
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>
#include <millsim/verlet_detector.hpp>

#include <omp.h>

#include <algorithm>
#include <numeric>

namespace millsim::plugins {

namespace {

/// Facet boxes of one mesh in its frame, sorted by their low end along `axis`.
struct SortedFacets {
  int axis = 0;
  double longest = 0.0;       // largest facet extent along the axis
  std::vector<int> facet;     // facets by ascending low end
  std::vector<double> low;    // their low ends along the axis (for the binary search)
  std::vector<Vec3> box_low, box_high;  // per facet, all axes
};

/// The axis along which the facets are thinnest relative to the mesh: the sweep's pruning is
/// then the sharpest.
int best_axis(const Mesh& mesh) {
  Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300), mean_extent = Vec3::Zero();
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]].cwiseMin(mesh.vertices[t[1]]).cwiseMin(mesh.vertices[t[2]]);
    const Vec3 b = mesh.vertices[t[0]].cwiseMax(mesh.vertices[t[1]]).cwiseMax(mesh.vertices[t[2]]);
    mean_extent += b - a;
    low = low.cwiseMin(a);
    high = high.cwiseMax(b);
  }
  int axis = 0;
  double best = 1e300;
  for (int d = 0; d < 3; ++d) {
    const double relative = mean_extent[d] / std::max(high[d] - low[d], 1e-300);
    if (relative < best) {
      best = relative;
      axis = d;
    }
  }
  return axis;
}

SortedFacets sort_facets(const Mesh& mesh) {
  SortedFacets s;
  s.axis = best_axis(mesh);
  const std::size_t n = mesh.facets();
  s.box_low.resize(n);
  s.box_high.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    const auto& t = mesh.triangles[f];
    s.box_low[f] = mesh.vertices[t[0]].cwiseMin(mesh.vertices[t[1]]).cwiseMin(mesh.vertices[t[2]]);
    s.box_high[f] = mesh.vertices[t[0]].cwiseMax(mesh.vertices[t[1]]).cwiseMax(mesh.vertices[t[2]]);
    s.longest = std::max(s.longest, s.box_high[f][s.axis] - s.box_low[f][s.axis]);
  }
  s.facet.resize(n);
  std::iota(s.facet.begin(), s.facet.end(), 0);
  std::stable_sort(s.facet.begin(), s.facet.end(),
                   [&](int a, int b) { return s.box_low[a][s.axis] < s.box_low[b][s.axis]; });
  for (int f : s.facet) s.low.push_back(s.box_low[f][s.axis]);
  return s;
}

}  // namespace

class SweepAndPrune final : public VerletDetector {
 public:
  explicit SweepAndPrune(const PluginArgs& args) : VerletDetector(args) {
    for (const Mesh& mesh : args.scene.meshes) facets_.push_back(sort_facets(mesh));
  }

 protected:
  void list_pairs(const Scene& scene, int threads, CandidateTable& pairs) override {
    const Spheres& s = scene.spheres;
    const int n = static_cast<int>(s.size());
    if (order_.size() != s.size()) start_order(scene);
    insertion_sort(scene);
    found_.resize(std::max<std::size_t>(found_.size(), threads));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) sweep(scene, equal_range_begin(n, t, threads), equal_range_begin(n, t + 1, threads), found_[t]);
    join_found_pairs(n, found_, threads, pairs, fill_);
  }

  /// The sweep order follows the new indices: still sorted, so the next insertion sort stays O(n).
  void spheres_reordered(const std::vector<std::uint32_t>& new_index) override {
    VerletDetector::spheres_reordered(new_index);
    for (int& i : order_) i = static_cast<int>(new_index[i]);
  }


 private:
  /// The sweep axis: the longest extent of the charge, never the periodic axis (a box sorted
  /// along it would have to wrap around).
  void start_order(const Scene& scene) {
    const Spheres& s = scene.spheres;
    Vec3 low = s.x[0], high = s.x[0];
    for (const Vec3& x : s.x) {
      low = low.cwiseMin(x);
      high = high.cwiseMax(x);
    }
    axis_ = -1;
    for (int d = 0; d < 3; ++d)
      if (d != scene.periodic.axis && (axis_ < 0 || high[d] - low[d] > high[axis_] - low[axis_])) axis_ = d;
    order_.resize(s.size());
    std::iota(order_.begin(), order_.end(), 0);
    low_.resize(s.size());
  }

  /// Insertion sort by the boxes' low ends (index breaks ties: the same order on every run).
  void insertion_sort(const Scene& scene) {
    const Spheres& s = scene.spheres;
    const double half_skin = 0.5 * skin();
    for (std::size_t i = 0; i < s.size(); ++i) low_[i] = s.x[i][axis_] - s.r[i] - half_skin;
    auto before = [&](int a, int b) { return low_[a] < low_[b] || (low_[a] == low_[b] && a < b); };
    for (std::size_t k = 1; k < order_.size(); ++k) {
      const int moving = order_[k];
      std::size_t at = k;
      for (; at > 0 && before(moving, order_[at - 1]); --at) order_[at] = order_[at - 1];
      order_[at] = moving;
    }
  }

  /// Sweeps boxes order_[begin, end) against the boxes that start after each of them.
  void sweep(const Scene& scene, int begin, int end, std::vector<std::pair<int, int>>& found) const {
    const Spheres& s = scene.spheres;
    const double skin_ = skin();
    const int n = static_cast<int>(order_.size());
    found.clear();
    for (int k = begin; k < end; ++k) {
      const int i = order_[k];
      const double high = s.x[i][axis_] + s.r[i] + 0.5 * skin_;
      for (int l = k + 1; l < n && low_[order_[l]] < high; ++l) {
        const int j = order_[l];
        Vec3 d = s.x[j] - s.x[i];
        d += minimum_image(scene.periodic, d);
        const double reach = s.r[i] + s.r[j] + skin_;
        // prune on the other two axes, then the distance itself
        const int e1 = (axis_ + 1) % 3, e2 = (axis_ + 2) % 3;
        if (std::abs(d[e1]) >= reach || std::abs(d[e2]) >= reach || d.squaredNorm() >= reach * reach) continue;
        found.emplace_back(pair_first(s, i, j) ? std::pair(i, j) : std::pair(j, i));
      }
    }
    keep_headroom(found);
  }

  /// Appends sphere i's candidate facets of mesh m (centre q in the mesh frame); returns how many.
  int facets_near(const Scene& scene, int m, int i, const Vec3& q, CandidatePart& part) const override {
    const Mesh& mesh = scene.meshes[m];
    const SortedFacets& sorted = facets_[m];
    const Spheres& s = scene.spheres;
    const double reach = s.r[i] + skin();
    const int a = sorted.axis;
    std::int8_t codes[2];
    const int images = image_codes(scene.periodic, s.x[i], reach, codes);
    int count = 0;
    for (int k = 0; k < images; ++k) {
      const Vec3 image = image_in_mesh(scene, m, i, codes[k], q);
      // boxes that start within [image - reach - longest, image + reach] along the axis
      const auto first = std::lower_bound(sorted.low.begin(), sorted.low.end(), image[a] - reach - sorted.longest);
      const auto last = std::upper_bound(first, sorted.low.end(), image[a] + reach);
      const std::size_t before = part.items.size();
      for (auto it = first; it != last; ++it) {
        const int f = sorted.facet[it - sorted.low.begin()];
        if (((sorted.box_low[f] - image).array() >= reach).any() || ((image - sorted.box_high[f]).array() >= reach).any())
          continue;
        const auto& t = mesh.triangles[f];
        const ClosestPoint cp =
            closest_point_on_triangle(image, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
        if ((cp.point - image).squaredNorm() >= reach * reach) continue;
        part.items.push_back(f);
      }
      // ascending facets within the image, as every detector offers them
      std::sort(part.items.begin() + static_cast<std::ptrdiff_t>(before), part.items.end());
      part.image.resize(part.items.size(), codes[k]);
      count += static_cast<int>(part.items.size() - before);
    }
    return count;
  }

  int axis_ = 0;
  std::vector<int> order_;     // spheres by ascending box low end along axis_
  std::vector<double> low_;    // box low ends, per sphere
  std::vector<std::vector<std::pair<int, int>>> found_;  // per thread
  std::vector<std::uint32_t> fill_;
  std::vector<SortedFacets> facets_;
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::detector,
      .name = "sweep_and_prune",
      .summary = "Verlet lists found by sweep and prune (as YADE's InsertionSortCollider): sphere boxes insertion-sorted along "
      "the charge's longest axis and swept, facet boxes sorted once in each mesh's frame; same contacts as grid",
      .params = VerletDetector::verlet_param_specs(),
      .create = &make_plugin<SweepAndPrune>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
