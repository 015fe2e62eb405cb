#include <millsim/atomic_file.hpp>
#include <millsim/app/wear/liner_update.hpp>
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

Shift negated(const Shift& s) { return {-s.plate, -s.axial}; }

const Vec3& vertex_of(const PlateSurface& plate, std::size_t f, int k) {
  return plate.vertices[static_cast<std::size_t>(plate.triangles[f][k])];
}

/// Twice the signed area of facet f in the (angle, y) plane of the plate.
double parametric_orientation(const PlateSurface& plate, std::size_t f) {
  Eigen::Vector2d q[3];
  for (int k = 0; k < 3; ++k) {
    const Vec3& p = vertex_of(plate, f, k);
    q[k] = {plate.angle(p) * plate.shell_radius, p.y()};
  }
  const Eigen::Vector2d a = q[1] - q[0], b = q[2] - q[0];
  return a.x() * b.y() - a.y() * b.x();
}

std::string format_volume(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v * 1e6 << " cm^3";
  return out.str();
}

}  // namespace

namespace {

/// Whether the facet's orientation over the (angle, y) plane flipped or vanished.
bool facet_folded(const PlateSurface& before, const PlateSurface& after, std::size_t f) {
  const double was = parametric_orientation(before, f), now = parametric_orientation(after, f);
  return !(now * was > 0.0) || std::abs(now) < 1e-9 * std::abs(was);
}

/// The first folded facet, or npos.
std::size_t folded_facet(const PlateSurface& before, const PlateSurface& after) {
  for (std::size_t f = 0; f < after.facets(); ++f)
    if (facet_folded(before, after, f)) return f;
  return std::string::npos;
}

}  // namespace

std::string surface_problem(const PlateSurface& before, const PlateSurface& after) {
  for (std::size_t v = 0; v < after.size(); ++v)
    if (!after.vertices[v].allFinite()) return "vertex " + std::to_string(v) + " is not finite";
  const std::size_t f = folded_facet(before, after);
  if (f == std::string::npos) return "";
  std::ostringstream out;
  out << "facet " << f << " (segment " << after.segment[f] << ", row " << after.row[f]
      << ") inverted or folded: the surface no longer lies as one sheet over the plate";
  return out.str();
}

namespace {

double shortest_edge(const PlateSurface& plate, std::size_t f) {
  double shortest = INFINITY;
  for (int k = 0; k < 3; ++k) shortest = std::min(shortest, (vertex_of(plate, f, (k + 1) % 3) - vertex_of(plate, f, k)).norm());
  return shortest;
}

/// One increment of the update: every vertex along its normal (outward_vertex_normals) so that
/// the facets round it recede along their own normals by their area-weighted mean loss (least
/// squares: s = d sum(A c) / sum(A c^2), c the cosine between vertex and facet normal).
void move_vertices(PlateSurface& plate, const std::vector<double>& loss, WearUpdate& update) {
  const PlateSurface before = plate;
  const std::vector<Vec3> normals = outward_vertex_normals(before);
  for (std::size_t v = 0; v < plate.size(); ++v) {
    double weighted = 0.0, area = 0.0, cosine = 0.0, cosine2 = 0.0;
    for (const auto& around : before.facets_around[v]) {
      const auto f = static_cast<std::size_t>(around.vertex);
      const double a = before.facet_area(f);
      const double c = -normals[v].dot(before.moved_direction(before.facet_normal(f), around.shift));
      weighted += a * loss[f];
      area += a;
      cosine += a * c;
      cosine2 += a * c * c;
    }
    const double move = weighted / area * cosine / cosine2;
    update.vertex_move[v] += move;
    plate.vertices[v] = before.vertices[v] + move * normals[v];
    const double r0 = std::hypot(before.vertices[v].x(), before.vertices[v].z());
    if (std::hypot(plate.vertices[v].x(), plate.vertices[v].z()) < r0 - 1e-12)
      throw GeometryError("the wear update moved vertex " + std::to_string(v) +
                          " towards the mill axis: its normal points out of the liner material");
  }
  for (std::size_t f = 0; f < plate.facets(); ++f) update.predicted_m3 += loss[f] * before.facet_area(f);
  for (std::size_t v = 0; v < plate.size(); ++v)
    if (!plate.vertices[v].allFinite())
      throw GeometryError("the wear update moved vertex " + std::to_string(v) + " to a non-finite position");
}

/// Why a facet folded, in the losses' terms: its own, those round its vertices, the plate's.
std::string loss_context(const PlateSurface& plate, const std::vector<double>& loss, std::size_t folded) {
  if (folded >= plate.facets() || loss.size() != plate.facets()) return "";
  double low = INFINITY, high = 0.0;
  for (int k = 0; k < 3; ++k)
    for (const auto& around : plate.facets_around[static_cast<std::size_t>(plate.triangles[folded][k])]) {
      low = std::min(low, loss[static_cast<std::size_t>(around.vertex)]);
      high = std::max(high, loss[static_cast<std::size_t>(around.vertex)]);
    }
  double mean = 0.0;
  for (double l : loss) mean += l / static_cast<double>(loss.size());
  const auto largest = static_cast<std::size_t>(std::max_element(loss.begin(), loss.end()) - loss.begin());
  std::ostringstream out;
  out << std::setprecision(3) << ". Over this update facet " << folded << " loses " << 1e3 * loss[folded]
      << " mm, the facets round its vertices " << 1e3 * low << " to " << 1e3 * high << " mm; over the plate the losses "
      << "average " << 1e3 * mean << " mm, the largest " << 1e3 * loss[largest] << " mm (facet " << largest
      << "): neighbouring facets wear too differently for one update (shorter steps, more smoothing or larger "
         "facets)";
  return out.str();
}

}  // namespace

std::string worn_surface_problem(const PlateSurface& start, const PlateSurface& worn, const std::vector<double>& loss) {
  const std::string problem = surface_problem(start, worn);
  if (problem.empty()) return "";
  return problem + loss_context(start, loss, folded_facet(start, worn));
}

WearUpdate apply_wear(PlateSurface& plate, const std::vector<double>& facet_loss, double volume_tolerance) {
  if (facet_loss.size() != plate.facets())
    throw GeometryError("the wear update has " + std::to_string(facet_loss.size()) + " losses for " +
                        std::to_string(plate.facets()) + " facets");
  double largest = 0.0;  // loss over a quarter of the facet's shortest edge
  for (std::size_t f = 0; f < plate.facets(); ++f) {
    if (!(facet_loss[f] >= 0.0) || !std::isfinite(facet_loss[f]))
      throw GeometryError("facet " + std::to_string(f) + " has height loss " + std::to_string(facet_loss[f]) +
                          " m: a loss must be finite and >= 0");
  }
  for (std::size_t f = 0; f < plate.facets(); ++f) {
    largest = std::max(largest, facet_loss[f] / (0.25 * shortest_edge(plate, f)));
    if (plate.shell_radius > 0.0) {
      double thickness = INFINITY;
      for (int k = 0; k < 3; ++k) thickness = std::min(thickness, plate.height(vertex_of(plate, f, k)));
      if (facet_loss[f] > thickness)
        throw GeometryError("facet " + std::to_string(f) + " would lose " + std::to_string(1e3 * facet_loss[f]) +
                            " mm, more than the plate's height above the shell there (" + std::to_string(1e3 * thickness) +
                            " mm): the liner is worn through (or K is far too large)");
    }
  }
  WearUpdate update;
  update.vertex_move.assign(plate.size(), 0.0);
  // increments of at most a quarter of a facet's shortest edge: the normals follow the receding
  // surface, and each increment's volume is loss x area of the surface it starts from (D52)
  update.increments = std::max(1, static_cast<int>(std::ceil(largest)));
  std::vector<double> part(facet_loss);
  for (double& l : part) l /= update.increments;
  const PlateSurface before = plate;
  try {
    for (int i = 0; i < update.increments; ++i) move_vertices(plate, part, update);
  } catch (const GeometryError& e) {
    const std::size_t folded = folded_facet(before, plate);
    if (folded == std::string::npos) throw;
    throw GeometryError(std::string(e.what()) + ", after the update folded facet " + std::to_string(folded) +
                        loss_context(before, facet_loss, folded));
  }
  for (std::size_t f = 0; f < plate.facets(); ++f)
    if (facet_folded(before, plate, f)) ++update.folded_facets;
  update.max_move_m = *std::max_element(update.vertex_move.begin(), update.vertex_move.end());
  update.removed_m3 = volume_between(before, plate);
  if (const std::string problem = volume_problem(update.removed_m3, update.predicted_m3, volume_tolerance); !problem.empty())
    throw GeometryError(problem);
  return update;
}

std::string volume_problem(double removed_m3, double predicted_m3, double tolerance) {
  if (std::abs(removed_m3 - predicted_m3) <= tolerance * std::abs(predicted_m3)) return "";
  std::ostringstream out;
  out << "the wear update removed " << format_volume(removed_m3) << " per plate, but the losses add up to "
      << format_volume(predicted_m3) << ": more than " << 100 * tolerance << " % apart";
  return out.str();
}

void regularise(PlateSurface& plate) {
  for (const std::vector<int>& members : plate.twins) {
    if (members.size() < 2) continue;
    Vec3 mean = Vec3::Zero();
    for (int m : members)
      mean += plate.moved(plate.vertices[static_cast<std::size_t>(m)], negated(plate.offset[static_cast<std::size_t>(m)]));
    mean /= static_cast<double>(members.size());
    // back on the reference's edge plane (angle 0 or the sector), at the same distance from the axis
    const int side = plate.edge_side[static_cast<std::size_t>(members.front())];
    if (side != 0) {
      const double r = std::hypot(mean.x(), mean.z()), a = side < 0 ? 0.0 : plate.sector;
      mean.x() = r * std::cos(a);
      mean.z() = r * std::sin(a);
    }
    for (int m : members) plate.vertices[static_cast<std::size_t>(m)] = plate.moved(mean, plate.offset[static_cast<std::size_t>(m)]);
  }
  for (std::size_t v = 0; v < plate.size(); ++v) {
    if (plate.end_side[v] < 0) plate.vertices[v].y() = plate.y_low;
    if (plate.end_side[v] > 0) plate.vertices[v].y() = plate.y_high;
  }
}

namespace {

/// "" or why the smoothed plate's metal is wrong: the volume lost since the start against what
/// the update removed (the smoother's own contract, 0.1 %) and against the losses (`tolerance`).
std::string smoothed_volume_problem(double smoothed_m3, const WearUpdate& update, const std::string& smoother_name,
                                    double tolerance) {
  const bool kept = std::abs(smoothed_m3 - update.removed_m3) <= 1e-3 * std::abs(update.removed_m3);
  const bool adds_up = std::abs(smoothed_m3 - update.predicted_m3) <= tolerance * std::abs(update.predicted_m3);
  if (kept && adds_up) return "";
  std::ostringstream out;
  out << "smoothed by " << smoother_name << ", the plate lost " << format_volume(smoothed_m3)
      << " of metal since the step's start; the update removed " << format_volume(update.removed_m3)
      << " and the losses add up to " << format_volume(update.predicted_m3) << ": ";
  if (!kept)
    out << "more than 0.1 % from what the update removed, so the smoother "
        << (smoothed_m3 < update.removed_m3 ? "added" : "removed")
        << " metal (a smoother ends with keep_volume, millsim/plate_surface.hpp)";
  else
    out << "more than " << 100 * tolerance << " % from the losses";
  return out.str();
}

}  // namespace

double smooth_worn_plate(PlateSurface& plate, const PlateSurface& start, const std::vector<double>& loss,
                         const WearUpdate& update, Smoother& smoother, const std::string& smoother_name,
                         double volume_tolerance) {
  try {
    smoother.smooth(plate);
  } catch (const std::invalid_argument& e) {  // keep_volume on a broken plate
    throw GeometryError("smoothed by " + smoother_name + ": " + e.what());
  }
  regularise(plate);
  if (const std::string problem = worn_surface_problem(start, plate, loss); !problem.empty())
    throw GeometryError("smoothed by " + smoother_name + " (the update folded " + std::to_string(update.folded_facets) +
                        " facets before smoothing): " + problem);
  const double smoothed_m3 = volume_between(start, plate);
  if (!std::isfinite(smoothed_m3))
    throw GeometryError("smoothed by " + smoother_name + ", the plate's volume is not finite");
  if (const std::string problem = smoothed_volume_problem(smoothed_m3, update, smoother_name, volume_tolerance); !problem.empty())
    throw GeometryError(problem);
  return smoothed_m3;
}

}  // namespace millsim
