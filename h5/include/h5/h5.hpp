// The project's one HDF5 layer, used by the DEM's run files (dem/io) and the reduced model's
// inputs and outputs (reduced/): owning handles, one checker that turns every negative return
// into an h5::Error carrying HDF5's own innermost message, and the shapes both use (1-D and 2-D
// datasets, scalar attributes).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "h5/error.hpp"

namespace h5 {

// Silences HDF5's automatic error printing (errors become exceptions instead).
void quiet();

// Throws Error("<what>: <HDF5 message>") when status < 0; returns status otherwise.
hid_t check(hid_t status, const std::string& what);

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// Every HDF5 file the project writes carries this root attribute, written_by: --force replaces
// only files that have it (dem/io/outputs.hpp).
inline constexpr const char* kWrittenBy = "tumbler";

Handle open_file(const std::string& path, bool writable);
Handle create_file(const std::string& path);  // truncates an existing file; sets written_by
Handle open_group(hid_t loc, const std::string& name);
Handle create_group(hid_t loc, const std::string& name);  // intermediate groups too
bool exists(hid_t loc, const std::string& path);           // every component of a /-path

void write_attribute(hid_t obj, const std::string& name, const AttributeValue& value);
AttributeValue read_attribute(hid_t obj, const std::string& name);

// Fixed-size contiguous 1-D dataset (snapshots, profiles).
void write_fixed(hid_t loc, const std::string& name, const std::vector<double>& data);
void write_fixed(hid_t loc, const std::string& name, const std::vector<std::int32_t>& data);
void write_fixed(hid_t loc, const std::string& name, const std::vector<std::int64_t>& data);
// Chunked, extendible 1-D dataset, resized and overwritten in place on every call, so repeated
// checkpoints reuse the file's space instead of growing it.
void write_replaceable(hid_t loc, const std::string& name, const std::vector<double>& data);

// Row-major n_rows x n_cols doubles (n_cols = 0: a 1-D dataset of n_rows).
void write_matrix(hid_t loc, const std::string& name, const std::vector<double>& rows, std::size_t n_rows,
                  std::size_t n_cols);

std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<std::int32_t> read_ints(hid_t loc, const std::string& name);
std::size_t length(hid_t loc, const std::string& name);

// Names of the members of a group, in name order.
std::vector<std::string> members(hid_t group);

}  // namespace h5
