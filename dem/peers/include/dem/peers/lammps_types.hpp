// A bed's sizes binned into LAMMPS atom types, and the per-type-pair coefficients of LAMMPS's
// linear spring-dashpot (pair granular: hooke, damping mass_velocity, tangential linear_history)
// that stand for our contact law (docs/contact-model.md).
//
// Ours sets k_n = m_eff ω0² per contact, so every pair has Δt_c and e exactly. LAMMPS takes k_n
// per type pair, while its damping η_n0·m_eff uses each contact's own m_eff (so γ_n = η_n0/2 is
// exact). A contact of reduced mass m under a type pair's k_n then has, by LAMMPS's equation
// m δ'' + η_n0 m δ' + k_n δ = 0,
//     Δt_c' = π / sqrt(k_n/m − γ_n²),   e' = exp(−γ_n Δt_c').
// Each species' diameters are cut into N bins of equal width in log d; every type pair takes
// k_n from the geometric mean of the smallest and largest m_eff its particles can form, and N
// grows until every pair's Δt_c' and e' are within the tolerance of ours.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dem/engine/particles.hpp"
#include "dem/tumbler/case.hpp"

namespace dem {

struct LammpsAtomType {
  int id = 0;       // LAMMPS type, from 1
  int species = 0;  // kSmall, kLarge or kWall
  double d_min = 0, d_max = 0, m_min = 0, m_max = 0;  // of the particles it holds [m], [kg]
  std::size_t count = 0;
};

// One pair_coeff line (b = 0: the smooth wall, a fix wall/gran/region for type a).
struct LammpsTypePair {
  int a = 0, b = 0;
  double m_eff_min = 0, m_eff_max = 0;  // the reduced masses its contacts can have [kg]
  double kn = 0, kt = 0, damping = 0, mu = 0;  // k_n [N/m], k_t [N/m], η_n0 [1/s], μ
  double tc_min = 0, tc_max = 0, e_min = 0, e_max = 0;  // over those masses, LAMMPS's formulas
  double tc_deviation = 0, e_deviation = 0;  // largest |x'/x − 1| against ours
};

struct LammpsTyping {
  double tolerance = 0;
  double collision_time = 0, restitution = 0;  // ours: the case's Δt_c and e
  int bins = 0;  // per species
  std::vector<LammpsAtomType> types;  // small types first, then large, then (rough) the wall's
  std::vector<int> type_of;           // per bed particle
  int wall_type = 0;                  // rough walls: the wall particles' type; 0 for smooth
  std::vector<LammpsTypePair> pairs;  // every free pair a <= b, then each free type with the wall
  std::size_t worst_tc = 0, worst_e = 0;  // indices into pairs
};

// LAMMPS's collision time and restitution of a contact of reduced mass m_eff.
double lammps_collision_time(double kn, double damping, double m_eff);
double lammps_restitution(double kn, double damping, double m_eff);

inline constexpr int kMaxBinsPerSpecies = 64;
// Before any work: refuses a --tolerance outside [0.001, 0.2] (std::invalid_argument) and a case
// LAMMPS's model cannot carry (CaseError): the literal-sign tangential law, or species whose
// sizes overlap (a dump, which has types and diameters, could not tell them apart).
void refuse_unexportable(const Case& c, double tolerance);
// `bed` holds the free particles; `wall_particles` the rough wall's count (0: smooth wall).
// Refuses what refuse_unexportable refuses, and a --tolerance that kMaxBinsPerSpecies bins
// cannot meet (std::invalid_argument naming it).
LammpsTyping type_bed(const Particles& bed, std::size_t wall_particles, const Case& c, double tolerance);

// A one-line account: "16 types (8 small + 8 large): collision time within ±0.93 %, ..."
std::string describe_typing(const LammpsTyping& t);

}  // namespace dem
