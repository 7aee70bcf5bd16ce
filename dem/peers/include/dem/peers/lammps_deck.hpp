// The text of a LAMMPS deck for a tumbler case and its settled bed (`tumbler export-lammps`,
// docs/scaling-out.md): four files, written by export_lammps.hpp.
//
//   bed.data      read_data file, atom_style sphere: the free particles (ids 1..N in the bed
//                 file's order, types from lammps_types.hpp) and, for a rough wall, its particles
//                 (ids N+1.., one more type, a density so large that m_eff = m_i to 1e-12, and
//                 the velocity ω × r and spin ω x̂ of the turning wall at t = 0)
//   contacts.lmp  pair granular with one pair_coeff per type pair
//   walls.lmp     smooth: a region sphere of radius R rotated by θ = ω·time about +x and one fix
//                 wall/gran/region per type; rough: fix move rotate of the wall's particles
//   tumbler.in    the run: gravity, the time step, the integrator on the free particles, the
//                 dumps, `run` for -var seconds S of rotation (default: the case's duration)
//
// The dump: every `stride` steps (SampleSteps::stride, frame_series.hpp: 5 ms for the drift
// tracker, which the series, profile and snapshot intervals are multiples of), file tumbler.dump,
// free particles sorted by id, `dump_modify time yes`, columns
//   id type diameter mass x y z vx vy vz omegax omegay omegaz
// the layout `tumbler import-lammps` reads (lammps_dump.hpp). Step 0 is the start of rotation.
#pragma once

#include <cstdint>
#include <string>

#include "dem/engine/particles.hpp"
#include "dem/peers/lammps_types.hpp"
#include "dem/tumbler/case.hpp"

namespace dem {

// The first line of each file: what claim_output recognises as ours.
inline constexpr const char* kLammpsDataHeader = "LAMMPS data file: tumbler export-lammps";
inline constexpr const char* kLammpsScriptHeader = "# tumbler export-lammps:";

struct LammpsDeckInput {
  const Case* c = nullptr;
  std::string case_path, bed_source;  // for the comments
  const Particles* bed = nullptr;     // the free particles, in the bed file's order
  const Particles* wall = nullptr;    // the rough wall's fixed particles (null or empty: smooth)
  const LammpsTyping* typing = nullptr;
};

struct LammpsDeck {
  std::string data, contacts, walls, input;
  std::uint64_t stride = 0;  // steps between dump frames
  std::uint64_t steps = 0;   // of the case's duration
};

LammpsDeck make_lammps_deck(const LammpsDeckInput& in);

// The density given to the rough wall's particles, whose motion fix move prescribes.
inline constexpr double kLammpsWallDensity = 1e15;

}  // namespace dem
