#include "h5/h5.hpp"

#include <algorithm>

namespace h5 {

void quiet() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

namespace {
herr_t first_message(unsigned n, const H5E_error2_t* e, void* out) {
  if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}
}  // namespace

hid_t check(hid_t status, const std::string& what) {
  if (status >= 0) return status;
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_message, &detail);
  H5Eclear2(H5E_DEFAULT);
  throw Error(what + (detail.empty() ? "" : ": " + detail));
}

Handle open_file(const std::string& path, bool writable) {
  quiet();
  const hid_t id = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  return Handle(check(id, "cannot open HDF5 file " + path), H5Fclose);
}

Handle create_file(const std::string& path) {
  quiet();
  Handle f(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "cannot create HDF5 file " + path),
           H5Fclose);
  write_attribute(f.get(), "written_by", std::string(kWrittenBy));
  return f;
}

Handle open_group(hid_t loc, const std::string& name) {
  return Handle(check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "cannot open group " + name),
                H5Gclose);
}

Handle create_group(hid_t loc, const std::string& name) {
  Handle lcpl(check(H5Pcreate(H5P_LINK_CREATE), "H5Pcreate"), H5Pclose);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "H5Pset_create_intermediate_group");
  return Handle(check(H5Gcreate2(loc, name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create group " + name),
                H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  std::string prefix;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    if (end > start) {
      prefix += (prefix.empty() && path[0] != '/' ? "" : "/") + path.substr(start, end - start);
      if (check(H5Lexists(loc, prefix.c_str(), H5P_DEFAULT), "H5Lexists " + prefix) <= 0)
        return false;
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

void write_attribute(hid_t obj, const std::string& name, const AttributeValue& value) {
  if (check(H5Aexists(obj, name.c_str()), "H5Aexists " + name) > 0)
    check(H5Adelete(obj, name.c_str()), "cannot replace attribute " + name);
  Handle space(check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
  const std::string what = "cannot write attribute " + name;
  if (const auto* d = std::get_if<double>(&value)) {
    Handle a(check(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                              H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, d), what);
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    Handle a(check(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                              H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a.get(), H5T_NATIVE_INT64, i), what);
  } else {
    // Variable-length UTF-8: what h5py reads as str and other tools expect of text.
    const char* text = std::get<std::string>(value).c_str();
    Handle type(check(H5Tcopy(H5T_C_S1), what), H5Tclose);
    check(H5Tset_size(type.get(), H5T_VARIABLE), what);
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), what);
    Handle a(check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                              H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a.get(), type.get(), &text), what);
  }
}

AttributeValue read_attribute(hid_t obj, const std::string& name) {
  const std::string what = "cannot read attribute " + name;
  Handle a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), what), H5Aclose);
  Handle type(check(H5Aget_type(a.get()), what), H5Tclose);
  switch (H5Tget_class(type.get())) {
    case H5T_FLOAT: {
      double d = 0.0;
      check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &d), what);
      return d;
    }
    case H5T_INTEGER: {
      std::int64_t i = 0;
      check(H5Aread(a.get(), H5T_NATIVE_INT64, &i), what);
      return i;
    }
    case H5T_STRING: {
      if (H5Tis_variable_str(type.get()) > 0) {
        char* s = nullptr;
        Handle mem(check(H5Tcopy(H5T_C_S1), what), H5Tclose);
        check(H5Tset_size(mem.get(), H5T_VARIABLE), what);
        check(H5Tset_cset(mem.get(), H5Tget_cset(type.get())), what);  // HDF5 converts no ASCII <-> UTF-8
        check(H5Aread(a.get(), mem.get(), &s), what);
        std::string out = s ? s : "";
        H5free_memory(s);
        return out;
      }
      std::string out(H5Tget_size(type.get()), '\0');
      check(H5Aread(a.get(), type.get(), out.data()), what);
      out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
      return out;
    }
    default:
      throw Error(what + ": not a number or a string");
  }
}

namespace {
template <class T>
void write_fixed_impl(hid_t loc, const std::string& name, const std::vector<T>& data,
                      hid_t file_type, hid_t mem_type) {
  const std::string what = "cannot write dataset " + name;
  const hsize_t n = data.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), what), H5Sclose);
  Handle d(check(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                            H5P_DEFAULT), what), H5Dclose);
  if (n > 0) check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), what);
}
}  // namespace

void write_fixed(hid_t loc, const std::string& name, const std::vector<double>& data) {
  write_fixed_impl(loc, name, data, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
void write_fixed(hid_t loc, const std::string& name, const std::vector<std::int32_t>& data) {
  write_fixed_impl(loc, name, data, H5T_STD_I32LE, H5T_NATIVE_INT32);
}
void write_fixed(hid_t loc, const std::string& name, const std::vector<std::int64_t>& data) {
  write_fixed_impl(loc, name, data, H5T_STD_I64LE, H5T_NATIVE_INT64);
}

void write_matrix(hid_t loc, const std::string& name, const std::vector<double>& rows, std::size_t n_rows,
                  std::size_t n_cols) {
  const std::string what = "cannot write dataset " + name;
  if (rows.size() != n_rows * (n_cols == 0 ? 1 : n_cols)) throw Error(what + ": the data do not fill its shape");
  const hsize_t dims[2] = {n_rows, n_cols};
  Handle space(check(H5Screate_simple(n_cols == 0 ? 1 : 2, dims, nullptr), what), H5Sclose);
  Handle d(check(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                            H5P_DEFAULT), what), H5Dclose);
  if (!rows.empty()) check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), what);
}

void write_replaceable(hid_t loc, const std::string& name, const std::vector<double>& data) {
  const std::string what = "cannot write dataset " + name;
  const hsize_t n = data.size();
  Handle d;
  if (check(H5Lexists(loc, name.c_str(), H5P_DEFAULT), what) > 0) {
    d = Handle(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), what), H5Dclose);
    check(H5Dset_extent(d.get(), &n), what);
  } else {
    const hsize_t unlimited = H5S_UNLIMITED, chunk = 4096;
    Handle space(check(H5Screate_simple(1, &n, &unlimited), what), H5Sclose);
    Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), what), H5Pclose);
    check(H5Pset_chunk(dcpl.get(), 1, &chunk), what);
    d = Handle(check(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT), what), H5Dclose);
  }
  if (n > 0)
    check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), what);
}

std::size_t length(hid_t loc, const std::string& name) {
  const std::string what = "cannot read dataset " + name;
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), what), H5Dclose);
  Handle space(check(H5Dget_space(d.get()), what), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) != 1) throw Error(what + ": not 1-D");
  hsize_t n = 0;
  check(H5Sget_simple_extent_dims(space.get(), &n, nullptr), what);
  return static_cast<std::size_t>(n);
}

namespace {
template <class T>
std::vector<T> read_impl(hid_t loc, const std::string& name, hid_t mem_type) {
  const std::string what = "cannot read dataset " + name;
  std::vector<T> out(length(loc, name));
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), what), H5Dclose);
  if (!out.empty())
    check(H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), what);
  return out;
}
}  // namespace

std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_impl<double>(loc, name, H5T_NATIVE_DOUBLE);
}
std::vector<std::int32_t> read_ints(hid_t loc, const std::string& name) {
  return read_impl<std::int32_t>(loc, name, H5T_NATIVE_INT32);
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> members(hid_t group) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_name, &names),
        "cannot list group");
  return names;
}

}  // namespace h5
