#include "dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "dem/analysis.hpp"
#include "dem/binary_io.hpp"
#include "dem/drift.hpp"
#include "dem/filling.hpp"
#include "dem/pictures.hpp"
#include "dem/provenance.hpp"
#include "dem/run_file.hpp"
#include "dem/scene.hpp"
#include "dem/trajectories.hpp"
#include "dem/trajectory_output.hpp"

namespace dem {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

SettledTest settled_test(const std::vector<double>& t, const std::vector<double>& index, double window) {
  SettledTest s;
  if (t.size() < 20) return s;
  // The time the series covers, counting its first sample's interval (100 s of 0.01 s samples).
  const double span = t.back() - t.front() + (t[1] - t[0]);
  s.long_enough = span >= 2.0 * window * (1.0 - 1e-9);
  window = std::min(window, 0.5 * span);
  s.window = window;
  const double t_end = t.back();
  std::vector<double> w;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_end - window && std::isfinite(index[k])) w.push_back(index[k]);
  if (w.size() < 20) return s;
  const std::size_t n = w.size(), edge = std::max<std::size_t>(1, n / 20);
  auto mean = [](auto a, auto b) { return std::accumulate(a, b, 0.0) / static_cast<double>(b - a); };
  s.i_inf = mean(w.begin(), w.end());
  double var = 0;
  for (double v : w) var += (v - s.i_inf) * (v - s.i_inf);
  s.fluctuation = std::sqrt(var / static_cast<double>(n - 1));
  s.change = mean(w.end() - static_cast<long>(edge), w.end()) - mean(w.begin(), w.begin() + static_cast<long>(edge));
  // A turning point (I dips, then recovers towards an LSL asymptote) has ends that agree; the
  // window's thirds do not: their means must also agree to within one fluctuation.
  const double t1 = mean(w.begin(), w.begin() + static_cast<long>(n / 3)),
               t2 = mean(w.begin() + static_cast<long>(n / 3), w.begin() + static_cast<long>(2 * n / 3)),
               t3 = mean(w.begin() + static_cast<long>(2 * n / 3), w.end());
  s.thirds_spread = std::max({t1, t2, t3}) - std::min({t1, t2, t3});
  s.settled = s.long_enough && std::fabs(s.change) < 2.0 * s.fluctuation && s.thirds_spread < s.fluctuation;
  // Standard error of the mean from five block means (the samples are correlated).
  double bm[5], bmean = 0;
  for (int b = 0; b < 5; ++b) {
    bm[b] = mean(w.begin() + static_cast<long>(b * n / 5), w.begin() + static_cast<long>((b + 1) * n / 5));
    bmean += bm[b] / 5;
  }
  double bvar = 0;
  for (double v : bm) bvar += (v - bmean) * (v - bmean);
  s.i_inf_error = std::sqrt(bvar / 4.0 / 5.0);
  return s;
}

namespace {

constexpr std::uint64_t kCkptMagic = 0x31545055534e5552ULL;  // "RUNSUPT1"

// The run's own state beside the simulation's: everything a resumed run needs.
struct RunState {
  Columns series;
  std::uint64_t rotation_step0 = 0;  // sim.steps() when rotation started
  double energy0 = 0;                // E_mech at rotation start
  EnergyLedger ledger0;
  double achieved_fill = 0;
};

void save_state(std::ostream& o, const RunState& s) {
  using binary::put;
  put(o, kCkptMagic);
  put(o, static_cast<std::uint64_t>(s.series.size()));
  for (const auto& [name, v] : s.series) {
    binary::put_vec(o, std::vector<char>(name.begin(), name.end()));
    binary::put_vec(o, v);
  }
  put(o, s.rotation_step0);
  put(o, s.energy0);
  put(o, s.ledger0);
  put(o, s.achieved_fill);
}

RunState load_state(std::istream& in) {
  using binary::get;
  RunState s;
  std::uint64_t magic = 0, n = 0;
  get(in, magic);
  if (magic != kCkptMagic) throw std::runtime_error("not a tumbler run checkpoint");
  get(in, n);
  for (std::uint64_t k = 0; k < n; ++k) {
    std::vector<char> name;
    binary::get_vec(in, name);
    binary::get_vec(in, s.series[std::string(name.begin(), name.end())]);
  }
  get(in, s.rotation_step0);
  get(in, s.energy0);
  get(in, s.ledger0);
  get(in, s.achieved_fill);
  return s;
}

// The checkpoint of a run still settling: where the settle is, and the simulation. Atomic too.
constexpr std::uint64_t kSettleMagic = 0x31454c5454455353ULL;  // "SSETTLE1"
void write_settle_checkpoint(const std::string& path, const Simulation& sim, const SettlePoint& at) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write checkpoint " + tmp);
    binary::put(f, kSettleMagic);
    binary::put(f, at.stage);
    binary::put(f, at.step);
    sim.save(f);
    if (!f) throw std::runtime_error("writing checkpoint " + tmp + " failed");
  }
  fs::rename(tmp, path);
}
SettlePoint read_settle_checkpoint(const std::string& path, Simulation& sim) {
  std::ifstream f(path, std::ios::binary);
  std::uint64_t magic = 0;
  binary::get(f, magic);
  if (!f || magic != kSettleMagic) throw std::runtime_error(path + " is not a tumbler settling checkpoint");
  SettlePoint at;
  binary::get(f, at.stage);
  binary::get(f, at.step);
  sim.load(f);
  return at;
}

// Writes the checkpoint beside the output, atomically (temporary name, then rename).
void write_checkpoint(const std::string& path, const Simulation& sim, const RunState& st,
                      const PassTracker& tracker, const TrajectoryAverager& traj) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write checkpoint " + tmp);
    save_state(f, st);
    tracker.save(f);
    traj.save(f);
    sim.save(f);
    if (!f) throw std::runtime_error("writing checkpoint " + tmp + " failed");
  }
  fs::rename(tmp, path);
}

// Free particles farther from the centre than `outer` (R, or R + d_w for a rough wall).
std::size_t count_outside(const Particles& p, double outer) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i) && norm(p.position(i)) > outer) ++n;
  return n;
}

bool state_is_finite(const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] + p.wy[i] + p.wz[i]))
      return false;
  return true;
}

std::string base_of(const std::string& h5) {
  const fs::path p(h5);
  return (p.parent_path() / p.stem()).string();
}

// What a run writes beside its run file: pictures and drift tables (the whole run's and each
// window's). An earlier run's are never overwritten without --force, and --force removes them,
// so that none can pass for the new run's.
std::vector<std::string> side_outputs(const std::string& h5, double rpm) {
  const std::string b = base_of(h5);
  std::vector<std::string> out;
  for (const char* suffix : {"_surface.png", "_section.png", "_index.png", "_profiles.png", "_trajectories_top.png",
                             "_trajectories_side.png", "_drift.csv"})
    out.push_back(b + suffix);
  for (const auto& w : standard_windows(rpm)) out.push_back(b + "_" + w.name + ".csv");
  return out;
}

// A drift table as run-file columns (/drift, /drift_early, /drift_late).
Columns drift_columns(const DriftColumns& d) {
  return {{"x_m", d.x_m}, {"mean_dx_small_m", d.mean_dx_small_m}, {"mean_dx_large_m", d.mean_dx_large_m},
          {"var_dx_small_m2", d.var_dx_small_m2}, {"var_dx_large_m2", d.var_dx_large_m2},
          {"pass_period_s", d.pass_period_s}, {"pass_period_small_s", d.pass_period_small_s},
          {"pass_period_large_s", d.pass_period_large_s}, {"n_small", d.n_small}, {"n_large", d.n_large},
          {"se_dx_small_m", d.se_dx_small_m}, {"se_dx_large_m", d.se_dx_large_m}};
}

std::string fmt_time(double s) {
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%dh%02dm", int(s / 3600), int(std::fmod(s, 3600) / 60));
  else std::snprintf(b, sizeof b, "%dm%02ds", int(s / 60), int(std::fmod(s, 60)));
  return b;
}

}  // namespace

RunSummary run_case(const RunOptions& o, std::ostream& log) {
  const auto run_start = Clock::now();  // --stop-after counts from here, the settle included
  const auto since_start = [&] { return std::chrono::duration<double>(Clock::now() - run_start).count(); };
  const auto stop_due = [&] { return o.stop_after_wall_seconds > 0 && since_start() > o.stop_after_wall_seconds; };
  const Case c = load_case(o.case_path);
  const std::string ckpt = o.output + ".ckpt";
  const double h = 1.0 / c.dt_ratio;
  RunSummary sum;
  sum.energy_tolerance = 5.0 * h;

  // --- state: fresh, or from the checkpoint -----------------------------------------------
  RunState st;
  // Per-pass drift over the whole rotation, in 20 bins of entry x (docs/tumbler-scene.md).
  PassTracker tracker(0, -c.radius, c.radius, 20, PassCriterion::for_tumbler(c.omega(), c.radius));
  const auto add_windows = [&](PassTracker& t) {
    for (const auto& w : standard_windows(c.rpm)) t.add_window(w);
  };
  add_windows(tracker);
  // Averaged trajectories (paper Figs. 9, 10), observed with the tracker every k_drift steps.
  const std::uint64_t k_drift = std::max<std::uint64_t>(1, std::llround(0.005 / c.dt()));
  const TrajectorySettings traj_settings =
      TrajectorySettings::for_tumbler(c.radius, c.rpm, static_cast<double>(k_drift) * c.dt(), c.upstream_trajectories);
  TrajectoryAverager traj(0, traj_settings);
  std::optional<Simulation> sim;
  std::optional<RunFile> file;
  // A run killed while settling has only the settling checkpoint: --resume continues the settle.
  const std::string settle_ckpt = o.output + ".settle.ckpt";
  const bool resume_settling = o.resume && !fs::exists(ckpt) && fs::exists(settle_ckpt);
  // The skin and the thread count change only the cost (tests/scene): they may differ.
  const auto take_resumed_case = [&] {
    Case started = parse_case(read_attribute_string(o.output + ".partial", "case_toml"), "the run's stored case");
    const double old_skin = sim->settings().skin;
    started.skin = c.skin;
    started.threads = c.threads;
    if (!same_case(started, c))
      throw std::runtime_error("--resume: " + o.case_path + " differs from the case this run was started with"
                               " (only [contact] skin_mm and [run] threads may change)");
    sim->set_cost_settings(settings_of(c).skin, c.threads);
    if (sim->settings().skin != old_skin)
      log << "resuming with skin " << sim->settings().skin * 1e3 << " mm (was " << old_skin * 1e3 << " mm)\n";
  };
  // Which build continued the run, from when: a run resumed on another binary is still one run
  // only if that binary computes the same bits (docs/results.md keeps such switches).
  const auto record_resume = [&](const std::string& when) {
    std::string resumed;
    try {
      resumed = read_attribute_string(o.output + ".partial", "resumed_by") + "\n";
    } catch (const std::exception&) {
    }
    const auto& bi = build_info();
    file->set_attribute("resumed_by", resumed + bi.git_revision + " (" + bi.compiler_flags + ") at " + when +
                                          (o.until_settled ? ", --until-settled" : ""));
  };
  if (o.resume && !resume_settling) {
    std::ifstream f(ckpt, std::ios::binary);
    if (!f) throw std::runtime_error("--resume: no checkpoint " + ckpt + " (the run never reached one; start it again)");
    st = load_state(f);
    tracker.load(f);
    traj.load(f);
    sim.emplace(Particles{}, c.contact, settings_of(c));  // load() brings the walls back
    sim->load(f);
    take_resumed_case();
    // Snapshots and profiles carry the rotation time tk(k) = k dt (k steps since rotation began),
    // not the simulation clock (which includes settling): trim by the same time.
    const double t_rotation = static_cast<double>(sim->steps() - st.rotation_step0) * c.dt();
    file.emplace(RunFile::reopen(o.output, t_rotation));
    record_resume("t = " + std::to_string(t_rotation) + " s of rotation");
    log << "resuming " << o.output << " at t = " << t_rotation << " s of rotation (step " << sim->steps() << ")\n";
  } else {
    SettlePoint settled_from;
    if (resume_settling) {
      if (!o.bed_in.empty()) throw std::runtime_error("--resume: this run fills and settles its own bed; drop --bed");
      sim.emplace(Particles{}, c.contact, settings_of(c));
      settled_from = read_settle_checkpoint(settle_ckpt, *sim);
      take_resumed_case();
      file.emplace(RunFile::reopen(o.output, 0.0));
      record_resume("settling stage " + std::to_string(settled_from.stage) + ", step " +
                    std::to_string(settled_from.step));
      log << "resuming " << o.output << " while settling (stage " << settled_from.stage << ", step "
          << settled_from.step << ")\n";
    } else {
      Particles bed;
      if (!o.bed_in.empty()) {
        bed = read_bed_file(o.bed_in, c.density);
        check_bed(bed, c, "--bed " + o.bed_in);
      } else {
        bed = fill_loose_bed(c, c.seed);
      }
      sim.emplace(build_scene(c, std::move(bed)));
      const std::string scene_text = describe_scene(c, *sim);  // measures a rough wall: once
      const auto& bi = build_info();
      Attributes attrs{{"case_toml", to_toml(c)}, {"case_file", o.case_path},
                       {"git_revision", bi.git_revision}, {"build_type", bi.build_type},
                       {"compiler", bi.compiler}, {"compiler_flags", bi.compiler_flags},
                       {"dt", c.dt()}, {"gamma_n", sim->law().gamma()},
                       {"stable_dt", sim->law().stable_time_step()}, {"radius", c.radius},
                       {"scene", scene_text},
                       {"bed", o.bed_in.empty() ? std::string("filled and settled by the run")
                                                : "read from " + o.bed_in + " (not settled again)"}};
      // (An existing run file or .partial gets RunFile::create's own advice, --resume among it.)
      if (!o.force && !fs::exists(o.output) && !fs::exists(o.output + ".partial"))
        for (const std::string& f : side_outputs(o.output, c.rpm))
          if (fs::exists(f))
            throw RunFileError(f + " exists (an earlier run's); refusing to overwrite it (use --force to replace it)");
      file.emplace(RunFile::create(o.output, o.force, attrs));
      if (o.force)
        for (const std::string& f : side_outputs(o.output, c.rpm)) fs::remove(f);
      // An earlier run's checkpoints would be taken for this one's by a later --resume.
      fs::remove(ckpt);
      fs::remove(settle_ckpt);
      log << "resolved case:\n" << to_toml(c) << scene_text << std::flush;
    }
    if (o.bed_in.empty()) {
      log << "settling " << c.settle_time << " s ...\n" << std::flush;
      const auto t0 = Clock::now();
      auto last_ckpt = t0;
      SettlePoint stopped_at;
      const bool settled = settle(
          *sim, c,
          [&](double frac) {
            if (o.progress) std::fprintf(stderr, "\r  settling %3.0f %%", 100 * frac);
          },
          [&](const SettlePoint& at) {
            const bool stop = stop_due();
            if (stop || std::chrono::duration<double>(Clock::now() - last_ckpt).count() > c.checkpoint_wall_seconds) {
              write_settle_checkpoint(settle_ckpt, *sim, at);
              last_ckpt = Clock::now();
            }
            if (stop) stopped_at = at;
            return !stop;
          },
          settled_from);
      if (!settled) {
        if (o.progress) std::fprintf(stderr, "\n");
        log << "stopped after " << since_start() << " s wall while settling (stage " << stopped_at.stage
            << ", step " << stopped_at.step << "); resume with --resume\n";
        return sum;  // RunFile closes as .partial (complete = 0)
      }
      if (o.progress) std::fprintf(stderr, "\r  settled in %.1f s wall\n", std::chrono::duration<double>(Clock::now() - t0).count());
      if (c.trim_to_fill) {
        TrimmedBed t = trim_to_fill(sim->particles(), c);
        log << "trimmed to the fill: " << t.small_removed << " small and " << t.large_removed
            << " large particles removed from the top (fill " << t.fill_before << " -> " << t.fill_after
            << "), " << t.bed.size() << " left; settling them again for " << 0.2 * c.settle_time << " s\n"
            << std::flush;
        file->set_attribute("trimmed", std::to_string(t.small_removed) + " small, " + std::to_string(t.large_removed) +
                                           " large removed; " + std::to_string(t.bed.size()) + " particles left");
        sim.emplace(build_scene(c, std::move(t.bed)));
        resettle(*sim, c);
      }
    }
    if (!o.bed_out.empty()) {
      write_bed_file(o.bed_out, sim->particles_by_id());
      log << "settled bed written to " << o.bed_out << "\n";
    }
    const FreeSurface s0 = fit_free_surface(sim->particles(), c.radius);
    st.achieved_fill = fill_below(s0.z0, c.radius);
    log << "achieved bulk fill from the settled free surface: " << st.achieved_fill << " (requested " << c.fill << ")\n";
    // The cross-check of that surface (analysis.hpp): how far below it the bulk surface lies.
    if (const BulkSurface b0 = bulk_surface(sim->particles(), s0, c.radius); b0.valid) {
      log << "  the bulk surface lies " << 1e3 * b0.shift << " mm below it (solid fraction " << b0.solid_fraction
          << "; it would give a fill of " << fill_below(b0.z0, c.radius) << ")\n";
      file->set_attribute("bulk_surface_shift_mm", 1e3 * b0.shift);
    }
    file->set_attribute("achieved_fill", st.achieved_fill);
    start_rotation(*sim, c);
    sim->set_energy_tracking(c.energy_budget);
    st.rotation_step0 = sim->steps();
    st.energy0 = sim->mechanical_energy();
    st.ledger0 = sim->energy_ledger();
    tracker = PassTracker(sim->particles().size(), -c.radius, c.radius, 20,
                          PassCriterion::for_tumbler(c.omega(), c.radius));
    add_windows(tracker);
    traj = TrajectoryAverager(sim->particles().size(), traj_settings);
    // The monitors of the rotation (check_state below), once before the first checkpoint.
    const double outer0 = c.radius + (c.wall == WallKind::rough ? c.wall_particle_diameter : 0.0);
    if (!state_is_finite(sim->particles()))
      throw std::runtime_error("non-finite particle state after settling; nothing to resume from");
    if (const std::size_t out = count_outside(sim->particles(), outer0); out > 0)
      throw std::runtime_error(std::to_string(out) + " particle(s) outside the tumbler after settling; nothing to resume from");
    write_checkpoint(ckpt, *sim, st, tracker, traj);
    fs::remove(settle_ckpt);  // the rotation's checkpoint supersedes it
    if (o.sabotage != RunOptions::Sabotage::none) {
      Particles& p = sim->particles();
      std::size_t i = 0;
      while (p.fixed(i)) ++i;
      const Vec3 out = p.position(i) * (1.0 / norm(p.position(i)));
      // Outward by 4R in one step, whatever the time step: beyond any wall before it can push back.
      const double escape = 4.0 * c.radius / c.dt();
      p.set_velocity(i, o.sabotage == RunOptions::Sabotage::kick_outward ? out * escape : Vec3{NAN, 0.0, 0.0});
      log << "verification: particle " << i << " sabotaged after the first checkpoint\n";
    }
  }

  // --- rotation ---------------------------------------------------------------------------
  Simulation& S = *sim;
  const auto every = [&](double seconds) { return std::max<std::uint64_t>(1, std::llround(seconds / c.dt())); };
  std::uint64_t total = std::llround(c.duration / c.dt());
  const auto tk = [&](std::uint64_t k) { return static_cast<double>(k) * c.dt(); };
  const std::uint64_t k_series = every(c.series_interval), k_profile = every(c.profile_interval),
                      k_snap = every(c.snapshot_interval);
  const double dl = c.large.diameter, outer = c.radius + (c.wall == WallKind::rough ? c.wall_particle_diameter : 0.0);
  const auto planes = uniform_planes(-c.radius, c.radius, 200);
  std::size_t nfree = 0;
  for (std::size_t i = 0; i < S.particles().size(); ++i) nfree += S.particles().fixed(i) ? 0 : 1;

  auto sample = [&](std::uint64_t k) {
    const Particles& p = S.particles();
    const FreeSurface fs_ = fit_free_surface(p, c.radius);
    const std::size_t outside = count_outside(p, outer);
    const EnergyLedger& L = S.energy_ledger();
    const double W = L.wall_work - st.ledger0.wall_work, D = L.dissipation() - st.ledger0.dissipation();
    const double dE = S.mechanical_energy() - st.energy0;
    auto& s = st.series;
    s["time"].push_back(tk(k));
    s["segregation_index"].push_back(segregation_index(p, c.radius));
    s["angle_of_repose_deg"].push_back(fs_.valid ? fs_.angle_deg : NAN);
    s["flowing_layer_m"].push_back(flowing_layer_thickness(p, fs_, 0.5 * dl));
    s["surface_speed_m_s"].push_back(surface_velocity(p, fs_, dl));
    s["radial_segregation"].push_back(radial_segregation(p, fs_, 0.5 * c.small.diameter));
    // New in 2026-12: a run resumed from an older checkpoint has no earlier values (NaN).
    auto& core = s["core_segregation"];
    core.resize(s["time"].size() - 1, NAN);
    core.push_back(core_segregation(p));
    s["wall_corotation"].push_back(wall_corotation(p, fs_, c.radius, dl, c.omega()));
    s["bed_corotation"].push_back(bed_corotation(p, fs_, c.radius, dl, c.omega()));
    s["max_overlap"].push_back(S.max_overlap());
    s["outside"].push_back(static_cast<double>(outside));
    // Without the budget (output.energy_budget = false) W and D are not tracked: NaN, not 0.
    const double off = c.energy_budget ? 1.0 : NAN;
    s["wall_work_J"].push_back(W * off);
    s["dissipation_J"].push_back(D * off);
    s["mechanical_energy_change_J"].push_back(dE);
    s["energy_residual"].push_back(std::fabs(W) > 0 ? (dE - W + D) / std::fabs(W) * off : 0.0 * off);
    return outside;
  };

  // The monitors that stop a run; also run before every checkpoint, so that a checkpoint never
  // holds a state they would refuse.
  const auto check_state = [&] {
    const double t_now = static_cast<double>(S.steps() - st.rotation_step0) * c.dt();
    if (!state_is_finite(S.particles()))
      throw std::runtime_error("non-finite particle state at t = " + std::to_string(t_now) +
                               " s of rotation; the last good checkpoint is " + ckpt);
    if (const std::size_t out = count_outside(S.particles(), outer); out > 0)
      throw std::runtime_error(std::to_string(out) + " particle(s) outside the tumbler at t = " +
                               std::to_string(t_now) + " s; the last good checkpoint is " + ckpt);
  };
  const auto wall0 = Clock::now();
  auto last_ckpt = wall0, last_progress = wall0;
  const std::uint64_t start_step = S.steps() - st.rotation_step0;
  bool stopped_early = false;
  // Steps run in chunks up to the next step at which something is due (a sample, a drift
  // observation, a profile, a snapshot, the settled check, the end): one parallel region a chunk.
  const auto next_due = [&](std::uint64_t k) {
    std::uint64_t next = total;
    for (const std::uint64_t every_k : {k_series, k_drift, k_profile, k_snap, every(5.0)})
      next = std::min(next, (k / every_k + 1) * every_k);
    return next;
  };
  // The tracker and the averager hold per-particle state in the simulation's slot order: after
  // a re-sort (Simulation::resorts) they take the same permutation.
  std::vector<std::uint32_t> ids_seen = S.ids();
  std::uint64_t resorts_seen = S.resorts();
  for (std::uint64_t k = start_step; k < total;) {
    const std::uint64_t next = next_due(k);
    try {
      S.run(next - k);
    } catch (const std::runtime_error& e) {  // e.g. a non-finite position met by the neighbour search
      throw std::runtime_error(std::string(e.what()) + " at t = " + std::to_string(tk(k)) +
                               " s of rotation or later; the last good checkpoint is " + ckpt);
    }
    k = next;
    if (S.resorts() != resorts_seen) {
      const auto order = S.permutation_since(ids_seen);
      tracker.permute(order);
      traj.permute(order);
      ids_seen = S.ids();
      resorts_seen = S.resorts();
    }
    if (k % k_series == 0 || k == total) {
      check_state();
      sample(k);
    }
    if (k % k_drift == 0) {
      tracker.observe(tk(k), S.particles(), c.omega());
      traj.observe(k / k_drift, S.particles(), c.omega());
    }
    // --until-settled: from two windows on, every 5 s, end the run (complete) once settled.
    if (o.until_settled && k % every(5.0) == 0 && tk(k) >= 2.0 * kSettledWindow &&
        settled_test(st.series.at("time"), st.series.at("segregation_index"), kSettledWindow).settled) {
      log << "settled test passed at t = " << tk(k) << " s: run ends here (--until-settled)\n";
      total = k;
      if (k % k_series != 0) {  // the last step is always sampled
        check_state();
        sample(k);
      }
    }
    if (k % k_profile == 0) {
      const auto prof = axial_profile(S.particles(), planes);
      file->write_profile(tk(k), prof.x, prof.c_small, prof.c_large);
    }
    if (k % k_snap == 0)  // in original-id order: the snapshots keep their layout
      file->write_snapshot(S.steps(), tk(k), S.resorts() ? S.particles_by_id() : S.particles(),
                           free_particles_only());
    const auto now = Clock::now();
    if (o.progress && std::chrono::duration<double>(now - last_progress).count() >= o.progress_seconds) {
      const double el = std::chrono::duration<double>(now - wall0).count();
      const double rate = static_cast<double>(k - start_step) * static_cast<double>(nfree) / el;
      const double eta = el / static_cast<double>(k - start_step) * static_cast<double>(total - k);
      const auto& I = st.series["segregation_index"];
      std::fprintf(stderr, "\r  t = %7.3f / %g s   I = %+.4f   %.3g particle-steps/s   ETA %s   ",
                   tk(k), c.duration, I.empty() ? 0.0 : I.back(), rate, fmt_time(eta).c_str());
      last_progress = now;
    }
    if (std::chrono::duration<double>(now - last_ckpt).count() > c.checkpoint_wall_seconds) {
      check_state();
      file->write_series(st.series);
      file->flush();
      write_checkpoint(ckpt, S, st, tracker, traj);
      last_ckpt = now;
    }
    if (stop_due()) {
      stopped_early = true;
      break;
    }
  }
  if (o.progress) std::fprintf(stderr, "\n");

  // Stopped: the state for --resume, and no summary (it may come before the first sample).
  if (stopped_early) {
    if (!st.series.empty()) file->write_series(st.series);
    check_state();
    file->flush();
    write_checkpoint(ckpt, S, st, tracker, traj);
    // The drift windows so far, as CSV: a closed window's table (the early one, once its last
    // passes have ended) is final, so a prediction from it can be made, and recorded, before the
    // run ends (docs/agreement.md). The finished run rewrites them.
    if (tracker.windows_recorded())
      for (std::size_t w = 0; w < tracker.windows().size(); ++w)
        if (const DriftColumns d = tracker.window_table(w); !d.x_m.empty())
          write_drift_csv(base_of(o.output) + "_" + tracker.windows()[w].name + ".csv", d);
    log << "stopped after " << since_start() << " s wall at t = " << tk(S.steps() - st.rotation_step0)
        << " s; resume with --resume\n";
    return sum;  // RunFile closes as .partial (complete = 0)
  }

  // --- summary ----------------------------------------------------------------------------
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  const auto& s = st.series;
  const auto& t = s.at("time");
  for (std::size_t i = 0; i < S.particles().size(); ++i) {
    const auto& p = S.particles();
    if (p.fixed(i)) ++sum.wall;
    else if (p.species[i] == kLarge) ++sum.large;
    else ++sum.small;
  }
  sum.simulated = t.empty() ? 0 : t.back();
  sum.particle_steps_per_second = static_cast<double>(S.steps() - st.rotation_step0 - start_step) * static_cast<double>(nfree) / wall_s;
  sum.achieved_fill = st.achieved_fill;
  // Flow statistics after the first quarter turn (the start-up of the flow).
  const double t_flow = 0.25 * 60.0 / c.rpm;
  auto mean_after = [&](const std::string& name) {
    double acc = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t_flow && std::isfinite(s.at(name)[k])) { acc += s.at(name)[k]; ++n; }
    return n ? acc / n : NAN;
  };
  sum.angle_of_repose = mean_after("angle_of_repose_deg");
  sum.flowing_layer = mean_after("flowing_layer_m");
  sum.surface_speed = mean_after("surface_speed_m_s");
  sum.corotation = mean_after("wall_corotation");
  sum.bed_corotation = mean_after("bed_corotation");
  // Slip: the layer at the wall turns at less than half the wall's rate (bed_slips). Slumping:
  // flow_slumps on the surface speed after the first quarter turn.
  sum.slipping = bed_slips(sum.corotation);
  std::vector<double> u_flow;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_flow) u_flow.push_back(s.at("surface_speed_m_s")[k]);
  sum.slumping = flow_slumps(u_flow);
  for (double r : s.at("energy_residual")) sum.energy_residual_max = std::max(sum.energy_residual_max, std::fabs(r));
  for (double v : s.at("max_overlap")) sum.max_overlap = std::max(sum.max_overlap, v);
  if (!c.energy_budget) sum.energy_residual_max = NAN;
  const auto& rs = s.at("core_segregation");
  sum.radially_segregated = !rs.empty() && rs.back() > kRadialThreshold;
  sum.settled = settled_test(t, s.at("segregation_index"), kSettledWindow);
  for (std::size_t k = 1, n = t.size(); n > 0 && k <= 8; ++k) {
    const std::size_t at = k * n / 8 - (k * n / 8 > 0 ? 1 : 0);
    if (sum.index_so_far.empty() || sum.index_so_far.back()[0] != t[at])
      sum.index_so_far.push_back({t[at], s.at("segregation_index")[at]});
  }
  if (!sum.settled.settled) sum.pattern = "transient";
  else if (sum.settled.i_inf > kPatternThreshold) sum.pattern = "LSL";
  else if (sum.settled.i_inf < -kPatternThreshold) sum.pattern = "SLS";
  else sum.pattern = "none";

  file->write_series(st.series);
  const Attributes result{{"I_inf", sum.settled.i_inf}, {"I_inf_error", sum.settled.i_inf_error},
                          {"I_fluctuation", sum.settled.fluctuation}, {"settled", std::int64_t(sum.settled.settled)},
                          {"pattern", sum.pattern}, {"angle_of_repose_deg", sum.angle_of_repose},
                          {"flowing_layer_m", sum.flowing_layer}, {"surface_speed_m_s", sum.surface_speed},
                          {"wall_corotation", sum.corotation}, {"bed_corotation", sum.bed_corotation},
                          {"slipping", std::int64_t(sum.slipping)},
                          {"slumping", std::int64_t(sum.slumping)},
                          {"energy_residual_max", sum.energy_residual_max}};
  for (const auto& [k, v] : result) file->set_attribute(k, v);
  // The drift table in the reduced model's format: /drift in the run file and a CSV beside it.
  const DriftColumns drift = tracker.table();
  if (!drift.x_m.empty()) {
    file->write_table("drift", {{"x_m", drift.x_m}, {"mean_dx_small_m", drift.mean_dx_small_m},
                                {"mean_dx_large_m", drift.mean_dx_large_m}, {"var_dx_small_m2", drift.var_dx_small_m2},
                                {"var_dx_large_m2", drift.var_dx_large_m2}, {"pass_period_s", drift.pass_period_s},
                                {"pass_period_small_s", drift.pass_period_small_s},
                                {"pass_period_large_s", drift.pass_period_large_s}, {"n_small", drift.n_small},
                                {"n_large", drift.n_large}, {"se_dx_small_m", drift.se_dx_small_m},
                                {"se_dx_large_m", drift.se_dx_large_m}});
    write_drift_csv(base_of(o.output) + "_drift.csv", drift);
  }
  sum.passes = tracker.passes();
  // The drift windows (docs/tumbler-scene.md, "Drift windows"): /drift_early, /drift_late and
  // <run>_drift_early.csv, <run>_drift_late.csv, with the window bounds as root attributes.
  if (!tracker.windows_recorded()) {
    file->set_attribute("drift_windows", std::string("not recorded: resumed from a checkpoint that predates them"));
    log << "drift windows not recorded (resumed from a checkpoint that predates them)\n";
  } else {
    for (std::size_t w = 0; w < tracker.windows().size(); ++w) {
      const EntryWindow& win = tracker.windows()[w];
      file->set_attribute(win.name + "_from_s", win.from);
      file->set_attribute(win.name + "_to_s", win.to);
      file->set_attribute(win.name + "_passes", static_cast<std::int64_t>(tracker.window_passes(w)));
      const DriftColumns d = tracker.window_table(w);
      if (w == 0) sum.early_passes = tracker.window_passes(w);
      else sum.late_passes = tracker.window_passes(w);
      if (d.x_m.empty()) continue;
      file->write_table(win.name, drift_columns(d));
      write_drift_csv(base_of(o.output) + "_" + win.name + ".csv", d);
    }
  }
  // Averaged trajectories: /trajectories, /trajectory_starts and the two views.
  std::vector<AveragedTrajectory> trajectories;
  if (traj.recorded()) {
    trajectories = traj.result();
    file->write_table("trajectories", trajectory_curves(trajectories));
    file->write_table("trajectory_starts", trajectory_starts(trajectories));
    file->set_attribute("trajectory_depth_m", traj_settings.depth);
    file->set_attribute("trajectory_start_radius_m", traj_settings.radius);
    file->set_attribute("trajectory_start_from_s", traj_settings.from);
    file->set_attribute("trajectory_start_to_s", traj_settings.to);
    file->set_attribute("trajectory_follow_s", traj_settings.follow);
    for (const auto& a : trajectories) sum.trajectories += static_cast<std::uint64_t>(a.started);
  }
  const auto prof = axial_profile(S.particles(), planes);
  if (o.pictures && c.pictures) {
    // The pictures only show what the file holds: a picture that cannot be drawn (gnuplot
    // missing, a full disk) is reported and the run still completes.
    try {
      const std::string b = base_of(o.output);
      surface_view_png(b + "_surface.png", S.particles(), c.radius);
      cross_section_png(b + "_section.png", S.particles(), c.radius);
      plot_series_png(b + "_index.png", "axial segregation index", "t [s]", "I", t,
                      {{"I(t)", s.at("segregation_index")}});
      plot_profiles_png(b + "_profiles.png", prof.x, prof.c_small, prof.c_large);
      if (sum.trajectories > 0) trajectories_png(b + "_trajectories", trajectories, "averaged trajectories, " + c.name);
    } catch (const std::exception& e) {
      sum.pictures_error = e.what();
      file->set_attribute("pictures_error", sum.pictures_error);
      log << "pictures not drawn (the run file is complete): " << e.what() << "\n";
    }
  }
  file->finish();
  fs::remove(ckpt);
  sum.completed = true;
  return sum;
}

}  // namespace dem
