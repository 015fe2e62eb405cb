#include <millsim/detection.hpp>
#include <millsim/mesh_contacts.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim {

MeshContactResolver::MeshContactResolver(MeshContactRules rules)
    : rules_(rules), merge_cos_(std::cos(rules.merge_angle * std::numbers::pi / 180.0)) {}

bool MeshContactResolver::has_region(int facet, bool face, bool edge) const {
  for (const auto& c : candidates_) {
    if (c.facet != facet) continue;
    if (face && c.region == TriangleRegion::face) return true;
    if (edge && edge_of(c.region) >= 0) return true;
  }
  return false;
}

void MeshContactResolver::keep(int candidate, const Vec3& q, double r, std::initializer_list<int> facets) {
  const Candidate& c = candidates_[candidate];
  Kept k{candidate, (c.point - q) / c.distance, r - c.distance, static_cast<std::uint32_t>(share_facets_.size()), 0};
  if (shares_)
    for (int f : facets) share_facets_.push_back(f);
  k.share_end = static_cast<std::uint32_t>(share_facets_.size());
  kept_.push_back(k);
}

void MeshContactResolver::keep_vertex(int candidate, int vertex, const Mesh& mesh, const Vec3& q, double r) {
  const Candidate& c = candidates_[candidate];
  Kept k{candidate, (c.point - q) / c.distance, r - c.distance, static_cast<std::uint32_t>(share_facets_.size()), 0};
  if (shares_)
    for (std::uint32_t i = mesh.vertex_facet_begin[vertex]; i < mesh.vertex_facet_begin[vertex + 1]; ++i)
      share_facets_.push_back(mesh.vertex_facets[i]);
  k.share_end = static_cast<std::uint32_t>(share_facets_.size());
  kept_.push_back(k);
}

void MeshContactResolver::emit(const Mesh& mesh, int mesh_index, int sphere, const Vec3& q, const Vec3& centre_world,
                               double r, const Eigen::Isometry3d& pose, const Vec3& image_shift,
                               ContactList& contacts) {
  kept_.clear();
  share_facets_.clear();
  shares_ = contacts.with_facet_shares;
  seen_features_.clear();
  const long long vertex_tag = 1LL << 62;  // features: edges as (v_min, v_max), vertices tagged
  for (int i = 0; i < static_cast<int>(candidates_.size()); ++i) {
    const Candidate& c = candidates_[i];
    if (rules_.mode == MeshContactMode::per_facet || c.region == TriangleRegion::face) {
      keep(i, q, r, {c.facet});
      continue;
    }
    const auto& t = mesh.triangles[c.facet];
    long long feature = 0;
    if (const int e = edge_of(c.region); e >= 0) {
      const int neighbour = mesh.edge_neighbour[c.facet][e];
      if (neighbour >= 0 && has_region(neighbour, true, false)) continue;  // the face contact wins
      const auto [lo, hi] = std::minmax(t[e], t[(e + 1) % 3]);
      feature = static_cast<long long>(lo) * static_cast<long long>(mesh.vertices.size()) + hi;
      if (std::find(seen_features_.begin(), seen_features_.end(), feature) != seen_features_.end()) continue;
      seen_features_.push_back(feature);
      if (neighbour >= 0) keep(i, q, r, {c.facet, neighbour});
      else keep(i, q, r, {c.facet});
      continue;
    }
    const int vertex = t[vertex_of(c.region)];
    bool shadowed = false;  // a face or edge contact on any facet around the vertex
    for (std::uint32_t k = mesh.vertex_facet_begin[vertex]; k < mesh.vertex_facet_begin[vertex + 1] && !shadowed; ++k)
      shadowed = has_region(mesh.vertex_facets[k], true, true);
    if (shadowed) continue;
    feature = vertex_tag + vertex;
    if (std::find(seen_features_.begin(), seen_features_.end(), feature) != seen_features_.end()) continue;
    seen_features_.push_back(feature);
    keep_vertex(i, vertex, mesh, q, r);
  }
  emit_merged(mesh_index, sphere, centre_world, r, pose, image_shift, contacts);
}

void MeshContactResolver::emit_merged(int mesh_index, int sphere, const Vec3& centre_world,
                                      double r, const Eigen::Isometry3d& pose, const Vec3& image_shift,
                                      ContactList& contacts) {
  // Deepest first; each contact joins the first deeper one within the merge angle, if any.
  std::sort(kept_.begin(), kept_.end(), [](const Kept& x, const Kept& y) {
    return x.overlap != y.overlap ? x.overlap > y.overlap : x.candidate < y.candidate;
  });
  const bool merge = rules_.mode == MeshContactMode::unique;
  used_.assign(kept_.size(), 0);
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    if (used_[i]) continue;
    merged_facets_.assign(share_facets_.begin() + kept_[i].share_begin, share_facets_.begin() + kept_[i].share_end);
    for (std::size_t j = i + 1; merge && j < kept_.size(); ++j) {
      if (used_[j] || kept_[i].normal.dot(kept_[j].normal) < merge_cos_) continue;
      used_[j] = 1;
      merged_facets_.insert(merged_facets_.end(), share_facets_.begin() + kept_[j].share_begin,
                            share_facets_.begin() + kept_[j].share_end);
    }
    if (shares_) {
      std::sort(merged_facets_.begin(), merged_facets_.end());
      merged_facets_.erase(std::unique(merged_facets_.begin(), merged_facets_.end()), merged_facets_.end());
    }
    const Candidate& c = candidates_[kept_[i].candidate];
    const Vec3 n = pose.linear() * kept_[i].normal;
    const double overlap = kept_[i].overlap;
    contacts.add(ContactKind::sphere_facet, sphere, c.facet, mesh_index, n, overlap,
                 centre_world + (r - 0.5 * overlap) * n, -image_shift);
    if (!shares_) continue;
    const double weight = 1.0 / static_cast<double>(merged_facets_.size());
    for (int f : merged_facets_) contacts.add_share(f, weight);
  }
}

}  // namespace millsim

namespace millsim {

ParamSpecs mesh_contact_param_specs() {
  return {ParamSpec::choice("mesh_contacts", {"unique", "per_facet"},
                            "unique: docs/mills.md#mill-geometry face/edge/vertex rules, near-coplanar contacts merged, one contact per "
                            "sphere and mesh while it slides across facets; per_facet: one contact per touched facet "
                            "with history reset per facet (YADE's behaviour, for comparisons)")
              .with_default("unique"),
          ParamSpec::number("merge_angle", "deg",
                            "contacts of one sphere and mesh whose normals differ by less are merged (unique mode); "
                            "also the identity angle across facets")
              .with_default("10")
              .non_negative()
              .below(90)};
}

MeshContactRules mesh_contact_rules(const Params& params) {
  MeshContactRules rules;
  rules.mode = params.string("mesh_contacts") == "per_facet" ? MeshContactMode::per_facet : MeshContactMode::unique;
  rules.merge_angle = params.number("merge_angle");
  return rules;
}

void set_contact_identity(ContactList& contacts, const MeshContactRules& rules) {
  contacts.facet_identity_per_mesh = rules.mode == MeshContactMode::unique;
  contacts.identity_cos = std::cos(rules.merge_angle * std::numbers::pi / 180.0);
}

}  // namespace millsim
