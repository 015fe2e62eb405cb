#pragma once
/// The Verlet-list machinery collision detectors share: candidates (sphere pairs within a skin,
/// and per mesh the facets within a skin in the mesh's own frame) are listed again only when
/// spheres have moved far enough - all pairs when the two spheres that moved farthest have moved
/// a skin together, a sphere's facets when that sphere has moved a skin in the mesh's frame - and each step
/// tests only the candidates, threads over sphere ranges of equal work, with a contact list that
/// is the same for any thread count. A detector plugin derives from it and says how candidates
/// are found.
#include <millsim/detection.hpp>
#include <millsim/export.hpp>
#include <millsim/plugin.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace millsim {

/// Candidate pairs per sphere in compressed rows: sphere i's partners are items[begin[i], begin[i + 1])
/// (`image` unused).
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

/// One thread's candidates for a contiguous range of spheres: a count per sphere, then the items;
/// for facets, `image` gives each entry's periodic image (0, +1 or -1 period along the periodic
/// axis), entries of one image together, image 0 first.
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

/// The pairs (row, partner) that threads 0, 1, ... found, each pair once, as a table of ascending
/// partners per row; `fill` is scratch.
MILLSIM_API void join_found_pairs(int n, const std::vector<std::vector<std::pair<int, int>>>& found, int threads,
                                  CandidateTable& table, std::vector<std::uint32_t>& fill);

/// The periodic images of a sphere within `reach` of a periodic end: code 0, and +1 or -1.
MILLSIM_API int image_codes(const Periodicity& periodic, const Vec3& x, double reach, std::int8_t out[2]);
/// Shift of an image code.
MILLSIM_API Vec3 image_shift(const Periodicity& periodic, std::int8_t code);
/// Sphere ranges [begin[t], begin[t + 1]) of `threads` equal parts of n.
MILLSIM_API int equal_range_begin(int n, int t, int threads);

/// One mesh's candidate facets, a row per sphere that is listed again on its own: sphere i's
/// entries are items[begin[i], begin[i] + count[i]) (image and clearance alike), in a slot of
/// `capacity[i]` entries. A row that outgrows its slot moves to the end of the arrays; the
/// slots are packed again when dead ones outweigh the live.
struct MILLSIM_API FacetRows {
  std::vector<std::uint32_t> begin, count, capacity;
  std::vector<int> items;
  std::vector<std::int8_t> image;
  std::vector<double> clearance;  ///< gap at the sphere's listing (m): distance less the radius
  std::vector<Vec3> q_listed;     ///< the sphere's centre in the mesh's frame at its listing
  std::vector<Vec3> axis_listed;  ///< the periodic axis in the mesh's frame at its listing
  std::vector<double> periodic_listed;  ///< the sphere's world coordinate along the periodic axis then
  std::size_t dead = 0;  ///< entries in slots no row uses
};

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
  /// How many sphere rows of facet candidates were listed since the start (each sphere is
  /// listed again on its own, when it has moved a skin in the mesh's frame): for tests and benchmarks.
  std::int64_t facet_rows_listed() const { return facet_rows_listed_; }

 protected:
  /// Lists every pair i < j with |x_j - x_i| < r_i + r_j + skin (nearest periodic image) into
  /// `pairs` (partners of each sphere ascending), using up to `threads` threads.
  virtual void list_pairs(const Scene& scene, int threads, CandidateTable& pairs) = 0;
  /// Appends to `part` (items and image) every facet of mesh m whose closest point lies within
  /// r_i + skin of sphere i's centre or of a periodic image of it (image_codes() with that reach),
  /// grouped by image (code 0 first), facets ascending within each; `q` is the centre in the
  /// mesh's frame now (image_in_mesh() gives an image's). Returns how many it appended. Called
  /// for one sphere at a time, from several threads at once: it must only read the detector.
  virtual int facets_near(const Scene& scene, int m, int i, const Vec3& q, CandidatePart& part) const = 0;
  /// The world-to-mesh transform of mesh m this step.
  const Eigen::Isometry3d& to_mesh(int m) const { return to_mesh_[m]; }
  /// Sphere i's periodic image `code` in mesh m's frame, given q, the sphere's own centre there.
  Vec3 image_in_mesh(const Scene& scene, int m, int i, std::int8_t code, const Vec3& q) const {
    return code == 0 ? q : Vec3(to_mesh_[m] * (scene.spheres.x[i] + image_shift(scene.periodic, code)));
  }

 private:
  void update_frames(const Scene& scene);
  bool find_expired(const Scene& scene, int threads);
  void list_all_facets(const Scene& scene);
  void list_facet_rows(const Scene& scene, int m, const std::vector<int>& spheres, int threads);
  void place_facet_row(FacetRows& rows, int i, int t, std::size_t from, std::uint32_t count);
  void pack_facet_rows(FacetRows& rows);
  void balance_work(int n, int threads);
  void rebalance_by_time(int n, int threads);
  void contacts_of(const Scene& scene, int i, MeshContactResolver& resolver, ContactList& contacts) const;
  void facet_contacts_of(const Scene& scene, int m, int i, MeshContactResolver& resolver, ContactList& contacts) const;

  MeshContactResolver resolver_;  // the rules; each thread works with a copy
  std::vector<MeshContactResolver> resolvers_;
  std::vector<ContactList> parts_;
  std::vector<Eigen::Isometry3d> mesh_poses_;  // mesh frame to world, this step
  std::vector<Eigen::Isometry3d> to_mesh_;     // world to mesh frame
  std::vector<Vec3> periodic_axis_in_mesh_;    // per mesh, this step (zero without periodicity)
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
  std::vector<Vec3> x_listed_;       // positions at the last pair listing
  std::vector<FacetRows> facets_;    // per mesh
  std::vector<std::vector<std::vector<int>>> expired_;  // per thread, per mesh: spheres to list again
  std::vector<std::vector<int>> expired_all_;           // per mesh, ascending
  std::vector<double> farthest_;                        // per thread: its two largest squared displacements
  std::vector<CandidatePart> facet_parts_;              // per thread: rows being listed
  std::vector<std::vector<double>> part_gaps_;           // per thread: the clearances of its part's entries
  std::vector<int> pack_items_;                          // pack_facet_rows' buffers, swapped with a mesh's
  std::vector<std::int8_t> pack_image_;
  std::vector<double> pack_clearance_;
  std::vector<double> work_before_;                      // balance_work: estimated work of spheres [0, i)
  std::int64_t facet_rows_listed_ = 0;
};

}  // namespace millsim
