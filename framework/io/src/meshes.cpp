#include <millsim/error.hpp>
#include <millsim/io/meshes.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numbers>

namespace millsim {

namespace {

/// Whether VTK's reader takes the file for binary: vtksys's DetectFileType, which looks at the
/// first 256 bytes and calls the file binary when 5 % of them or more are not text.
bool read_as_binary(const std::string& head) {
  const std::size_t n = head.size();
  if (n == 0) return true;
  const auto binary = std::count_if(head.begin(), head.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return !(u == '\n' || u == '\r' || u == '\t' || (u >= 0x20 && u <= 0x7f));
  });
  return static_cast<double>(binary) / static_cast<double>(n) >= 0.05;
}

/// Refuses a file VTK would read as a binary STL although it is shorter than its triangle count
/// needs (84 + 50 bytes a triangle): VTK takes bytes 80-83 as the count and allocates for it
/// (tests/fuzz, docs/reliability.md#fuzzing). Whatever VTK reads as ASCII goes to it unchanged.
void check_stl_layout(const std::filesystem::path& file) {
  const std::uintmax_t size = std::filesystem::file_size(file);
  std::string head(std::min<std::uintmax_t>(size, 256), '\0');  // all VTK and the header need
  std::ifstream(file, std::ios::binary).read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!read_as_binary(head)) return;
  if (size < 84)
    throw InputError(file.string() + ": not an STL file: binary (not text), and " + std::to_string(size) +
                     " bytes, shorter than a binary STL's 84-byte header");
  std::uint32_t triangles = 0;  // little-endian, as the format
  std::memcpy(&triangles, head.data() + 80, sizeof triangles);
  const std::uint64_t needed = 84 + 50 * static_cast<std::uint64_t>(triangles);
  if (size < needed)
    throw InputError(file.string() + ": a binary STL whose header gives " + std::to_string(triangles) +
                     " triangles, which take " + std::to_string(needed) + " bytes; the file has " +
                     std::to_string(size) + " (truncated or not an STL file)");
}

}  // namespace

Mesh read_stl(const std::filesystem::path& file, double scale) {
  require_readable_file(file, "STL file");
  check_stl_layout(file);
  vtkNew<vtkSTLReader> reader;
  reader->SetFileName(file.c_str());
  reader->MergingOn();
  reader->Update();
  vtkPolyData* data = reader->GetOutput();
  if (data == nullptr || data->GetNumberOfPolys() == 0)
    throw InputError(file.string() + ": no triangles could be read from this STL file");
  Mesh mesh;
  mesh.vertices.reserve(data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) {
    double p[3];
    data->GetPoint(i, p);
    mesh.vertices.emplace_back(scale * p[0], scale * p[1], scale * p[2]);
    if (!mesh.vertices.back().allFinite())
      throw InputError(file.string() + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  vtkCellArray* polys = data->GetPolys();
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  while (polys->GetNextCell(ids)) {
    if (ids->GetNumberOfIds() != 3) throw InputError(file.string() + ": a facet is not a triangle");
    mesh.triangles.emplace_back(ids->GetId(0), ids->GetId(1), ids->GetId(2));
  }
  mesh.update_facet_geometry();
  return mesh;
}

namespace {

/// The mesh's triangles as VTK polydata, vertices placed by `placement` (double precision).
vtkSmartPointer<vtkPolyData> to_polydata(const Mesh& mesh, const Eigen::Isometry3d& placement) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const Vec3& v : mesh.vertices) {
    const Vec3 p = placement * v;
    points->InsertNextPoint(p.data());
  }
  vtkNew<vtkCellArray> cells;
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(cells);
  return data;
}

}  // namespace

void write_stl(const Mesh& mesh, const std::filesystem::path& file) {
  const auto data = to_polydata(mesh, Eigen::Isometry3d::Identity());
  vtkNew<vtkSTLWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(data);
  writer->SetFileTypeToBinary();
  if (writer->Write() != 1) throw InputError(file.string() + ": cannot write STL file");
}

void write_vtp(const Mesh& mesh, const std::filesystem::path& file, const Eigen::Isometry3d& placement,
               const std::vector<FacetField>& fields) {
  const auto data = to_polydata(mesh, placement);
  const auto facets = static_cast<vtkIdType>(mesh.facets());
  auto add_int = [&](const char* name, const std::vector<int>& values) {
    vtkNew<vtkIntArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(facets);
    for (vtkIdType f = 0; f < facets; ++f) a->SetValue(f, f < static_cast<vtkIdType>(values.size()) ? values[f] : -1);
    data->GetCellData()->AddArray(a);
  };
  add_int("plate", mesh.plate);
  add_int("segment", mesh.segment);
  add_int("row", mesh.row);
  std::vector<FacetField> all{{"area", mesh.area}};
  all.insert(all.end(), fields.begin(), fields.end());
  for (const FacetField& field : all) {
    if (field.values.size() != mesh.facets())
      throw std::invalid_argument("write_vtp: field " + field.name + " has not one value per facet");
    vtkNew<vtkDoubleArray> a;
    a->SetName(field.name.c_str());
    a->SetNumberOfTuples(facets);
    for (vtkIdType f = 0; f < facets; ++f) a->SetValue(f, field.values[f]);
    data->GetCellData()->AddArray(a);
  }
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToBinary();
  if (writer->Write() != 1) throw InputError(file.string() + ": cannot write the VTK file (is the folder writable?)");
}

Mesh make_cylinder(double radius, double length, int segments, int rows) {
  if (!(radius > 0.0) || !(length > 0.0) || segments < 3 || rows < 1)
    throw InputError("cylinder: need radius > 0, length > 0, segments >= 3, rows >= 1");
  Mesh mesh;
  for (int j = 0; j <= rows; ++j) {
    const double y = -0.5 * length + length * j / rows;
    for (int i = 0; i < segments; ++i) {
      const double angle = 2.0 * std::numbers::pi * i / segments;
      mesh.vertices.emplace_back(radius * std::cos(angle), y, radius * std::sin(angle));
    }
  }
  auto index = [segments](int i, int j) { return j * segments + (i % segments); };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < segments; ++i) {
      // Counter-clockwise seen from the axis, so (v1 - v0) x (v2 - v0) points inwards.
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i, j + 1));
      mesh.triangles.emplace_back(index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
      for (int k = 0; k < 2; ++k) {
        mesh.plate.push_back(i);
        mesh.row.push_back(j);
      }
    }
  }
  mesh.update_facet_geometry();
  return mesh;
}

}  // namespace millsim
