#include <millsim/contacts.hpp>

#include <boost/iterator/counting_iterator.hpp>
#include <omp.h>

#include <algorithm>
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
  if (!with_kinematics) return;
  for (auto* column : {&normal_velocity, &normal_damper}) column->reserve(want);
  for (auto* column : {&tangential_velocity, &tangential_damper}) column->reserve(want);
  clamped.reserve(want);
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
  if (with_kinematics) {  // the law writes every row
    normal_velocity.resize(n);
    tangential_velocity.resize(n);
    normal_damper.resize(n);
    tangential_damper.resize(n);
    clamped.resize(n);
  }
  const std::int64_t count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (count > parallel_contacts)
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
#pragma omp parallel for schedule(static, 1) if (count > 1 && static_cast<std::int64_t>(n) > parallel_contacts)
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
#pragma omp parallel reduction(min : fits, sorted) if (n > parallel_contacts)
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

namespace {

/// Matches the current contacts at key-order positions [first, last) of one sphere with one mesh
/// (identity per mesh) to the previous contacts at positions [old_first, old_last) of the same
/// sphere and mesh: each takes the previous contact with the closest normal, if within
/// `identity_cos`, and no previous contact passes its history to two current ones (at a kinked
/// corner two new contacts can both be near one old normal): pairs are taken closest first.
template <class CurAt, class OldAt>
MILLSIM_HOT_INLINE void match_facet_run(const ContactList& current, const ContactList& previous, double identity_cos,
                                        std::int64_t first, std::int64_t last, std::size_t old_first,
                                        std::size_t old_last, CurAt cur_at, OldAt old_at, std::int64_t* match_of) {
  if (last - first == 1) {  // the usual case: one contact per sphere and mesh
    const std::size_t i = cur_at(first);
    std::int64_t match = -1;
    double best = identity_cos;
    for (std::size_t it = old_first; it < old_last; ++it) {
      const double alignment = current.normal[i].dot(previous.normal[old_at(it)]);
      if (alignment >= best) {
        best = alignment;
        match = old_at(it);
      }
    }
    match_of[i] = match;
    return;
  }
  for (std::int64_t q = first; q < last; ++q) match_of[cur_at(q)] = -1;
  auto taken = [&](std::int64_t old) {
    for (std::int64_t q = first; q < last; ++q)
      if (match_of[cur_at(q)] == old) return true;
    return false;
  };
  for (std::int64_t round = first; round < last; ++round) {
    double best = identity_cos;
    std::int64_t best_current = -1, best_old = -1;
    for (std::int64_t q = first; q < last; ++q) {
      const std::size_t i = cur_at(q);
      if (match_of[i] >= 0) continue;
      for (std::size_t it = old_first; it < old_last; ++it) {
        const std::int64_t old = old_at(it);
        const double alignment = current.normal[i].dot(previous.normal[old]);
        if ((alignment > best || (best_current < 0 && alignment >= best)) && !taken(old)) {
          best = alignment;
          best_current = static_cast<std::int64_t>(i);
          best_old = old;
        }
      }
    }
    if (best_current < 0) return;
    match_of[best_current] = best_old;
  }
}

/// `index` = 0 .. n - 1 sorted by `less`, ties in index order (as a stable sort would leave them,
/// without its buffer).
template <class Less>
void sort_positions(std::size_t n, Less less, std::vector<std::uint32_t>& index) {
  index.resize(n);
  for (std::uint32_t i = 0; i < index.size(); ++i) index[i] = i;
  std::sort(index.begin(), index.end(),
            [&](std::uint32_t i, std::uint32_t j) { return less(i, j) || (!less(j, i) && i < j); });
}

}  // namespace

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
  // Both lists are walked in key order: detectors that list contacts sphere by sphere produce
  // them in that order already; otherwise a sorted index stands in.
  auto sorted_index = [](const std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& index) {
    sort_positions(keys.size(), [&](std::uint32_t i, std::uint32_t j) { return keys[i] < keys[j]; }, index);
  };
  auto identity = [](std::size_t p) { return static_cast<std::uint32_t>(p); };
  if (!keys_sorted_) sorted_index(keys_, order_);
  if (!previous.keys_sorted_) sorted_index(previous.keys_, scratch);
  auto in_order = [this](std::size_t p) { return order_[p]; };
  auto old_in_order = [&scratch](std::size_t p) { return scratch[p]; };
  if (keys_sorted_ && previous.keys_sorted_) carry_packed(previous, identity, identity);
  else if (keys_sorted_) carry_packed(previous, identity, old_in_order);
  else if (previous.keys_sorted_) carry_packed(previous, in_order, identity);
  else carry_packed(previous, in_order, old_in_order);
}

/// The packed-key carry; `cur_at(p)` and `old_at(p)` are the current and previous contacts
/// p-th in key order. A merge walk finds each contact's predecessors in O(1), in chunks of fixed
/// size that threads take independently (each starts with a binary search); a run of equal keys
/// belongs whole to the chunk where it starts, so that no row is matched by two threads.
template <class CurAt, class OldAt>
void ContactList::carry_packed(const ContactList& previous, CurAt cur_at, OldAt old_at) {
  const std::vector<std::uint64_t>& old_keys = previous.keys_;
  const std::size_t old_count = old_keys.size();
  // over positions in key order (counting iterators: clang 14 with libstdc++ 12, the checking
  // build's, cannot use iota_view in the ranges algorithms)
  auto first_not_below = [&](std::uint64_t wanted) {
    return *std::partition_point(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(old_count),
                                 [&](std::size_t p) { return old_keys[old_at(p)] < wanted; });
  };
  const std::int64_t n = static_cast<std::int64_t>(size());
  constexpr std::int64_t chunk = 512;  // small enough to share a slice's 5,000 contacts evenly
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
  const std::uint64_t* const key = keys_.data();
#pragma omp parallel for schedule(static) if (n > parallel_contacts)
  for (std::int64_t c = 0; c < chunks; ++c) {
    std::int64_t begin = c * chunk, end = std::min(n, (c + 1) * chunk);
    while (begin > 0 && begin < end && key[cur_at(begin)] == key[cur_at(begin - 1)]) ++begin;
    if (begin >= end) continue;  // the whole chunk continues a run an earlier chunk owns
    while (end < n && key[cur_at(end)] == key[cur_at(end - 1)]) ++end;
    std::size_t at = first_not_below(key[cur_at(begin)]);
    for (std::int64_t p = begin; p < end;) {
      const std::size_t i = cur_at(p);
      const std::uint64_t wanted = key[i];
      while (at < old_count && old_keys[old_at(at)] < wanted) ++at;
      if (per_mesh && kind[i] == ContactKind::sphere_facet) {
        std::size_t old_end = at;
        while (old_end < old_count && old_keys[old_at(old_end)] == wanted) ++old_end;
        std::int64_t run_end = p + 1;
        while (run_end < end && key[cur_at(run_end)] == wanted) ++run_end;
        match_facet_run(*this, previous, identity_cos, p, run_end, at, old_end, cur_at, old_at, match_of);
        p = run_end;
      } else {
        match_of[i] = at < old_count && old_keys[old_at(at)] == wanted ? static_cast<std::int64_t>(old_at(at)) : -1;
        ++p;
      }
    }
    for (std::int64_t p = begin; p < end; ++p) is_new[cur_at(p)] = match_of[cur_at(p)] < 0;
    // then column by column: the walk above stores bytes, which would make the compiler reload
    // every column's address for every row
    for (std::size_t h = 0; h < columns; ++h) {
      const double* const source = from[h];
      double* const target = to[h];
      for (std::int64_t p = begin; p < end; ++p) {
        const std::size_t i = cur_at(p);
        target[i] = match_of[i] < 0 ? 0.0 : source[match_of[i]];
      }
    }
  }
}

/// The carry for lists whose indices do not fit the packed keys (rare: serial, by field tuples).
void ContactList::carry_history_by_fields(const ContactList& previous, std::vector<std::uint32_t>& scratch) {
  const bool per_mesh = facet_identity_per_mesh;
  auto key = [per_mesh](const ContactList& list, std::uint32_t i) {
    const bool by_mesh = per_mesh && list.kind[i] == ContactKind::sphere_facet;
    return std::make_tuple(list.a[i], list.kind[i], list.body[i], by_mesh ? 0 : list.b[i]);
  };
  auto sorted_index = [&](const ContactList& list, std::vector<std::uint32_t>& index) {
    sort_positions(list.size(), [&](std::uint32_t i, std::uint32_t j) { return key(list, i) < key(list, j); }, index);
  };
  sorted_index(previous, scratch);
  sorted_index(*this, order_);
  auto cur_at = [this](std::size_t p) { return order_[p]; };
  auto old_at = [&scratch](std::size_t p) { return scratch[p]; };
  const std::int64_t n = static_cast<std::int64_t>(size());
  match_.resize(size());
  std::size_t at = 0;
  for (std::int64_t p = 0; p < n;) {
    const std::uint32_t i = cur_at(p);
    const auto wanted = key(*this, i);
    while (at < scratch.size() && key(previous, old_at(at)) < wanted) ++at;
    std::size_t old_end = at;
    while (old_end < scratch.size() && key(previous, old_at(old_end)) == wanted) ++old_end;
    std::int64_t run_end = p + 1;
    if (per_mesh && kind[i] == ContactKind::sphere_facet) {
      while (run_end < n && key(*this, cur_at(run_end)) == wanted) ++run_end;
      match_facet_run(*this, previous, identity_cos, p, run_end, at, old_end, cur_at, old_at, match_.data());
    } else {
      match_[i] = at < old_end ? static_cast<std::int64_t>(old_at(at)) : -1;
    }
    p = run_end;
  }
  for (std::int64_t i = 0; i < n; ++i) {
    is_new[i] = match_[i] < 0;
    for (std::size_t h = 0; h < history_.size(); ++h) history_[h][i] = match_[i] < 0 ? 0.0 : previous.history_[h][match_[i]];
  }
}

}  // namespace millsim
