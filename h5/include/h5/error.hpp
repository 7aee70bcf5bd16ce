// The HDF5 layer's error and attribute types, without the HDF5 C API (h5/h5.hpp has that).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>

namespace h5 {

// What every function of the layer throws: the operation, and HDF5's own message where it gave one.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A scalar attribute: a number, an integer or a UTF-8 string.
using AttributeValue = std::variant<double, std::int64_t, std::string>;

}  // namespace h5
