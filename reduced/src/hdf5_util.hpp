// Minimal RAII over the HDF5 C API for the reduced model's inputs and outputs: owned handles,
// one check for every return code, 1-D/2-D double datasets and scalar attributes.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

namespace reduced::h5 {

// Throws std::runtime_error naming the operation when status < 0.
void check(herr_t status, const std::string& what);

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what);
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  ~Handle();
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

Handle create_file(const std::string& path);  // truncates
Handle open_file_read(const std::string& path);
Handle create_group(const Handle& parent, const std::string& name);
bool exists(const Handle& parent, const std::string& name);

void write_vector(const Handle& parent, const std::string& name, const std::vector<double>& v);
void write_matrix(const Handle& parent, const std::string& name, const std::vector<double>& rows,
                  size_t n_rows, size_t n_cols);
std::vector<double> read_vector(const Handle& parent, const std::string& name,
                                const std::string& where);

void write_attribute(const Handle& obj, const std::string& name, double value);
void write_attribute(const Handle& obj, const std::string& name, const std::string& value);

}  // namespace reduced::h5
