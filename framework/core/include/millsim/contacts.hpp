#pragma once
/// The contact list: one row per contact, columns for identity, geometry, results and history.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace millsim {

enum class ContactKind : std::uint8_t { sphere_sphere = 0, sphere_facet = 1, sphere_plane = 2 };

/// A pass over more contacts than this runs on every thread, a smaller one on one (starting a
/// parallel region and its barrier cost a few microseconds; 2,048 contacts take the law some
/// hundred). An industrial slice has some 5,000 contacts: every pass of its step is threaded.
inline constexpr std::int64_t parallel_contacts = 2048;
MILLSIM_API const char* to_string(ContactKind kind);

/// Contacts of one step. A detector fills identity and geometry; the kernel carries history over
/// from the previous step; a contact law fills the results. Body a is always a sphere; body b is
/// a sphere, a facet of mesh `body`, or plane `b`; for a sphere pair, a is the sphere with the
/// smaller id (Spheres::id).
///
/// Sign conventions (docs/physics.md#contact-laws): `normal` points from a to b, `overlap` > 0, `point` is the
/// middle of the overlap, `force` acts on b (a gets -force).
class MILLSIM_API ContactList {
 public:
  // identity
  std::vector<int> a;
  std::vector<int> b;
  std::vector<int> body;  ///< mesh index for facet contacts, -1 otherwise
  std::vector<ContactKind> kind;
  // geometry
  std::vector<Vec3> normal;
  std::vector<double> overlap;
  std::vector<Vec3> point;
  std::vector<Vec3> shift;  ///< periodic image shift added to body b's position
  std::vector<std::uint8_t> is_new;
  // results of the contact law
  std::vector<Vec3> force;
  std::vector<Vec3> torque_a;
  std::vector<Vec3> torque_b;
  // energy terms of docs/physics.md#power-and-energy-bookkeeping, filled by the law only when StepContext::needs.energy is set (W)
  std::vector<double> power_normal;      ///< cn v_n^2 while the normal force is not clamped
  std::vector<double> power_tangential;  ///< F_t . v_t while not sliding (the kernel rebooks it after the kick
                                         ///< with the velocity at the forces' time)
  std::vector<double> power_sliding;     ///< F_t . v_t while sliding (likewise)
  std::vector<double> power_clamp;       ///< spring energy released while the normal force is clamped to 0
  std::vector<std::uint8_t> sliding;     ///< 1 if the Coulomb limit was reached this step
  // contact kinematics, filled by the law when some plugin needs them (with_kinematics): at the
  // velocities the forces were computed with - the spheres' half-step v(t - dt/2) and w(t - dt/2),
  // a boundary's velocity at t - so that F . v reproduces the law's own power terms
  bool with_kinematics = false;          ///< set by the kernel from Needs::contact_kinematics
  std::vector<double> normal_velocity;   ///< v_n = n . v_c, > 0 while approaching (v_c: a relative to b at the point, spin included)
  std::vector<Vec3> tangential_velocity; ///< v_t = v_c - v_n n
  std::vector<double> normal_damper;     ///< cn v_n, the normal damper's force before the no-attraction clamp
  std::vector<Vec3> tangential_damper;   ///< ct v_t, the tangential damper's force before the Coulomb limit (0 without friction)
  std::vector<std::uint8_t> clamped;     ///< 1 if the normal force was clamped to 0 (the damper would pull)
  // facets a facet contact involves, with the share of the contact each gets (wear splitting):
  // contact k owns share_facet / share_weight entries [share_begin[k], share_end(k)); listed only
  // when with_facet_shares (the kernel sets it from Needs::facet_shares; none otherwise)
  bool with_facet_shares = true;
  std::vector<std::uint32_t> share_begin;
  std::vector<int> share_facet;
  std::vector<double> share_weight;

  /// How sphere-facet contacts keep their identity from step to step (the detector sets it):
  /// per mesh (docs/mills.md#mill-geometry: a sphere sliding across facets keeps one contact, matched to the previous
  /// contact of the same sphere and mesh with the closest normal, if within identity_cos) or per
  /// facet (YADE: a new contact on every facet).
  bool facet_identity_per_mesh = true;
  double identity_cos = 0.98480775301220802;  ///< cos(10 degrees)

  std::size_t size() const { return a.size(); }
  std::size_t share_end(std::size_t k) const {
    return k + 1 < share_begin.size() ? share_begin[k + 1] : share_facet.size();
  }
  /// Adds a facet share to the contact added last.
  void add_share(int facet, double weight) {
    share_facet.push_back(facet);
    share_weight.push_back(weight);
  }
  /// Removes every contact but keeps capacity and history column names. Result and history
  /// columns keep their length until prepare_results() and carry_history_from() size them: a
  /// cleared vector grown again would be zero-filled, serially, and then written once more.
  void clear();
  /// Reserves spare capacity in every column when little is left, so that a contact count
  /// fluctuating around a capacity does not reallocate step after step.
  void keep_headroom();
  /// Appends a contact's identity and geometry (detectors); results and history are sized by
  /// prepare_results() and carry_history_from().
  void add(ContactKind contact_kind, int sphere, int other, int mesh, const Vec3& n, double dx,
           const Vec3& contact_point, const Vec3& image_shift = Vec3::Zero());

  /// Sizes the result columns (force, torques, powers, sliding; the kinematics columns when
  /// with_kinematics) and history to the contacts, zeroed; the kernel calls it once detection is
  /// done, before the law.
  void prepare_results();

  /// Appends every contact of `other` (identity, geometry, shares).
  /// Detectors fill one list per thread and append them in a fixed order.
  void append(const ContactList& other);
  /// The same for `count` lists in a row, copied in parallel (detectors' per-thread parts).
  void append_parts(const ContactList* parts, int count);

  /// History columns, owned here and carried across steps by the kernel (a law registers them).
  int add_history_column(const std::string& name);
  int history_column(const std::string& name) const;  ///< -1 if absent
  const std::vector<std::string>& history_names() const { return history_names_; }
  std::vector<double>& history(int column) { return history_[column]; }
  const std::vector<double>& history(int column) const { return history_[column]; }

  /// After the kernel reordered the spheres (old index i is now new_index[i]): the contacts name
  /// the same spheres by their new indices. Orientation and history are unchanged (a pair's a is
  /// the sphere of the smaller id, which reordering keeps).
  void renumber_spheres(const std::vector<std::uint32_t>& new_index);

  /// Copies history from `previous` for every contact present in both (same kind and bodies);
  /// contacts not found in `previous` are marked new with zero history. `scratch` is reused.
  void carry_history_from(const ContactList& previous, std::vector<std::uint32_t>& scratch);

 private:
  /// Identity keys, one per contact, computed by carry_history_from() (and then reused when this
  /// list is the previous one): 64-bit packed when the indices fit, so that matching compares one
  /// integer instead of four fields.
  bool compute_keys() const;  ///< false when some index does not fit the packed layout
  std::uint64_t packed_key(std::size_t k, bool& fits) const;
  void carry_history_by_fields(const ContactList& previous, std::vector<std::uint32_t>& scratch);
  template <class CurAt, class OldAt>
  void carry_packed(const ContactList& previous, CurAt cur_at, OldAt old_at);
  mutable std::vector<std::uint64_t> keys_;
  mutable bool keys_sorted_ = false;  ///< keys_ ascending (set with them)
  std::vector<std::int64_t> match_;   ///< carry: each contact's predecessor, -1 if new
  std::vector<std::uint32_t> order_;  ///< carry: the contacts in key order, when the list is not
  std::vector<const double*> source_columns_;
  std::vector<double*> target_columns_;
  std::vector<std::string> history_names_;
  std::vector<std::vector<double>> history_;
};

}  // namespace millsim
