// LAMMPS text dumps (`dump custom`) of a granular bed, read into dem::Particles so that LAMMPS's
// frames go through the same analysis code as our own state (docs/performance.md, "Physics
// beside LAMMPS").
//
// A frame, as LAMMPS writes it:
//   [ITEM: TIME]              the simulated time (dump_modify time yes), optional; LAMMPS writes
//                             it before ITEM: TIMESTEP, and after it is read too
//   ITEM: TIMESTEP            the step number
//   ITEM: NUMBER OF ATOMS     N
//   ITEM: BOX BOUNDS ...      three lines (skipped)
//   ITEM: ATOMS c1 c2 ...     the column names, then N rows
// Required columns, in any order: id type diameter mass x y z vx vy vz; optional: omegax omegay
// omegaz (all three or none); other columns are ignored. Type 1 is the small species, 2 the
// large (as in the shared decks), unless a SpeciesOf map says otherwise (the binned types of
// `tumbler export-lammps`). Rows are stored in id order. Anything else throws
// std::runtime_error naming the file, the line and what was expected.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/engine/particles.hpp"

namespace dem {

struct LammpsDumpFrame {
  long long step = 0;
  double time = 0.0;        // ITEM: TIME if the frame had it
  bool has_time = false;
  bool spins = false;       // the frame had omegax omegay omegaz (otherwise spins are 0)
  std::size_t small = 0, large = 0;
  long line = 0;            // line of the file where the frame starts (its first ITEM)
  Particles particles;      // free particles in id order; masses as the file gives them
  std::vector<long long> ids;  // their LAMMPS atom ids, ascending
};

// The species of an atom from its type and diameter [m]; throws std::runtime_error (the reader
// adds the file and line) when it has none. Empty: type 1 small, 2 large, anything else refused.
using SpeciesOf = std::function<int(long long type, double diameter)>;

// Reads one frame after another from a stream.
class LammpsDumpReader {
 public:
  LammpsDumpReader(std::istream& in, std::string source, SpeciesOf species_of = {});
  // Reads the next frame into f; false at the end of the stream (only blank lines left).
  bool next(LammpsDumpFrame& f);
  const std::string& source() const { return source_; }

 private:
  bool getline(std::string& s);
  [[noreturn]] void fail(const std::string& what) const;
  std::istream& in_;
  std::string source_;
  SpeciesOf species_of_;
  long lineno_ = 0;
};

std::vector<LammpsDumpFrame> read_lammps_dump(std::istream& in, const std::string& source);

// Writes one frame in the layout the reader wants (id = index + 1, type 1 small / 2 large, all
// digits): for tests, and to put our own state through the LAMMPS path (`compare-lammps
// --write-dump`). Fixed particles (a rough wall) are not written.
void write_lammps_dump_frame(std::ostream& out, long long step, double time, const Particles& p, double box);

}  // namespace dem
