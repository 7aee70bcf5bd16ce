// A sweep file (TOML): a base case, axes of case keys and the values they take, and seeds. Every
// combination of one value per axis and one seed is a point: the base case with those keys set,
// validated exactly as `tumbler run --set` validates them (docs/sweeps.md).
//
//   [sweep]
//   base = "base.toml"                     # relative to the sweep file
//   name = "study-{wall}-{fill}-s{seed}"   # each point's case.name: {axis} is its label
//   seeds = [1, 2]
//   until_settled = true                   # a point ends once the settled test passes
//   [axes.fill]                            # an axis: a key and its values
//   labels = ["f30", "f50"]                # optional: the values name the points
//   "tumbler.fill" = [0.3, 0.5]
//   [axes.wall]                            # or one table of keys per point, so a point may
//   labels = ["smooth", "rough2"]          # set keys another one leaves out
//   values = [{ "tumbler.wall" = "smooth" },
//             { "tumbler.wall" = "rough", "tumbler.wall_particle_d_mm" = 2 }]
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/tumbler/case.hpp"

namespace sweep {

struct Axis {
  std::string name;
  std::vector<std::vector<std::string>> settings;  // settings[i]: point i's `key=value` (TOML values)
  std::vector<std::string> labels;                 // one per point of the axis
};

struct SweepSpec {
  std::string path;           // the sweep file
  std::string base;           // the base case, resolved against the sweep file's folder
  std::string name_template;  // with {axis} and {seed}
  std::vector<std::uint64_t> seeds;
  bool until_settled = true;
  std::vector<Axis> axes;     // in the file's order; the first varies slowest
};

struct Point {
  std::size_t index = 0;
  std::string name;                 // case.name and the stem of its files
  std::vector<std::string> labels;  // one per axis
  std::vector<std::size_t> at;      // the axis points it takes, one per axis
  std::uint64_t seed = 1;
  std::vector<std::string> overrides;  // `key=value` as for `tumbler run --set`
  dem::Case resolved;                  // the base with the overrides, validated
};

// Throws dem::CaseError naming the file, the key, the value and what is allowed.
SweepSpec read_sweep_file(const std::string& path);
// Every point, validated; throws dem::CaseError naming the point's overrides for a value the
// case refuses, and for two points of one name.
std::vector<Point> expand(const SweepSpec& spec);

}  // namespace sweep
