#include <millsim/verlet_detector.hpp>

#include <omp.h>

#include <algorithm>

namespace millsim {

int image_codes(const Periodicity& periodic, const Vec3& x, double reach, std::int8_t out[2]) {
  out[0] = 0;
  Vec3 shifts[2];
  const int count = boundary_images(periodic, x, reach, shifts);
  if (count == 2) out[1] = shifts[1][periodic.axis] > 0.0 ? 1 : -1;
  return count;
}

Vec3 image_shift(const Periodicity& periodic, std::int8_t code) {
  Vec3 shift = Vec3::Zero();
  if (code != 0) shift[periodic.axis] = code * periodic.length();
  return shift;
}

int equal_range_begin(int n, int t, int threads) { return static_cast<int>(static_cast<long long>(n) * t / threads); }

void join_candidate_parts(int n, const std::vector<CandidatePart>& parts, int threads, CandidateTable& table) {
  table.begin.assign(static_cast<std::size_t>(n) + 1, 0);
  table.items.clear();
  table.image.clear();
  int i = 0;
  for (int t = 0; t < threads; ++t) {
    const CandidatePart& part = parts[t];
    table.items.insert(table.items.end(), part.items.begin(), part.items.end());
    table.image.insert(table.image.end(), part.image.begin(), part.image.end());
    for (int count : part.count) {
      table.begin[i + 1] = table.begin[i] + static_cast<std::uint32_t>(count);
      ++i;
    }
  }
}

ParamSpecs VerletDetector::verlet_param_specs() {
  ParamSpecs specs = mesh_contact_param_specs();
  specs.push_back(ParamSpec::number("skin", "m",
                                    "Verlet skin: candidates within this distance beyond touching are listed; 0 lists "
                                    "every step (default: a quarter of the largest radius)")
                      .with_default("null")
                      .non_negative());
  specs.push_back(ParamSpec::integer("reorder_every",
                                     "steps between reorderings of the spheres by position (cache locality, compact "
                                     "thread regions); 0 never (default: 1000 from 4096 spheres up, else 0)")
                      .with_default("null")
                      .non_negative());
  return specs;
}

VerletDetector::VerletDetector(const PluginArgs& args) : resolver_(mesh_contact_rules(args.params)) {
  const auto& r = args.scene.spheres.r;
  max_radius_ = r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
  skin_ = args.params.has("skin") ? args.params.number("skin") : 0.25 * max_radius_;
  // below some 4096 spheres the data stay in cache and one thread does the work: nothing to gain
  reorder_every_ = args.params.has("reorder_every") ? args.params.integer("reorder_every")
                   : r.size() >= 4096                 ? 1000
                                                      : 0;
}

void VerletDetector::spheres_reordered(const std::vector<std::uint32_t>& /*new_index*/) {
  listed_ = false;  // every list is by index: list again
}

void VerletDetector::detect(const Scene& scene, ContactList& contacts) {
  set_contact_identity(contacts, resolver_.rules());
  const int n = static_cast<int>(scene.spheres.size());
  if (n == 0) return;
  update_frames(scene);
  const int threads = n >= 4096 ? omp_get_max_threads() : 1;
  if (static_cast<int>(parts_.size()) < threads) {
    parts_.resize(threads);
    resolvers_.resize(threads, resolver_);
  }
  const Relist relist = listed_ ? what_to_relist(scene) : Relist::all;
  if (relist != Relist::none) list_candidates(scene, threads, relist == Relist::all);
  if (work_begin_.size() != static_cast<std::size_t>(threads) + 1) balance_work(n, threads);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    const double start = omp_get_wtime();
    ContactList& part = parts_[t];
    part.clear();
    part.with_facet_shares = contacts.with_facet_shares;
    for (int i = work_begin_[t]; i < work_begin_[t + 1]; ++i) contacts_of(scene, i, resolvers_[t], part);
    test_seconds_[t] += omp_get_wtime() - start;
  }
  if (threads > 1 && ++timed_steps_ == 32) rebalance_by_time(n, threads);
  contacts.append_parts(parts_.data(), threads);
}

void VerletDetector::update_frames(const Scene& scene) {
  mesh_poses_.clear();
  to_mesh_.clear();
  for (const Mesh& mesh : scene.meshes) {
    mesh_poses_.push_back(mesh.motion.pose(scene.time));
    to_mesh_.push_back(mesh_poses_.back().inverse());
  }
  planes_.clear();
  for (const Plane& plane : scene.planes) planes_.push_back(world_plane(plane, scene.time));
}

/// Pairs: two spheres may close the skin once each has moved half of it. Facets do not move in
/// their mesh's frame: a sphere closes the skin to an unlisted facet only after moving a whole
/// skin in that frame - which a turning liner makes every sphere do, so facets alone are listed
/// again far more often than pairs.
VerletDetector::Relist VerletDetector::what_to_relist(const Scene& scene) const {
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

void VerletDetector::list_candidates(const Scene& scene, int threads, bool with_pairs) {
  const Spheres& s = scene.spheres;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  if (with_pairs) {
    list_pairs(scene, threads, pairs_);
    keep_headroom(pairs_.items);
    x_listed_ = s.x;
  }
  const std::size_t meshes = scene.meshes.size();
  q_listed_.resize(meshes);
  facets_.resize(meshes);
  facet_clearance_.resize(meshes);
  for (std::size_t m = 0; m < meshes; ++m) {
    std::vector<Vec3>& q = q_listed_[m];
    q.resize(s.size());
    const Eigen::Isometry3d to = to_mesh_[m];
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) q[i] = to * s.x[i];
    list_facets(scene, static_cast<int>(m), q, threads, facets_[m]);
    keep_headroom(facets_[m].items);
    keep_headroom(facets_[m].image);
    measure_facet_clearances(scene, static_cast<int>(m), threads);
  }
  balance_work(static_cast<int>(n), threads);
  listed_ = true;
}

/// Each listed facet's clearance (distance from the sphere's listed image, less its radius): a
/// facet cannot touch the sphere before the sphere has moved that far in the mesh's frame, so the
/// per-step test skips it until then. Most listed facets lie beside the one a sphere touches, in
/// the skin, and are skipped for much of the time between listings.
void VerletDetector::measure_facet_clearances(const Scene& scene, int m, int threads) {
  const CandidateTable& table = facets_[m];
  const Mesh& mesh = scene.meshes[m];
  const Spheres& s = scene.spheres;
  std::vector<double>& clearance = facet_clearance_[m];
  clearance.resize(table.items.size());
  keep_headroom(clearance);
  const std::int64_t n = static_cast<std::int64_t>(s.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i)
    for (std::uint32_t k = table.begin[i]; k < table.begin[i + 1]; ++k) {
      const Vec3 q = image_in_mesh(scene, m, static_cast<int>(i), table.image[k], q_listed_[m][i]);
      const auto& t = mesh.triangles[table.items[k]];
      const ClosestPoint c = closest_point_on_triangle(q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
      clearance[k] = (c.point - q).norm() - s.r[i];
    }
}

/// Sphere ranges of equal work for the per-step tests: a charge lies in the lower part of a mill,
/// so equal counts of spheres would give one thread most of the candidates. The contact list is
/// the same for any split (ranges are appended in sphere order), which lets measured times
/// correct the split (rebalance_by_time).
void VerletDetector::balance_work(int n, int threads) {
  if (share_shift_.size() != static_cast<std::size_t>(threads) + 1) {
    share_shift_.assign(static_cast<std::size_t>(threads) + 1, 0.0);
    test_seconds_.assign(static_cast<std::size_t>(threads), 0.0);
    timed_steps_ = 0;
  }
  auto work_before = [&](int i) {  // candidates of spheres [0, i), plus one per sphere for planes
    double w = static_cast<double>(pairs_.begin[i]) + i;
    for (const CandidateTable& f : facets_) w += 4.0 * f.begin[i];  // a facet test costs more
    return w;
  };
  const double total = work_before(n);
  work_begin_.assign(static_cast<std::size_t>(threads) + 1, n);
  work_begin_[0] = 0;
  int i = 0;
  for (int t = 1; t < threads; ++t) {
    while (i < n && work_before(i) < total * (static_cast<double>(t) / threads + share_shift_[t])) ++i;
    work_begin_[t] = i;
  }
}

/// The work estimate above is only an estimate (a facet test costs more or less as the clearances
/// skip more or fewer facets; a touching pair costs more than a passing one): every 32 steps the
/// measured times move each boundary towards the faster thread, by half the relative
/// difference. The contacts are the same wherever the boundaries lie.
void VerletDetector::rebalance_by_time(int n, int threads) {
  for (int t = 1; t < threads; ++t) {
    const double before = test_seconds_[t - 1], after = test_seconds_[t];
    if (before + after > 0.0) share_shift_[t] -= 0.5 * (before - after) / (before + after) / threads;
    share_shift_[t] = std::clamp(share_shift_[t], -0.5 / threads, 0.5 / threads);
  }
  std::fill(test_seconds_.begin(), test_seconds_.end(), 0.0);
  timed_steps_ = 0;
  balance_work(n, threads);
}

void VerletDetector::contacts_of(const Scene& scene, int i, MeshContactResolver& resolver, ContactList& contacts) const {
  for (std::uint32_t k = pairs_.begin[i]; k < pairs_.begin[i + 1]; ++k)
    add_sphere_pair_contact(scene, i, pairs_.items[k], contacts);
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) facet_contacts_of(scene, static_cast<int>(m), i, resolver, contacts);
  for (std::size_t p = 0; p < scene.planes.size(); ++p) add_plane_contact(scene, static_cast<int>(p), planes_[p], i, contacts);
}

void VerletDetector::facet_contacts_of(const Scene& scene, int m, int i, MeshContactResolver& resolver,
                                       ContactList& contacts) const {
  const CandidateTable& table = facets_[m];
  const std::uint32_t begin = table.begin[i], end = table.begin[i + 1];
  if (begin == end) return;
  const Mesh& mesh = scene.meshes[m];
  const Spheres& s = scene.spheres;
  const std::vector<double>& clearance = facet_clearance_[m];
  // How far the sphere has moved in the mesh's frame since the listing (its images alike: a
  // periodic shift is fixed in the world frame, and so turns with the mesh only as it did at the
  // listing if the mesh keeps its orientation - images are tested without this bound). The
  // margin covers the rounding of the clearances.
  const Vec3 q_own = to_mesh_[m] * s.x[i];  // the sphere comes into the mesh's frame
  const double moved = (q_own - q_listed_[m][i]).norm() + 1e-9 * s.r[i];
  // entries come grouped by image: one resolver pass per image
  for (std::uint32_t k = begin; k < end;) {
    const std::int8_t code = table.image[k];
    const Vec3 shift = image_shift(scene.periodic, code);
    const Vec3 q = image_in_mesh(scene, m, i, code, q_own);
    resolver.begin();
    for (; k < end && table.image[k] == code; ++k)
      if (code != 0 || clearance[k] < moved) offer_facet(mesh, table.items[k], q, s.r[i], resolver);
    if (!resolver.empty()) resolver.emit(mesh, m, i, q, s.x[i], s.r[i], mesh_poses_[m], shift, contacts);
  }
}

}  // namespace millsim
