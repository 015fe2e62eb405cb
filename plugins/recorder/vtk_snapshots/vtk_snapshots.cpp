// Recorder `vtk_snapshots`: sphere and mesh snapshots for ParaView, written with VTK's own XML
// writers - spheres as .vtu points (radius, velocity, angular velocity, id), each mesh as .vtp
// triangles with per-facet fields (plate, segment, row, area, contacts on the facet this step,
// through millsim::write_vtp) -
// and a .pvd collection per series so that ParaView opens the whole run as one time series.
// Snapshots are in the lab frame or in a mesh's frame (the liner stands still, the charge moves).
#include <millsim/atomic_file.hpp>
#include <millsim/error.hpp>
#include <millsim/io/meshes.hpp>
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace millsim::plugins {

namespace {

namespace fs = std::filesystem;

vtkNew<vtkDoubleArray> vector_array(const char* name, vtkIdType count) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(count);
  return a;
}

template <class Array>
vtkNew<Array> scalar_array(const char* name, vtkIdType count) {
  vtkNew<Array> a;
  a->SetName(name);
  a->SetNumberOfTuples(count);
  return a;
}

/// A ParaView collection (.pvd) listing the snapshots of one series with their times.
class Collection {
 public:
  void add(double time, const std::string& file) { entries_.emplace_back(time, file); }
  void clear() { entries_.clear(); }
  std::vector<double> times() const {
    std::vector<double> t;
    for (const auto& entry : entries_) t.push_back(entry.first);
    return t;
  }
  void write(const fs::path& file) const {
    write_atomically(file, [&](const fs::path& temporary) { write_now(temporary); });
  }

 private:
  void write_now(const fs::path& file) const {
    std::ofstream out(file);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n"
        << std::setprecision(12);
    for (const auto& [time, name] : entries_)
      out << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << name << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    out.flush();
    if (!out) throw std::runtime_error("vtk_snapshots: cannot write " + file.string());
  }

  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace

class VtkSnapshots final : public Recorder {
 public:
  explicit VtkSnapshots(const PluginArgs& args)
      : schedule_(args.params.number("interval")), dir_(args.output_dir / args.params.string("folder")),
        prefix_(args.params.string("prefix")), with_meshes_(args.params.boolean("meshes")) {
    const std::string frame = args.params.string("frame");
    if (frame != "lab") {
      for (std::size_t m = 0; m < args.scene.meshes.size(); ++m)
        if (args.scene.meshes[m].name == frame) frame_mesh_ = static_cast<int>(m);
      if (frame_mesh_ < 0) {
        std::string names;
        for (const Mesh& mesh : args.scene.meshes) names += (names.empty() ? "" : ", ") + mesh.name;
        throw InputError(join_path(args.params.path(), "frame") + ": no mesh named '" + frame +
                         "' (expected 'lab' or one of: " + (names.empty() ? "none" : names) + ")");
      }
    }
    fs::create_directories(dir_);
    mesh_series_.resize(args.scene.meshes.size());
    for (const Mesh& mesh : args.scene.meshes) mesh_names_.push_back(mesh.name);
  }

  // the meshes' contact counts per facet come from the facet shares
  Needs needs() const override { return {.facet_shares = with_meshes_}; }

  void record(const Scene& scene, const ContactList& contacts, const StepContext& step) override {
    if (!schedule_.due(step)) return;
    // lab frame: meshes placed at their pose; mesh frame: spheres brought into that mesh's frame
    const Eigen::Isometry3d to_frame =
        frame_mesh_ < 0 ? Eigen::Isometry3d::Identity() : scene.meshes[frame_mesh_].motion.pose(scene.time).inverse();
    const std::string number = std::to_string(count_++);
    const std::string spheres = sphere_file(number);
    write_atomically(dir_ / spheres, [&](const fs::path& temporary) { write_spheres(scene, to_frame, temporary); });
    sphere_series_.add(step.time, spheres);
    if (!with_meshes_) return;
    facet_contacts_.clear();
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (contacts.kind[k] == ContactKind::sphere_facet)
        for (std::size_t s = contacts.share_begin[k]; s < contacts.share_end(k); ++s)
          facet_contacts_.emplace_back(contacts.body[k], contacts.share_facet[s]);
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
      const Mesh& mesh = scene.meshes[m];
      const Eigen::Isometry3d placement = to_frame * mesh.motion.pose(scene.time);
      const std::string file = mesh_file(m, number);
      write_atomically(dir_ / file, [&](const fs::path& temporary) { write_mesh(mesh, static_cast<int>(m), placement, temporary); });
      mesh_series_[m].add(step.time, file);
    }
  }

  void finish() override {
    sphere_series_.write(dir_ / (prefix_ + "_spheres.pvd"));
    if (!with_meshes_) return;
    for (std::size_t m = 0; m < mesh_series_.size(); ++m)
      mesh_series_[m].write(dir_ / (prefix_ + "_" + mesh_names_[m] + ".pvd"));
  }

  // snapshot files are written as they are taken; the state is their count and times
  PluginState save_state() const override {
    PluginState state;
    schedule_.save(state);
    state["snapshot_times"] = sphere_series_.times();
    return state;
  }
  void restore_state(const PluginState& state) override {
    schedule_.restore(state);
    const std::vector<double>& times = saved_values(state, "snapshot_times");
    count_ = static_cast<int>(times.size());
    sphere_series_.clear();
    for (auto& series : mesh_series_) series.clear();
    for (int n = 0; n < count_; ++n) {
      sphere_series_.add(times[static_cast<std::size_t>(n)], sphere_file(std::to_string(n)));
      if (with_meshes_)
        for (std::size_t m = 0; m < mesh_series_.size(); ++m)
          mesh_series_[m].add(times[static_cast<std::size_t>(n)], mesh_file(m, std::to_string(n)));
    }
  }

 private:
  std::string sphere_file(const std::string& number) const { return prefix_ + "_spheres_" + number + ".vtu"; }
  std::string mesh_file(std::size_t m, const std::string& number) const {
    return prefix_ + "_" + mesh_names_[m] + "_" + number + ".vtp";
  }

  static void write_spheres(const Scene& scene, const Eigen::Isometry3d& to_frame, const fs::path& file) {
    const Spheres& s = scene.spheres;
    const auto n = static_cast<vtkIdType>(s.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(n);
    auto velocity = vector_array("velocity", n);
    auto spin = vector_array("angular_velocity", n);
    auto radius = scalar_array<vtkDoubleArray>("radius", n);
    auto id = scalar_array<vtkIntArray>("id", n);
    vtkNew<vtkCellArray> cells;
    const Eigen::Matrix3d rotation = to_frame.linear();
    const std::vector<std::uint32_t> by_id = s.indices_by_id();  // point p is sphere id p in every snapshot
    for (vtkIdType p = 0; p < n; ++p) {
      const std::uint32_t i = by_id[p];
      const Vec3 x = to_frame * s.x[i], v = rotation * s.v[i], w = rotation * s.w[i];
      points->SetPoint(p, x.data());
      velocity->SetTuple(p, v.data());
      spin->SetTuple(p, w.data());
      radius->SetValue(p, s.r[i]);
      id->SetValue(p, s.id[i]);
      cells->InsertNextCell(1, &p);
    }
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    grid->SetCells(1 /* VTK_VERTEX */, cells);
    grid->GetPointData()->AddArray(velocity);
    grid->GetPointData()->AddArray(spin);
    grid->GetPointData()->AddArray(radius);
    grid->GetPointData()->AddArray(id);
    grid->GetPointData()->SetActiveScalars("radius");
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(file.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToBinary();
    if (writer->Write() != 1) throw std::runtime_error("vtk_snapshots: cannot write " + file.string());
  }

  void write_mesh(const Mesh& mesh, int m, const Eigen::Isometry3d& placement, const fs::path& file) {
    FacetField touching{"contacts", std::vector<double>(mesh.facets(), 0.0)};
    for (const auto& [body, facet] : facet_contacts_)
      if (body == m) touching.values[facet] += 1.0;
    write_vtp(mesh, file, placement, {touching});
  }

  RecordSchedule schedule_;
  fs::path dir_;
  std::string prefix_;
  bool with_meshes_;
  int frame_mesh_ = -1;
  int count_ = 0;
  Collection sphere_series_;
  std::vector<Collection> mesh_series_;
  std::vector<std::string> mesh_names_;
  std::vector<std::pair<int, int>> facet_contacts_;  // (mesh, facet) of this step's facet contacts
};

namespace {


const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::recorder,
      .name = "vtk_snapshots",
      .summary = "ParaView snapshots with VTK's XML writers: spheres as .vtu (radius, velocity, angular velocity, id), meshes "
      "as .vtp (plate, segment, row, area, contacts per facet), a .pvd time series each; lab or liner frame",
      .params = {ParamSpec::number("interval", "s", "time between snapshots (the first is at the start)").positive(),
       ParamSpec::string("folder", "folder in the output folder").with_default("vtk"),
       ParamSpec::string("prefix", "file name prefix").with_default("snapshot"),
       ParamSpec::string("frame", "'lab', or the name of a mesh whose frame the snapshots are in (the liner stands "
                                  "still, the charge moves through it)")
           .with_default("lab"),
       ParamSpec::boolean("meshes", "also write the meshes").with_default("true")},
      .create = &make_plugin<VtkSnapshots>};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
