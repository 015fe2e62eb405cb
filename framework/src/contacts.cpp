#include <millsim/contacts.hpp>

#include <omp.h>

#include <algorithm>
#include <ranges>
#include <tuple>

namespace millsim {

const char* to_string(ContactKind kind) {
  switch (kind) {
    case ContactKind::sphere_sphere: return "sphere-sphere";
    case ContactKind::sphere_facet: return "sphere-facet";
    case ContactKind::sphere_plane: return "sphere-plane";
  }
  return "?";
}

void ContactList::clear() {
  keys_.clear();
  a.clear();
  b.clear();
  body.clear();
  kind.clear();
  normal.clear();
  overlap.clear();
  point.clear();
  shift.clear();
  is_new.clear();
  share_begin.clear();
  share_facet.clear();
  share_weight.clear();
}

void ContactList::keep_headroom() {
  const std::size_t n = size();
  if (a.capacity() >= n + n / 4 && share_facet.capacity() >= share_facet.size() + share_facet.size() / 4) return;
  const std::size_t want = n + n / 2, shares = share_facet.size() + share_facet.size() / 2;
  for (auto* column : {&a, &b, &body}) column->reserve(want);
  kind.reserve(want);
  for (auto* column : {&normal, &point, &shift, &force, &torque_a, &torque_b}) column->reserve(want);
  for (auto* column : {&overlap, &power_normal, &power_tangential, &power_sliding, &power_clamp}) column->reserve(want);
  is_new.reserve(want);
  sliding.reserve(want);
  share_begin.reserve(want);
  share_facet.reserve(shares);
  share_weight.reserve(shares);
  for (auto& column : history_) column.reserve(want);
}

void ContactList::add(ContactKind contact_kind, int sphere, int other, int mesh, const Vec3& n, double dx,
                      const Vec3& contact_point, const Vec3& image_shift) {
  a.push_back(sphere);
  b.push_back(other);
  body.push_back(mesh);
  kind.push_back(contact_kind);
  normal.push_back(n);
  overlap.push_back(dx);
  point.push_back(contact_point);
  shift.push_back(image_shift);
  is_new.push_back(1);
  share_begin.push_back(static_cast<std::uint32_t>(share_facet.size()));
}

// History columns are only sized: carry_history_from() writes every row.
void ContactList::prepare_results() {
  const std::size_t n = size();
  for (auto* column : {&force, &torque_a, &torque_b}) column->resize(n);
  for (auto* column : {&power_normal, &power_tangential, &power_sliding, &power_clamp}) column->resize(n);
  sliding.resize(n);
  for (auto& column : history_) column.resize(n);
  const std::int64_t count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (count > 8192)
  for (std::int64_t k = 0; k < count; ++k) {
    force[k].setZero();
    torque_a[k].setZero();
    torque_b[k].setZero();
    power_normal[k] = power_tangential[k] = power_sliding[k] = power_clamp[k] = 0.0;
    sliding[k] = 0;
  }
}

void ContactList::append(const ContactList& other) { append_parts(&other, 1); }

void ContactList::append_parts(const ContactList* parts, int count) {
  // Offsets first, then every part copied to its place, in parallel: the result is the same as
  // appending the parts one after the other.
  thread_local std::vector<std::size_t> at_buffer, share_buffer;  // reused: no allocation per step
  at_buffer.assign(static_cast<std::size_t>(count) + 1, size());
  share_buffer.assign(static_cast<std::size_t>(count) + 1, share_facet.size());
  // plain pointers: inside the parallel loop a thread_local name would be each thread's own copy
  std::size_t* const at = at_buffer.data();
  std::size_t* const share_at = share_buffer.data();
  for (int t = 0; t < count; ++t) {
    at[t + 1] = at[t] + parts[t].size();
    share_at[t + 1] = share_at[t] + parts[t].share_facet.size();
  }
  const std::size_t n = at[count], shares = share_at[count];
  for (auto* column : {&a, &b, &body}) column->resize(n);
  kind.resize(n);
  for (auto* column : {&normal, &point, &shift}) column->resize(n);
  overlap.resize(n);
  is_new.resize(n);
  share_begin.resize(n);
  share_facet.resize(shares);
  share_weight.resize(shares);
#pragma omp parallel for schedule(static, 1) if (count > 1 && n > 8192)
  for (int t = 0; t < count; ++t) {
    const ContactList& p = parts[t];
    const auto to = static_cast<std::ptrdiff_t>(at[t]);
    std::copy(p.a.begin(), p.a.end(), a.begin() + to);
    std::copy(p.b.begin(), p.b.end(), b.begin() + to);
    std::copy(p.body.begin(), p.body.end(), body.begin() + to);
    std::copy(p.kind.begin(), p.kind.end(), kind.begin() + to);
    std::copy(p.normal.begin(), p.normal.end(), normal.begin() + to);
    std::copy(p.overlap.begin(), p.overlap.end(), overlap.begin() + to);
    std::copy(p.point.begin(), p.point.end(), point.begin() + to);
    std::copy(p.shift.begin(), p.shift.end(), shift.begin() + to);
    std::copy(p.is_new.begin(), p.is_new.end(), is_new.begin() + to);
    const auto offset = static_cast<std::uint32_t>(share_at[t]);
    for (std::size_t k = 0; k < p.size(); ++k) share_begin[at[t] + k] = p.share_begin[k] + offset;
    std::copy(p.share_facet.begin(), p.share_facet.end(), share_facet.begin() + static_cast<std::ptrdiff_t>(share_at[t]));
    std::copy(p.share_weight.begin(), p.share_weight.end(),
              share_weight.begin() + static_cast<std::ptrdiff_t>(share_at[t]));
  }
}

void ContactList::renumber_spheres(const std::vector<std::uint32_t>& new_index) {
  for (std::size_t k = 0; k < size(); ++k) {
    a[k] = static_cast<int>(new_index[a[k]]);
    if (kind[k] == ContactKind::sphere_sphere) b[k] = static_cast<int>(new_index[b[k]]);
  }
  keys_.clear();  // they were of the old indices
}

int ContactList::add_history_column(const std::string& name) {
  int existing = history_column(name);
  if (existing >= 0) return existing;
  history_names_.push_back(name);
  history_.emplace_back(a.size(), 0.0);
  return static_cast<int>(history_names_.size()) - 1;
}

int ContactList::history_column(const std::string& name) const {
  auto it = std::find(history_names_.begin(), history_names_.end(), name);
  return it == history_names_.end() ? -1 : static_cast<int>(it - history_names_.begin());
}

namespace {

// key layout: sphere a (32 bits) | kind (2 bits) | other (30 bits): the other body is sphere b, or
// the plane, or the mesh (identity per mesh), or mesh and facet (identity per facet: 6 + 24 bits)
constexpr std::uint64_t kind_shift = 30;
constexpr int facet_bits = 24, mesh_bits = 6;

}  // namespace

MILLSIM_HOT_INLINE std::uint64_t ContactList::packed_key(std::size_t k, bool& fits) const {
  std::uint64_t other = static_cast<std::uint64_t>(b[k]);
  if (kind[k] == ContactKind::sphere_facet) {
    if (!facet_identity_per_mesh && (body[k] >= (1 << mesh_bits) || b[k] >= (1 << facet_bits))) fits = false;
    other = facet_identity_per_mesh ? static_cast<std::uint64_t>(body[k])
                                    : (static_cast<std::uint64_t>(body[k]) << facet_bits) | other;
  }
  if (a[k] < 0 || b[k] < 0 || b[k] >= (1 << 30)) fits = false;
  return (static_cast<std::uint64_t>(a[k]) << 32) | (static_cast<std::uint64_t>(kind[k]) << kind_shift) | other;
}

bool ContactList::compute_keys() const {
  const std::int64_t n = static_cast<std::int64_t>(size());
  keys_.resize(size());
  int fits = 1, sorted = 1;
#pragma omp parallel reduction(min : fits, sorted) if (n > 8192)
  {
    // each thread keys its own range and judges its order, the first row against the key before
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
    const std::int64_t low = n * t / threads, high = n * (t + 1) / threads;
    bool key_fits = true;
    std::uint64_t before = low > 0 ? packed_key(static_cast<std::size_t>(low - 1), key_fits) : 0;
    for (std::int64_t k = low; k < high; ++k) {
      keys_[k] = packed_key(static_cast<std::size_t>(k), key_fits);
      if (keys_[k] < before) sorted = 0;
      before = keys_[k];
    }
    if (!key_fits) fits = 0;
  }
  keys_sorted_ = sorted;
  if (!fits) keys_.clear();
  return fits;
}

void ContactList::carry_history_from(const ContactList& previous, std::vector<std::uint32_t>& scratch) {
  for (auto& column : history_) column.resize(size(), 0.0);
  // the previous list's keys were computed when it was the current list, or are computed now
  const bool packed = facet_identity_per_mesh == previous.facet_identity_per_mesh && compute_keys() &&
                      (previous.keys_.size() == previous.size() || previous.compute_keys());
  if (!packed) {
    keys_.clear();
    carry_history_by_fields(previous, scratch);
    return;
  }
  const std::vector<std::uint64_t>& old_keys = previous.keys_;
  // Keys lead with the sphere: detectors that list contacts sphere by sphere produce them in key
  // order; then a merge walk finds each contact's predecessor in O(1), in chunks that threads
  // take independently (each chunk starts with a binary search). Otherwise a sorted index and a
  // binary search per contact.
  if (previous.keys_sorted_) {
    carry_packed(previous, [](std::size_t p) { return static_cast<std::uint32_t>(p); });
    return;
  }
  scratch.resize(previous.size());
  for (std::uint32_t i = 0; i < scratch.size(); ++i) scratch[i] = i;
  // ties in index order, as a stable sort would leave them but without its buffer
  std::sort(scratch.begin(), scratch.end(), [&](std::uint32_t i, std::uint32_t j) {
    return old_keys[i] < old_keys[j] || (old_keys[i] == old_keys[j] && i < j);
  });
  carry_packed(previous, [&scratch](std::size_t p) { return scratch[p]; });
}

/// The packed-key carry; `old_at(p)` is the previous contact p-th in key order.
template <class OldAt>
void ContactList::carry_packed(const ContactList& previous, OldAt old_at) {
  const std::vector<std::uint64_t>& old_keys = previous.keys_;
  const std::size_t old_count = old_keys.size();
  auto first_not_below = [&](std::uint64_t wanted) {  // binary search over positions in key order
    const auto positions = std::views::iota(std::size_t{0}, old_count);
    return *std::ranges::partition_point(positions, [&](std::size_t p) { return old_keys[old_at(p)] < wanted; });
  };
  const std::int64_t n = static_cast<std::int64_t>(size());
  const std::int64_t chunk = keys_sorted_ ? 2048 : 1;
  const std::int64_t chunks = (n + chunk - 1) / chunk;
  const bool per_mesh = facet_identity_per_mesh;
  match_.resize(size());
  source_columns_.clear();
  target_columns_.clear();
  for (std::size_t h = 0; h < history_.size(); ++h) {
    source_columns_.push_back(previous.history_[h].data());
    target_columns_.push_back(history_[h].data());
  }
  const std::size_t columns = history_.size();
  const double* const* const from = source_columns_.data();
  double* const* const to = target_columns_.data();
  std::int64_t* const match_of = match_.data();
#pragma omp parallel for schedule(static) if (n > 8192)
  for (std::int64_t c = 0; c < chunks; ++c) {
    std::size_t at = 0;
    const std::int64_t end = std::min(n, (c + 1) * chunk);
    for (std::int64_t i = c * chunk; i < end; ++i) {
      const std::uint64_t wanted = keys_[i];
      if (i == c * chunk) at = first_not_below(wanted);
      while (at < old_count && old_keys[old_at(at)] < wanted) ++at;
      std::int64_t match = -1;
      if (per_mesh && kind[i] == ContactKind::sphere_facet) {
        double best = identity_cos;  // the previous contact of this sphere and mesh with the closest normal
        for (std::size_t it = at; it < old_count && old_keys[old_at(it)] == wanted; ++it) {
          const double alignment = normal[i].dot(previous.normal[old_at(it)]);
          if (alignment >= best) {
            best = alignment;
            match = old_at(it);
          }
        }
      } else if (at < old_count && old_keys[old_at(at)] == wanted) {
        match = old_at(at);
      }
      is_new[i] = match < 0;
      match_of[i] = match;
    }
    // then column by column: the walk above stores bytes, which would make the compiler reload
    // every column's address for every row
    for (std::size_t h = 0; h < columns; ++h) {
      const double* const source = from[h];
      double* const target = to[h];
      for (std::int64_t i = c * chunk; i < end; ++i) target[i] = match_of[i] < 0 ? 0.0 : source[match_of[i]];
    }
  }
}

void ContactList::carry_history_by_fields(const ContactList& previous, std::vector<std::uint32_t>& scratch) {
  const bool per_mesh = facet_identity_per_mesh;
  // Keys lead with the sphere: detectors that list contacts sphere by sphere (pairs, facets,
  // planes) produce them already in key order, and then no sort is needed.
  auto key = [per_mesh](const ContactList& list, std::uint32_t i) {
    const bool by_mesh = per_mesh && list.kind[i] == ContactKind::sphere_facet;
    return std::make_tuple(list.a[i], list.kind[i], list.body[i], by_mesh ? 0 : list.b[i]);
  };
  scratch.resize(previous.size());
  for (std::uint32_t i = 0; i < scratch.size(); ++i) scratch[i] = i;
  bool sorted = true;
  for (std::uint32_t i = 1; i < scratch.size() && sorted; ++i) sorted = !(key(previous, i) < key(previous, i - 1));
  if (!sorted)  // ties in index order, without a stable sort's buffer
    std::sort(scratch.begin(), scratch.end(), [&](std::uint32_t i, std::uint32_t j) {
      return std::make_pair(key(previous, i), i) < std::make_pair(key(previous, j), j);
    });
  // Both lists are usually in key order (detectors list sphere by sphere): then a merge walk
  // finds each contact's predecessor in O(1), in chunks that threads take independently (each
  // chunk starts with a binary search); otherwise a binary search per contact.
  const std::int64_t n = static_cast<std::int64_t>(size());
  for (auto& column : history_) column.resize(size(), 0.0);
  bool current_sorted = true;
  for (std::int64_t i = 1; i < n && current_sorted; ++i) current_sorted = !(key(*this, i) < key(*this, i - 1));
  const std::int64_t chunk = current_sorted ? 2048 : 1;
  const std::int64_t chunks = (n + chunk - 1) / chunk;
  auto search = [&](const auto& wanted) {
    return std::lower_bound(scratch.begin(), scratch.end(), wanted,
                            [&](std::uint32_t j, const auto& k) { return key(previous, j) < k; });
  };
#pragma omp parallel for schedule(static) if (n > 8192)
  for (std::int64_t c = 0; c < chunks; ++c) {
    auto first_not_below = scratch.begin();
    for (std::int64_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
      const auto wanted = key(*this, static_cast<std::uint32_t>(i));
      auto it = i == c * chunk ? search(wanted) : first_not_below;
      while (it != scratch.end() && key(previous, *it) < wanted) ++it;
      first_not_below = it;
      std::int64_t match = -1;
      if (per_mesh && kind[i] == ContactKind::sphere_facet) {
        double best = identity_cos;  // the previous contact of this sphere and mesh with the closest normal
        for (; it != scratch.end() && key(previous, *it) == wanted; ++it) {
          const double alignment = normal[i].dot(previous.normal[*it]);
          if (alignment >= best) {
            best = alignment;
            match = *it;
          }
        }
      } else if (it != scratch.end() && key(previous, *it) == wanted) {
        match = *it;
      }
      is_new[i] = match < 0;
      for (std::size_t h = 0; h < history_.size(); ++h) history_[h][i] = match < 0 ? 0.0 : previous.history_[h][match];
    }
  }
}

}  // namespace millsim
