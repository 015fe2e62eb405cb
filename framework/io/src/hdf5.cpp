#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>

#include <hdf5.h>

#include <limits>
#include <mutex>

namespace millsim {

namespace fs = std::filesystem;

namespace {

static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is stored as std::int64_t");

/// HDF5 prints its error stack to stderr by default; millsim reports errors itself.
void silence_hdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

/// Closes an HDF5 handle at scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

/// Object creation properties without timestamps: identical data, identical bytes.
hid_t untimed(hid_t property_class) {
  const hid_t properties = H5Pcreate(property_class);
  H5Pset_obj_track_times(properties, 0);
  return properties;
}

}  // namespace

H5File H5File::create(const fs::path& file) {
  silence_hdf5();
  const hid_t id = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw InputError(file.string() + ": cannot create the HDF5 file (is the folder writable?)");
  return H5File(file, id);
}

H5File H5File::open(const fs::path& file) {
  silence_hdf5();
  require_readable_file(file);
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(file.string() + ": not an HDF5 file, or it cannot be read");
  return H5File(file, id);
}

H5File::H5File(H5File&& other) noexcept : path_(std::move(other.path_)), id_(other.id_) { other.id_ = -1; }

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    path_ = std::move(other.path_);
    id_ = other.id_;
    other.id_ = -1;
  }
  return *this;
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

void H5File::fail(const std::string& object, const std::string& what) const {
  throw InputError(path_.string() + ": " + object + ": " + what);
}

std::int64_t H5File::open_group_for(const std::string& name) {
  // every group on the way to the object, created when missing
  std::size_t at = name.find('/', name.front() == '/' ? 1 : 0);
  while (at != std::string::npos) {
    const std::string group = name.substr(0, at);
    if (H5Lexists(id_, group.c_str(), H5P_DEFAULT) <= 0) {
      Handle properties{untimed(H5P_GROUP_CREATE), H5Pclose};
      Handle created{H5Gcreate2(id_, group.c_str(), H5P_DEFAULT, properties.id, H5P_DEFAULT), H5Gclose};
      if (created.id < 0) fail(group, "cannot create the group");
    }
    at = name.find('/', at + 1);
  }
  return id_;
}

void H5File::write_raw(const std::string& name, std::int64_t memory_type, const void* data, std::size_t rows,
                       std::size_t columns) {
  open_group_for(name);
  const hsize_t dims[2] = {rows, columns};
  Handle space{H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose};
  Handle properties{untimed(H5P_DATASET_CREATE), H5Pclose};
  Handle dataset{H5Dcreate2(id_, name.c_str(), memory_type, space.id, H5P_DEFAULT, properties.id, H5P_DEFAULT),
                 H5Dclose};
  if (dataset.id < 0) fail(name, "cannot create the dataset (does it exist already?)");
  if (rows > 0 && H5Dwrite(dataset.id, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(name, "cannot write the dataset (disk full?)");
}

void H5File::write(const std::string& name, const std::vector<double>& values, std::size_t columns) {
  write_raw(name, H5T_NATIVE_DOUBLE, values.data(), values.size() / columns, columns);
}

void H5File::write(const std::string& name, const std::vector<std::int32_t>& values, std::size_t columns) {
  write_raw(name, H5T_NATIVE_INT32, values.data(), values.size() / columns, columns);
}

void H5File::write(const std::string& name, const std::vector<std::uint8_t>& values) {
  write_raw(name, H5T_NATIVE_UINT8, values.data(), values.size(), 1);
}

void H5File::write(const std::string& name, const std::vector<Vec3>& values) {
  // Eigen's Vector3d is three contiguous doubles without padding
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  write_raw(name, H5T_NATIVE_DOUBLE, values.data(), values.size(), 3);
}

namespace {

void write_attribute(hid_t file, const std::string& object, const std::string& key, hid_t type, const void* value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists_by_name(file, object.c_str(), key.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(file, object.c_str(), key.c_str(), H5P_DEFAULT);
  Handle attribute{H5Acreate_by_name(file, object.c_str(), key.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT,
                                     H5P_DEFAULT),
                   H5Aclose};
  if (attribute.id < 0 || H5Awrite(attribute.id, type, value) < 0)
    throw InputError("cannot write the attribute " + key + " of " + object);
}

}  // namespace

void H5File::set_attribute(const std::string& object, const std::string& key, double value) {
  write_attribute(id_, object, key, H5T_NATIVE_DOUBLE, &value);
}

void H5File::set_attribute(const std::string& object, const std::string& key, std::int64_t value) {
  write_attribute(id_, object, key, H5T_NATIVE_INT64, &value);
}

void H5File::set_attribute(const std::string& object, const std::string& key, const std::string& value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  write_attribute(id_, object, key, type.id, padded.data());
}

bool H5File::has(const std::string& name) const {
  // each level must exist for H5Lexists on the full path to be meaningful
  std::size_t at = name.find('/', name.front() == '/' ? 1 : 0);
  while (true) {
    const std::string part = at == std::string::npos ? name : name.substr(0, at);
    if (H5Lexists(id_, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (at == std::string::npos) return true;
    at = name.find('/', at + 1);
  }
}

namespace {

/// millsim writes its datasets and attributes uncompressed: one that claims more bytes than the
/// whole file holds is damaged, and is refused before anything is allocated for it.
bool fits_in_file(hid_t file, hsize_t count, hsize_t element_size) {
  hsize_t file_size = 0;
  if (H5Fget_filesize(file, &file_size) < 0) return false;
  return element_size > 0 && count <= file_size / element_size;
}

}  // namespace

std::vector<std::size_t> H5File::shape(std::int64_t dataset, const std::string& name) const {
  Handle space{H5Dget_space(dataset), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) fail(name, "expected a 1- or 2-dimensional dataset");
  hsize_t dims[2] = {0, 1};
  if (H5Sget_simple_extent_dims(space.id, dims, nullptr) < 0) fail(name, "cannot read the dataset's shape");
  Handle type{H5Dget_type(dataset), H5Tclose};
  const hsize_t element_size = type.id < 0 ? 0 : H5Tget_size(type.id);
  if (dims[1] == 0) fail(name, "the dataset has no columns (" + std::to_string(dims[0]) + " x 0)");
  if (dims[0] > std::numeric_limits<hsize_t>::max() / dims[1] || !fits_in_file(id_, dims[0] * dims[1], element_size))
    fail(name, "the dataset's shape (" + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                   ") is larger than the file: the file is damaged");
  return {static_cast<std::size_t>(dims[0]), rank == 2 ? static_cast<std::size_t>(dims[1]) : 1};
}

std::size_t H5File::rows_of(const std::string& name, std::size_t columns) const {
  if (!has(name)) fail(name, "missing dataset");
  Handle dataset{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (dataset.id < 0) fail(name, "not a dataset");
  const auto dims = shape(dataset.id, name);
  if (dims[1] != columns)
    fail(name, "expected " + std::to_string(columns) + " column(s), found " + std::to_string(dims[1]));
  return dims[0];
}

void H5File::read_raw(const std::string& name, std::int64_t memory_type, void* data, std::size_t rows) const {
  Handle dataset{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (rows > 0 && H5Dread(dataset.id, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(name, "cannot read the dataset (wrong type?)");
}

std::vector<double> H5File::read_doubles(const std::string& name, std::size_t columns) const {
  const std::size_t rows = rows_of(name, columns);
  std::vector<double> values(rows * columns);
  read_raw(name, H5T_NATIVE_DOUBLE, values.data(), rows);
  return values;
}

std::vector<std::int32_t> H5File::read_ints(const std::string& name, std::size_t columns) const {
  const std::size_t rows = rows_of(name, columns);
  std::vector<std::int32_t> values(rows * columns);
  read_raw(name, H5T_NATIVE_INT32, values.data(), rows);
  return values;
}

std::vector<Vec3> H5File::read_vec3(const std::string& name) const {
  const std::size_t rows = rows_of(name, 3);
  std::vector<Vec3> values(rows);
  read_raw(name, H5T_NATIVE_DOUBLE, values.data(), rows);
  return values;
}

namespace {

Handle open_attribute(hid_t file, const fs::path& path, const std::string& object, const std::string& key) {
  if (H5Aexists_by_name(file, object.c_str(), key.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(path.string() + ": " + object + ": missing attribute '" + key + "'");
  return Handle{H5Aopen_by_name(file, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
}

}  // namespace

double H5File::double_attribute(const std::string& object, const std::string& key) const {
  Handle attribute = open_attribute(id_, path_, object, key);
  double value = 0.0;
  if (H5Aread(attribute.id, H5T_NATIVE_DOUBLE, &value) < 0) fail(object, "attribute '" + key + "' is not a number");
  return value;
}

std::int64_t H5File::int_attribute(const std::string& object, const std::string& key) const {
  Handle attribute = open_attribute(id_, path_, object, key);
  std::int64_t value = 0;
  if (H5Aread(attribute.id, H5T_NATIVE_INT64, &value) < 0) fail(object, "attribute '" + key + "' is not an integer");
  return value;
}

std::string H5File::string_attribute(const std::string& object, const std::string& key) const {
  Handle attribute = open_attribute(id_, path_, object, key);
  Handle type{H5Aget_type(attribute.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) != 0)
    fail(object, "attribute '" + key + "' is not a fixed-length string");
  const std::size_t size = H5Tget_size(type.id);
  if (size == 0 || !fits_in_file(id_, size, 1)) fail(object, "attribute '" + key + "' is damaged");
  std::string value(size, '\0');
  Handle memory{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(memory.id, value.size());
  H5Tset_strpad(memory.id, H5T_STR_NULLPAD);
  if (H5Aread(attribute.id, memory.id, value.data()) < 0) fail(object, "cannot read attribute '" + key + "'");
  value.erase(value.find_last_not_of('\0') + 1);
  return value;
}

std::vector<std::string> H5File::members(const std::string& group) const {
  std::vector<std::string> names;
  if (!has(group)) return names;
  Handle g{H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose};
  H5G_info_t info;
  if (g.id < 0 || H5Gget_info(g.id, &info) < 0) fail(group, "not a group");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size = H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0 || !fits_in_file(id_, static_cast<hsize_t>(size), 1)) fail(group, "cannot read its members' names");
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(size));
    names.push_back(name);
  }
  return names;
}

}  // namespace millsim
