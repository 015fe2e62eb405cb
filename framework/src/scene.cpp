#include <millsim/error.hpp>
#include <millsim/scene.hpp>

#include <algorithm>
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
