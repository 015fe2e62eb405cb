#pragma once
/// Helpers for recorder plugins that write tables at a record interval, and keep what they
/// need to resume a run from a checkpoint (docs/reliability.md): each has save(state, prefix)
/// and restore(state, prefix) for its part of the recorder's PluginState.
#include <millsim/error.hpp>
#include <millsim/plugin.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

/// Record times at t = 0 and every multiple of an interval, robust to a dt that does not divide
/// the interval (the step nearest each record time records).
class RecordSchedule {
 public:
  explicit RecordSchedule(double interval) : interval_(interval) {}
  bool due(const StepContext& step) {
    if (step.time + 0.5 * step.dt < next_time_) return false;
    next_time_ = (std::floor(step.time / interval_ + 0.5) + 1.0) * interval_;
    return true;
  }
  void save(PluginState& state, const std::string& prefix = "") const { state[prefix + "next_record_s"] = {next_time_}; }
  void restore(const PluginState& state, const std::string& prefix = "") {
    next_time_ = saved_values(state, prefix + "next_record_s", 1).front();
  }

 private:
  double interval_;
  double next_time_ = 0.0;
};

/// Averages of the power terms over each record interval, from the work integrals (so that the
/// mean of a run of intervals is the energy over their duration).
class IntervalAverages {
 public:
  /// The averages since the last call (zero at the first), then starts the next interval.
  PowerTerms next(const EnergyLedger& e, double time) {
    const double span = time - last_time_;
    auto average = [&](double now, double before) { return started_ && span > 0.0 ? (now - before) / span : 0.0; };
    const PowerTerms& w = e.work;
    PowerTerms a;
    a.drive = average(w.drive, last_.drive);
    a.normal = average(w.normal, last_.normal);
    a.tangential = average(w.tangential, last_.tangential);
    a.sliding = average(w.sliding, last_.sliding);
    a.clamp = average(w.clamp, last_.clamp);
    last_ = w;
    last_time_ = time;
    started_ = true;
    return a;
  }
  void save(PluginState& state, const std::string& prefix = "") const {
    state[prefix + "interval_start"] = {last_.drive, last_.normal, last_.tangential, last_.sliding, last_.clamp, last_time_,
                                        started_ ? 1.0 : 0.0};
  }
  void restore(const PluginState& state, const std::string& prefix = "") {
    const std::vector<double>& v = saved_values(state, prefix + "interval_start", 7);
    last_ = {v[0], v[1], v[2], v[3], v[4]};
    last_time_ = v[5];
    started_ = v[6] != 0.0;
  }

 private:
  PowerTerms last_;
  double last_time_ = 0.0;
  bool started_ = false;
};

/// The energy bookkeeping's columns as recorders write them:
/// names with their SI unit, then per record the values in the same order - time; drive power
/// in total and per body; normal, tangential, sliding, clamp and total dissipation; the same as
/// averages over the record interval, plus the artificial power; the work integrals; kinetic and
/// potential energy.
class EnergyColumns {
 public:
  explicit EnergyColumns(const Scene& scene) {
    names_ = {"time_s", "drive_W"};
    for (const Mesh& mesh : scene.meshes) names_.push_back("drive_" + mesh.name + "_W");
    for (const Plane& plane : scene.planes) names_.push_back("drive_" + plane.name + "_W");
    for (const char* name : {"normal_W", "tangential_W", "sliding_W", "clamp_W", "dissipation_W", "drive_avg_W",
                             "normal_avg_W", "tangential_avg_W", "sliding_avg_W", "clamp_avg_W", "dissipation_avg_W",
                             "artificial_avg_W", "drive_J", "normal_J", "tangential_J", "sliding_J", "clamp_J",
                             "kinetic_J", "potential_J"})
      names_.push_back(name);
    if (!scene.meshes.empty())  // the ball-liner part of the dissipation integrals (what wear measures compare with)
      for (const char* name : {"mesh_normal_J", "mesh_tangential_J", "mesh_sliding_J", "mesh_clamp_J"}) names_.push_back(name);
  }
  const std::vector<std::string>& names() const { return names_; }
  void save(PluginState& state, const std::string& prefix = "") const { averages_.save(state, prefix); }
  void restore(const PluginState& state, const std::string& prefix = "") { averages_.restore(state, prefix); }

  /// This record's values; the averages cover the time since the previous call.
  const std::vector<double>& values(const EnergyLedger& e, double time) {
    const PowerTerms &p = e.power, &w = e.work;
    const PowerTerms a = averages_.next(e, time);
    values_ = {time, p.drive};
    values_.insert(values_.end(), e.mesh_drive.begin(), e.mesh_drive.end());
    values_.insert(values_.end(), e.plane_drive.begin(), e.plane_drive.end());
    values_.insert(values_.end(), {p.normal, p.tangential, p.sliding, p.clamp, p.dissipation(), a.drive, a.normal,
                                   a.tangential, a.sliding, a.clamp, a.dissipation(), a.drive - a.dissipation(), w.drive,
                                   w.normal, w.tangential, w.sliding, w.clamp, e.kinetic, e.potential});
    if (values_.size() < names_.size()) {
      const PowerTerms& m = e.mesh_work;
      values_.insert(values_.end(), {m.normal, m.tangential, m.sliding, m.clamp});
    }
    return values_;
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> values_;
  IntervalAverages averages_;
};

/// The spheres' centre of gravity (mass-weighted mean position) and total mass.
inline std::pair<Vec3, double> centre_of_gravity(const Spheres& s) {
  Vec3 moment = Vec3::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    moment += s.m[i] * s.x[i];
    mass += s.m[i];
  }
  return {mass > 0.0 ? Vec3(moment / mass) : Vec3::Zero(), mass};
}

/// The parameters of a table recorder: interval, file name, significant digits.
inline ParamSpecs table_recorder_params(const std::string& default_file, int default_precision) {
  return {ParamSpec::number("interval", "s", "time between records (the first is at t = 0)").positive(),
          ParamSpec::string("file", "file name in the output folder").with_default(default_file),
          ParamSpec::integer("precision", "significant digits")
              .with_default(std::to_string(default_precision))
              .at_least(1)
              .at_most(17)};
}

/// A CSV file in the output folder, opened from a table recorder's `file` and `precision`.
/// Rows go to row() and reach the file whole with commit(), so that a run killed at any moment
/// leaves the table readable up to its last committed row. When the run resumes from a
/// checkpoint (PluginArgs::resuming) the file is opened as it is and restore() cuts it back to
/// the length save() noted then.
class CsvTable {
 public:
  CsvTable(const PluginArgs& args, const std::string& recorder)
      : recorder_(recorder), path_(args.output_dir / args.params.string("file")) {
    if (args.resuming && !std::filesystem::exists(path_))
      throw InputError(recorder_ + ": cannot resume: " + path_.string() + " is missing (the run folder was changed)");
    out_.open(path_, args.resuming ? std::ios::in | std::ios::out : std::ios::out | std::ios::trunc);
    if (!out_) throw InputError(recorder_ + ": cannot write " + path_.string());
    const int precision = static_cast<int>(args.params.integer("precision"));
    out_ << std::setprecision(precision);
    row_ << std::setprecision(precision);
  }
  /// The next row (or rows) to write, empty.
  std::ostream& row() {
    row_.str("");
    return row_;
  }
  /// Writes what row() was given to the file in one piece.
  void commit() {
    out_ << row_.str();
    out_.flush();
    if (!out_) throw std::runtime_error(recorder_ + ": error while writing " + path_.string());
  }
  std::ofstream& out() { return out_; }
  /// Flushes and closes; throws if anything failed to be written.
  void close() {
    out_.flush();
    if (!out_) throw std::runtime_error(recorder_ + ": error while writing " + path_.string());
    out_.close();
  }
  /// The file's length now (everything committed).
  void save(PluginState& state, const std::string& prefix = "") const {
    out_.flush();
    state[prefix + "file_bytes"] = {static_cast<double>(out_.tellp())};
  }
  /// Cuts the file back to the length save() noted and goes on writing at its end.
  void restore(const PluginState& state, const std::string& prefix = "") {
    const auto bytes = static_cast<std::uintmax_t>(saved_values(state, prefix + "file_bytes", 1).front());
    out_.close();
    if (std::filesystem::file_size(path_) < bytes)
      throw InputError(recorder_ + ": cannot resume: " + path_.string() + " is shorter than at the checkpoint");
    std::filesystem::resize_file(path_, bytes);
    out_.open(path_, std::ios::out | std::ios::app);
    out_ << std::setprecision(static_cast<int>(row_.precision()));
    if (!out_) throw InputError(recorder_ + ": cannot write " + path_.string());
  }

 private:
  std::string recorder_;
  std::filesystem::path path_;
  mutable std::ofstream out_;  // save() flushes it
  std::ostringstream row_;
};

/// A recorder's state from its parts' save(state) (RecordSchedule, CsvTable, ...), and back.
template <class... Parts>
PluginState saved_parts(const Parts&... parts) {
  PluginState state;
  (parts.save(state), ...);
  return state;
}
template <class... Parts>
void restore_parts(const PluginState& state, Parts&... parts) {
  (parts.restore(state), ...);
}

}  // namespace millsim
