// The tumbler scene built from a case: the bed, the wall (smooth frictional sphere or a rough
// monolayer of fixed particles), gravity along −z, rotation about +x; and the two phases
// before the measured run: settling from the loose start, then the start of rotation.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/tumbler/case.hpp"
#include "dem/tumbler/rough_wall.hpp"
#include "dem/engine/simulation.hpp"

namespace dem {

// The integrator settings of the case: Δt, gravity −z, friction (particles, wall particles),
// skin (0.1 d_small when automatic), threads, re-sort interval.
SimulationSettings settings_of(const Case& c);

// A simulation of the case around the given free particles; the wall is added (smooth: one
// SphereWall of radius R; rough: the fixed particles of make_rough_wall) but does not turn yet.
// A rough wall with a hole the smallest flowing particle could pass through is refused
// (CaseError naming tumbler.wall_particle_d_mm).
Simulation build_scene(const Case& c, Particles bed);

// The smallest radius a flowing particle can have (diameter × (1 − polydispersity) / 2).
double smallest_flowing_radius(const Case& c);
// Throws CaseError when the wall's largest hole passes a sphere of kHoleMargin times the
// smallest_flowing_radius (the margin covers the overlaps of soft contacts).
inline constexpr double kHoleMargin = 0.9;
void refuse_leaky_wall(const Case& c, const RoughWallStats& st);
// Coverage and largest hole of the rough wall a simulation holds (its fixed particles).
RoughWallStats rough_wall_stats_of(const Case& c, const Simulation& sim);

// Settles the bed under gravity: most of settle_time with a ten times softer contact (Δt_c·10,
// Δt_c/Δt = 20), then Δt_c ramped geometrically down to the case's value over a fifth of it
// (one jump to full stiffness makes the bed jump), then the rest at the case's Δt_c and Δt.
// progress(fraction) is called now and then.
// Checkpoints while settling: at_chunk(point) is called between chunks of 2000 steps, inside a
// stage (point.step > 0) and after at least one chunk of this call; a simulation saved there
// and loaded again continues with settle(..., from = point) and ends bit for bit where the
// uninterrupted settle ends. at_chunk returns false to stop there (a run's --stop-after):
// settle() then returns false, the simulation left at that point. It returns true once the bed
// has settled.
inline constexpr std::uint32_t kLastSettleStage = 6;  // the stage at the case's contact
struct SettlePoint {
  std::uint32_t stage = 0;  // 0: the soft stage, 1-5: the ramp, 6: the case's contact
  std::uint64_t step = 0;   // steps done in it
};
bool settle(Simulation& sim, const Case& c, const std::function<void(double)>& progress = {},
            const std::function<bool(const SettlePoint&)>& at_chunk = {}, SettlePoint from = {});

// The loose start of any fill: the blocks of fill_loose_bed (filling.hpp) placed at once when they
// fit, otherwise poured in stages (the bed placed so far falls and packs under gravity with the
// settle's soft contact, then the next blocks go above it), at most kMaxPourStages. The same
// bed as fill_loose_bed wherever that one fits. Throws std::invalid_argument naming the fill
// when the stages cannot place every block.
inline constexpr int kMaxPourStages = 8;
struct PouredBed {
  Particles bed;                     // free particles, at rest
  int stages = 1;
  std::size_t last_stage_first = 0;  // the last stage's particles are bed[last_stage_first, size)
  std::string description;           // "placed at once" or "poured in stages of A + B + ... blocks"
  bool stopped = false;              // `stop` said so between two 2000-step chunks: no bed
};
PouredBed pour_loose_bed(const Case& c, std::uint64_t seed, std::ostream& log,
                         const std::function<bool()>& stop = {});

// particles.trim_to_fill: the loose bed holds kTrimSurplus more solid than packing_fraction
// gives (bed_counts, filling.hpp); once it has settled, its highest particles are removed, each species in
// proportion to its volume share, until the free surface (analysis.hpp, fit_free_surface: the
// run's achieved fill) gives the case's fill.
// The packing a bed settles to depends on the contact (with the paper's, 0.33 at R = 2.5 cm for
// 0.3 asked: docs/tumbler-scene.md); trimming makes the fill the case's, whatever the packing.
struct TrimmedBed {
  Particles bed;  // the free particles that stay, at rest
  std::size_t small_removed = 0, large_removed = 0;
  double fill_before = 0.0, fill_after = 0.0;  // fill_below(fit_free_surface(...).z0)
};
// Throws std::runtime_error when the settled bed is below the fill already (nothing to trim).
TrimmedBed trim_to_fill(const Particles& settled, const Case& c);
// After trim_to_fill: the trimmed bed settles again through settle()'s last stage (the case's
// contact, a fifth of settle_s), and is stopped.
void resettle(Simulation& sim, const Case& c);

// Starts the wall turning at the case's rpm (the smooth sphere's surface velocity, or the rigid
// rotation of the rough wall's particles).
void start_rotation(Simulation& sim, const Case& c);

// Resolved parameters and derived quantities, for the run's header: k_n and γ_n per pair class
// (nominal diameters), Δt and its stable bound, particle counts, wall geometry.
std::string describe_scene(const Case& c, const Simulation& sim);

// A settled bed as text (one particle per line, all digits), to ship and start runs from.
void write_bed(std::ostream& out, const Particles& p);
Particles read_bed(std::istream& in, const std::string& source, double density);
// The same as files, for --bed and --bed-out / --save-bed: a file that cannot be opened is an
// error naming it; a written file is complete or absent (temporary name, then renamed).
Particles read_bed_file(const std::string& path, double density);
// Refuses (CaseError naming the source) a bed with a particle outside the case's tumbler or of a
// size its species cannot have.
void check_bed(const Particles& bed, const Case& c, const std::string& source);
void write_bed_file(const std::string& path, const Particles& p);
inline constexpr const char* kBedHeader = "# tumbler bed v1: species radius_m x y z vx vy vz wx wy wz (free particles only)";

}  // namespace dem
