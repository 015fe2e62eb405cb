#include <millsim/error.hpp>
#include <millsim/scene.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace millsim {

Eigen::Isometry3d Kinematics::pose(double t) const {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.translate(point + velocity * t);
  if (omega != 0.0) transform.rotate(Eigen::AngleAxisd(omega * t, axis));
  transform.translate(-point);
  return transform;
}

Vec3 Kinematics::velocity_at(const Vec3& p, double t) const {
  return velocity + angular_velocity().cross(p - (point + velocity * t));
}

void Spheres::reserve(std::size_t n) {
  for (auto* column : {&x, &v, &w, &f, &torque}) column->reserve(n);
  for (auto* column : {&r, &m, &inertia}) column->reserve(n);
  material.reserve(n);
  id.reserve(n);
}

namespace {

template <class T>
void gather_into(const std::vector<T>& from, const std::vector<std::uint32_t>& order, std::vector<T>& to) {
  to.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) to[k] = from[order[k]];
}

}  // namespace

void Spheres::permute(const std::vector<std::uint32_t>& order, Spheres& scratch) {
  gather_into(x, order, scratch.x);
  gather_into(v, order, scratch.v);
  gather_into(w, order, scratch.w);
  gather_into(f, order, scratch.f);
  gather_into(torque, order, scratch.torque);
  gather_into(r, order, scratch.r);
  gather_into(m, order, scratch.m);
  gather_into(inertia, order, scratch.inertia);
  gather_into(material, order, scratch.material);
  gather_into(id, order, scratch.id);
  std::swap(*this, scratch);
}

namespace {

/// The low 21 bits of v spread to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

void morton_order(const Spheres& s, double cell, std::vector<std::pair<std::uint64_t, std::uint32_t>>& keys,
                  std::vector<std::uint32_t>& order) {
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity());
  for (const Vec3& x : s.x) low = low.cwiseMin(x);
  keys.resize(s.size());
  constexpr double top = (1 << 21) - 1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::uint64_t key = 0;
    for (int d = 0; d < 3; ++d) {
      const double c = std::clamp(std::floor((s.x[i][d] - low[d]) / cell), 0.0, top);
      key |= spread_bits(static_cast<std::uint64_t>(c)) << d;
    }
    keys[i] = {key, static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  order.resize(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) order[k] = keys[k].second;
}

std::vector<std::uint32_t> Spheres::indices_by_id() const {
  std::vector<std::uint32_t> index;
  inverse_permutation(id, index);
  return index;
}

void Spheres::add(const Vec3& position, double radius, double density, int material_index,
                  const Vec3& velocity, const Vec3& angular_velocity) {
  const double mass = 4.0 / 3.0 * std::numbers::pi * density * radius * radius * radius;
  x.push_back(position);
  v.push_back(velocity);
  w.push_back(angular_velocity);
  f.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  r.push_back(radius);
  m.push_back(mass);
  inertia.push_back(0.4 * mass * radius * radius);
  material.push_back(material_index);
  id.push_back(static_cast<int>(id.size()));
}

void Mesh::update_facet_geometry() {
  normal.resize(triangles.size());
  area.resize(triangles.size());
  plate.resize(triangles.size(), -1);
  row.resize(triangles.size(), -1);
  segment.resize(triangles.size(), -1);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= vertices.size())
        throw InputError("mesh '" + name + "': facet " + std::to_string(i) + " refers to vertex " +
                         std::to_string(t[k]) + " of " + std::to_string(vertices.size()));
    const Vec3 cross = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    const double norm = cross.norm();
    if (!(norm > 0.0))
      throw InputError("mesh '" + name + "': facet " + std::to_string(i) + " is degenerate (zero area)");
    normal[i] = cross / norm;
    area[i] = 0.5 * norm;
  }
  update_topology();
}

void Mesh::update_topology() {
  const std::size_t n = triangles.size();
  edge_neighbour.assign(n, Eigen::Vector3i(-1, -1, -1));
  std::map<std::pair<int, int>, std::pair<int, int>> first_owner;  // edge -> (facet, local edge)
  for (std::size_t f = 0; f < n; ++f) {
    for (int e = 0; e < 3; ++e) {
      const int v0 = triangles[f][e], v1 = triangles[f][(e + 1) % 3];
      const auto key = std::minmax(v0, v1);
      auto [it, inserted] = first_owner.emplace(key, std::make_pair(static_cast<int>(f), e));
      if (inserted) continue;
      const auto [other, other_edge] = it->second;
      // neighbours run along a shared edge in opposite directions (a third facet on it, a
      // T-junction, is not compared)
      if (edge_neighbour[other][other_edge] < 0 && triangles[other][other_edge] == v0)
        throw InputError("mesh '" + name + "': facets " + std::to_string(other) + " and " + std::to_string(f) +
                         " run along their shared edge (vertices " + std::to_string(v0) + " and " + std::to_string(v1) +
                         ") in the same direction: the facets are not consistently oriented (all must face the "
                         "spheres' side)");
      edge_neighbour[f][e] = it->second.first;
      edge_neighbour[it->second.first][it->second.second] = static_cast<int>(f);
    }
  }
  vertex_facet_begin.assign(vertices.size() + 1, 0);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++vertex_facet_begin[t[k] + 1];
  for (std::size_t v = 0; v < vertices.size(); ++v) vertex_facet_begin[v + 1] += vertex_facet_begin[v];
  vertex_facets.assign(vertex_facet_begin.back(), -1);
  std::vector<std::uint32_t> fill(vertex_facet_begin.begin(), vertex_facet_begin.end() - 1);
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) vertex_facets[fill[triangles[f][k]]++] = static_cast<int>(f);
}

std::size_t Scene::facet_count() const {
  std::size_t n = 0;
  for (const auto& mesh : meshes) n += mesh.facets();
  return n;
}

int Scene::material_index(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace millsim
