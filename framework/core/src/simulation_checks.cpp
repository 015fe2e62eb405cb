// The per-step sanity checks of a simulation (docs/reliability.md): a speed no scene can reach,
// non-finite values, overlaps beyond the plausible; each stops the run with where and why.
#include <millsim/geometry.hpp>
#include <millsim/detection.hpp>
#include <millsim/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace millsim {

namespace {

std::string vector_text(const Vec3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}


}  // namespace

double Simulation::plausible_speed_limit() const {
  // Ten times the fastest speed the scene can plausibly reach: an initial speed, a boundary's
  // surface speed, plus free fall across the whole scene.
  const Scene& scene = scenario_.scene;
  const Spheres& s = scene.spheres;
  double fastest = 1.0;
  Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300);
  for (std::size_t i = 0; i < s.size(); ++i) {
    fastest = std::max(fastest, s.v[i].norm() + s.w[i].norm() * s.r[i]);
    low = low.cwiseMin(s.x[i]);
    high = high.cwiseMax(s.x[i]);
  }
  double boundary = 0.0;
  for (const Mesh& mesh : scene.meshes)
    for (const Vec3& v : mesh.vertices) {
      boundary = std::max(boundary, mesh.motion.velocity_at(v, 0.0).norm());
      low = low.cwiseMin(v);
      high = high.cwiseMax(v);
    }
  for (const Plane& plane : scene.planes) boundary = std::max(boundary, plane.motion.velocity.norm());
  const double extent = s.size() || !scene.meshes.empty() ? (high - low).norm() : 0.0;
  return 10.0 * (fastest + boundary + std::sqrt(2.0 * scene.gravity.norm() * extent));
}


void Simulation::fail(const std::string& what, const std::string& cause) const {
  std::ostringstream out;
  out << "step " << scenario_.scene.step << " (t = " << scenario_.scene.time << " s): " << what
      << ". Likely cause: " << cause;
  throw NumericalError(out.str());
}

/// A sphere faster than this is suspect: beyond the plausible speed, or moving more than
/// checks.max_step_travel of the smallest radius in one step.
double Simulation::fastest_plausible_speed() const {
  return std::min(speed_limit_, scenario_.checks.max_step_travel * smallest_radius_ / context_.dt);
}

/// The message for the first suspect sphere that integrate() found, if any.
void Simulation::check_state() const {
  const Spheres& s = scenario_.scene.spheres;
  const double dt = context_.dt;
  const double travel = scenario_.checks.max_step_travel;
  for (std::size_t i = static_cast<std::size_t>(first_suspect_); i < s.size(); ++i) {
    if (!(s.x[i].allFinite() && s.v[i].allFinite() && s.w[i].allFinite()))
      fail("non-finite state of sphere " + std::to_string(s.id[i]) + ": x = " + vector_text(s.x[i]) +
               ", v = " + vector_text(s.v[i]) + ", force = " + vector_text(s.f[i]),
           "the time step is too large for the contact stiffness and sphere mass, or a parameter is invalid");
    if (s.v[i].norm() > speed_limit_)
      fail("sphere " + std::to_string(s.id[i]) + " moves at " + std::to_string(s.v[i].norm()) +
               " m/s, faster than anything in this scene can plausibly move (" + std::to_string(speed_limit_) +
               " m/s, checks.max_speed): the energy is growing without bound",
           "an unstable time step: dt above the stability bound 0.22 sqrt(m/k) for the stiffest spring "
           "(see `millsim timestep`)");
    const double step_length = s.v[i].norm() * dt;
    if (step_length > travel * s.r[i])
      fail("sphere " + std::to_string(s.id[i]) + " moved " + std::to_string(step_length) + " m in one step, more than " +
               std::to_string(travel) + " of its radius (" + std::to_string(s.r[i]) + " m); speed " +
               std::to_string(s.v[i].norm()) + " m/s",
           "forces exploding because dt is too large for the stiffness and mass (stability bound "
           "0.22 sqrt(m/k)), or an impact too fast for this dt (contacts would be missed)");
  }
}

void Simulation::check_overlaps() const {
  const ContactList& c = contacts_;
  const Spheres& s = scenario_.scene.spheres;
  const double limit = scenario_.checks.max_overlap;
  // a parallel scan for the first suspect contact; the message comes from the serial pass below
  const std::int64_t m = static_cast<std::int64_t>(c.size());
  auto misordered = [&](std::int64_t k) {
    return c.kind[k] == ContactKind::sphere_sphere && !pair_first(s, c.a[k], c.b[k]);
  };
  std::int64_t first = m;
#pragma omp parallel for reduction(min : first) schedule(static) if (m > parallel_contacts)
  for (std::int64_t k = 0; k < m; ++k)
    if (misordered(k) || c.overlap[k] > limit * s.r[c.a[k]]) first = std::min(first, k);
  for (std::int64_t k = first; k < m; ++k) {
    if (misordered(k))
      throw std::logic_error("detector '" + scenario_.detector.name + "' listed the pair of spheres " +
                             std::to_string(s.id[c.a[k]]) + " and " + std::to_string(s.id[c.b[k]]) +
                             " with body a the sphere of the larger id (a detector must follow pair_first())");
    if (c.overlap[k] <= limit * s.r[c.a[k]]) continue;
    std::string other = c.kind[k] == ContactKind::sphere_sphere ? "sphere " + std::to_string(s.id[c.b[k]])
                        : c.kind[k] == ContactKind::sphere_facet
                            ? "facet " + std::to_string(c.b[k]) + " of mesh '" + scenario_.scene.meshes[c.body[k]].name + "'"
                            : "plane '" + scenario_.scene.planes[c.b[k]].name + "'";
    fail("overlap of sphere " + std::to_string(s.id[c.a[k]]) + " with " + other + " is " + std::to_string(c.overlap[k]) +
             " m, more than " + std::to_string(limit) + " of the radius " + std::to_string(s.r[c.a[k]]) + " m",
         "the contact stiffness is too low for the impact speed and mass, or dt too large (a sphere moved deep "
         "into another body within one step)");
  }
}


}  // namespace millsim
