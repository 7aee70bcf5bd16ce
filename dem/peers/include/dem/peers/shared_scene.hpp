// The shared scaled benchmark scene of the peer decks (R = 3.5 cm, 2 + 4 mm, 30 % fill, 15 rpm,
// the paper's contact), as our case, and where its settled LAMMPS bed is found.
#pragma once

#include <string>

#include "dem/tumbler/case.hpp"

namespace dem {

// The case of the scaled scenes (the shared scaled tumbler, smooth wall) on `threads` threads:
// what `tumbler bench --scene scaled-smooth` and `tumbler compare-lammps` run.
Case scaled_bench_case(int threads);

// Default location of the shared settled bed, relative to the repository root.
std::string default_bed_data(const std::string& repo_root);

}  // namespace dem
