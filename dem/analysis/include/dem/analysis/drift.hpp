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

#include "dem/engine/particles.hpp"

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

// A window of pass *entry* times: a pass counts when from <= t_entry < to (it closes later, at the
// next entry). The run records two (docs/tumbler-scene.md, "Drift windows"): the paper's early
// window, entries in 2–6 s (before radial segregation), and a late one, entries from three turns
// on (t >= 3 · 60/rpm), after radial segregation has formed.
struct EntryWindow {
  std::string name;  // the run file's group and the CSV suffix, e.g. "drift_early"
  double from = 0.0, to = 0.0;  // [s]; to = +inf for "until the end of the run"
};
inline constexpr double kEarlyWindowFrom = 2.0, kEarlyWindowTo = 6.0;  // [s] (paper Sec. III C)
inline constexpr double kLateWindowTurns = 3.0;                          // late: t >= 3 turns
std::vector<EntryWindow> standard_windows(double rpm);

class PassTracker {
 public:
  PassTracker(std::size_t particles, double x_min, double x_max, int bins, PassCriterion c);
  // One observation of the state at time t (call at a fixed, short interval: much shorter than
  // the time spent in the flowing layer).
  void observe(double t, const Particles& p, double omega);
  DriftColumns table(std::size_t min_count = 5) const;
  std::uint64_t passes() const { return passes_; }
  // Windows of entry times, each with its own statistics (add them before load()).
  std::size_t add_window(const EntryWindow& w);
  const std::vector<EntryWindow>& windows() const { return windows_; }
  DriftColumns window_table(std::size_t w, std::size_t min_count = 5) const;
  std::uint64_t window_passes(std::size_t w) const { return win_[w].passes; }
  // False after loading a checkpoint written before windows existed: their statistics would miss
  // the passes before the resume, so they are not reported.
  bool windows_recorded() const { return windows_recorded_; }
  // Drift by state: every pass is also binned by the local share of large particles at its entry
  // x, read (linearly interpolated) from the latest axial profile given here (x ascending; call
  // it whenever the run computes one). A pass whose entry saw no profile is not counted there.
  // The table has kStateBins bins of c_large in [0, 1] for each x bin.
  static constexpr int kStateBins = 5;
  void set_composition(std::vector<double> x, std::vector<double> c_large);
  struct StateColumns {
    std::vector<double> c_large;  // the bin's centre, one per row
    DriftColumns drift;           // the rows' x and statistics, as the x-only table's
  };
  StateColumns state_table(std::size_t min_count = 5) const;
  std::uint64_t state_passes() const { return state_passes_; }
  // False after loading a checkpoint written before the state table existed.
  bool state_recorded() const { return state_recorded_; }
  std::size_t in_layer() const;  // particles currently in the flowing layer
  std::size_t particles() const { return flowing_.size(); }
  // The particles were reordered (Simulation::reorder): entry k takes old entry order[k].
  void permute(const std::vector<std::size_t>& order);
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
  struct WindowAcc {
    std::vector<Acc> acc[2];
    std::uint64_t passes = 0;
  };
  std::vector<EntryWindow> windows_;
  std::vector<WindowAcc> win_;
  bool windows_recorded_ = true;
  std::vector<double> entry_c_;              // c_large at the entry, NaN when unknown
  std::vector<Acc> state_acc_[2];            // per species, per (x bin, c bin): x bin * kStateBins + c bin
  std::vector<double> comp_x_, comp_c_;      // the latest profile
  std::uint64_t state_passes_ = 0;
  bool state_recorded_ = true;
  double composition_at(double x) const;
  // Appends a row to d for every x bin of acc with both species seen min_count times.
  static void append_columns(DriftColumns& d, const std::vector<Acc> (&acc)[2], double x_min, double x_max,
                             int bins, std::size_t min_count);
  double x_min_, x_max_;
  int bins_;
  PassCriterion c_;
  std::uint64_t passes_ = 0;
  bool primed_ = false;  // the first observation only sets who is in the layer
};

// CSV with the reduced model's header (x_m, mean_dx_small_m, ...), written via a temporary file.
inline constexpr const char* kDriftCsvHeader =
    "x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,"
    "pass_period_small_s,pass_period_large_s,n_small,n_large";
void write_drift_csv(const std::string& path, const DriftColumns& d);
// The drift by state: the same columns after a first one, c_large.
void write_state_csv(const std::string& path, const PassTracker::StateColumns& s);

}  // namespace dem
