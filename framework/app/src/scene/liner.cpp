#include <millsim/error.hpp>
#include <millsim/app/scene/liner.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

constexpr double degree = std::numbers::pi / 180.0;

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

/// Distance of point p from the segment [a, b] (2D).
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Signed angle from u to v (2D, counter-clockwise in (x, z) positive).
double angle_between(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
}

}  // namespace

Eigen::Vector2d ProfileCurve::point(std::size_t k) const {
  return {radius[k] * std::cos(angle[k]), radius[k] * std::sin(angle[k])};
}

double ProfileCurve::length() const {
  double total = 0.0;
  for (std::size_t k = 1; k < size(); ++k) total += (point(k) - point(k - 1)).norm();
  return total;
}

ProfileCurve read_profile_csv(const fs::path& file) {
  require_readable_file(file, "profile file");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the profile file");
  ProfileCurve profile;
  std::string line;
  int number = 0;
  bool header = false;
  auto fail = [&](const std::string& what) {
    throw InputError(file.string() + ":" + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trim(line);
    if (text.empty()) continue;
    if (text[0] == '#') {
      profile.provenance += trim(text.substr(1)) + "\n";
      continue;
    }
    if (!header) {
      std::string columns = text;
      columns.erase(std::remove(columns.begin(), columns.end(), ' '), columns.end());
      if (columns != "angle_deg,radius_m") fail("expected the header 'angle_deg,radius_m', found '" + text + "'");
      header = true;
      continue;
    }
    std::istringstream cells(text);
    double angle = 0.0, radius = 0.0;
    char comma = 0;
    if (!(cells >> angle >> comma >> radius) || comma != ',' || !(cells >> std::ws).eof())
      fail("expected two numbers 'angle_deg,radius_m', found '" + text + "'");
    if (!(radius > 0.0) || !std::isfinite(radius)) fail("the radius must be a positive number, found " + std::to_string(radius));
    if (!profile.angle.empty() && !(angle * degree > profile.angle.back()))
      fail("angles must rise from point to point (" + std::to_string(angle) + " deg after " +
           std::to_string(profile.angle.back() / degree) + " deg)");
    profile.angle.push_back(angle * degree);
    profile.radius.push_back(radius);
  }
  if (!header) throw InputError(file.string() + ": no header 'angle_deg,radius_m' and no points");
  if (profile.size() < 2) throw InputError(file.string() + ": a profile needs at least two points");
  const double first = profile.angle.front();
  for (double& a : profile.angle) a -= first;  // angles from the plate's start
  return profile;
}

void write_profile_csv(const fs::path& file, const ProfileCurve& profile, const std::string& header) {
  std::ofstream out(file);
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "angle_deg,radius_m\n" << std::setprecision(12);
  for (std::size_t k = 0; k < profile.size(); ++k) out << profile.angle[k] / degree << ',' << profile.radius[k] << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string ring_problem(const ProfileCurve& profile, int plates) {
  if (plates < 1) return "the plate count must be at least 1";
  if (profile.size() < 2) return "a profile needs at least two points";
  const double sector = 2.0 * std::numbers::pi / plates;
  std::ostringstream out;
  if (std::abs(profile.sector() - sector) > 1e-6 * degree)
    out << "the profile spans " << profile.sector() / degree << " deg, but " << plates << " plates need "
        << sector / degree << " deg each";
  else if (std::abs(profile.radius.front() - profile.radius.back()) > 1e-9)
    out << "the profile's ends do not meet: radius " << profile.radius.front() << " m at the start, "
        << profile.radius.back() << " m at the end (neighbouring plates would leave a step)";
  return out.str();
}

double ring_area(const ProfileCurve& profile, int plates) {
  double plate = 0.0;  // fan of triangles from the axis
  for (std::size_t k = 1; k < profile.size(); ++k)
    plate += 0.5 * profile.radius[k - 1] * profile.radius[k] * std::sin(profile.angle[k] - profile.angle[k - 1]);
  return plates * plate;
}

double mean_diameter(const ProfileCurve& profile, int plates) {
  return 2.0 * std::sqrt(ring_area(profile, plates) / std::numbers::pi);
}

ProfileCurve refine_by_curvature(const ProfileCurve& dense, double tolerance, int max_vertices) {
  const std::size_t n = dense.size();
  std::vector<std::size_t> kept{0, n - 1};
  std::vector<Eigen::Vector2d> points(n);
  for (std::size_t k = 0; k < n; ++k) points[k] = dense.point(k);
  while (max_vertices <= 0 || static_cast<int>(kept.size()) < max_vertices) {
    double worst = -1.0;
    std::size_t worst_point = 0, insert_at = 0;
    for (std::size_t s = 0; s + 1 < kept.size(); ++s)
      for (std::size_t k = kept[s] + 1; k < kept[s + 1]; ++k) {
        const double d = distance_to_segment(points[k], points[kept[s]], points[kept[s + 1]]);
        if (d > worst) {
          worst = d;
          worst_point = k;
          insert_at = s + 1;
        }
      }
    if (worst <= tolerance) break;  // also when no point is left to add (worst < 0)
    kept.insert(kept.begin() + static_cast<std::ptrdiff_t>(insert_at), worst_point);
  }
  ProfileCurve refined;
  refined.provenance = dense.provenance;
  for (std::size_t k : kept) {
    refined.angle.push_back(dense.angle[k]);
    refined.radius.push_back(dense.radius[k]);
  }
  return refined;
}

namespace {

/// Walks along the dense polyline from its start in chords of length `chord`: the points where
/// each chord ends (as segment index and parameter), as many as fit, up to `count`.
struct CurvePosition {
  std::size_t segment;  // dense segment [segment, segment + 1]
  double t;             // parameter within it
};

std::vector<CurvePosition> walk_chords(const std::vector<Eigen::Vector2d>& points, double chord, int count) {
  std::vector<CurvePosition> ends;
  Eigen::Vector2d from = points.front();
  std::size_t segment = 0;
  double t = 0.0;
  while (static_cast<int>(ends.size()) < count) {
    bool found = false;
    for (; segment + 1 < points.size(); ++segment, t = 0.0) {
      // the point a + u (b - a), u in [t, 1], at distance `chord` from `from`: |a - from + u d| = chord
      const Eigen::Vector2d a = points[segment], d = points[segment + 1] - a, w = a - from;
      const double qa = d.squaredNorm(), qb = 2.0 * w.dot(d), qc = w.squaredNorm() - chord * chord;
      const double discriminant = qb * qb - 4.0 * qa * qc;
      if (qa == 0.0 || discriminant < 0.0) continue;
      const double u = (-qb + std::sqrt(discriminant)) / (2.0 * qa);  // the far crossing: moving on
      if (u >= t && u <= 1.0) {
        t = u;
        from = a + u * d;
        ends.push_back({segment, u});
        found = true;
        break;
      }
    }
    if (!found) break;
  }
  return ends;
}

}  // namespace

ProfileCurve split_equal_segments(const ProfileCurve& dense, double segment_length, int segment_count) {
  if (!(segment_length > 0.0) && segment_count < 1)
    throw InputError("equal segments: the segment length must be positive");
  const std::size_t n = dense.size();
  std::vector<Eigen::Vector2d> points(n);
  for (std::size_t k = 0; k < n; ++k) points[k] = dense.point(k);
  const double length = dense.length();
  const int segments =
      segment_count > 0 ? segment_count : std::max(1, static_cast<int>(std::lround(length / segment_length)));
  // the chord with which `segments` equal chords end exactly at the profile's end (bisection:
  // a chord is at most the arc it spans, and one too long does not fit `segments` times)
  double low = 0.5 * length / segments, high = length / segments;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double chord = 0.5 * (low + high);
    const auto ends = walk_chords(points, chord, segments);
    const bool fits = static_cast<int>(ends.size()) == segments &&
                      (ends.back().segment + 1 < n - 1 || ends.back().t < 1.0);  // short of the end
    (fits ? low : high) = chord;
  }
  auto ends = walk_chords(points, low, segments - 1);
  ProfileCurve split;
  split.provenance = dense.provenance;
  split.angle.push_back(dense.angle.front());
  split.radius.push_back(dense.radius.front());
  for (const CurvePosition& e : ends) {
    const Eigen::Vector2d a = points[e.segment], p = a + e.t * (points[e.segment + 1] - a);
    split.angle.push_back(dense.angle[e.segment] + angle_between(a, p));
    split.radius.push_back(p.norm());
  }
  split.angle.push_back(dense.angle.back());  // exactly the dense end
  split.radius.push_back(dense.radius.back());
  return split;
}

Mesh build_liner_mesh(const ProfileCurve& plate, const LinerLayout& layout) {
  const std::string problem = ring_problem(plate, layout.plates);
  if (!problem.empty()) throw InputError("liner: " + problem);
  if (layout.rows < 1 || !(layout.y_high > layout.y_low)) throw InputError("liner: need rows >= 1 and y_high > y_low");
  const int per_plate = static_cast<int>(plate.size()) - 1;  // the last point is the next plate's first
  const int columns = layout.plates * per_plate;
  const double sector = 2.0 * std::numbers::pi / layout.plates;
  Mesh mesh;
  for (int j = 0; j <= layout.rows; ++j) {
    const double y = layout.y_low + (layout.y_high - layout.y_low) * j / layout.rows;
    for (int c = 0; c < columns; ++c) {
      const int p = c / per_plate, k = c % per_plate;
      const double theta = p * sector + plate.angle[k], r = plate.radius[k];
      mesh.vertices.emplace_back(r * std::cos(theta), y, r * std::sin(theta));
    }
  }
  auto index = [columns](int c, int j) { return j * columns + (c % columns); };
  for (int c = 0; c < columns; ++c)
    for (int j = 0; j < layout.rows; ++j) {
      // counter-clockwise seen from the axis: (v1 - v0) x (v2 - v0) points inwards
      mesh.triangles.emplace_back(index(c, j), index(c + 1, j), index(c, j + 1));
      mesh.triangles.emplace_back(index(c + 1, j), index(c + 1, j + 1), index(c, j + 1));
      for (int t = 0; t < 2; ++t) {
        mesh.plate.push_back(c / per_plate);
        mesh.segment.push_back(c % per_plate);
        mesh.row.push_back(j);
      }
    }
  mesh.update_facet_geometry();
  return mesh;
}

}  // namespace millsim
