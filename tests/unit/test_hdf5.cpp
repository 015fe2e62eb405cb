// The HDF5 wrapper's reading checks on shapes a damaged or foreign file can hold.
#include "../support.hpp"

#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>

#include <catch2/catch.hpp>
#include <hdf5.h>

using namespace test_support;
using Catch::Matchers::Contains;

namespace {

/// A file with one 2-dimensional dataset of doubles `rows` x `columns`, written with HDF5 itself
/// (millsim's writer never makes a dataset without columns).
fs::path file_with_dataset(const std::string& name, hsize_t rows, hsize_t columns) {
  const fs::path file = scratch_dir("hdf5_" + name) / "data.h5";
  const hid_t id = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[2] = {rows, columns};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t dataset = H5Dcreate2(id, "values", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<double> zeros(rows * columns, 0.0);
  if (rows * columns > 0) H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(id);
  return file;
}

}  // namespace

TEST_CASE("datasets of the wrong shape are refused with what they hold", "[hdf5]") {
  const millsim::H5File empty = millsim::H5File::open(file_with_dataset("no_columns", 5, 0));
  CHECK_THAT(input_error_of([&] { empty.read_doubles("values", 3); }), Contains("values: the dataset has no columns (5 x 0)"));
  const millsim::H5File two = millsim::H5File::open(file_with_dataset("two_columns", 4, 2));
  CHECK_THAT(input_error_of([&] { two.read_vec3("values"); }), Contains("values: expected 3 column(s), found 2"));
  CHECK(two.read_doubles("values", 2).size() == 8);
}
