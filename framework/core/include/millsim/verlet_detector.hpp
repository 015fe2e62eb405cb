#pragma once
/// The Verlet-list machinery collision detectors share: candidates (sphere pairs within a skin,
/// and per mesh the facets within a skin in the mesh's own frame) are listed again only when a
/// sphere has moved far enough, and each step tests only the candidates, threads over sphere
/// ranges of equal work, with a contact list that is the same for any thread count. A detector
/// plugin derives from it and says how candidates are found.
#include <millsim/detection.hpp>
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace millsim {

/// Candidates per sphere in compressed rows: sphere i's are items[begin[i], begin[i + 1]).
/// For facets, `image` gives each entry's periodic image (0, +1 or -1 period along the
/// periodic axis), entries of one image together, image 0 first.
struct MILLSIM_API CandidateTable {
  std::vector<std::uint32_t> begin;
  std::vector<int> items;
  std::vector<std::int8_t> image;
  void clear(std::size_t spheres) {
    begin.assign(spheres + 1, 0);
    items.clear();
    image.clear();
  }
};

/// One thread's candidates for a contiguous range of spheres: a count per sphere, then the items.
struct MILLSIM_API CandidatePart {
  std::vector<int> count;
  std::vector<int> items;
  std::vector<std::int8_t> image;
  void clear() {
    count.clear();
    items.clear();
    image.clear();
  }
};

/// Joins the parts of threads 0, 1, ... (sphere ranges equal_range_begin) into one table.
MILLSIM_API void join_candidate_parts(int n, const std::vector<CandidatePart>& parts, int threads, CandidateTable& table);

/// The periodic images of a sphere within `reach` of a periodic end: code 0, and +1 or -1.
MILLSIM_API int image_codes(const Periodicity& periodic, const Vec3& x, double reach, std::int8_t out[2]);
/// Shift of an image code.
MILLSIM_API Vec3 image_shift(const Periodicity& periodic, std::int8_t code);
/// Sphere ranges [begin[t], begin[t + 1]) of `threads` equal parts of n.
MILLSIM_API int equal_range_begin(int n, int t, int threads);

class MILLSIM_API VerletDetector : public Detector {
 public:
  /// Reads `skin` (default: a quarter of the largest radius) and the mesh contact rules.
  VerletDetector(const PluginArgs& args);
  void detect(const Scene& scene, ContactList& contacts) override;
  std::int64_t reorder_every() const override { return reorder_every_; }
  void spheres_reordered(const std::vector<std::uint32_t>& new_index) override;
  double skin() const { return skin_; }
  double max_radius() const { return max_radius_; }
  /// The `skin` and `reorder_every` parameters every Verlet detector offers, plus the mesh contact rules.
  static ParamSpecs verlet_param_specs();

 protected:
  /// Lists every pair i < j with |x_j - x_i| < r_i + r_j + skin (nearest periodic image) into
  /// `pairs` (partners of each sphere ascending), using up to `threads` threads.
  virtual void list_pairs(const Scene& scene, int threads, CandidateTable& pairs) = 0;
  /// Lists for mesh m every facet whose closest point lies within r_i + skin of sphere i's
  /// centre (or of a periodic image of it), in mesh frame coordinates `q` (q[i] = to_mesh * x_i),
  /// facets ascending within each image.
  virtual void list_facets(const Scene& scene, int m, const std::vector<Vec3>& q, int threads,
                           CandidateTable& facets) = 0;
  /// The world-to-mesh transform of mesh m this step.
  const Eigen::Isometry3d& to_mesh(int m) const { return to_mesh_[m]; }
  /// Sphere i's periodic image `code` in mesh m's frame, given q, the sphere's own centre there.
  Vec3 image_in_mesh(const Scene& scene, int m, int i, std::int8_t code, const Vec3& q) const {
    return code == 0 ? q : Vec3(to_mesh_[m] * (scene.spheres.x[i] + image_shift(scene.periodic, code)));
  }

  /// The frame of a list_facets(): `near(i, q_i, part)` appends sphere i's candidates to its
  /// thread's part and returns how many; threads take equal sphere ranges; the parts are joined.
  template <class Near>
  void list_facets_per_sphere(const std::vector<Vec3>& q, int threads, CandidateTable& facets, Near near) {
    const int n = static_cast<int>(q.size());
    facet_parts_.resize(std::max<std::size_t>(facet_parts_.size(), static_cast<std::size_t>(threads)));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      CandidatePart& part = facet_parts_[t];
      part.clear();
      for (int i = equal_range_begin(n, t, threads); i < equal_range_begin(n, t + 1, threads); ++i)
        part.count.push_back(near(i, q[i], part));
      keep_headroom(part.items);
      keep_headroom(part.image);
    }
    join_candidate_parts(n, facet_parts_, threads, facets);
  }

 private:
  enum class Relist { none, facets, all };
  void update_frames(const Scene& scene);
  Relist what_to_relist(const Scene& scene) const;
  void list_candidates(const Scene& scene, int threads, bool with_pairs);
  void measure_facet_clearances(const Scene& scene, int m, int threads);
  void balance_work(int n, int threads);
  void rebalance_by_time(int n, int threads);
  void contacts_of(const Scene& scene, int i, MeshContactResolver& resolver, ContactList& contacts) const;
  void facet_contacts_of(const Scene& scene, int m, int i, MeshContactResolver& resolver, ContactList& contacts) const;

  std::vector<CandidatePart> facet_parts_;  // per thread, for list_facets_per_sphere
  MeshContactResolver resolver_;  // the rules; each thread works with a copy
  std::vector<MeshContactResolver> resolvers_;
  std::vector<ContactList> parts_;
  std::vector<Eigen::Isometry3d> mesh_poses_;  // mesh frame to world, this step
  std::vector<Eigen::Isometry3d> to_mesh_;     // world to mesh frame
  std::vector<WorldPlane> planes_;
  double max_radius_ = 0.0;
  double skin_ = 0.0;
  std::int64_t reorder_every_ = 0;
  bool listed_ = false;
  std::vector<int> work_begin_;  // sphere ranges of the threads' per-step tests
  std::vector<double> share_shift_;   // per range boundary: shift of its share of the estimated work
  std::vector<double> test_seconds_;  // per thread: time in the per-step tests since the last rebalancing
  int timed_steps_ = 0;
  CandidateTable pairs_;
  std::vector<CandidateTable> facets_;     // per mesh
  std::vector<std::vector<double>> facet_clearance_;  // per mesh, per entry of facets_: gap at the listing (m)
  std::vector<Vec3> x_listed_;               // positions at the last listing
  std::vector<std::vector<Vec3>> q_listed_;  // and in each mesh's frame
};

}  // namespace millsim
