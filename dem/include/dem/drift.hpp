// Per-pass axial drift from particle trajectories (the DEM side of the reduced model).
//
// Flowing-layer criterion: a particle is in the flowing layer when its velocity departs from the
// tumbler's solid-body rotation, |v − ω x̂ × r|, by more than `enter` (and leaves it when the
// departure falls below `leave` < `enter`: hysteresis against flicker at the layer's base). In
// the fixed bed the departure is only the slow creep of the packing; in the layer it is the flow
// speed, ~ωR. A pass runs from one entry into the layer to the next (one trip through the layer
// and the fixed bed); its axial displacement and duration are binned by the entry position x,
// per species.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/particles.hpp"

namespace dem {

struct PassCriterion {
  double enter = 0.0, leave = 0.0;  // [m/s]
  // Enter above 0.5 ω R, leave below 0.05 ω R. Chosen against the solid-body pass period
  // 2A/(ωL²) (docs/tumbler-scene.md): 0.25/0.1 counted re-entries from rattling at the layer's
  // base (passes of 0.2 s against 1.46 s on the 2.5 cm CI scene); 0.5/0.05 gives 1.0–1.5 s.
  static PassCriterion for_tumbler(double omega, double radius) {
    return {0.5 * omega * radius, 0.05 * omega * radius};
  }
};

bool departs_from_rotation(const Vec3& position, const Vec3& velocity, double omega, double speed);

// The drift table in the reduced model's format (reduced/drift_table.hpp): one row per bin of
// entry x with both species seen at least `min_count` times.
struct DriftColumns {
  std::vector<double> x_m, mean_dx_small_m, mean_dx_large_m, var_dx_small_m2, var_dx_large_m2,
      pass_period_s, pass_period_small_s, pass_period_large_s, n_small, n_large,
      se_dx_small_m, se_dx_large_m;  // standard errors of the means
};

class PassTracker {
 public:
  PassTracker(std::size_t particles, double x_min, double x_max, int bins, PassCriterion c);
  // One observation of the state at time t (call at a fixed, short interval: much shorter than
  // the time spent in the flowing layer).
  void observe(double t, const Particles& p, double omega);
  DriftColumns table(std::size_t min_count = 5) const;
  std::uint64_t passes() const { return passes_; }
  std::size_t in_layer() const;  // particles currently in the flowing layer
  // Exact state for the run's checkpoints.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  struct Acc {
    double n = 0, sum = 0, sum2 = 0, period = 0;
  };
  std::vector<std::uint8_t> flowing_;
  std::vector<double> entry_x_, entry_t_;  // NaN until the first entry
  std::vector<Acc> acc_[2];                // per species, per bin
  double x_min_, x_max_;
  int bins_;
  PassCriterion c_;
  std::uint64_t passes_ = 0;
  bool primed_ = false;  // the first observation only sets who is in the layer
};

// CSV with the reduced model's header (x_m, mean_dx_small_m, ...), written via a temporary file.
void write_drift_csv(const std::string& path, const DriftColumns& d);

}  // namespace dem
