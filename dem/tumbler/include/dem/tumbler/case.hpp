// A tumbler case: everything a run needs, as the user wrote it (SI inside; the TOML keys say
// where they are in mm or rpm). Loaded and validated by load_case (dem/tumbler/src/case_file.cpp);
// derived quantities (k_n, γ_n per pair class, Δt, particle counts) are computed from it.
#pragma once

#include "dem/tumbler/rough_wall.hpp"
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/engine/contact/law.hpp"

namespace dem {

enum class WallKind { smooth, rough };

struct Species {
  std::string name;             // "small" or "large"
  double diameter = 2e-3;       // nominal d [m]            (key d_mm)
  double polydispersity = 0.05; // diameters uniform in d(1 ± p)  (key polydispersity)
  double volume_share = 0.5;    // share of the solid volume     (key volume_share)
};

struct Case {
  std::string name;              // [case] name
  // [tumbler]
  double radius = 0.035;         // R [m] (radius_m): the smooth wall; rough: see rough_wall.hpp
  double fill = 0.30;            // f, bulk volume fraction of the sphere
  double rpm = 15.0;             // rotation speed about +x
  WallKind wall = WallKind::smooth;
  double wall_particle_diameter = 2e-3;  // d_w [m] (wall_particle_d_mm), rough walls only
  RoughLattice wall_lattice = RoughLattice::rings;  // (wall_lattice), rough walls only
  double mu_wall = 0.7;          // particle-wall friction
  // [particles]
  double density = 1308.0;       // kg/m³
  double mu = 0.7;               // particle-particle friction
  Species small{"small", 2e-3, 0.05, 0.5};
  Species large{"large", 4e-3, 0.05, 0.5};
  double packing_fraction = 0.6; // solid fraction of the bed used to size the particle counts
  bool trim_to_fill = false;     // settle a surplus, then remove the top to the fill (scene.hpp)
  // [contact]
  ContactParameters contact;     // collision_time_s, restitution, stiffness_ratio, tangential,
                                 // clamp_attraction
  double dt_ratio = 50.0;        // Δt_c / Δt
  double skin = 0.0;             // neighbour skin [m] (skin_mm); 0 = automatic (0.1 d_small)
  // Steps between spatial re-sorts (resort_every; 0: never). One re-sort costs ~7 steps at
  // N = 4e3-1e5, so 2000 is ~0.35 % (docs/performance.md, "How the fast path works, and why").
  std::uint64_t resort_every = 2000;
  // [run]
  double settle_time = 0.5;      // s of settling before rotation starts
  double duration = 10.0;        // s of rotation
  std::uint64_t seed = 1;
  int threads = 1;
  // [output]
  double series_interval = 0.01;     // s between time-series samples (I(t), energies, ...)
  double profile_interval = 1.0;     // s between axial profiles
  double snapshot_interval = 5.0;    // s between particle snapshots
  double checkpoint_wall_seconds = 300.0;  // wall-clock s between checkpoints
  bool pictures = true;
  bool energy_budget = true;  // track W, D and the budget (about 12 % of a step)
  bool upstream_trajectories = false;  // averaged trajectories also from halfway up the chord

  double omega() const { return rpm * 2.0 * 3.14159265358979323846 / 60.0; }
  double dt() const { return contact.collision_time / dt_ratio; }
};

// Reads and validates a TOML case file. Every key is checked: an unknown key, a missing key, a
// wrong type or a value out of range throws CaseError naming the key, the value and the allowed
// range. Nothing is written.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// overrides: `section.key=value` assignments (`tumbler run --set`) applied to the file's keys
// before validation, each validated exactly as a key of the file (errors name the --set).
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});
Case parse_case(const std::string& toml_text, const std::string& source_name = "<string>");
// Where `section.key` of the case was given, as the parser's own messages name it: its --set, or
// "path:line" (just "path" when the file leaves it at its default).
std::string case_key_origin(const std::string& path, const std::vector<std::string>& overrides,
                            const std::string& dotted_key);
// The case as TOML, such that parse_case(to_toml(c)) == c (stored in every run's output).
std::string to_toml(const Case& c);
// True when a and b agree in every field a case file carries (d_w only for rough walls; the
// verification-only contact faults are not part of a case). Used to check a resumed run's case.
bool same_case(const Case& a, const Case& b);
// The keys in which a and b differ, as dotted case-file keys with both values as to_toml writes
// them ("tumbler.fill", "0.3", "0.35"); a key only one of them has (wall_particle_d_mm of a
// rough wall) has "(absent)" for the other. In to_toml's order.
struct CaseDifference {
  std::string key, a, b;
};
std::vector<CaseDifference> case_differences(const Case& a, const Case& b);

}  // namespace dem
