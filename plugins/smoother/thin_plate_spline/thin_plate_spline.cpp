// Smoother `thin_plate_spline`: the plate's height above the shell h(s, y) (s the arc length
// along the shell, y the axial position, both in units of the plate's width w, the arc length of
// its sector) replaced by the thin-plate smoothing spline f that minimises
//   p (1/n) sum_i (h_i - f(s_i, y_i))^2 + (1 - p) J(f),
// J the bending energy (integral of f_ss^2 + 2 f_sy^2 + f_yy^2) and n the number of data points;
// p = 1 interpolates, p = 0 is the least-squares plane (docs/wear-study.md#smoothers); a sine of
// k radians per plate width shrinks by about 1 / (1 + (1 - p) / p a k^4), a the fitted area in
// plate widths squared, so smoothing over parts of a plate needs p within 1e-4 of 1. Lengths in
// plate widths and the mean over the points make p dimensionless: the same p smooths a plate
// drawn in any unit, and at any point density, alike. The data are the plate's points (twins
// once) and their copies in the neighbouring plates (and slices, with periodic ends) within
// `margin` of the plate's width (length), so the spline sees across plate edges. Vertices keep
// their angle and y; only their distance from the axis changes, and the plate keeps its metal
// (keep_volume). Solved densely with Eigen (a plate has at most a few thousand points).
#include <millsim/plugin.hpp>

#include <Eigen/Dense>

#include <cmath>

namespace millsim_smoother_thin_plate_spline {

using namespace millsim;

struct Sample {
  double s, y, h;
};

/// Green's function of the bending energy: J(f) = 8 pi c' K c for f = sum c_j G(|x - x_j|) + plane.
double green(double r2) { return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0; }  // r^2 log r

class ThinPlateSpline final : public Smoother {
 public:
  explicit ThinPlateSpline(const PluginArgs& args)
      : p_(args.params.number("p")), margin_(args.params.number("margin")) {}

  void smooth(PlateSurface& plate) override {
    const PlateSurface given = plate;
    const std::vector<Sample> data = samples(plate);
    const Eigen::VectorXd c = coefficients(data);
    // once per physical point, the mean of the spline at its vertices (twins on opposite edges or
    // ends, where the spline differs a little): every twin the same distance from the axis, so
    // the plates still tile
    for (const std::vector<int>& members : plate.twins) {
      double f = 0.0;
      for (int m : members) f += spline(c, data, plate, plate.vertices[static_cast<std::size_t>(m)]);
      f /= static_cast<double>(members.size());
      for (int m : members) {
        Vec3& twin = plate.vertices[static_cast<std::size_t>(m)];
        const double r_old = std::hypot(twin.x(), twin.z()), r_new = plate.shell_radius - f;
        twin.x() *= r_new / r_old;
        twin.z() *= r_new / r_old;
      }
    }
    keep_volume(plate, given);
  }

 private:
  static double arc(const PlateSurface& plate, const Vec3& p) { return plate.shell_radius * plate.angle(p); }
  /// The spline's height above the shell at `v`.
  static double spline(const Eigen::VectorXd& c, const std::vector<Sample>& data, const PlateSurface& plate, const Vec3& v) {
    const std::size_t n = data.size();
    const double s = arc(plate, v) / width(plate), y = v.y() / width(plate);
    double f = c[static_cast<Eigen::Index>(n)] + c[static_cast<Eigen::Index>(n + 1)] * s + c[static_cast<Eigen::Index>(n + 2)] * y;
    for (std::size_t j = 0; j < n; ++j)
      f += c[static_cast<Eigen::Index>(j)] * green((s - data[j].s) * (s - data[j].s) + (y - data[j].y) * (y - data[j].y));
    return f;
  }
  /// The unit of s and y: the plate's width along the shell.
  static double width(const PlateSurface& plate) { return plate.shell_radius * plate.sector; }

  std::vector<Sample> samples(const PlateSurface& plate) const {
    std::vector<Sample> out;
    const double width = plate.shell_radius * plate.sector, length = plate.length();
    const int axial = plate.periodic_ends ? 1 : 0;
    for (const std::vector<int>& members : plate.twins) {
      const Vec3& p = plate.vertices[static_cast<std::size_t>(members.front())];
      for (int a = -1; a <= 1; ++a)
        for (int e = -axial; e <= axial; ++e) {
          const Vec3 q = plate.moved(p, {a, e});
          const double s = arc(plate, q);
          const bool inside_s = s >= -margin_ * width - 1e-12 && s <= (1.0 + margin_) * width + 1e-12;
          const bool inside_y = q.y() >= plate.y_low - margin_ * length - 1e-12 &&
                                q.y() <= plate.y_high + margin_ * length + 1e-12;
          if ((a == 0 && e == 0) || (margin_ > 0.0 && inside_s && inside_y))
            out.push_back({s / width, q.y() / width, plate.height(q)});
        }
    }
    return out;
  }

  /// Kernel weights (n) then the plane's constant, s and y coefficients.
  Eigen::VectorXd coefficients(const std::vector<Sample>& data) const {
    const auto n = static_cast<Eigen::Index>(data.size());
    Eigen::MatrixXd P(n, 3);
    Eigen::VectorXd h(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      P.row(i) << 1.0, data[static_cast<std::size_t>(i)].s, data[static_cast<std::size_t>(i)].y;
      h[i] = data[static_cast<std::size_t>(i)].h;
    }
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n + 3);
    if (p_ <= 0.0) {  // no weight on the data: the least-squares plane
      out.tail(3) = P.colPivHouseholderQr().solve(h);
      return out;
    }
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 3, n + 3);
    // p (1/n) |h - f|^2 + (1 - p) J with J = 8 pi c'Kc: (K + 8 pi n (1 - p) / p) c + P a = h
    const double lambda = 8.0 * M_PI * static_cast<double>(n) * (1.0 - p_) / p_;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const Sample &a = data[static_cast<std::size_t>(i)], &b = data[static_cast<std::size_t>(j)];
        A(i, j) = green((a.s - b.s) * (a.s - b.s) + (a.y - b.y) * (a.y - b.y));
      }
      A(i, i) += lambda;
    }
    A.block(0, n, n, 3) = P;
    A.block(n, 0, 3, n) = P.transpose();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 3);
    rhs.head(n) = h;
    out = A.fullPivLu().solve(rhs);
    return out;
  }

  double p_, margin_;
};

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::smoother,
      .name = "thin_plate_spline",
      .summary = "thin-plate smoothing spline of the height above the shell over (arc length, axial position)",
      .params = {ParamSpec::number("p", "-", "smoothing parameter, dimensionless (lengths in plate widths, the data term a mean over the points): 1 interpolates, 0 gives the least-squares plane")
                     .with_default("0.99999").non_negative().at_most(1.0),
                 ParamSpec::number("margin", "-", "fraction of the plate's width (and length) of neighbouring copies fitted too")
                     .with_default("0.25").non_negative().at_most(1.0)},
      .create = &make_plugin<ThinPlateSpline>};
  return plugin_info;
}

}  // namespace millsim_smoother_thin_plate_spline

MILLSIM_PLUGIN(millsim_smoother_thin_plate_spline::info)
