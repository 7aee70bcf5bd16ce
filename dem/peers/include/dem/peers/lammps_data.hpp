// Reader of the LAMMPS data files our peer decks write (write_data, atom_style sphere): the
// settled bed the shared benchmark scene starts from.
#pragma once

#include <iosfwd>
#include <string>

#include "dem/engine/particles.hpp"

namespace dem {

// A LAMMPS data file of atom_style sphere (as written by write_data): the header's "N atoms",
// the "Atoms # sphere" section (id type diameter density x y z [ix iy iz]) and, if present,
// "Velocities" (id vx vy vz wx wy wz). Type 1 is the small species, 2 the large; particles are
// stored in id order. Throws std::runtime_error naming the file and line on anything else.
struct LammpsBed {
  Particles particles;
  std::size_t small = 0, large = 0;
  bool velocities = false;  // the file had a Velocities section (otherwise at rest)
};
LammpsBed read_lammps_data(std::istream& in, const std::string& source);
LammpsBed read_lammps_data_file(const std::string& path);

}  // namespace dem
