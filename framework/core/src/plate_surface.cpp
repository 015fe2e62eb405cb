#include <millsim/error.hpp>
#include <millsim/plate_surface.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <string>
#include <tuple>

namespace millsim {

namespace {

using Shift = PlateSurface::Shift;

Shift operator+(const Shift& a, const Shift& b) { return {a.plate + b.plate, a.axial + b.axial}; }
Shift operator-(const Shift& a, const Shift& b) { return {a.plate - b.plate, a.axial - b.axial}; }

struct TwinLink {
  int from, to;
  Shift shift;  // vertices[to] = moved(vertices[from], shift)
};

/// Pairs each vertex of `targets` with the vertex of `sources` that `shift` moves onto it.
void link_twins(const PlateSurface& plate, const std::vector<int>& sources, const std::vector<int>& targets,
                Shift shift, double tolerance, const char* edges, std::vector<TwinLink>& links) {
  if (sources.size() != targets.size())
    throw InputError(std::string("the plate's ") + edges + " do not match: " + std::to_string(sources.size()) + " and " +
                     std::to_string(targets.size()) + " vertices");
  for (int w : targets) {
    const Vec3& target = plate.vertices[static_cast<std::size_t>(w)];
    auto best = sources.end();
    double best_distance = tolerance;
    for (auto it = sources.begin(); it != sources.end(); ++it) {
      const double d = (plate.moved(plate.vertices[static_cast<std::size_t>(*it)], shift) - target).norm();
      if (d <= best_distance) best = it, best_distance = d;
    }
    if (best == sources.end())
      throw InputError(std::string("the plate's ") + edges + " do not match: vertex " + std::to_string(w) +
                       " has no twin on the opposite edge (plates would not tile)");
    for (const TwinLink& l : links)
      if (l.from == *best && l.shift == shift)
        throw InputError(std::string("the plate's ") + edges + " do not match: vertex " + std::to_string(*best) +
                         " is the twin of two vertices");
    links.push_back({*best, w, shift});
  }
}

/// Groups twin vertices into points (a breadth-first walk over the twin links): each vertex's
/// point and where it lies relative to its point's first vertex.
void group_twins(PlateSurface& plate, const std::vector<TwinLink>& links) {
  const int n = static_cast<int>(plate.size());
  std::vector<std::vector<std::pair<int, Shift>>> linked(plate.size());
  for (const TwinLink& l : links) {
    linked[static_cast<std::size_t>(l.from)].push_back({l.to, l.shift});
    linked[static_cast<std::size_t>(l.to)].push_back({l.from, Shift{} - l.shift});
  }
  plate.point.assign(plate.size(), -1);
  plate.offset.assign(plate.size(), Shift{});
  plate.twins.clear();
  for (int start = 0; start < n; ++start) {
    if (plate.point[static_cast<std::size_t>(start)] >= 0) continue;
    const int id = static_cast<int>(plate.twins.size());
    plate.twins.push_back({start});
    plate.point[static_cast<std::size_t>(start)] = id;
    std::deque<int> queue{start};
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop_front();
      for (const auto& [w, shift] : linked[static_cast<std::size_t>(v)]) {
        if (plate.point[static_cast<std::size_t>(w)] >= 0) continue;
        plate.point[static_cast<std::size_t>(w)] = id;
        plate.offset[static_cast<std::size_t>(w)] = plate.offset[static_cast<std::size_t>(v)] + shift;
        plate.twins.back().push_back(w);
        queue.push_back(w);
      }
    }
  }
}

/// Each vertex's 1-ring and the facets round it across plate edges: those of all its twins,
/// moved into its own copy.
void link_rings(PlateSurface& plate) {
  const int n = static_cast<int>(plate.size());
  std::vector<std::vector<int>> own_ring(plate.size()), own_facets(plate.size());
  for (std::size_t f = 0; f < plate.facets(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(plate.triangles[f][k]);
      own_facets[v].push_back(static_cast<int>(f));
      for (int j : {plate.triangles[f][(k + 1) % 3], plate.triangles[f][(k + 2) % 3]})
        if (std::find(own_ring[v].begin(), own_ring[v].end(), j) == own_ring[v].end()) own_ring[v].push_back(j);
    }
  plate.ring.assign(plate.size(), {});
  plate.facets_around.assign(plate.size(), {});
  for (int v = 0; v < n; ++v) {
    const auto sv = static_cast<std::size_t>(v);
    // a physical neighbour is (its point, the copy it lies in relative to that point's reference)
    std::vector<std::tuple<int, int, int>> seen{{plate.point[sv], plate.offset[sv].plate, plate.offset[sv].axial}};
    for (int m : plate.twins[static_cast<std::size_t>(plate.point[sv])]) {
      const Shift to_v = plate.offset[sv] - plate.offset[static_cast<std::size_t>(m)];
      for (int u : own_ring[static_cast<std::size_t>(m)]) {
        const Shift at = plate.offset[static_cast<std::size_t>(u)] + to_v;
        const std::tuple<int, int, int> key{plate.point[static_cast<std::size_t>(u)], at.plate, at.axial};
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
        seen.push_back(key);
        plate.ring[sv].push_back({u, to_v});
      }
      for (int f : own_facets[static_cast<std::size_t>(m)]) plate.facets_around[sv].push_back({f, to_v});
    }
  }
}

}  // namespace

Vec3 PlateSurface::moved_direction(const Vec3& d, const Shift& shift) const {
  if (shift.plate == 0) return d;
  const double a = shift.plate * sector, c = std::cos(a), s = std::sin(a);
  return {c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z()};
}

Vec3 PlateSurface::moved(const Vec3& p, const Shift& shift) const {
  Vec3 q = moved_direction(p, shift);
  q.y() += shift.axial * length();
  return q;
}

Vec3 PlateSurface::facet_normal(std::size_t f) const {
  const Eigen::Vector3i& t = triangles[f];
  const Vec3 &a = vertices[static_cast<std::size_t>(t[0])], &b = vertices[static_cast<std::size_t>(t[1])],
             &c = vertices[static_cast<std::size_t>(t[2])];
  return (b - a).cross(c - a).normalized();
}

double PlateSurface::facet_area(std::size_t f) const {
  const Eigen::Vector3i& t = triangles[f];
  const Vec3 &a = vertices[static_cast<std::size_t>(t[0])], &b = vertices[static_cast<std::size_t>(t[1])],
             &c = vertices[static_cast<std::size_t>(t[2])];
  return 0.5 * (b - a).cross(c - a).norm();
}

double PlateSurface::angle(const Vec3& p) const { return std::atan2(p.z(), p.x()); }

double PlateSurface::height(const Vec3& p) const { return shell_radius - std::hypot(p.x(), p.z()); }

void PlateSurface::update_topology(double tolerance) {
  const int n = static_cast<int>(size());
  for (std::size_t f = 0; f < facets(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (triangles[f][k] < 0 || triangles[f][k] >= n)
        throw InputError("plate facet " + std::to_string(f) + " names vertex " + std::to_string(triangles[f][k]) +
                         ", but the plate has " + std::to_string(n));
    if (!(facet_area(f) > 0.0)) throw InputError("plate facet " + std::to_string(f) + " is degenerate (zero area)");
  }
  std::vector<int> leading, trailing, low, high;
  end_side.assign(size(), 0);
  edge_side.assign(size(), 0);
  for (int v = 0; v < n; ++v) {
    const Vec3& p = vertices[static_cast<std::size_t>(v)];
    const double arc_tolerance = tolerance / std::max(1e-9, std::hypot(p.x(), p.z()));
    if (std::abs(angle(p)) <= arc_tolerance) edge_side[static_cast<std::size_t>(v)] = -1, leading.push_back(v);
    if (std::abs(angle(p) - sector) <= arc_tolerance) edge_side[static_cast<std::size_t>(v)] = 1, trailing.push_back(v);
    if (std::abs(p.y() - y_low) <= tolerance) end_side[static_cast<std::size_t>(v)] = -1, low.push_back(v);
    if (std::abs(p.y() - y_high) <= tolerance) end_side[static_cast<std::size_t>(v)] = 1, high.push_back(v);
  }
  if (leading.empty() || trailing.empty())
    throw InputError("the plate has no vertex on its " + std::string(leading.empty() ? "leading" : "trailing") +
                     " edge (angle " + (leading.empty() ? std::string("0") : std::to_string(sector)) +
                     " rad): it does not span its sector, or its edges are off their planes");
  std::vector<TwinLink> links;
  link_twins(*this, leading, trailing, {1, 0}, tolerance, "leading and trailing edges", links);
  if (periodic_ends) link_twins(*this, low, high, {0, 1}, tolerance, "two ends", links);

  group_twins(*this, links);
  link_rings(*this);
}

}  // namespace millsim
