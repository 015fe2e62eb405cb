#pragma once
/// A small HDF5 file wrapper for the kernel and plugins: datasets of doubles, integers and 3-vectors
/// under slash-separated paths (groups created on the way), scalar attributes, and no object
/// timestamps, so that the same data gives byte-identical files. Errors throw InputError naming
/// the file and the object.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

class MILLSIM_API H5File {
 public:
  /// Creates (or truncates) a file for writing.
  static H5File create(const std::filesystem::path& file);
  /// Opens an existing file read-only.
  static H5File open(const std::filesystem::path& file);
  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  const std::filesystem::path& path() const { return path_; }

  void write(const std::string& name, const std::vector<double>& values, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::int32_t>& values, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::uint8_t>& values);
  void write(const std::string& name, const std::vector<Vec3>& values);  ///< an n x 3 dataset

  /// Attributes on a group or dataset (`object` "/" is the file's root group).
  void set_attribute(const std::string& object, const std::string& key, double value);
  void set_attribute(const std::string& object, const std::string& key, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& key, const std::string& value);

  bool has(const std::string& name) const;
  /// Reads a dataset; its shape must be rows x `columns` (throws otherwise).
  std::vector<double> read_doubles(const std::string& name, std::size_t columns = 1) const;
  std::vector<std::int32_t> read_ints(const std::string& name, std::size_t columns = 1) const;
  std::vector<Vec3> read_vec3(const std::string& name) const;
  double double_attribute(const std::string& object, const std::string& key) const;
  std::int64_t int_attribute(const std::string& object, const std::string& key) const;
  std::string string_attribute(const std::string& object, const std::string& key) const;
  /// Names of the members of a group (sorted).
  std::vector<std::string> members(const std::string& group) const;

 private:
  H5File(std::filesystem::path file, std::int64_t id) : path_(std::move(file)), id_(id) {}
  [[noreturn]] void fail(const std::string& object, const std::string& what) const;
  std::int64_t open_group_for(const std::string& name);  // creates parent groups, returns the parent's id
  void write_raw(const std::string& name, std::int64_t memory_type, const void* data, std::size_t rows,
                 std::size_t columns);
  std::vector<std::size_t> shape(std::int64_t dataset, const std::string& name) const;
  void read_raw(const std::string& name, std::int64_t memory_type, void* data, std::size_t rows) const;
  std::size_t rows_of(const std::string& name, std::size_t columns) const;

  std::filesystem::path path_;
  std::int64_t id_ = -1;
};

}  // namespace millsim
