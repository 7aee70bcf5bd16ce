// Averaged particle trajectories (paper Sec. III C, Figs. 9 and 10): for each start point and
// species, the mean displacement r(t_s + τ) − r(t_s) of the particles whose centre is within
// `radius` (1 mm) of the start point at a start time t_s in [from, to] (2–6 s), and where the
// first pass through the flowing layer and the fixed bed ends.
//
// Start points (our choice, docs/tumbler-scene.md "Averaged trajectories"): at each axial position
// x_k, the midpoint of the free-surface chord in the slice x = x_k (the point of the fitted
// surface line nearest the axis, in the y–z plane), or a point of the chord upstream of it
// (towards its upper end, where the flow enters the layer), moved `depth` (3 mm) along the inward
// surface normal. The surface is refitted at every start check, so the points follow the bed.
// Rules: a particle starts a trajectory only if it is in the flowing layer then (the PassCriterion
// enter threshold: the paper's "starting in the flowing zone"), and not while it is already being
// followed; every trajectory is followed for `follow` seconds (one turn by default) whatever
// happens, so the mean at each τ is over the same trajectories (no survivor bias); the first pass
// ends at its first re-entry into the layer after leaving it (the PassTracker's hysteresis).
#pragma once

#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "dem/analysis/drift.hpp"
#include "dem/engine/particles.hpp"

namespace dem {

struct TrajectorySettings {
  double tumbler_radius = 0;     // R [m] (the free-surface fit)
  std::vector<double> x_starts;  // axial positions of the start points [m]
  // Per start point (empty: all 0): the position along the surface chord of its slice, in
  // half-chords from the midpoint (0) towards the upstream, upper end (1); in [-1, 1].
  std::vector<double> chord;
  double depth = 3e-3;           // below the free surface [m]
  double radius = 1e-3;          // start ball [m]
  double from = 2.0, to = 6.0;   // start times [s]
  double follow = 4.0;           // each trajectory is followed this long [s]
  double interval = 0.005;       // time between observations [s] (observe() every tick)
  PassCriterion criterion;
  // Start points at x/R = 0, 0.2, 0.4, 0.6 (one half: the bed is mirror-symmetric) at the chord
  // midpoints and, with `upstream`, also halfway up the chord (points 4-7), followed one turn,
  // the flowing-layer criterion of the drift tracker.
  static TrajectorySettings for_tumbler(double radius_m, double rpm, double interval_s, bool upstream = false);
};

// One start point, one species.
struct AveragedTrajectory {
  int point = 0, species = 0;
  double x0 = 0, y0 = 0, z0 = 0;         // mean start point [m]
  std::vector<double> tau, dx, dy, dz;   // mean displacement at τ [s], [m]
  std::vector<double> count;             // trajectories behind each sample
  double started = 0, ended = 0;         // trajectories; of those, whose first pass ended
  double end_tau = NAN, end_dx = NAN, end_dy = NAN, end_dz = NAN;  // means at the pass end
  double end_dx_se = NAN;                // standard error of end_dx
};

// The start point at axial position x: `depth` below the surface z = z0 + y tan β (FreeSurface),
// along its normal, under the chord point `chord` half-chords from the midpoint towards the
// upper end (the chord of the slice x of the sphere of radius R; chord = 0 needs no R).
Vec3 trajectory_start_point(double z0, double angle_deg, double x, double depth, double R = 0, double chord = 0);

class TrajectoryAverager {
 public:
  TrajectoryAverager(std::size_t particles, const TrajectorySettings& s);
  // One observation at tick k (time t = k · interval): call at every tick, in order.
  void observe(std::uint64_t tick, const Particles& p, double omega);
  std::vector<AveragedTrajectory> result() const;
  const TrajectorySettings& settings() const { return s_; }
  std::size_t active() const { return active_.size(); }
  std::size_t particles() const { return busy_.size(); }
  // The particles were reordered (Simulation::reorder): particle k is old particle order[k].
  void permute(const std::vector<std::size_t>& order);
  // Exact state for checkpoints (an optional section: recorded() is false after loading a
  // checkpoint written before it existed, and then nothing is reported).
  void save(std::ostream& out) const;
  void load(std::istream& in);
  bool recorded() const { return recorded_; }

 private:
  struct Active {
    std::uint32_t particle = 0, point = 0;
    std::uint64_t start_tick = 0;
    double sx = 0, sy = 0, sz = 0;  // start position
    std::uint8_t flowing = 1, left = 0, ended = 0;
  };
  struct Sums {
    std::vector<double> n, dx, dy, dz;  // per sample
    double started = 0, ended = 0, end_tau = 0, end_dx = 0, end_dx2 = 0, end_dy = 0, end_dz = 0;
    double px = 0, py = 0, pz = 0;      // sum of start points
  };
  Sums& sums(std::uint32_t point, int species) { return sums_[2 * point + (species ? 1 : 0)]; }
  TrajectorySettings s_;
  std::uint64_t samples_ = 0;  // per trajectory, τ = 0 … follow
  std::vector<std::uint8_t> busy_;
  std::vector<Active> active_;
  std::vector<Sums> sums_;     // 2 per point: small, large
  bool recorded_ = true;
};

}  // namespace dem
