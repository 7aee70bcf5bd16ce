// A DEM system: particles, walls, the contact law and the velocity Verlet integrator.
//
// One step: half kick (v, ω), drift (x), neighbour list refreshed if any particle moved more than
// half the skin, forces at the new positions and half-step velocities, half kick. Contact
// histories are stored beside the neighbour list and carried across rebuilds by pair identity.
#pragma once

#include <array>
#include <cstdint>
#include <exception>
#include <iosfwd>
#include <memory>
#include <vector>

#include "dem/engine/cell_list.hpp"
#include "dem/engine/contact/law.hpp"
#include "dem/engine/particles.hpp"
#include "dem/engine/walls.hpp"

namespace dem {

struct ContactBlock;

// What one contact evaluation saw; handed to an observer (verification, diagnostics).
struct ContactSample {
  bool wall = false;       // j is a wall index when true
  std::uint32_t i = 0, j = 0;
  Vec3 normal;             // from j (or the wall) to i
  double overlap = 0.0;
  Vec3 velocity;           // contact-point velocity of i relative to j (or the wall)
  double m_eff = 0.0;
  double normal_force = 0.0;  // signed
  Vec3 force;                 // on i
  Vec3 tangential_force;
};

class ContactObserver {
 public:
  virtual ~ContactObserver() = default;
  virtual void on_contact(const ContactSample& s) = 0;
};

// Energy flows accumulated over the run (when tracking is on), for the budget
// E_mech(t) − E_mech(0) = W_wall − D: independent measures of each term.
struct EnergyLedger {
  double wall_work = 0.0;    // ∫ F_on_particle · v_wall(contact) dt, walls and fixed particles
  double dashpot = 0.0;      // ∫ 2γ_n m_eff v_n² dt (≥ 0)
  double friction = 0.0;     // ∫ −F_t·V_t dt − Δ(½ k_s |ζ|²): tangential slip dissipation
  double spring_lost = 0.0;  // ½ k_s |ζ|² dropped when a contact opens
  double dissipation() const { return dashpot + friction + spring_lost; }
};

// Wall-clock seconds spent in the parts of step(), accumulated only while timing is on (off by
// default; timing reads a clock and changes no arithmetic), from thread 0. forces: the pair part
// of the force loop and the lane reduction; walls: the wall-contact part of the force loop (the
// two share the loop's wall time by the lanes' own measures); rebuild: the displacement check and
// the neighbour-list rebuilds; integrate: kicks, drift and placing the fixed particles.
// wait: thread 0's time blocked at the step's barriers and at the serial sections another thread
// runs (the other four are thread 0's work without it); wait_threads: the same summed over all
// threads. A perfectly balanced run spends neither.
struct StepTimers {
  double forces = 0.0, walls = 0.0, rebuild = 0.0, integrate = 0.0;
  double wait = 0.0, wait_threads = 0.0;
  std::array<double, 2> lanes{};  // each force lane's own time (pairs and walls), on whichever thread
};

struct SimulationSettings {
  double dt = 2e-6;                 // time step [s]
  Vec3 gravity{0.0, 0.0, -9.81};    // [m/s²]
  double friction = 0.7;            // μ between free particles (analytic walls carry their own)
  double friction_fixed = 0.7;      // μ against fixed particles (the rough wall)
  double skin = 2e-4;               // neighbour-list skin [m]
  // The force loop reads a near list per lane: the listed pairs within near_skin_share · skin of
  // touching, rebuilt from the pair list (not the cells) when a particle has moved 0.45 of
  // that since the last near build. Cost only: a pair left out cannot touch before then.
  double near_skin_share = 0.1;
  int threads = 1;                  // OpenMP threads; results do not depend on it
  // Re-sort the free particles in space every this many steps (counted by steps(), 0 = never):
  // at fixed steps, so the trajectory still depends on neither skin nor threads. A re-sort
  // changes the order of force sums, hence the trajectory's last bits (docs/performance.md).
  std::uint64_t resort_every = 0;
};

class Simulation {
 public:
  // Throws std::invalid_argument if dt exceeds the law's stable bound (named in the message).
  Simulation(Particles particles, const ContactParameters& contact, SimulationSettings settings);
  // With a law built elsewhere: verification passes one with injected faults (contact/faults.hpp).
  Simulation(Particles particles, const ContactLaw& law, SimulationSettings settings);

  std::size_t add_wall(const Wall& w);
  Wall& wall(std::size_t k) { return walls_[k]; }
  const std::vector<Wall>& walls() const { return walls_; }

  void set_observer(ContactObserver* o) { observer_ = o; }

  // Fixed particles (a rough wall) turn rigidly about the x axis through the origin at omega_x,
  // from their positions now; their velocity and spin are those of the solid-body rotation.
  void set_fixed_rotation(double omega_x);
  // Changes the contact law and time step (e.g. the soft-to-stiff ramp after filling);
  // refuses an unstable step like the constructor.
  void set_contact(const ContactParameters& contact, double dt);
  void set_energy_tracking(bool on) { track_energy_ = on; }
  // What changes only the cost, never a bit of the trajectory (tests/scene: any skin, any
  // thread count): a resumed run may take new values. A new skin rebuilds the list now.
  void set_cost_settings(double skin, int threads);
  void set_near_skin_share(double share);
  // From this many particles on, the pair loop prefetches the far side of the pairs ahead: the
  // bed has left the caches and the gathers wait on memory (docs/performance.md, "How the fast
  // path works, and why").
  // Changes no bit; not saved in checkpoints (a loaded run takes the default).
  static constexpr std::size_t kPrefetchFrom = 20000;
  void set_prefetch_from(std::size_t particles) { prefetch_from_ = particles; }
  bool prefetches() const { return p_.size() >= prefetch_from_; }
  // Off: the step's end and the next step's start run as separate kick, kick and drift loops
  // instead of one fused pass (kick_kick_drift). Changes no bit; for testing that.
  void set_fused_integration(bool on) { fused_integration_ = on; }
  const EnergyLedger& energy_ledger() const { return ledger_; }
  void set_timing(bool on) { timing_ = on; }
  const StepTimers& timers() const { return timers_; }
  void reset_timers() { timers_ = {}; }

  // Bit-exact state for checkpoints: particles, walls, neighbour list, contact histories,
  // clocks. load() restores it without rebuilding anything, so a resumed run continues exactly.
  void save(std::ostream& out) const;
  void load(std::istream& in);
  std::size_t active_fixed() const { return active_fixed_; }
  void step() { run(1); }
  // Runs the steps; re-sorts after each step whose count steps() is a multiple of resort_every.
  void run(std::uint64_t steps);

  // Memory order. Slot k holds the particle of original id ids()[k] (its index at
  // construction). reorder(order): slot k takes the particle of old slot order[k], with every
  // per-particle array, the pair list and the histories; the physics is unchanged. resort():
  // free particles in x-major cell order (Morton in y-z within a slab of cells 2 r_max wide),
  // fixed particles keep their slots. resorts() counts the re-sorts, so that holders of
  // per-particle state can tell when to remap theirs (permutation_since()).
  const std::vector<std::uint32_t>& ids() const { return ids_; }
  std::uint64_t resorts() const { return resorts_; }
  void set_resort_every(std::uint64_t steps) { s_.resort_every = steps; }
  void reorder(const std::vector<std::size_t>& order);
  void resort();
  std::vector<std::size_t> spatial_order() const;
  // The particles in original-id order (output files keep their layout).
  Particles particles_by_id() const;
  // The order that takes per-particle state kept in the slot order `old_ids` to the current one.
  std::vector<std::size_t> permutation_since(const std::vector<std::uint32_t>& old_ids) const;

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  const ContactLaw& law() const { return law_; }
  const SimulationSettings& settings() const { return s_; }
  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  std::uint64_t near_builds() const { return near_builds_; }

  // Energies at the current step [J]: kinetic (incl. rotation), gravitational (relative to
  // z = 0 along −gravity), elastic (normal ½k_nδ² and tangential ½k_s|ζ|² springs).
  double kinetic_energy() const { return p_.kinetic_energy(); }
  double potential_energy() const;
  // The elastic energy and the largest overlap are those of the last step of run() (the other
  // steps do not work them out).
  double elastic_energy() const { return elastic_; }
  double mechanical_energy() const { return kinetic_energy() + potential_energy() + elastic_; }
  std::size_t contact_count() const { return contacts_; }
  // What each force lane holds (the two threads' shares): listed pairs, and the contacts (pairs
  // and walls) of the last step.
  struct LaneLoad {
    std::size_t pairs = 0, near = 0, contacts = 0;
    std::size_t lo = 0, hi = 0;  // the particle slots its contacts touch, [lo, hi)
  };
  std::array<LaneLoad, 2> lane_loads() const;
  double max_overlap() const { return max_overlap_; }  // largest δ/(r_i + r_j)

  // Forces for the current state (done at construction). After editing particles' positions or
  // velocities call it again; after editing masses or fixed flags, the per-pair constants are
  // stale until the next rebuild (set_contact() refreshes them).
  void compute_forces();

 private:
  struct WallCandidate {
    std::uint32_t wall, i;
    Vec3 history;
  };
  void rebuild();
  void run_steps(std::uint64_t steps);
  std::vector<std::uint32_t> ids_;
  std::uint64_t resorts_ = 0;
  // The first particle of lane 1. Until the first re-sort, the median free particle; each
  // re-sort sets it to halve the touching contacts (rows i of pairs (i, j), wall contacts of i).
  // Touching contacts depend on neither skin nor threads, and re-sorts come at fixed steps.
  static constexpr std::size_t kMedianSplit = SIZE_MAX;
  std::size_t lane_split_ = kMedianSplit;
  std::size_t resolved_lane_split() const;  // lane_split_, with the median worked out
  void balance_lanes();
  // rebuild() in three parts, for the threads of run(): rebuild_begin(angle) (serial: every
  // wall particle placed at the wall's angle, active wall particles, cell binning),
  // cells_.find_part(k) into part_pairs_[k] (one per thread), then rebuild_finish(parts)
  // (serial: the merged union of the sorted parts, histories, wall candidates, constants).
  void rebuild_begin(double angle);
  void rebuild_finish(int parts);
  std::vector<std::vector<Pair>> part_pairs_;
  std::vector<std::exception_ptr> part_failures_;
  // The parts of step(), each over a thread's share [begin, end) of the particles.
  // Drift (fixed particles of a rotating wall placed instead) and the displacement check: true
  // if one moved more than skin/2 since the last rebuild.
  // fixed_here: some particle in [begin, end) may be fixed.
  int drift(std::size_t begin, std::size_t end, double dt, double cos_a, double sin_a, double limit2,
            double near_limit2, bool fixed_here);
  // Forces and torques of particles [first, ...): p_'s own arrays (first = 0), or a chunk's.
  struct ForceRows {
    double *fx, *fy, *fz, *tx, *ty, *tz;
    std::size_t first;
  };
  ForceRows particle_force_rows();
  // Both half kicks and the drift of free particles [begin, end), in one pass (integrate()'s
  // fused pass where no particle is fixed), with their forces read from f.
  int kick_kick_drift(std::size_t begin, std::size_t end, double half_dt, double dt, double limit2,
                      double near_limit2, const ForceRows& f);
  // finish: reduce the lanes' forces and half kick (the end of a step); start: half kick, drift
  // and check (the start of the next). Returns drift()'s answer.
  int integrate(std::size_t begin, std::size_t end, bool finish, bool start, double half_dt,
                double dt, double cos_a, double sin_a, double limit2, double near_limit2);
  // Per thread, this step: kMovedSkin (a particle moved skin/2 since the rebuild: rebuild),
  // kMovedNear (moved 0.45 near skin since the near build: new near lists).
  static constexpr int kMovedSkin = 1, kMovedNear = 2;
  std::vector<char> moved_flags_;
  // On two threads, where thread 0's share of the integration ends. It starts at the lanes'
  // split and moves, step by step, towards the point where the two threads wait equally long
  // at the step's first barrier; who integrates a particle changes no bit. Kept from one run() to
  // the next while the lanes' split it was found for stays.
  std::size_t integration_cut_ = 0, integration_cut_for_ = SIZE_MAX;
  void mark_active_fixed();
  // The force loop runs in a fixed number of lanes, each over the contacts of a fixed share of
  // the particles with its own accumulators, summed in lane order: bit-identical results on any
  // number of threads and with any skin.
  static constexpr int kLanes = 2;
  struct Lane {
    std::vector<double> force;  // 6 N, particle-major: fx, fy, fz, tx, ty, tz of i at 6 i
    EnergyLedger ledger;
    double elastic = 0.0, max_overlap = 0.0;
    std::size_t contacts = 0;
    double pair_seconds = 0.0, wall_seconds = 0.0;  // this call's, when timing is on
    std::shared_ptr<ContactBlock> block;             // the pair loop's scratch
    std::size_t lo = 0, hi = 0;                      // particles [lo, hi) this lane touches
    std::size_t pair_begin = 0, pair_end = 0;        // its pairs, in the list
    bool wall_pairs = false;                         // some of them touch a wall particle
    bool diagnostics = true;                         // this step: elastic energy, largest overlap
    std::vector<std::array<std::size_t, 2>> wall_runs;  // its wall candidates, one run per wall
    std::vector<std::uint32_t> near;                 // its pairs that may touch (indices, in order)
    // Beside the near list, in its order, so that the pair loop reads them with vector loads:
    // each pair's reduced mass, friction and wall side, and its history, which lives here while
    // the list is valid (store_near_history() writes it back to pair_history_).
    std::vector<double> near_m_eff, near_mu, near_hx, near_hy, near_hz;
    std::vector<std::int32_t> near_i, near_j;  // the pair
    std::vector<std::int32_t> near_fixed_side;  // as PairConstants::fixed_side
    bool near_valid = false;                         // false: build near before the next forces
  };
  std::vector<Lane> lanes_;
  std::size_t prefetch_from_ = kPrefetchFrom;
  bool fused_integration_ = true;
  // The lanes' buffers are +0 between steps: the reduction zeroes what it has read, so no lane
  // clears its buffer before it adds (false after a run that threw part-way).
  bool lane_buffers_clean_ = true;
  template <TangentialModel Model, bool Plain, bool Energy, bool Observe>
  void force_lane(Lane& out);
  template <TangentialModel Model, bool Plain>
  void dispatch(Lane& out);
  void prepare_lanes();
  void reduce_forces(std::size_t begin, std::size_t end, const ForceRows& out);
  void run_lane(int lane, bool diagnostics = true, bool new_near = false);
  void build_near(int lane);
  // The near lists hold the histories of their pairs while they are valid: written back before
  // anything else reads or rearranges pair_history_ (a rebuild, a re-sort, a new split, contact
  // law or near skin) and merged into what save() writes.
  static void copy_near_history(const Lane& lane, std::vector<Vec3>& history);
  void store_near_history(Lane& lane);
  void store_near_history();
  std::vector<Vec3> current_pair_history() const;
  double near_skin() const { return s_.near_skin_share * s_.skin; }
  void reset_lane_totals();
  static void reset_lane_totals(Lane& l);
  void finish_lanes();
  void split_force_time(double seconds);
  // Per pair, constant between rebuilds: worked out once beside the pair list.
  struct PairConstants {
    double m_eff = 0.0, mu = 0.0;
    int fixed_side = 0;  // 0: two free particles; 1: i is a wall particle; 2: j is
  };
  std::vector<PairConstants> pair_constants_;
  void refresh_pair_constants();
  void account(EnergyLedger& ledger, double m_eff, const Vec3& n, const Vec3& vel,
               const Vec3& old_history, const ContactLaw::Output& out) const;

  Particles p_;
  ContactLaw law_;
  SimulationSettings s_;
  std::vector<Wall> walls_;
  ContactObserver* observer_ = nullptr;

  CellList cells_;
  std::vector<Pair> pairs_;
  std::vector<Vec3> pair_history_;
  std::vector<WallCandidate> wall_candidates_;
  std::vector<double> x0_, y0_, z0_;  // positions at the last rebuild
  std::vector<double> x1_, y1_, z1_;  // positions at the last near build
  std::vector<Pair> scratch_pairs_;

  // Rigid rotation of the fixed particles.
  double fixed_omega_ = 0.0;
  double fixed_angle_ = 0.0;  // accumulated ω t of the fixed particles
  std::vector<double> ref_x_, ref_y_, ref_z_;
  // Which particles take part in the pair search. Between rebuilds only these are placed on a
  // rotating wall: the rest are placed at each rebuild. The included set always holds the
  // unincluded wall particle farthest from the axis (the sentinel): every wall particle turns
  // by the same angle, so its displacement bounds theirs, and its check triggers the rebuild
  // before any of them could reach a free particle unseen.
  std::vector<std::uint8_t> include_;
  std::size_t active_fixed_ = 0;  // wall particles near free ones (not counting the sentinel)
  void include_sentinel();
  void check_loaded() const;  // load(): throws CheckpointError on an inconsistent state
  void place_fixed(double angle);
  void place_fixed_one(std::size_t i, double cos_a, double sin_a);

  bool track_energy_ = false;
  EnergyLedger ledger_;
  bool timing_ = false;
  StepTimers timers_;

  double time_ = 0.0;
  std::uint64_t steps_ = 0, rebuilds_ = 0, near_builds_ = 0;
  double elastic_ = 0.0, max_overlap_ = 0.0;
  std::size_t contacts_ = 0;
};

}  // namespace dem
