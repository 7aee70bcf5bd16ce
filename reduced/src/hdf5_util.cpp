#include "hdf5_util.hpp"

#include <stdexcept>

namespace reduced::h5 {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
  if (id_ < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

Handle::~Handle() {
  if (id_ >= 0) close_(id_);
}

namespace {
// HDF5 prints its own error stack by default; our exceptions carry the message instead.
void silence() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}
}  // namespace

Handle create_file(const std::string& path) {
  silence();
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), &H5Fclose,
                "create " + path);
}

Handle open_file_read(const std::string& path) {
  silence();
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), &H5Fclose, "open " + path);
}

Handle create_group(const Handle& parent, const std::string& name) {
  return Handle(H5Gcreate2(parent.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                &H5Gclose, "create group " + name);
}

bool exists(const Handle& parent, const std::string& name) {
  return H5Lexists(parent.get(), name.c_str(), H5P_DEFAULT) > 0;
}

void write_matrix(const Handle& parent, const std::string& name, const std::vector<double>& rows,
                  size_t n_rows, size_t n_cols) {
  const hsize_t dims[2] = {n_rows, n_cols};
  Handle space(H5Screate_simple(n_cols == 0 ? 1 : 2, dims, nullptr), &H5Sclose,
               "dataspace " + name);
  Handle set(H5Dcreate2(parent.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT,
                        H5P_DEFAULT, H5P_DEFAULT),
             &H5Dclose, "create dataset " + name);
  check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()),
        "write dataset " + name);
}

void write_vector(const Handle& parent, const std::string& name, const std::vector<double>& v) {
  write_matrix(parent, name, v, v.size(), 0);
}

std::vector<double> read_vector(const Handle& parent, const std::string& name,
                                const std::string& where) {
  if (!exists(parent, name))
    throw std::invalid_argument(where + ": dataset " + name + " is missing");
  Handle set(H5Dopen2(parent.get(), name.c_str(), H5P_DEFAULT), &H5Dclose, "open dataset " + name);
  Handle space(H5Dget_space(set.get()), &H5Sclose, "dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 1)
    throw std::invalid_argument(where + ": dataset " + name + " has rank " +
                                std::to_string(rank) + ", must be 1-D");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  std::vector<double> v(n);
  check(H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
        "read dataset " + name);
  return v;
}

void write_attribute(const Handle& obj, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), &H5Sclose, "scalar dataspace");
  Handle attr(H5Acreate2(obj.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT,
                         H5P_DEFAULT),
              &H5Aclose, "create attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void write_attribute(const Handle& obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), &H5Tclose, "string type");
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), "string size");
  Handle space(H5Screate(H5S_SCALAR), &H5Sclose, "scalar dataspace");
  Handle attr(H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                         H5P_DEFAULT),
              &H5Aclose, "create attribute " + name);
  check(H5Awrite(attr.get(), type.get(), value.c_str()), "write attribute " + name);
}

}  // namespace reduced::h5
