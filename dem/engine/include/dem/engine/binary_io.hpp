// Raw binary reads and writes for checkpoints: trivially copyable values and vectors of them,
// vectors prefixed with their length. Checkpoints are read back by the same build on the same
// machine, so no byte-order or layout conversion is attempted; a short read throws.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace dem::binary {

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
void get(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) throw std::runtime_error("checkpoint is truncated");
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
  if (n > (1ULL << 34) / sizeof(T)) throw std::runtime_error("checkpoint is corrupt (array size)");
  v.resize(n);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw std::runtime_error("checkpoint is truncated");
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
