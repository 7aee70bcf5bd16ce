// `tumbler export-lammps CASE [--bed FILE] --out-dir DIR`: the case and its settled bed as a LAMMPS
// deck (lammps_deck.hpp) on LAMMPS's GRANULAR package, for runs larger than one node holds
// (docs/scaling-out.md). Without --bed the bed is filled and settled by our run driver
// (run_case with --save-bed DIR/bed.txt, rotated for a single step in a scratch folder that is then
// removed), so `tumbler run CASE --bed DIR/bed.txt` starts our engine from the same bed.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/peers/lammps_types.hpp"
#include "dem/tumbler/case.hpp"

namespace dem {

struct ExportLammpsOptions {
  std::string case_path;
  std::string bed;      // a bed file as `tumbler run --save-bed` writes; empty: fill and settle
  std::string out_dir;  // required
  bool force = false;   // replace the deck's files (only ones this program wrote)
  double tolerance = 0.01;  // on every pair's collision time and restitution, [0.001, 0.2]
  bool progress = true;     // the settle's progress lines on stderr
};

struct ExportLammpsResult {
  Case c;
  std::string bed_source;
  std::vector<std::string> files;  // written, in DIR
  std::size_t small = 0, large = 0, wall = 0;
  LammpsTyping typing;
  std::uint64_t stride = 0, steps = 0;  // dump interval and the case's duration, in steps
};

// Throws std::invalid_argument, CaseError, OutputError or std::runtime_error with a message that
// names the option or key, the value and what is allowed; writes nothing before the bed is ready.
ExportLammpsResult export_lammps(const ExportLammpsOptions& o, std::ostream& log);

}  // namespace dem
