#pragma once
/// The contact list: one row per contact, columns for identity, geometry, results and history.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace millsim {

enum class ContactKind : std::uint8_t { sphere_sphere = 0, sphere_facet = 1, sphere_plane = 2 };
MILLSIM_API const char* to_string(ContactKind kind);

/// Contacts of one step. A detector fills identity and geometry; the kernel carries history over
/// from the previous step; a contact law fills the results. Body a is always a sphere; body b is
/// a sphere, a facet of mesh `body`, or plane `b`.
///
/// Sign conventions (SPEC 1.1): `normal` points from a to b, `overlap` > 0, `point` is the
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

  std::size_t size() const { return a.size(); }
  /// Removes every contact but keeps capacity and history column names.
  void clear();
  /// Appends a contact's identity and geometry; results and history start at zero.
  void add(ContactKind contact_kind, int sphere, int other, int mesh, const Vec3& n, double dx,
           const Vec3& contact_point, const Vec3& image_shift = Vec3::Zero());

  /// History columns, owned here and carried across steps by the kernel (a law registers them).
  int add_history_column(const std::string& name);
  int history_column(const std::string& name) const;  ///< -1 if absent
  const std::vector<std::string>& history_names() const { return history_names_; }
  std::vector<double>& history(int column) { return history_[column]; }
  const std::vector<double>& history(int column) const { return history_[column]; }

  /// Copies history from `previous` for every contact present in both (same kind and bodies);
  /// contacts not found in `previous` are marked new with zero history. `scratch` is reused.
  void carry_history_from(const ContactList& previous, std::vector<std::uint32_t>& scratch);

 private:
  std::vector<std::string> history_names_;
  std::vector<std::vector<double>> history_;
};

}  // namespace millsim
