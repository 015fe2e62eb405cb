// Recorders against analytic values.
#include "../support.hpp"

#include <millsim/io/hdf5.hpp>

#include <catch2/catch.hpp>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
#include <sstream>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

std::vector<std::vector<double>> read_csv_rows(const fs::path& file) {
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("centre_of_gravity_csv follows two spheres in free fall", "[recorders]") {
  // masses 1 : 8 (radii 1 : 2): x_cog = (0 + 8 * 0.9) / 9; z_cog(t) = z_cog(0) - g t^2 / 2, which
  // the leapfrog with its half first kick reproduces exactly
  const fs::path dir = scratch_dir("cog");
  write_text(dir / "fall.yaml", R"(
materials: {steel: {density: 7640}}
time: {dt: 1.0e-4, end: 0.2}
bodies:
  - {type: spheres, material: steel, radius: 0.01, positions: [[0, 0, 1]]}
  - {type: spheres, material: steel, radius: 0.02, positions: [[0.9, 0.3, 2]]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: [{type: centre_of_gravity_csv, interval: 0.05, precision: 17}]
)");
  auto r = run(cli + " run '" + (dir / "fall.yaml").string() + "' -q -o '" + (dir / "out").string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto rows = read_csv_rows(dir / "out" / "centre_of_gravity.csv");
  REQUIRE(rows.size() == 5);  // t = 0, 0.05, ..., 0.2
  const double mass = 4.0 / 3.0 * M_PI * 7640 * (std::pow(0.01, 3) + std::pow(0.02, 3));
  for (const auto& row : rows) {
    const double t = row[0];
    CHECK(row[1] == Approx(8.0 * 0.9 / 9.0).epsilon(1e-12));
    CHECK(row[2] == Approx(8.0 * 0.3 / 9.0).epsilon(1e-12));
    CHECK(row[3] == Approx((1.0 + 8.0 * 2.0) / 9.0 - 0.5 * 9.81 * t * t).epsilon(1e-12));
    CHECK(row[4] == Approx(mass).epsilon(1e-12));
  }
  CHECK(rows.back()[0] == Approx(0.2));
}

TEST_CASE("vtk_snapshots writes files VTK's own readers read back, in the lab or the liner frame", "[recorders]") {
  const fs::path dir = scratch_dir("vtk");
  const fs::path drum = source_dir / "scenarios" / "examples" / "drum.yaml";
  for (const std::string frame : {"lab", "shell"}) {
    const fs::path out = dir / frame;
    auto r = run(cli + " run '" + drum.string() + "' -q -o '" + out.string() +
                 "' --set time.end=0.3 --set 'recorders=[{type: vtk_snapshots, interval: 0.1, frame: " + frame + "}]'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string pvd = read_text(out / "vtk" / "snapshot_spheres.pvd");
    CHECK_THAT(pvd, Contains("snapshot_spheres_3.vtu") && Contains("timestep=\"0.3"));
    CHECK_THAT(read_text(out / "vtk" / "snapshot_shell.pvd"), Contains("snapshot_shell_0.vtp"));
    vtkNew<vtkXMLUnstructuredGridReader> spheres;
    spheres->SetFileName((out / "vtk" / "snapshot_spheres_3.vtu").c_str());
    spheres->Update();
    vtkUnstructuredGrid* grid = spheres->GetOutput();
    REQUIRE(grid->GetNumberOfPoints() == 200);
    CHECK(grid->GetNumberOfCells() == 200);
    vtkDataArray* radius = grid->GetPointData()->GetArray("radius");
    REQUIRE(radius != nullptr);
    CHECK(radius->GetTuple1(17) == Approx(0.005));
    REQUIRE(grid->GetPointData()->GetArray("velocity") != nullptr);
    CHECK(grid->GetPointData()->GetArray("velocity")->GetNumberOfComponents() == 3);
    vtkNew<vtkXMLPolyDataReader> shell;
    shell->SetFileName((out / "vtk" / "snapshot_shell_3.vtp").c_str());
    shell->Update();
    vtkPolyData* mesh = shell->GetOutput();
    CHECK(mesh->GetNumberOfCells() == 192);
    for (const char* field : {"plate", "segment", "row", "area", "contacts"})
      CHECK(mesh->GetCellData()->GetArray(field) != nullptr);
    double contacts = 0.0;
    for (vtkIdType f = 0; f < mesh->GetNumberOfCells(); ++f) contacts += mesh->GetCellData()->GetArray("contacts")->GetTuple1(f);
    CHECK(contacts > 10);  // the charge lies on the shell
    // in the lab frame the shell has turned by omega t; in its own frame it has not
    double p[3];
    mesh->GetPoint(0, p);
    const double angle = std::atan2(p[2], p[0]);
    // rpm -40 about +y: the angle rises by 40 rpm t, t the snapshot's time as the collection lists it
    const auto entry = pvd.rfind("timestep=\"");
    const double t = std::stod(pvd.substr(entry + 10));
    CHECK(t == Approx(0.3).margin(1e-5));
    const double turned = -40.0 * 2 * M_PI / 60.0 * t;
    if (frame == "lab") CHECK(std::remainder(angle - (-turned), 2 * M_PI) == Approx(0).margin(1e-6));
    else CHECK(angle == Approx(0).margin(1e-9));
  }
}

TEST_CASE("timeseries_hdf5 holds the values energy_csv and centre_of_gravity_csv write", "[recorders]") {
  const fs::path out = scratch_dir("timeseries");
  const fs::path drum = source_dir / "scenarios" / "examples" / "drum.yaml";
  auto r = run(cli + " run '" + drum.string() + "' -q -o '" + out.string() +
               "' --set time.end=0.2 --set 'recorders=[{type: timeseries_hdf5, interval: 0.02}, "
               "{type: energy_csv, interval: 0.02, precision: 17}, {type: centre_of_gravity_csv, interval: 0.02, "
               "precision: 17}]'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const millsim::H5File h5 = millsim::H5File::open(out / "timeseries.h5");
  const auto energy = read_csv_rows(out / "energy.csv");
  const auto cog = read_csv_rows(out / "centre_of_gravity.csv");
  const auto time = h5.read_doubles("/time_s");
  const auto drive_avg = h5.read_doubles("/drive_avg_W");
  const auto shell = h5.read_doubles("/drive_shell_W");
  const auto z = h5.read_doubles("/centre_of_gravity_z_m");
  REQUIRE(time.size() == energy.size());
  REQUIRE(time.size() == 11u);
  // the CSV's columns by name
  std::istringstream header_line(read_text(out / "energy.csv"));
  std::string header;
  std::getline(header_line, header);
  std::vector<std::string> names;
  std::istringstream cells(header);
  for (std::string name; std::getline(cells, name, ',');) names.push_back(name);
  auto at = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  REQUIRE(at("drive_avg_W") < names.size());
  for (std::size_t k = 0; k < time.size(); ++k) {
    CHECK(time[k] == Approx(energy[k][0]).epsilon(1e-15));
    CHECK(shell[k] == Approx(energy[k][at("drive_shell_W")]).epsilon(1e-15));
    CHECK(drive_avg[k] == Approx(energy[k][at("drive_avg_W")]).epsilon(1e-15));
    CHECK(z[k] == Approx(cog[k][3]).epsilon(1e-15));
  }
  CHECK(drive_avg.back() > 0.0);
}
