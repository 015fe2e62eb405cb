// The master plate of a plate liner and what is made from it: the ring tiled back, normals, the volume
// between two states, the average profile at the measured stations, the plate file (docs/wear-study.md).
#include <millsim/app/scene/plate.hpp>
#include <millsim/atomic_file.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

using Shift = PlateSurface::Shift;

const Vec3& vertex_of(const PlateSurface& plate, std::size_t f, int k) {
  return plate.vertices[static_cast<std::size_t>(plate.triangles[f][k])];
}

}  // namespace

PlateSurface master_plate_surface(const std::vector<Vec3>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                                  const std::vector<int>& plate, const std::vector<int>& segment,
                                  const std::vector<int>& row, int plates, bool periodic_ends, double shell_radius) {
  if (plate.size() != triangles.size()) throw InputError("the liner's facet tables disagree in length");
  PlateSurface out;
  out.sector = 2.0 * std::numbers::pi / plates;
  out.periodic_ends = periodic_ends;
  out.shell_radius = shell_radius;
  std::vector<int> local(vertices.size(), -1);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    if (plate[f] != 0) continue;
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(triangles[f][k]);
      if (v >= vertices.size()) throw InputError("liner facet " + std::to_string(f) + " names a vertex it does not have");
      if (local[v] < 0) local[v] = static_cast<int>(out.vertices.size()), out.vertices.push_back(vertices[v]);
      t[k] = local[v];
    }
    out.triangles.push_back(t);
    out.segment.push_back(f < segment.size() ? segment[f] : -1);
    out.row.push_back(f < row.size() ? row[f] : -1);
  }
  if (out.triangles.empty()) throw InputError("the liner has no facet of plate 0: it is not a plate liner");
  out.y_low = INFINITY, out.y_high = -INFINITY;
  for (const Vec3& v : vertices) out.y_low = std::min(out.y_low, v.y()), out.y_high = std::max(out.y_high, v.y());
  out.update_topology();
  return out;
}

PlateSurface master_plate_surface(const Mesh& liner, int plates, bool periodic_ends, double shell_radius) {
  return master_plate_surface(liner.vertices, liner.triangles, liner.plate, liner.segment, liner.row, plates,
                              periodic_ends, shell_radius);
}

std::vector<Eigen::Vector3i> triangles_of(const std::vector<std::int32_t>& flat) {
  std::vector<Eigen::Vector3i> triangles;
  for (std::size_t k = 0; k + 2 < flat.size(); k += 3) triangles.emplace_back(flat[k], flat[k + 1], flat[k + 2]);
  return triangles;
}

Mesh tile_plates(const PlateSurface& plate, int plates) {
  // a vertex's tiled identity: the twin with the same axial copy and the lowest plate copy
  std::vector<std::pair<int, int>> identity(plate.size());  // (reference vertex, plate copies to add)
  for (std::size_t v = 0; v < plate.size(); ++v) {
    int best = static_cast<int>(v);
    for (int m : plate.twins[static_cast<std::size_t>(plate.point[v])]) {
      const Shift& om = plate.offset[static_cast<std::size_t>(m)];
      if (om.axial == plate.offset[v].axial && om.plate < plate.offset[static_cast<std::size_t>(best)].plate) best = m;
    }
    identity[v] = {best, plate.offset[v].plate - plate.offset[static_cast<std::size_t>(best)].plate};
  }
  Mesh mesh;
  std::map<std::pair<int, int>, int> index;  // (reference vertex, plate) -> mesh vertex
  auto vertex = [&](int p, std::size_t v) {
    const auto [reference, extra] = identity[v];
    const int at = (p + extra) % plates;
    auto [it, fresh] = index.try_emplace({reference, at}, static_cast<int>(mesh.vertices.size()));
    if (fresh) mesh.vertices.push_back(plate.moved(plate.vertices[static_cast<std::size_t>(reference)], {at, 0}));
    return it->second;
  };
  for (int p = 0; p < plates; ++p)
    for (std::size_t f = 0; f < plate.facets(); ++f) {
      const Eigen::Vector3i& t = plate.triangles[f];
      mesh.triangles.emplace_back(vertex(p, static_cast<std::size_t>(t[0])), vertex(p, static_cast<std::size_t>(t[1])),
                                  vertex(p, static_cast<std::size_t>(t[2])));
      mesh.plate.push_back(p);
      mesh.segment.push_back(plate.segment[f]);
      mesh.row.push_back(plate.row[f]);
    }
  mesh.update_facet_geometry();
  return mesh;
}

std::vector<Vec3> outward_vertex_normals(const PlateSurface& plate) {
  std::vector<Vec3> normals(plate.size());
  for (std::size_t v = 0; v < plate.size(); ++v) {
    Vec3 sum = Vec3::Zero();
    for (const auto& around : plate.facets_around[v])
      sum += plate.moved_direction(plate.facet_normal(static_cast<std::size_t>(around.vertex)), around.shift);
    normals[v] = -sum.normalized();
  }
  return normals;
}

double station_angle(double x_mm, double sector) {
  return sector * (x_mm + 0.5 * nominal_plate_width_mm) / nominal_plate_width_mm;
}

std::vector<double> default_stations_mm() {
  std::vector<double> x;
  const int stations = static_cast<int>(std::lround(nominal_plate_width_mm / measured_station_spacing_mm));
  for (int k = 0; k < stations; ++k) x.push_back(-0.5 * nominal_plate_width_mm + measured_station_spacing_mm * (k + 0.5));
  return x;
}

namespace {

/// One piece of a station's section: the plate surface cut by the plane at the station's angle,
/// from (y0, r0) to (y1, r1), r the distance from the axis.
struct SectionPiece {
  double y0, r0, y1, r1;
};

std::vector<SectionPiece> section_at(const PlateSurface& plate, double x_mm) {
  const double a = station_angle(x_mm, plate.sector);
  const Vec3 along(std::cos(a), 0.0, std::sin(a)), across(-std::sin(a), 0.0, std::cos(a));
  std::vector<SectionPiece> pieces;
  double covered = 0.0;
  for (std::size_t f = 0; f < plate.facets(); ++f) {
    std::array<double, 3> d;
    bool forward = false;
    for (int k = 0; k < 3; ++k)
      d[k] = across.dot(vertex_of(plate, f, k)), forward = forward || along.dot(vertex_of(plate, f, k)) > 0.0;
    if (!forward) continue;
    std::vector<Vec3> crossing;
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3;
      if ((d[k] >= 0.0) == (d[j] >= 0.0)) continue;
      crossing.push_back(vertex_of(plate, f, k) + (vertex_of(plate, f, j) - vertex_of(plate, f, k)) * (d[k] / (d[k] - d[j])));
    }
    if (crossing.size() != 2) continue;
    pieces.push_back({crossing[0].y(), along.dot(crossing[0]), crossing[1].y(), along.dot(crossing[1])});
    covered += std::abs(crossing[1].y() - crossing[0].y());
  }
  if (std::abs(covered - plate.length()) > 1e-6 * plate.length())
    throw InputError("station x = " + std::to_string(x_mm) + " mm: the plate covers " + std::to_string(covered) +
                     " m of the slice's " + std::to_string(plate.length()) + " m there (not a single sheet)");
  return pieces;
}

double height_mm(const PlateSurface& plate, double x_mm, double r_mm) {
  return 1e3 * plate.shell_radius - std::sqrt(r_mm * r_mm - x_mm * x_mm);
}

}  // namespace

std::vector<double> profile_z_mm(const PlateSurface& plate, const std::vector<double>& x_mm) {
  std::vector<double> z(x_mm.size());
  for (std::size_t s = 0; s < x_mm.size(); ++s) {
    double integral = 0.0, covered = 0.0;
    for (const SectionPiece& p : section_at(plate, x_mm[s])) {
      const double dy = std::abs(p.y1 - p.y0);
      integral += dy * 0.5 * (p.r0 + p.r1);
      covered += dy;
    }
    z[s] = height_mm(plate, x_mm[s], 1e3 * integral / covered);
  }
  return z;
}

std::vector<std::pair<double, double>> profile_z_range_mm(const PlateSurface& plate, const std::vector<double>& x_mm,
                                                          double y_from, double y_to) {
  std::vector<std::pair<double, double>> range(x_mm.size());
  for (std::size_t s = 0; s < x_mm.size(); ++s) {
    double r_low = INFINITY, r_high = -INFINITY;
    for (SectionPiece p : section_at(plate, x_mm[s])) {
      if (p.y1 < p.y0) std::swap(p.y0, p.y1), std::swap(p.r0, p.r1);
      const double a = std::max(p.y0, y_from), b = std::min(p.y1, y_to);
      if (a > b) continue;
      auto r_at = [&](double y) { return p.y1 > p.y0 ? p.r0 + (p.r1 - p.r0) * (y - p.y0) / (p.y1 - p.y0) : p.r0; };
      for (double r : {r_at(a), r_at(b)}) r_low = std::min(r_low, r), r_high = std::max(r_high, r);
    }
    if (!(r_low <= r_high))
      throw InputError("station x = " + std::to_string(x_mm[s]) + " mm: the plate has no section between y = " +
                       std::to_string(y_from) + " and " + std::to_string(y_to) + " m");
    range[s] = {height_mm(plate, x_mm[s], 1e3 * r_high), height_mm(plate, x_mm[s], 1e3 * r_low)};  // farther from the axis: lower
  }
  return range;
}

void write_plate_file(const fs::path& file, const PlateSurface& plate, const std::string& provenance) {
  write_atomically(file, [&](const fs::path& temporary) {
    H5File h5 = H5File::create(temporary);
    std::vector<std::int32_t> triangles;
    for (const auto& t : plate.triangles) triangles.insert(triangles.end(), {t[0], t[1], t[2]});
    h5.write("/vertices", plate.vertices);
    h5.write("/triangles", triangles, 3);
    h5.write("/segment", std::vector<std::int32_t>(plate.segment.begin(), plate.segment.end()));
    h5.write("/row", std::vector<std::int32_t>(plate.row.begin(), plate.row.end()));
    h5.set_attribute("/", "format", std::string("millsim-plate"));
    h5.set_attribute("/", "format_version", std::int64_t{1});
    h5.set_attribute("/", "sector_rad", plate.sector);
    h5.set_attribute("/", "y_low", plate.y_low);
    h5.set_attribute("/", "y_high", plate.y_high);
    h5.set_attribute("/", "periodic_ends", std::int64_t{plate.periodic_ends ? 1 : 0});
    h5.set_attribute("/", "shell_radius", plate.shell_radius);
    h5.set_attribute("/", "provenance", provenance);
  });
}

PlateSurface read_plate_file(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file.string() + ": no such plate file");
  const H5File h5 = H5File::open(file);
  if (!h5.has("/vertices") || h5.string_attribute("/", "format") != "millsim-plate")
    throw InputError(file.string() + ": not a millsim plate file (format attribute 'millsim-plate' expected)");
  PlateSurface plate;
  plate.vertices = h5.read_vec3("/vertices");
  plate.triangles = triangles_of(h5.read_ints("/triangles", 3));
  const std::vector<std::int32_t> segment = h5.read_ints("/segment"), row = h5.read_ints("/row");
  plate.segment.assign(segment.begin(), segment.end());
  plate.row.assign(row.begin(), row.end());
  if (plate.segment.size() != plate.facets() || plate.row.size() != plate.facets())
    throw InputError(file.string() + ": /segment and /row need one entry per triangle");
  plate.sector = h5.double_attribute("/", "sector_rad");
  plate.y_low = h5.double_attribute("/", "y_low");
  plate.y_high = h5.double_attribute("/", "y_high");
  plate.periodic_ends = h5.int_attribute("/", "periodic_ends") != 0;
  plate.shell_radius = h5.double_attribute("/", "shell_radius");
  try {
    plate.update_topology();
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  return plate;
}

double ring_mean_radius(const Mesh& liner, double length) {
  double volume = 0.0;
  for (std::size_t f = 0; f < liner.facets(); ++f) {
    const Eigen::Vector3i& t = liner.triangles[f];
    const Vec3 c = (liner.vertices[static_cast<std::size_t>(t[0])] + liner.vertices[static_cast<std::size_t>(t[1])] +
                    liner.vertices[static_cast<std::size_t>(t[2])]) / 3.0;
    volume -= 0.5 * liner.area[f] * (c.x() * liner.normal[f].x() + c.z() * liner.normal[f].z());
  }
  return std::sqrt(volume / (std::numbers::pi * length));
}

}  // namespace millsim
