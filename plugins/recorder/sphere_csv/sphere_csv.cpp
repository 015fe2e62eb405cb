// Recorder `sphere_csv`: sphere states at a record interval, one CSV table for the whole run.
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

namespace millsim::plugins {

class SphereCsv final : public Recorder {
 public:
  explicit SphereCsv(const PluginArgs& args) : schedule_(args.params.number("interval")), table_(args, "sphere_csv") {
    table_.row() << "time_s,step,id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,radius_m\n";
    table_.commit();
  }

  void record(const Scene& scene, const ContactList&, const StepContext& step) override {
    if (!schedule_.due(step)) return;
    std::ostream& out = table_.row();
    const Spheres& s = scene.spheres;
    for (const std::uint32_t i : s.indices_by_id()) {  // rows by id: the same sphere in the same row each time
      out << step.time << ',' << step.step << ',' << s.id[i];
      for (const Vec3* v : {&s.x[i], &s.v[i], &s.w[i]}) out << ',' << v->x() << ',' << v->y() << ',' << v->z();
      out << ',' << s.r[i] << '\n';
    }
    table_.commit();  // the record's rows in one piece
  }

  void finish() override { table_.close(); }

  PluginState save_state() const override { return saved_parts(schedule_, table_); }
  void restore_state(const PluginState& state) override { restore_parts(state, schedule_, table_); }

 private:
  RecordSchedule schedule_;
  CsvTable table_;
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::recorder,
      .name = "sphere_csv",
      .summary = "sphere positions, velocities (leapfrog half-step values) and radii every `interval`, as one CSV table",
      .params = table_recorder_params("spheres.csv", 9),
      .create = &make_plugin<SphereCsv>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
