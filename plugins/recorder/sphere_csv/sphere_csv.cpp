// Recorder `sphere_csv`: sphere states at a record interval, one CSV table for the whole run.
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>

namespace millsim::plugins {

class SphereCsv final : public Recorder {
 public:
  explicit SphereCsv(const PluginArgs& args)
      : interval_(args.params.number("interval")), path_(args.output_dir / args.params.string("file")) {
    out_.open(path_);
    if (!out_) throw InputError("sphere_csv: cannot write " + path_.string());
    out_ << std::setprecision(static_cast<int>(args.params.integer("precision")));
    out_ << "time_s,step,id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,radius_m\n";
  }

  void record(const Scene& scene, const ContactList&, const StepContext& step) override {
    // Record times are multiples of the interval; compare in steps so rounding cannot skip one.
    if (step.time + 0.5 * step.dt < next_time_) return;
    next_time_ = (std::floor(step.time / interval_ + 0.5) + 1.0) * interval_;
    const Spheres& s = scene.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      out_ << step.time << ',' << step.step << ',' << i;
      for (const Vec3* v : {&s.x[i], &s.v[i], &s.w[i]}) out_ << ',' << v->x() << ',' << v->y() << ',' << v->z();
      out_ << ',' << s.r[i] << '\n';
    }
  }

  void finish() override {
    out_.flush();
    if (!out_) throw std::runtime_error("sphere_csv: error while writing " + path_.string());
    out_.close();
  }

 private:
  double interval_;
  double next_time_ = 0.0;
  std::filesystem::path path_;
  std::ofstream out_;
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<SphereCsv>(args); }

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version,
      PluginKind::recorder,
      "sphere_csv",
      "sphere positions, velocities (leapfrog half-step values) and radii every `interval`, as one CSV table",
      {ParamSpec::number("interval", "s", "time between records (the first is at t = 0)").positive(),
       ParamSpec::string("file", "file name in the output folder").with_default("spheres.csv"),
       ParamSpec::integer("precision", "significant digits").with_default("9").at_least(1).at_most(17)},
      &create,
      nullptr,
      false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
