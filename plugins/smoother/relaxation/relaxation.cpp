// Smoother `relaxation`: Laplacian passes, every vertex moved towards the mean of its 1-ring
// (across plate edges; the study procedure's step 5, docs/wear-study.md#the-procedure and
// #smoothers). A pass moves all vertices at once (from the previous pass's positions), so the
// result does not depend on vertex order. The strength is a length along the plate's arc,
// `radius`: a pass of step lambda spreads a point's position over a variance lambda x (the
// 1-ring's mean squared arc offset), so n passes of lambda = radius^2 / (n x that) spread it over
// radius^2 whatever the mesh, and a sine mode of wavenumber k shrinks by exp(-k^2 radius^2 / 2)
// (the heat kernel's factor) in the limit of many passes. `passes` instead gives the pass count
// of full steps (lambda = 1), whose strength follows the mesh. Either way the plate keeps its
// metal (keep_volume): relaxation pulls a concave arc towards the axis, which would add metal.
#include <millsim/plugin.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace millsim_smoother_relaxation {

using namespace millsim;

/// The plate's mean over vertices of the 1-ring's mean squared offset along the arc, m^2: the
/// variance along the arc that one full pass spreads a vertex's position over.
double arc_variance_per_pass(const PlateSurface& plate) {
  double sum = 0.0;
  int counted = 0;
  for (std::size_t v = 0; v < plate.size(); ++v) {
    if (plate.ring[v].empty()) continue;
    const Vec3& p = plate.vertices[v];
    const double r = std::hypot(p.x(), p.z()), a = plate.angle(p);
    double ring = 0.0;
    for (const auto& n : plate.ring[v]) {
      const double ds = r * (plate.angle(plate.position(n)) - a);
      ring += ds * ds;
    }
    sum += ring / static_cast<double>(plate.ring[v].size());
    ++counted;
  }
  return counted > 0 ? sum / counted : 0.0;
}

/// One pass: every vertex moved `step` of the way to its 1-ring's mean.
void relax(PlateSurface& plate, double step) {
  const PlateSurface before = plate;
  for (std::size_t v = 0; v < plate.size(); ++v) {
    if (before.ring[v].empty()) continue;
    Vec3 sum = Vec3::Zero();
    for (const auto& n : before.ring[v]) sum += before.position(n);
    const Vec3 mean = sum / static_cast<double>(before.ring[v].size());
    plate.vertices[v] = before.vertices[v] + step * (mean - before.vertices[v]);
  }
}

class Relaxation final : public Smoother {
 public:
  explicit Relaxation(const PluginArgs& args)
      : radius_(args.params.has("radius") ? args.params.number("radius") : -1.0),
        passes_(args.params.has("passes") ? static_cast<int>(args.params.integer("passes")) : 1) {}

  void smooth(PlateSurface& plate) override {
    const PlateSurface given = plate;
    int passes = passes_;
    double step = 1.0;
    if (radius_ >= 0.0) {
      const double variance = arc_variance_per_pass(plate), wanted = radius_ * radius_;
      if (variance > 0.0 && wanted / variance > 1e5)  // a radius of hundreds of 1-ring spacings
        throw std::invalid_argument("relaxation: radius " + std::to_string(radius_) + " m needs " +
                                    std::to_string(wanted / variance) + " passes on this plate (over 100,000)");
      passes = variance > 0.0 ? static_cast<int>(std::ceil(wanted / variance)) : 0;
      step = passes > 0 ? wanted / (passes * variance) : 0.0;
    }
    for (int pass = 0; pass < passes; ++pass) relax(plate, step);
    keep_volume(plate, given);
  }

 private:
  double radius_;  // m; < 0: full passes
  int passes_;
};

void check(const Params& p, const Scene&, Diagnostics& diagnostics) {
  if (p.has("radius") && p.has("passes"))
    diagnostics.add(p.location("passes"), join_path(p.path(), "passes"),
                    "give radius (the smoothing length along the arc, m) or passes (full passes, whose strength "
                    "follows the mesh), not both");
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::smoother,
      .name = "relaxation",
      .summary = "1-ring averaging passes (each vertex towards the mean of its neighbours, across plate edges) over a "
                 "smoothing length along the arc, keeping the plate's metal",
      .params = {ParamSpec::number("radius", "m",
                                   "smoothing length along the plate's arc: the passes spread a vertex over this "
                                   "standard deviation whatever the mesh (a sine mode of wavenumber k shrinks by "
                                   "exp(-k^2 radius^2 / 2)); or give passes")
                     .with_default("null")
                     .non_negative()
                     .at_most(0.5),
                 ParamSpec::integer("passes", "number of full passes (strength follows the mesh); 1 when neither this "
                                              "nor radius is given")
                     .with_default("null")
                     .at_least(0)
                     .at_most(10000)},
      .create = &make_plugin<Relaxation>,
      .check = &check};
  return plugin_info;
}

}  // namespace millsim_smoother_relaxation

MILLSIM_PLUGIN(millsim_smoother_relaxation::info)
