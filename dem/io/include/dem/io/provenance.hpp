// Build provenance recorded in every run's output: which code, built how, by which compiler.
// The values are generated at build time (dem/io/cmake/provenance.cmake runs `git describe` on
// every build), so a rebuilt binary never reports a stale revision.
#pragma once

#include <string>

namespace dem {

struct BuildInfo {
  std::string git_revision;    // `git describe --always --dirty --abbrev=12`; "-dirty": local edits
  std::string build_type;      // CMAKE_BUILD_TYPE, e.g. "Release"
  std::string compiler;        // e.g. "GNU 12.2.0"
  std::string compiler_flags;  // CMAKE_CXX_FLAGS + per-config flags + standard + sanitizer
};

const BuildInfo& build_info();

}  // namespace dem
