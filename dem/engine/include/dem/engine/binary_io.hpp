// Raw binary reads and writes for checkpoints: trivially copyable values and vectors of them,
// vectors prefixed with their length. Checkpoints are read back by the same build on the same
// machine, so no byte-order or layout conversion is attempted. A short read, a length beyond the
// bytes left or a flag that is neither 0 nor 1 throws CheckpointError: the payload a checksum
// passed can still be another program's (or, before format 1, damaged), and is never trusted.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "dem/engine/checkpoint_file.hpp"

namespace dem::binary {

// A short read: the file's length was checked (or, before format 1, could not be), so the state
// itself ends early.
[[noreturn]] inline void truncated() {
  throw CheckpointError(CheckpointFault::damaged, "checkpoint is damaged (its state ends early)");
}
[[noreturn]] inline void corrupt(const std::string& what) {
  throw CheckpointError(CheckpointFault::damaged, "checkpoint is damaged (" + what + ")");
}

// Bytes left to read, or UINT64_MAX where the stream cannot tell.
inline std::uint64_t remaining(std::istream& in) {
  const auto at = in.tellg();
  if (at < 0) return UINT64_MAX;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(at);
  return end < at ? 0 : static_cast<std::uint64_t>(end - at);
}

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
void get(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) truncated();
}

// A bool as one byte that must be 0 or 1 (any other byte would be undefined behaviour as a bool).
inline void get_flag(std::istream& in, bool& v) {
  std::uint8_t b = 0;
  get(in, b);
  if (b > 1) corrupt("a flag reads " + std::to_string(b));
  v = b != 0;
}

template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  put(o, static_cast<std::uint64_t>(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

template <class T>
void get_vec(std::istream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > remaining(in) / sizeof(T)) corrupt("an array of " + std::to_string(n) + " elements, more than the bytes left");
  v.resize(n);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) truncated();
}

// Optional checkpoint sections: a section starts with its 8-byte tag. take_tag() reads the next
// 8 bytes and returns true if they are `tag`; otherwise it puts the stream back where it was (an
// older checkpoint without the section) and returns false.
inline bool take_tag(std::istream& in, std::uint64_t tag) {
  const auto at = in.tellg();
  std::uint64_t v = 0;
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (in && v == tag) return true;
  in.clear();
  in.seekg(at);
  return false;
}

}  // namespace dem::binary
