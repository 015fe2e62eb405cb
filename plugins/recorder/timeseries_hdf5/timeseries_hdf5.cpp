// Recorder `timeseries_hdf5`: the power and energy bookkeeping of SPEC 1.3 and the centre of
// gravity as HDF5 time series (one 1-D dataset per quantity, SI units in each name), the same
// values energy_csv and centre_of_gravity_csv write, in one file for analysis tools (h5py,
// MATLAB, ParaView). Rows are kept in memory and written at the end (a 5 s run sampled every
// 0.01 s is 500 rows), with no object timestamps: the same run gives the same bytes.
#include <millsim/hdf5.hpp>
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

#include <map>

namespace millsim::plugins {

class TimeseriesHdf5 final : public Recorder {
 public:
  explicit TimeseriesHdf5(const PluginArgs& args)
      : schedule_(args.params.number("interval")), file_(args.output_dir / args.params.string("file")) {
    for (const Mesh& mesh : args.scene.meshes) bodies_.push_back("drive_" + mesh.name + "_W");
    for (const Plane& plane : args.scene.planes) bodies_.push_back("drive_" + plane.name + "_W");
  }

  Needs needs() const override { return {true, false}; }

  void record(const Scene& scene, const ContactList&, const StepContext& step) override {
    if (step.energy == nullptr || !schedule_.due(step)) return;
    const EnergyLedger& e = *step.energy;
    const PowerTerms& p = e.power;
    add("time_s", step.time);
    add("drive_W", p.drive);
    std::size_t body = 0;
    for (double d : e.mesh_drive) add(bodies_[body++], d);
    for (double d : e.plane_drive) add(bodies_[body++], d);
    add("normal_W", p.normal);
    add("tangential_W", p.tangential);
    add("sliding_W", p.sliding);
    add("clamp_W", p.clamp);
    add("dissipation_W", p.dissipation());
    const PowerTerms a = averages_.next(e, step.time);
    add("drive_avg_W", a.drive);
    add("normal_avg_W", a.normal);
    add("tangential_avg_W", a.tangential);
    add("sliding_avg_W", a.sliding);
    add("clamp_avg_W", a.clamp);
    add("dissipation_avg_W", a.dissipation());
    add("artificial_avg_W", a.drive - a.dissipation());
    add("kinetic_J", e.kinetic);
    add("potential_J", e.potential);
    const Vec3 centre = centre_of_gravity(scene.spheres).first;
    add("centre_of_gravity_x_m", centre.x());
    add("centre_of_gravity_y_m", centre.y());
    add("centre_of_gravity_z_m", centre.z());
  }

  void finish() override {
    H5File h5 = H5File::create(file_);
    h5.set_attribute("/", "format", std::string("millsim-timeseries"));
    for (const auto& [name, values] : columns_) h5.write("/" + name, values);
  }

 private:
  void add(const std::string& name, double value) { columns_[name].push_back(value); }

  RecordSchedule schedule_;
  std::filesystem::path file_;
  std::vector<std::string> bodies_;
  std::map<std::string, std::vector<double>> columns_;
  IntervalAverages averages_;
};

namespace {

std::unique_ptr<Plugin> create(const PluginArgs& args) { return std::make_unique<TimeseriesHdf5>(args); }

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      plugin_api_version,
      PluginKind::recorder,
      "timeseries_hdf5",
      "HDF5 time series of the power and energy bookkeeping (as energy_csv) and the centre of gravity, one dataset per "
      "quantity, written at the end",
      {ParamSpec::number("interval", "s", "time between records (the first is at the start)").positive(),
       ParamSpec::string("file", "file name in the output folder").with_default("timeseries.h5")},
      &create,
      nullptr,
      false};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
