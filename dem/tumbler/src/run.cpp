#include "dem/tumbler/run.hpp"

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
#include <unistd.h>

#include "dem/analysis/analysis.hpp"
#include "dem/analysis/drift.hpp"
#include "dem/analysis/trajectories.hpp"
#include "dem/io/outputs.hpp"
#include "dem/io/pictures.hpp"
#include "dem/io/provenance.hpp"
#include "dem/io/run_file.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/tumbler/run_cost.hpp"
#include "dem/tumbler/run_results.hpp"
#include "dem/tumbler/scene.hpp"
#include "dem/tumbler/trajectory_output.hpp"
#include "run_checkpoint.hpp"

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

std::string fmt_time(double s) {
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%dh%02dm", int(s / 3600), int(std::fmod(s, 3600) / 60));
  else std::snprintf(b, sizeof b, "%dm%02ds", int(s / 60), int(std::fmod(s, 60)));
  return b;
}

// Nothing is allocated or written for a case this machine cannot hold.
RunCost checked_cost(const Case& c) {
  check_makes_a_scene(c);
  const RunCost cost = estimate_cost(c);
  check_fits_memory(cost, available_memory_bytes());
  return cost;
}

// One run of a case, in stages: start (fill or read the bed) or resume, settle, rotate, and
// finish (summary and outputs); a run stopped by --stop-after saves its state instead of finishing.
class CaseRun {
 public:
  CaseRun(const RunOptions& o, std::ostream& log);
  RunSummary run();

 private:
  // Stages.
  bool start_new();  // false: stopped (--stop-after) while pouring
  void resume_rotation();
  void reopen_for_extension();
  SettlePoint resume_settling();
  bool settle_bed(const SettlePoint& from);  // false: stopped while settling
  void begin_rotation();
  bool rotate();                             // false: stopped by --stop-after
  void save_stopped();
  RunSummary finish();
  // Their parts.
  void add_windows(PassTracker& t) const;
  void claim_outputs() const;
  void check_resumed_case();
  void take_cost_settings(double checkpoint_skin);
  void save_checkpoint();
  std::string last_good_checkpoint() const;
  void sabotage();
  void record_resume(const std::string& when);
  std::size_t sample(std::uint64_t k);
  void check_state() const;
  void write_outputs(const std::vector<double>& t);
  double since_start() const { return std::chrono::duration<double>(Clock::now() - run_start_).count(); }
  bool stop_due() const { return o_.stop_after_wall_seconds > 0 && since_start() > o_.stop_after_wall_seconds; }
  std::uint64_t every(double seconds) const { return std::max<std::uint64_t>(1, std::llround(seconds / c_.dt())); }
  double tk(std::uint64_t k) const { return static_cast<double>(k) * c_.dt(); }

  const RunOptions& o_;
  std::ostream& log_;
  const Clock::time_point run_start_ = Clock::now();  // --stop-after counts from here, the settle included
  const bool tty_ = isatty(fileno(stderr)) != 0;      // progress rewritten in place, or one line each
  Case c_;  // as loaded; only its duration may change, on a resume or an extension (check_resumed_case)
  const RunCost cost_;  // worked out, and checked against the memory, before anything is allocated
  const std::string ckpt_, settle_ckpt_, restart_;  // restart_: the finished run's final state (--extend)
  CheckpointIdentity id_;  // the checkpoints this run writes and accepts
  // The rotation's checkpoints: rotation time of the last one this process wrote (< 0: none),
  // and of the one it resumed from (< 0: it did not resume the rotation).
  double saved_t_ = -1, resumed_t_ = -1;
  RunSummary sum_;
  RunState st_;
  PassTracker tracker_;
  std::uint64_t k_drift_;
  TrajectorySettings traj_settings_;
  TrajectoryAverager traj_;
  const std::vector<double> planes_;  // the axial profiles' planes x
  std::optional<OutputLock> lock_;  // one process writes the output at a time
  std::optional<Simulation> sim_;
  std::optional<RunFile> file_;
  // The rotation: steps in [start_step_, total_) since it began; particles farther than outer_
  // from the centre are outside.
  std::uint64_t total_ = 0, start_step_ = 0;
  double outer_ = 0;
  std::size_t nfree_ = 0;
  Clock::time_point wall0_;
};

CaseRun::CaseRun(const RunOptions& o, std::ostream& log)
    : o_(o), log_(log), c_(load_case(o.case_path, o.overrides)), cost_(checked_cost(c_)), ckpt_(o.output + ".ckpt"), settle_ckpt_(o.output + ".settle.ckpt"),
      restart_(o.output + ".restart"),
      // Per-pass drift over the whole rotation, in 20 bins of entry x (docs/tumbler-scene.md).
      tracker_(0, -c_.radius, c_.radius, 20, PassCriterion::for_tumbler(c_.omega(), c_.radius)),
      // Averaged trajectories (paper Figs. 9, 10), observed with the tracker every k_drift steps.
      k_drift_(std::max<std::uint64_t>(1, std::llround(0.005 / c_.dt()))),
      traj_settings_(TrajectorySettings::for_tumbler(c_.radius, c_.rpm, static_cast<double>(k_drift_) * c_.dt(),
                                                     c_.upstream_trajectories)),
      traj_(0, traj_settings_), planes_(uniform_planes(-c_.radius, c_.radius, 200)) {
  sum_.energy_tolerance = 5.0 * (1.0 / c_.dt_ratio);
  add_windows(tracker_);
}

RunSummary CaseRun::run() {
  log_ << cost_.describe() << "\n";
  lock_.emplace(o_.output);
  // A run killed while settling has only the settling checkpoint: --resume continues the settle.
  const bool resume_settle = o_.resume && !fs::exists(ckpt_) && fs::exists(settle_ckpt_);
  if (o_.extend_seconds > 0) {
    reopen_for_extension();
    resume_rotation();
  } else if (o_.resume && !resume_settle) {
    resume_rotation();
  } else {
    SettlePoint settled_from;
    if (resume_settle) settled_from = resume_settling();
    else if (!start_new()) return sum_;  // stopped while pouring: nothing written
    if (o_.bed_in.empty() && !settle_bed(settled_from)) return sum_;  // RunFile closes as .partial
    begin_rotation();
  }
  if (!rotate()) {
    save_stopped();
    return sum_;  // RunFile closes as .partial (complete = 0)
  }
  return finish();
}

void CaseRun::add_windows(PassTracker& t) const {
  for (const auto& w : standard_windows(c_.rpm)) t.add_window(w);
}

// Before anything is read or changed: the case must be the one the run file was started with,
// apart from the skin and the thread count, which change only the cost (tests/scene). The run
// file's run_id then names the checkpoints that belong to it.
void CaseRun::check_resumed_case() {
  const std::string partial = o_.output + ".partial";
  if (!fs::exists(partial))
    throw std::runtime_error("--resume: no partial run file " + partial + " (nothing to resume; start the run without --resume)");
  Case started = parse_case(read_attribute_string(partial, "case_toml"), "the run's stored case");
  started.skin = c_.skin;
  started.threads = c_.threads;
  // The duration may change: a resume runs to the longer of the case's and the run's (an
  // interrupted extension continues to its end); an extension to the end it asks for.
  const double stored_duration = started.duration;
  started.duration = c_.duration;
  if (o_.extend_seconds <= 0) c_.duration = std::max(c_.duration, stored_duration);
  if (!same_case(started, c_)) {
    const auto d = case_differences(started, c_);
    throw std::runtime_error("--resume: " + o_.case_path + " differs from the case this run was started with" +
                             (d.empty() ? std::string() : ": " + d.front().key + " = " + d.front().b + " here, " + d.front().a + " in the run") +
                             " (only [contact] skin_mm, [run] threads and [run] duration_s may change)");
  }
  id_ = checkpoint_identity(c_, has_attribute(partial, "run_id") ? read_attribute_string(partial, "run_id") : "");
}

void CaseRun::take_cost_settings(double checkpoint_skin) {
  sim_->set_cost_settings(settings_of(c_).skin, c_.threads);
  if (sim_->settings().skin != checkpoint_skin)
    log_ << "resuming with skin " << sim_->settings().skin * 1e3 << " mm (was " << checkpoint_skin * 1e3 << " mm)\n";
}

// The rotation's checkpoint, once the monitors have passed the state it holds.
void CaseRun::save_checkpoint() {
  write_checkpoint(ckpt_, id_, *sim_, st_, tracker_, traj_);
  saved_t_ = tk(sim_->steps() - st_.rotation_step0);
}

// What a monitor's diagnostic names to go back to. The run is deterministic: any checkpoint on
// the way replays the failure bit for bit, so the one to inspect is the last one written before
// the trouble, never the state the run resumed from when it failed before its next checkpoint.
std::string CaseRun::last_good_checkpoint() const {
  const bool prev = fs::exists(ckpt_ + ".prev");
  if (saved_t_ >= 0)
    return "the last good checkpoint is " + ckpt_ + " (t = " + std::to_string(saved_t_) + " s of rotation" +
           (prev ? "; the one before it is " + ckpt_ + ".prev" : "") + ")";
  if (resumed_t_ >= 0)
    return "the run resumed from " + ckpt_ + " (t = " + std::to_string(resumed_t_) +
           " s of rotation) and failed before its next checkpoint: this failure starts there, and resuming it replays it; " +
           (prev ? "the checkpoint written before it is " + ckpt_ + ".prev" : "no earlier checkpoint is kept");
  return "no checkpoint was written before it";
}

// Which build continued the run, from when: a run resumed on another binary is still one run
// only if that binary computes the same bits.
void CaseRun::record_resume(const std::string& when) {
  std::string resumed;
  try {
    resumed = read_attribute_string(o_.output + ".partial", "resumed_by") + "\n";
  } catch (const std::exception&) {
  }
  const auto& bi = build_info();
  file_->set_attribute("resumed_by", resumed + bi.git_revision + " (" + bi.compiler_flags + ") at " + when +
                                         (o_.until_settled ? ", --until-settled" : ""));
}

// --extend: the finished run becomes a partial one again, resumed from its final restart. In
// this order, so that a kill at any point leaves a state --resume or --extend continues: the
// restart is linked as the checkpoint, then the file renamed to .partial.
void CaseRun::reopen_for_extension() {
  if (o_.resume) throw std::runtime_error("--extend continues a finished run; --resume an unfinished one (not both)");
  const std::string partial = o_.output + ".partial";
  if (fs::exists(partial) && !fs::exists(o_.output))
    throw std::runtime_error("--extend: " + partial + " is a run that has not finished; continue it with --resume");
  if (!fs::exists(o_.output)) throw std::runtime_error("--extend: no finished run file " + o_.output);
  if (!fs::exists(restart_))
    throw std::runtime_error("--extend: no final restart " + restart_ +
                             " beside the run file (runs finished before restarts were kept have none)");
  const auto t = read_series(o_.output, "time");
  const double t_end = t.empty() ? 0.0 : t.back();
  c_.duration = t_end + o_.extend_seconds;
  log_ << "extending " << o_.output << " from t = " << t_end << " s to " << c_.duration << " s of rotation\n";
  fs::remove(ckpt_);
  fs::create_hard_link(restart_, ckpt_);
  fs::rename(o_.output, partial);  // RunFile::reopen marks it incomplete
}

void CaseRun::resume_rotation() {
  if (!fs::exists(ckpt_)) throw std::runtime_error("--resume: no checkpoint " + ckpt_ + " (the run never reached one; start it again)");
  check_resumed_case();
  sim_.emplace(Particles{}, c_.contact, settings_of(c_));  // load() brings the walls back
  if (read_checkpoint(ckpt_, id_, *sim_, st_, tracker_, traj_))
    log_ << "checkpoint " << ckpt_ << " predates checkpoint format 1 (no checksum or identity): checked against the run file's case only\n";
  take_cost_settings(sim_->settings().skin);
  // Snapshots and profiles carry the rotation time tk(k) = k dt (k steps since rotation began),
  // not the simulation clock (which includes settling): trim by the same time.
  const double t_rotation = static_cast<double>(sim_->steps() - st_.rotation_step0) * c_.dt();
  resumed_t_ = t_rotation;
  file_.emplace(RunFile::reopen(o_.output, t_rotation));
  file_->set_attribute("case_toml", to_toml(c_));  // the resolved case, with the duration it runs to
  record_resume("t = " + std::to_string(t_rotation) + " s of rotation" +
                (o_.extend_seconds > 0 ? ", extended to " + std::to_string(c_.duration) + " s" : ""));
  log_ << "resuming " << o_.output << " at t = " << t_rotation << " s of rotation (step " << sim_->steps() << ")\n";
  if (o_.sabotage != RunOptions::Sabotage::none) sabotage();
}

SettlePoint CaseRun::resume_settling() {
  if (!o_.bed_in.empty()) throw std::runtime_error("--resume: this run fills and settles its own bed; drop --bed");
  check_resumed_case();
  sim_.emplace(Particles{}, c_.contact, settings_of(c_));
  bool legacy = false;
  const SettlePoint from = read_settle_checkpoint(settle_ckpt_, id_, *sim_, legacy);
  if (legacy)
    log_ << "checkpoint " << settle_ckpt_ << " predates checkpoint format 1 (no checksum or identity): checked against the run file's case only\n";
  take_cost_settings(sim_->settings().skin);
  file_.emplace(RunFile::reopen(o_.output, 0.0));
  record_resume("settling stage " + std::to_string(from.stage) + ", step " + std::to_string(from.step));
  log_ << "resuming " << o_.output << " while settling (stage " << from.stage << ", step " << from.step << ")\n";
  return from;
}

// Before a new run writes anything: without --force nothing of an earlier run is overwritten;
// with it, only what this program wrote is replaced (the run file and its partial, recognised by
// their attributes, then the pictures and tables beside them); the case and the bed are never
// written onto.
void CaseRun::claim_outputs() const {
  const std::vector<std::string> inputs{o_.case_path, o_.bed_in};
  const std::string partial = o_.output + ".partial";
  if (!o_.force && fs::exists(partial) && !fs::exists(o_.output))
    throw RunFileError(partial + " exists: a run that did not finish; continue it with --resume or start over with --force");
  claim_output({o_.output, OutputKind::hdf5}, o_.force, inputs);
  claim_output({partial, OutputKind::hdf5}, o_.force, inputs);
  const bool ours = fs::exists(o_.output) || fs::exists(partial);  // and recognised, or refused above
  std::vector<std::string> beside = side_outputs(o_.output, c_.rpm);
  beside.push_back(xdmf_path(o_.output));
  for (const std::string& f : beside) {
    if (!o_.force && fs::exists(f)) throw RunFileError(f + " exists (an earlier run's); refusing to overwrite it (use --force to replace it)");
    const bool png = f.size() > 4 && f.compare(f.size() - 4, 4, ".png") == 0;
    const bool xmf = f.size() > 4 && f.compare(f.size() - 4, 4, ".xmf") == 0;
    claim_output({f, ours ? OutputKind::sidecar : png ? OutputKind::png : OutputKind::text,
                  xmf ? "<?xml version=\"1.0\" ?>" : kDriftCsvHeader},
                 o_.force, inputs);
  }
  if (!o_.bed_out.empty()) claim_output({o_.bed_out, OutputKind::text, kBedHeader}, o_.force, inputs);
}

bool CaseRun::start_new() {
  claim_outputs();  // before the pour, which can take a while
  Particles bed;
  std::string loose_start;
  if (!o_.bed_in.empty()) {
    bed = read_bed_file(o_.bed_in, c_.density);
    check_bed(bed, c_, "--bed " + o_.bed_in);
  } else {
    PouredBed poured;
    try {
      poured = pour_loose_bed(c_, c_.seed, log_, [this] { return o_.stop_while_pouring && stop_due(); });
    } catch (const std::invalid_argument& e) {  // the loose start cannot place this fill
      throw CaseError(case_key_origin(o_.case_path, o_.overrides, "tumbler.fill") + ": tumbler.fill: " + e.what());
    }
    if (poured.stopped) {
      log_ << "stopped after " << since_start() << " s wall while pouring the loose bed (stage " << poured.stages + 1
           << "): nothing was written, and pouring is not resumable; start the run again with a longer --stop-after\n";
      return false;
    }
    bed = std::move(poured.bed);
    loose_start = poured.description;
  }
  sim_.emplace(build_scene(c_, std::move(bed)));
  const std::string scene_text = describe_scene(c_, *sim_);  // measures a rough wall: once
  const auto& bi = build_info();
  id_ = checkpoint_identity(c_, new_run_id());
  Attributes attrs{{"case_toml", to_toml(c_)}, {"case_file", o_.case_path}, {"run_id", id_.run_id},
                   {"git_revision", bi.git_revision}, {"build_type", bi.build_type},
                   {"compiler", bi.compiler}, {"compiler_flags", bi.compiler_flags},
                   {"dt", c_.dt()}, {"gamma_n", sim_->law().gamma()},
                   {"stable_dt", sim_->law().stable_time_step()}, {"radius", c_.radius},
                   {"scene", scene_text},
                   {"bed", o_.bed_in.empty() ? "filled (loose start " + loose_start + ") and settled by the run"
                                             : "read from " + o_.bed_in + " (not settled again)"}};
  file_.emplace(RunFile::create(o_.output, o_.force, attrs));
  if (o_.force)
    for (const std::string& f : side_outputs(o_.output, c_.rpm)) fs::remove(f);
  // An earlier run's checkpoints would be taken for this one's by a later --resume.
  for (const std::string& f : {ckpt_, ckpt_ + ".prev", settle_ckpt_, restart_}) fs::remove(f);
  log_ << "resolved case:\n" << to_toml(c_) << scene_text << std::flush;
  return true;
}

bool CaseRun::settle_bed(const SettlePoint& from) {
  log_ << "settling " << c_.settle_time << " s ...\n" << std::flush;
  const auto t0 = Clock::now();
  auto last_ckpt = t0, last_progress = t0;
  SettlePoint stopped_at, now_at = from;
  double start_frac = -1.0;  // the fraction done when this call began (a resumed settle starts late)
  const bool settled = settle(
      *sim_, c_,
      [&](double frac) {
        if (!o_.progress) return;
        if (start_frac < 0.0) start_frac = frac;
        if (tty_) {
          std::fprintf(stderr, "\r  settling %3.0f %%", 100 * frac);
          return;
        }
        // In a log: one plain line per interval, with the stage and the time left.
        const auto now = Clock::now();
        if (std::chrono::duration<double>(now - last_progress).count() < o_.progress_seconds) return;
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double eta = frac > start_frac ? el / (frac - start_frac) * (1.0 - frac) : NAN;
        std::fprintf(stderr, "settling: stage %u of %u, %3.0f %%   elapsed %s   ETA %s\n", now_at.stage,
                     kLastSettleStage, 100 * frac, fmt_time(el).c_str(), std::isfinite(eta) ? fmt_time(eta).c_str() : "-");
      },
      [&](const SettlePoint& at) {
        now_at = at;
        const bool stop = stop_due();
        if (stop || std::chrono::duration<double>(Clock::now() - last_ckpt).count() > c_.checkpoint_wall_seconds) {
          write_settle_checkpoint(settle_ckpt_, id_, *sim_, at);
          last_ckpt = Clock::now();
        }
        if (stop) stopped_at = at;
        return !stop;
      },
      from);
  if (!settled) {
    if (o_.progress && tty_) std::fprintf(stderr, "\n");
    log_ << "stopped after " << since_start() << " s wall while settling (stage " << stopped_at.stage
         << ", step " << stopped_at.step << "); resume with --resume\n";
    return false;
  }
  if (o_.progress)
    std::fprintf(stderr, tty_ ? "\r  settled in %.1f s wall\n" : "settled in %.1f s wall\n",
                 std::chrono::duration<double>(Clock::now() - t0).count());
  if (c_.trim_to_fill) {
    TrimmedBed t = trim_to_fill(sim_->particles(), c_);
    log_ << "trimmed to the fill: " << t.small_removed << " small and " << t.large_removed
         << " large particles removed from the top (fill " << t.fill_before << " -> " << t.fill_after
         << "), " << t.bed.size() << " left; settling them again for " << 0.2 * c_.settle_time << " s\n"
         << std::flush;
    file_->set_attribute("trimmed", std::to_string(t.small_removed) + " small, " + std::to_string(t.large_removed) +
                                        " large removed; " + std::to_string(t.bed.size()) + " particles left");
    sim_.emplace(build_scene(c_, std::move(t.bed)));
    resettle(*sim_, c_);
  }
  return true;
}

void CaseRun::begin_rotation() {
  if (!o_.bed_out.empty()) {
    write_bed_file(o_.bed_out, sim_->particles_by_id());
    log_ << "settled bed written to " << o_.bed_out << "\n";
  }
  const FreeSurface s0 = fit_free_surface(sim_->particles(), c_.radius);
  st_.achieved_fill = fill_below(s0.z0, c_.radius);
  log_ << "achieved bulk fill from the settled free surface: " << st_.achieved_fill << " (requested " << c_.fill << ")\n";
  // The cross-check of that surface (analysis.hpp): how far below it the bulk surface lies.
  if (const BulkSurface b0 = bulk_surface(sim_->particles(), s0, c_.radius); b0.valid) {
    log_ << "  the bulk surface lies " << 1e3 * b0.shift << " mm below it (solid fraction " << b0.solid_fraction
         << "; it would give a fill of " << fill_below(b0.z0, c_.radius) << ")\n";
    file_->set_attribute("bulk_surface_shift_mm", 1e3 * b0.shift);
  }
  file_->set_attribute("achieved_fill", st_.achieved_fill);
  start_rotation(*sim_, c_);
  sim_->set_energy_tracking(c_.energy_budget);
  st_.rotation_step0 = sim_->steps();
  st_.energy0 = sim_->mechanical_energy();
  st_.ledger0 = sim_->energy_ledger();
  tracker_ = PassTracker(sim_->particles().size(), -c_.radius, c_.radius, 20,
                         PassCriterion::for_tumbler(c_.omega(), c_.radius));
  add_windows(tracker_);
  traj_ = TrajectoryAverager(sim_->particles().size(), traj_settings_);
  // The monitors of the rotation (check_state), once before the first checkpoint.
  const double outer0 = c_.radius + (c_.wall == WallKind::rough ? c_.wall_particle_diameter : 0.0);
  if (!state_is_finite(sim_->particles()))
    throw std::runtime_error("non-finite particle state after settling; nothing to resume from");
  if (const std::size_t out = count_outside(sim_->particles(), outer0); out > 0)
    throw std::runtime_error(std::to_string(out) + " particle(s) outside the tumbler after settling; nothing to resume from");
  save_checkpoint();
  fs::remove(settle_ckpt_);  // the rotation's checkpoint supersedes it
  if (o_.sabotage != RunOptions::Sabotage::none) sabotage();
}

// Verification only (RunOptions::sabotage): right after the checkpoint the run started from.
void CaseRun::sabotage() {
  Particles& p = sim_->particles();
  std::size_t i = 0;
  while (p.fixed(i)) ++i;
  const Vec3 out = p.position(i) * (1.0 / norm(p.position(i)));
  // Outward by 4R in one step, whatever the time step: beyond any wall before it can push back.
  const double escape = 4.0 * c_.radius / c_.dt();
  p.set_velocity(i, o_.sabotage == RunOptions::Sabotage::kick_outward ? out * escape : Vec3{NAN, 0.0, 0.0});
  log_ << "verification: particle " << i << " sabotaged after the checkpoint\n";
}

// One sample of the series at rotation step k; returns the particles outside.
std::size_t CaseRun::sample(std::uint64_t k) {
  const Simulation& S = *sim_;
  const Particles& p = S.particles();
  const double dl = c_.large.diameter;
  const FreeSurface fs_ = fit_free_surface(p, c_.radius);
  const std::size_t outside = count_outside(p, outer_);
  const EnergyLedger& L = S.energy_ledger();
  const double W = L.wall_work - st_.ledger0.wall_work, D = L.dissipation() - st_.ledger0.dissipation();
  const double dE = S.mechanical_energy() - st_.energy0;
  auto& s = st_.series;
  s["time"].push_back(tk(k));
  s["segregation_index"].push_back(segregation_index(p, c_.radius));
  s["angle_of_repose_deg"].push_back(fs_.valid ? fs_.angle_deg : NAN);
  s["flowing_layer_m"].push_back(flowing_layer_thickness(p, fs_, 0.5 * dl));
  s["surface_speed_m_s"].push_back(surface_velocity(p, fs_, dl));
  s["radial_segregation"].push_back(radial_segregation(p, fs_, 0.5 * c_.small.diameter));
  // A run resumed from a checkpoint that predates this series has no earlier values (NaN).
  auto& core = s["core_segregation"];
  core.resize(s["time"].size() - 1, NAN);
  core.push_back(core_segregation(p));
  s["wall_corotation"].push_back(wall_corotation(p, fs_, c_.radius, dl, c_.omega()));
  s["bed_corotation"].push_back(bed_corotation(p, fs_, c_.radius, dl, c_.omega()));
  s["max_overlap"].push_back(S.max_overlap());
  s["outside"].push_back(static_cast<double>(outside));
  // Without the budget (output.energy_budget = false) W and D are not tracked: NaN, not 0.
  const double off = c_.energy_budget ? 1.0 : NAN;
  s["wall_work_J"].push_back(W * off);
  s["dissipation_J"].push_back(D * off);
  s["mechanical_energy_change_J"].push_back(dE);
  s["energy_residual"].push_back(std::fabs(W) > 0 ? (dE - W + D) / std::fabs(W) * off : 0.0 * off);
  return outside;
}

// The monitors that stop a run; also run before every checkpoint, so that a checkpoint never
// holds a state they would refuse.
void CaseRun::check_state() const {
  const Simulation& S = *sim_;
  const double t_now = static_cast<double>(S.steps() - st_.rotation_step0) * c_.dt();
  if (!state_is_finite(S.particles()))
    throw std::runtime_error("non-finite particle state at t = " + std::to_string(t_now) +
                             " s of rotation; " + last_good_checkpoint());
  if (const std::size_t out = count_outside(S.particles(), outer_); out > 0)
    throw std::runtime_error(std::to_string(out) + " particle(s) outside the tumbler at t = " +
                             std::to_string(t_now) + " s; " + last_good_checkpoint());
}

bool CaseRun::rotate() {
  Simulation& S = *sim_;
  total_ = std::llround(c_.duration / c_.dt());
  const std::uint64_t k_series = every(c_.series_interval), k_profile = every(c_.profile_interval),
                      k_snap = every(c_.snapshot_interval);
  outer_ = c_.radius + (c_.wall == WallKind::rough ? c_.wall_particle_diameter : 0.0);
  for (std::size_t i = 0; i < S.particles().size(); ++i) nfree_ += S.particles().fixed(i) ? 0 : 1;
  wall0_ = Clock::now();
  auto last_ckpt = wall0_, last_progress = wall0_;
  start_step_ = S.steps() - st_.rotation_step0;
  // Steps run in chunks up to the next step at which something is due (a sample, a drift
  // observation, a profile, a snapshot, the settled check, the end): one parallel region a chunk.
  const auto next_due = [&](std::uint64_t k) {
    std::uint64_t next = total_;
    for (const std::uint64_t every_k : {k_series, k_drift_, k_profile, k_snap, every(5.0)})
      next = std::min(next, (k / every_k + 1) * every_k);
    return next;
  };
  // The tracker and the averager hold per-particle state in the simulation's slot order: after
  // a re-sort (Simulation::resorts) they take the same permutation.
  std::vector<std::uint32_t> ids_seen = S.ids();
  std::uint64_t resorts_seen = S.resorts();
  const auto write_profile = [&](std::uint64_t k, bool to_file = true) {
    const auto prof = axial_profile(S.particles(), planes_);
    if (to_file) file_->write_profile(tk(k), prof.x, prof.c_small, prof.c_large);
    tracker_.set_composition(prof.x, prof.c_large);  // the local state later entries are binned by
  };
  const auto write_snapshot = [&](std::uint64_t k) {  // in original-id order: the snapshots keep their layout
    file_->write_snapshot(S.steps(), tk(k), S.resorts() ? S.particles_by_id() : S.particles(), free_particles_only());
  };
  // The state the rotation starts from, at t = 0 (kept, not written twice, by a resume at t = 0).
  if (start_step_ == 0) {
    // A resume from the checkpoint taken before rotation has the t = 0 profile in its file but not
    // in the tracker (that checkpoint predates it): the tracker takes it either way.
    write_profile(0, file_->profile_count() == 0);
    if (file_->snapshot_count() == 0) write_snapshot(0);
  }
  for (std::uint64_t k = start_step_; k < total_;) {
    const std::uint64_t next = next_due(k);
    try {
      S.run(next - k);
    } catch (const std::runtime_error& e) {  // e.g. a non-finite position met by the neighbour search
      throw std::runtime_error(std::string(e.what()) + " at t = " + std::to_string(tk(k)) +
                               " s of rotation or later; " + last_good_checkpoint());
    }
    k = next;
    if (S.resorts() != resorts_seen) {
      const auto order = S.permutation_since(ids_seen);
      tracker_.permute(order);
      traj_.permute(order);
      ids_seen = S.ids();
      resorts_seen = S.resorts();
    }
    if (k % k_series == 0 || k == total_) {
      check_state();
      sample(k);
    }
    if (k % k_drift_ == 0) {
      tracker_.observe(tk(k), S.particles(), c_.omega());
      traj_.observe(k / k_drift_, S.particles(), c_.omega());
    }
    // --until-settled: from two windows on, every 5 s, end the run (complete) once settled.
    if (o_.until_settled && k % every(5.0) == 0 && tk(k) >= 2.0 * kSettledWindow &&
        settled_test(st_.series.at("time"), st_.series.at("segregation_index"), kSettledWindow).settled) {
      log_ << "settled test passed at t = " << tk(k) << " s: run ends here (--until-settled)\n";
      total_ = k;
      if (k % k_series != 0) {  // the last step is always sampled
        check_state();
        sample(k);
      }
    }
    // The final state is stored too, also off the intervals' grid (an --until-settled end).
    if (k % k_profile == 0 || k == total_) write_profile(k);
    if (k % k_snap == 0 || k == total_) write_snapshot(k);
    const auto now = Clock::now();
    if (o_.progress && std::chrono::duration<double>(now - last_progress).count() >= o_.progress_seconds) {
      const double el = std::chrono::duration<double>(now - wall0_).count();
      const double rate = static_cast<double>(k - start_step_) * static_cast<double>(nfree_) / el;
      const double eta = el / static_cast<double>(k - start_step_) * static_cast<double>(total_ - k);
      const auto& I = st_.series["segregation_index"];
      // On a terminal one line rewritten in place; in a log one plain line per interval.
      std::fprintf(stderr, tty_ ? "\r  t = %7.3f / %g s   I = %+.4f   %.3g particle-steps/s   ETA %s   elapsed %s   "
                                : "t = %7.3f / %g s   I = %+.4f   %.3g particle-steps/s   ETA %s   elapsed %s\n",
                   tk(k), c_.duration, I.empty() ? 0.0 : I.back(), rate, fmt_time(eta).c_str(), fmt_time(el).c_str());
      last_progress = now;
    }
    if (std::chrono::duration<double>(now - last_ckpt).count() > c_.checkpoint_wall_seconds) {
      check_state();
      file_->write_series(st_.series);
      file_->flush();
      save_checkpoint();
      last_ckpt = now;
    }
    if (stop_due()) {
      if (o_.progress && tty_) std::fprintf(stderr, "\n");
      return false;
    }
  }
  if (o_.progress && tty_) std::fprintf(stderr, "\n");
  return true;
}

// Stopped: the state for --resume, and no summary (it may come before the first sample).
void CaseRun::save_stopped() {
  if (!st_.series.empty()) file_->write_series(st_.series);
  check_state();
  file_->flush();
  save_checkpoint();
  // The drift windows so far, as CSV: a closed window's table (the early one, once its last
  // passes have ended) is final, so a prediction from it can be made, and recorded, before the
  // run ends (docs/agreement.md). The finished run rewrites them.
  if (tracker_.windows_recorded())
    for (std::size_t w = 0; w < tracker_.windows().size(); ++w)
      if (const DriftColumns d = tracker_.window_table(w); !d.x_m.empty())
        write_drift_csv(run_base(o_.output) + "_" + tracker_.windows()[w].name + ".csv", d);
  write_state_drift_csv(tracker_, run_base(o_.output));
  log_ << "stopped after " << since_start() << " s wall at t = " << tk(sim_->steps() - st_.rotation_step0)
       << " s; resume with --resume\n";
}

RunSummary CaseRun::finish() {
  const Simulation& S = *sim_;
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0_).count();
  for (std::size_t i = 0; i < S.particles().size(); ++i) {
    const auto& p = S.particles();
    if (p.fixed(i)) ++sum_.wall;
    else if (p.species[i] == kLarge) ++sum_.large;
    else ++sum_.small;
  }
  sum_.particle_steps_per_second =
      static_cast<double>(S.steps() - st_.rotation_step0 - start_step_) * static_cast<double>(nfree_) / wall_s;
  sum_.achieved_fill = st_.achieved_fill;
  summarise_series(sum_, st_.series, c_);
  // The final state as a checkpoint first (a kill before the file is finished resumes at the
  // end), kept as the restart --extend continues from once the file is complete.
  save_checkpoint();
  write_outputs(st_.series.at("time"));
  file_->finish();
  fs::rename(ckpt_, restart_);
  fs::remove(ckpt_ + ".prev");
  sum_.completed = true;
  return sum_;
}

// The finished run's series, results, drift tables, trajectories and pictures.
void CaseRun::write_outputs(const std::vector<double>& t) {
  const Simulation& S = *sim_;
  const auto& s = st_.series;
  file_->write_series(st_.series);
  for (const auto& [k, v] : result_attributes(sum_)) file_->set_attribute(k, v);
  // The drift table in the reduced model's format: /drift in the run file and a CSV beside it.
  // Every group the summary names is there, empty with passes = 0 when nothing qualified.
  const DriftColumns drift = tracker_.table();
  sum_.passes = tracker_.passes();
  file_->write_table("drift", drift_columns(drift), {{"passes", static_cast<std::int64_t>(sum_.passes)}});
  if (!drift.x_m.empty()) write_drift_csv(run_base(o_.output) + "_drift.csv", drift);
  // The drift windows (docs/tumbler-scene.md, "Drift windows"): /drift_early, /drift_late and
  // <run>_drift_early.csv, <run>_drift_late.csv, with the window bounds as root attributes.
  if (!tracker_.windows_recorded()) {
    file_->set_attribute("drift_windows", std::string("not recorded: resumed from a checkpoint that predates them"));
    for (const char* name : {"drift_early", "drift_late"})
      file_->write_table(name, drift_columns({}), {{"passes", std::int64_t(0)}});
    log_ << "drift windows not recorded (resumed from a checkpoint that predates them)\n";
  } else {
    for (std::size_t w = 0; w < tracker_.windows().size(); ++w) {
      const EntryWindow& win = tracker_.windows()[w];
      file_->set_attribute(win.name + "_from_s", win.from);
      file_->set_attribute(win.name + "_to_s", win.to);
      file_->set_attribute(win.name + "_passes", static_cast<std::int64_t>(tracker_.window_passes(w)));
      const DriftColumns d = tracker_.window_table(w);
      if (w == 0) sum_.early_passes = tracker_.window_passes(w);
      else sum_.late_passes = tracker_.window_passes(w);
      file_->write_table(win.name, drift_columns(d), {{"passes", static_cast<std::int64_t>(tracker_.window_passes(w))}});
      if (!d.x_m.empty()) write_drift_csv(run_base(o_.output) + "_" + win.name + ".csv", d);
    }
  }
  write_state_drift(*file_, tracker_, run_base(o_.output));  // /drift_state (docs/tumbler-scene.md)
  // Averaged trajectories: /trajectories, /trajectory_starts and the two views.
  std::vector<AveragedTrajectory> trajectories;
  if (traj_.recorded()) trajectories = traj_.result();
  for (const auto& a : trajectories) sum_.trajectories += static_cast<std::uint64_t>(a.started);
  const Attributes started{{"started", static_cast<std::int64_t>(sum_.trajectories)}};
  file_->write_table("trajectories", trajectory_curves(trajectories), started);
  file_->write_table("trajectory_starts", trajectory_starts(trajectories), started);
  if (traj_.recorded()) {
    file_->set_attribute("trajectory_depth_m", traj_settings_.depth);
    file_->set_attribute("trajectory_start_radius_m", traj_settings_.radius);
    file_->set_attribute("trajectory_start_from_s", traj_settings_.from);
    file_->set_attribute("trajectory_start_to_s", traj_settings_.to);
    file_->set_attribute("trajectory_follow_s", traj_settings_.follow);
  }
  if (!(o_.pictures && c_.pictures)) return;
  // The pictures only show what the file holds: a picture that cannot be drawn (gnuplot missing,
  // a full disk) is reported and the run still completes.
  const auto prof = axial_profile(S.particles(), planes_);
  try {
    const std::string b = run_base(o_.output);
    surface_view_png(b + "_surface.png", S.particles(), c_.radius);
    cross_section_png(b + "_section.png", S.particles(), c_.radius);
    plot_series_png(b + "_index.png", "axial segregation index", "t [s]", "I", t,
                    {{"I(t)", s.at("segregation_index")}});
    plot_profiles_png(b + "_profiles.png", prof.x, prof.c_small, prof.c_large);
    if (sum_.trajectories > 0) trajectories_png(b + "_trajectories", trajectories, "averaged trajectories, " + c_.name);
  } catch (const std::exception& e) {
    sum_.pictures_error = e.what();
    file_->set_attribute("pictures_error", sum_.pictures_error);
    log_ << "pictures not drawn (the run file is complete): " << e.what() << "\n";
  }
}

}  // namespace

RunSummary run_case(const RunOptions& o, std::ostream& log) { return CaseRun(o, log).run(); }

}  // namespace dem
