#include <millsim/verlet_detector.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>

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

void join_found_pairs(int n, const std::vector<std::vector<std::pair<int, int>>>& found, int threads,
                      CandidateTable& table, std::vector<std::uint32_t>& fill) {
  table.begin.assign(static_cast<std::size_t>(n) + 1, 0);
  std::size_t total = 0;
  for (int t = 0; t < threads; ++t) {
    total += found[t].size();
    for (const auto& p : found[t]) ++table.begin[p.first + 1];
  }
  for (int i = 0; i < n; ++i) table.begin[i + 1] += table.begin[i];
  table.items.resize(total);
  table.image.clear();
  fill.assign(table.begin.begin(), table.begin.end() - 1);
  for (int t = 0; t < threads; ++t)
    for (const auto& p : found[t]) table.items[fill[p.first]++] = p.second;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) std::sort(table.items.begin() + table.begin[i], table.items.begin() + table.begin[i + 1]);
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
  const bool list_all = !listed_;
  if (list_all) list_all_facets(scene);
  const bool pairs_due = list_all || find_expired(scene, threads);
  if (pairs_due) {
    list_pairs(scene, threads, pairs_);
    keep_headroom(pairs_.items);
    x_listed_ = scene.spheres.x;
  }
  for (std::size_t m = 0; m < scene.meshes.size(); ++m)
    if (!expired_all_[m].empty()) list_facet_rows(scene, static_cast<int>(m), expired_all_[m], threads);
  listed_ = true;
  if (pairs_due || work_begin_.size() != static_cast<std::size_t>(threads) + 1) balance_work(n, threads);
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
  periodic_axis_in_mesh_.clear();
  for (const Mesh& mesh : scene.meshes) {
    mesh_poses_.push_back(mesh.motion.pose(scene.time));
    to_mesh_.push_back(mesh_poses_.back().inverse());
    // the periodic axis's unit vector in the mesh's frame (zero without periodicity)
    periodic_axis_in_mesh_.push_back(scene.periodic.enabled() ? Vec3(to_mesh_.back().linear() * Vec3::Unit(scene.periodic.axis))
                                                              : Vec3::Zero());
  }
  planes_.clear();
  for (const Plane& plane : scene.planes) planes_.push_back(world_plane(plane, scene.time));
}

/// Which candidates have expired, in one pass over the spheres. Pairs: two spheres may close the
/// skin between them once their displacements since the listing add up to it; all pairs are
/// listed again when the two largest do. Facets do
/// not move in their mesh's frame: a sphere can reach a facet it was not listed with only after
/// moving a whole skin in that frame, so each sphere's facets are listed again on their own, when
/// that sphere (or its periodic image, which turns with the mesh as the axis does) has moved so
/// far, or has moved a skin along the periodic axis (which decides its images; a wrap across the
/// period counts as such a move). A turning liner moves the cascading balls through its frame
/// quickly and leaves the rest of the charge nearly at rest there. Returns whether the pairs have
/// expired.
bool VerletDetector::find_expired(const Scene& scene, int threads) {
  const Spheres& s = scene.spheres;
  const int n = static_cast<int>(s.size());
  const std::size_t meshes = scene.meshes.size();
  const int axis = scene.periodic.enabled() ? scene.periodic.axis : -1;
  const double period = scene.periodic.enabled() ? scene.periodic.length() : 0.0;
  const double skin2 = skin_ * skin_;
  // every list cleared here, not only by its thread: a team smaller than asked for (OMP_DYNAMIC,
  // a thread limit) leaves the lists of the threads it lacks empty, not those of an earlier step
  expired_.resize(std::max<std::size_t>(expired_.size(), static_cast<std::size_t>(threads)));
  for (int t = 0; t < threads; ++t) {
    expired_[t].resize(meshes);
    for (auto& list : expired_[t]) list.clear();
  }
  farthest_.assign(2 * static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), count = omp_get_num_threads();
    const int low = equal_range_begin(n, t, count), high = equal_range_begin(n, t + 1, count);
    // the loops read through local pointers: a push_back below could otherwise, for all the
    // compiler knows, have moved any member's array, which it would then reload every sphere
    const Vec3* const x = s.x.data();
    const Vec3* const x_listed = x_listed_.data();
    double first2 = 0.0, second2 = 0.0;  // the two largest squared displacements of this thread's spheres
    for (int i = low; i < high; ++i) {
      Vec3 d = x[i] - x_listed[i];
      d += minimum_image(scene.periodic, d);
      const double moved2 = d.squaredNorm();
      if (moved2 > second2) {
        second2 = std::min(first2, moved2);
        first2 = std::max(first2, moved2);
      }
    }
    farthest_[2 * t] = first2;
    farthest_[2 * t + 1] = second2;
    for (std::size_t m = 0; m < meshes; ++m) {
      std::vector<int>& expired = expired_[t][m];
      const FacetRows& rows = facets_[m];
      const Vec3* const q_listed = rows.q_listed.data();
      const Vec3* const axis_listed = rows.axis_listed.data();
      const double* const periodic_listed = rows.periodic_listed.data();
      const Eigen::Isometry3d to = to_mesh_[m];
      const Vec3 axis_now = periodic_axis_in_mesh_[m];
      for (int i = low; i < high; ++i) {
        const double moved2 = (to * x[i] - q_listed[i]).squaredNorm();
        bool far = moved2 > skin2;
        if (axis >= 0) {
          const double turn2 = (axis_now - axis_listed[i]).squaredNorm();
          if (turn2 > 0.0) far = std::sqrt(moved2) + period * std::sqrt(turn2) > skin_;
          far = far || std::abs(x[i][axis] - periodic_listed[i]) > skin_;
        }
        if (far) expired.push_back(i);
      }
      keep_headroom(expired);
    }
  }
  expired_all_.resize(meshes);
  for (std::size_t m = 0; m < meshes; ++m) {  // in thread order: ascending
    expired_all_[m].clear();
    for (int t = 0; t < threads; ++t) expired_all_[m].insert(expired_all_[m].end(), expired_[t][m].begin(), expired_[t][m].end());
    keep_headroom(expired_all_[m]);
  }
  // a pair closes the skin between them only once the two spheres have moved a skin together:
  // no pair can have before the two that moved farthest have
  std::sort(farthest_.begin(), farthest_.end(), std::greater<>());
  return std::sqrt(farthest_[0]) + std::sqrt(farthest_[1]) > skin_;
}

/// Every sphere's facets anew (at the start and after the spheres were reordered): rows in
/// sphere order, the slots packed.
void VerletDetector::list_all_facets(const Scene& scene) {
  const Spheres& s = scene.spheres;
  const int n = static_cast<int>(s.size());
  const std::size_t meshes = scene.meshes.size();
  facets_.resize(meshes);
  expired_all_.resize(meshes);
  for (std::size_t m = 0; m < meshes; ++m) {
    FacetRows& rows = facets_[m];
    for (auto* column : {&rows.begin, &rows.count, &rows.capacity}) column->assign(s.size(), 0);
    rows.items.clear();
    rows.image.clear();
    rows.clearance.clear();
    rows.dead = 0;
    rows.q_listed.resize(s.size());
    rows.axis_listed.resize(s.size());
    rows.periodic_listed.resize(s.size());
    expired_all_[m].resize(s.size());
    for (int i = 0; i < n; ++i) expired_all_[m][i] = i;
  }
}

/// Lists the facet rows of `spheres` (ascending) on mesh m: each thread lists an equal share
/// into its part, with each entry's clearance (a facet cannot touch the sphere before the sphere
/// has moved that far in the mesh's frame, so the per-step test skips it until then: most listed
/// facets lie beside the one a sphere touches), then the rows are placed in sphere order.
void VerletDetector::list_facet_rows(const Scene& scene, int m, const std::vector<int>& spheres, int threads) {
  const Spheres& s = scene.spheres;
  const Mesh& mesh = scene.meshes[m];
  FacetRows& rows = facets_[m];
  const Eigen::Isometry3d to = to_mesh_[m];
  const int listed = static_cast<int>(spheres.size());
  const int axis = scene.periodic.enabled() ? scene.periodic.axis : 0;
  const int workers = listed >= 256 ? threads : 1;
  if (static_cast<int>(facet_parts_.size()) < workers) {
    facet_parts_.resize(workers);
    part_gaps_.resize(workers);
  }
#pragma omp parallel for schedule(static, 1) num_threads(workers)
  for (int t = 0; t < workers; ++t) {
    CandidatePart& part = facet_parts_[t];
    std::vector<double>& gaps = part_gaps_[t];
    part.clear();
    gaps.clear();
    for (int k = equal_range_begin(listed, t, workers); k < equal_range_begin(listed, t + 1, workers); ++k) {
      const int i = spheres[k];
      const std::size_t first = part.items.size();
      const Vec3 q_own = to * s.x[i];
      part.count.push_back(facets_near(scene, m, i, q_own, part));
      for (std::size_t e = first; e < part.items.size(); ++e) {
        const Vec3 q = image_in_mesh(scene, m, i, part.image[e], q_own);
        const auto& tri = mesh.triangles[part.items[e]];
        const ClosestPoint c = closest_point_on_triangle(q, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
        gaps.push_back((c.point - q).norm() - s.r[i]);
      }
      rows.q_listed[i] = q_own;
      rows.axis_listed[i] = periodic_axis_in_mesh_[m];
      rows.periodic_listed[i] = s.x[i][axis];
    }
    keep_headroom(part.items);
    keep_headroom(part.image);
    keep_headroom(gaps);
  }
  for (int t = 0; t < workers; ++t) {
    std::size_t from = 0;
    const CandidatePart& part = facet_parts_[t];
    int k = equal_range_begin(listed, t, workers);
    for (const int count : part.count) {
      place_facet_row(rows, spheres[k++], t, from, static_cast<std::uint32_t>(count));
      from += static_cast<std::size_t>(count);
    }
  }
  keep_headroom(rows.items);
  keep_headroom(rows.image);
  keep_headroom(rows.clearance);
  if (rows.dead > rows.items.size() / 2) pack_facet_rows(rows);
  facet_rows_listed_ += listed;
}

namespace {

/// A row's slot: room to grow by a quarter, and by two facets (a sphere coming near the liner).
std::uint32_t slot_for(std::uint32_t count) { return count + count / 4 + 2; }

}  // namespace

/// Sphere i's new row, entries [from, from + count) of thread t's part: in its slot if it fits,
/// else in a new slot at the end.
void VerletDetector::place_facet_row(FacetRows& rows, int i, int t, std::size_t from, std::uint32_t count) {
  if (count > rows.capacity[i]) {
    rows.dead += rows.capacity[i];
    rows.begin[i] = static_cast<std::uint32_t>(rows.items.size());
    rows.capacity[i] = slot_for(count);
    const std::size_t size = rows.items.size() + rows.capacity[i];
    rows.items.resize(size);
    rows.image.resize(size);
    rows.clearance.resize(size);
  }
  const CandidatePart& part = facet_parts_[t];
  const auto at = static_cast<std::ptrdiff_t>(rows.begin[i]);
  const auto first = static_cast<std::ptrdiff_t>(from), last = first + static_cast<std::ptrdiff_t>(count);
  std::copy(part.items.begin() + first, part.items.begin() + last, rows.items.begin() + at);
  std::copy(part.image.begin() + first, part.image.begin() + last, rows.image.begin() + at);
  std::copy(part_gaps_[t].begin() + first, part_gaps_[t].begin() + last, rows.clearance.begin() + at);
  rows.count[i] = count;
}

/// The rows again in sphere order, each in a fresh slot, without the dead slots (into buffers
/// kept from the last packing: no allocation once the sizes settle).
void VerletDetector::pack_facet_rows(FacetRows& rows) {
  const std::size_t n = rows.count.size();
  std::size_t size = 0;
  for (std::size_t i = 0; i < n; ++i) size += slot_for(rows.count[i]);
  pack_items_.resize(size);
  pack_image_.resize(size);
  pack_clearance_.resize(size);
  std::uint32_t at = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t from = rows.begin[i], count = rows.count[i];
    std::copy_n(rows.items.begin() + from, count, pack_items_.begin() + at);
    std::copy_n(rows.image.begin() + from, count, pack_image_.begin() + at);
    std::copy_n(rows.clearance.begin() + from, count, pack_clearance_.begin() + at);
    rows.begin[i] = at;
    rows.capacity[i] = slot_for(count);
    at += rows.capacity[i];
  }
  rows.items.swap(pack_items_);
  rows.image.swap(pack_image_);
  rows.clearance.swap(pack_clearance_);
  keep_headroom(rows.items);
  keep_headroom(rows.image);
  keep_headroom(rows.clearance);
  rows.dead = 0;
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
  work_begin_.assign(static_cast<std::size_t>(threads) + 1, n);
  work_begin_[0] = 0;
  if (threads == 1) return;
  // candidates of spheres [0, i), plus one per sphere for planes; a facet test costs more
  work_before_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    double w = static_cast<double>(pairs_.begin[i + 1] - pairs_.begin[i]) + 1.0;
    for (const FacetRows& f : facets_) w += 4.0 * f.count[i];
    work_before_[i + 1] = work_before_[i] + w;
  }
  const double total = work_before_[n];
  int i = 0;
  for (int t = 1; t < threads; ++t) {
    while (i < n && work_before_[i] < total * (static_cast<double>(t) / threads + share_shift_[t])) ++i;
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
  const FacetRows& rows = facets_[m];
  const std::uint32_t begin = rows.begin[i], end = begin + rows.count[i];
  if (begin == end) return;
  const Mesh& mesh = scene.meshes[m];
  const Spheres& s = scene.spheres;
  // How far the sphere has moved in the mesh's frame since its listing; an image has moved as
  // much plus the turn of its periodic shift in that frame (none when the mesh turns about the
  // periodic axis, as a mill does). The margin covers the rounding of the clearances.
  const Vec3 q_own = to_mesh_[m] * s.x[i];  // the sphere comes into the mesh's frame
  const Vec3 own_move = q_own - rows.q_listed[i];
  const Vec3 shift_turn = scene.periodic.enabled() ? Vec3(scene.periodic.length() * (periodic_axis_in_mesh_[m] - rows.axis_listed[i]))
                                                   : Vec3::Zero();
  const double margin = 1e-9 * s.r[i];
  // entries come grouped by image: one resolver pass per image
  for (std::uint32_t k = begin; k < end;) {
    const std::int8_t code = rows.image[k];
    const Vec3 shift = image_shift(scene.periodic, code);
    const Vec3 q = image_in_mesh(scene, m, i, code, q_own);
    const double moved = (code == 0 ? own_move : Vec3(own_move + code * shift_turn)).norm() + margin;
    resolver.begin();
    for (; k < end && rows.image[k] == code; ++k)
      if (rows.clearance[k] < moved) offer_facet(mesh, rows.items[k], q, s.r[i], resolver);
    if (!resolver.empty()) resolver.emit(mesh, m, i, q, s.x[i], s.r[i], mesh_poses_[m], shift, contacts);
  }
}

}  // namespace millsim
