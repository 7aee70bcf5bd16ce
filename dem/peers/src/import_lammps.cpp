#include "dem/peers/import_lammps.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <stdexcept>

#include "dem/analysis/analysis.hpp"
#include "dem/analysis/drift.hpp"
#include "dem/analysis/trajectories.hpp"
#include "dem/engine/contact/law.hpp"
#include "dem/engine/species.hpp"
#include "dem/io/outputs.hpp"
#include "dem/io/pictures.hpp"
#include "dem/io/provenance.hpp"
#include "dem/io/run_file.hpp"
#include "dem/peers/frame_series.hpp"
#include "dem/peers/lammps_dump.hpp"
#include "dem/tumbler/rough_wall.hpp"
#include "dem/tumbler/run_results.hpp"
#include "dem/tumbler/trajectory_output.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string random_id() {
  std::random_device rd;
  char w[40];
  std::snprintf(w, sizeof w, "%08x%08x%08x%08x", rd(), rd(), rd(), rd());
  return w;
}

void claim_outputs(const ImportLammpsOptions& o, const Case& c) {
  std::vector<std::string> inputs = o.dumps;
  inputs.push_back(o.case_path);
  const std::string partial = o.output + ".partial";
  claim_output({o.output, OutputKind::hdf5}, o.force, inputs);
  claim_output({partial, OutputKind::hdf5}, o.force, inputs);
  const bool ours = fs::exists(o.output) || fs::exists(partial);
  std::vector<std::string> beside = side_outputs(o.output, c.rpm);
  beside.push_back(xdmf_path(o.output));
  for (const std::string& f : beside) {
    const bool png = f.size() > 4 && f.compare(f.size() - 4, 4, ".png") == 0;
    const bool xmf = f.size() > 4 && f.compare(f.size() - 4, 4, ".xmf") == 0;
    claim_output({f, ours ? OutputKind::sidecar : png ? OutputKind::png : OutputKind::text,
                  xmf ? "<?xml version=\"1.0\" ?>" : kDriftCsvHeader},
                 o.force, inputs);
  }
}

// Species from size: each type's diameters must lie in exactly one species' range of the case.
SpeciesOf species_by_size(const Case& c) {
  auto seen = std::make_shared<std::map<long long, int>>();
  return [seen, c](long long type, double d) {
    const auto range = [](const Species& s) { return std::pair{s.diameter * (1 - s.polydispersity), s.diameter * (1 + s.polydispersity)}; };
    const auto in = [&](const Species& s) {
      const auto [lo, hi] = range(s);
      return d >= lo * (1 - 1e-6) && d <= hi * (1 + 1e-6);  // the dump's 10 digits
    };
    const bool small = in(c.small), large = in(c.large);
    if (small == large) {
      const auto [slo, shi] = range(c.small);
      const auto [llo, lhi] = range(c.large);
      throw std::runtime_error("type " + std::to_string(type) + ", diameter " + num(d * 1e3) + " mm: " +
                               (small ? "in both species' ranges" : "in neither species' range") + " of " + c.name +
                               " (small " + num(slo * 1e3) + "-" + num(shi * 1e3) + " mm, large " + num(llo * 1e3) + "-" +
                               num(lhi * 1e3) + " mm): the dump is not of this case");
    }
    const int species = small ? kSmall : kLarge;
    const auto [it, fresh] = seen->emplace(type, species);
    if (it->second != species)
      throw std::runtime_error("type " + std::to_string(type) + " holds small and large particles: not a deck of export-lammps");
    return species;
  };
}

// The rough wall at its angle θ (for the pictures: the frames hold the free particles only).
void add_rough_wall(Particles& p, const Case& c, double theta) {
  const RoughWall w = make_rough_wall(c.radius, c.wall_particle_diameter, c.wall_lattice);
  const double cs = std::cos(theta), sn = std::sin(theta);
  for (const Vec3& q : w.centres) p.add_fixed({q.x, cs * q.y - sn * q.z, sn * q.y + cs * q.z}, w.particle_radius, {}, kWall);
}

class Import {
 public:
  Import(const ImportLammpsOptions& o, std::ostream& log)
      : o_(o), log_(log), c_(load_case(o.case_path)), k_(sample_steps(c_)),
        traj_settings_(TrajectorySettings::for_tumbler(c_.radius, c_.rpm, static_cast<double>(k_.drift) * c_.dt(),
                                                       c_.upstream_trajectories)),
        planes_(uniform_planes(-c_.radius, c_.radius, 200)) {}
  ImportLammpsResult run();

 private:
  double tk(std::uint64_t k) const { return static_cast<double>(k) * c_.dt(); }
  void start(const LammpsDumpFrame& f, const std::string& path);
  void check(const LammpsDumpFrame& f, const std::string& path) const;
  void process(std::uint64_t k, const LammpsDumpFrame& f);
  void finish(std::uint64_t k_end, const Particles& last, bool processed);
  void write_profile(std::uint64_t k, const Particles& p) {
    const auto prof = axial_profile(p, planes_);
    file_->write_profile(tk(k), prof.x, prof.c_small, prof.c_large);
    tracker_->set_composition(prof.x, prof.c_large);
  }

  const ImportLammpsOptions& o_;
  std::ostream& log_;
  Case c_;
  const SampleSteps k_;
  const TrajectorySettings traj_settings_;
  const std::vector<double> planes_;
  std::optional<RunFile> file_;
  std::optional<PassTracker> tracker_;
  std::optional<TrajectoryAverager> traj_;
  Columns series_;
  std::vector<long long> ids0_;
  double energy0_ = 0;
  ImportLammpsResult r_;
};

void Import::start(const LammpsDumpFrame& f, const std::string& path) {
  if (f.step != 0)
    throw std::runtime_error(path + ":" + std::to_string(f.line) + ": the first frame is step " + std::to_string(f.step) +
                             "; an exported deck's frames begin at step 0, the start of rotation (give the dumps in the "
                             "order they were written)");
  check(f, path);
  ids0_ = f.ids;
  const Particles& p = f.particles;
  const ContactLaw law(c_.contact);
  const auto& bi = build_info();
  std::string dumps;
  for (const auto& d : o_.dumps) dumps += (dumps.empty() ? "" : "\n") + d;
  const Attributes attrs{
      {"case_toml", to_toml(c_)}, {"case_file", o_.case_path}, {"run_id", random_id()},
      {"git_revision", bi.git_revision}, {"build_type", bi.build_type}, {"compiler", bi.compiler},
      {"compiler_flags", bi.compiler_flags}, {"dt", c_.dt()}, {"gamma_n", law.gamma()},
      {"stable_dt", law.stable_time_step()}, {"radius", c_.radius},
      {"source", std::string("LAMMPS")}, {"lammps_dumps", dumps},
      {"scene", "a LAMMPS run of the deck `tumbler export-lammps` wrote for " + c_.name + " (" + std::to_string(f.small) +
                    " small + " + std::to_string(f.large) + " large particles), imported by tumbler import-lammps"},
      {"bed", "the LAMMPS run's frame at step 0 (" + path + ")"},
      {"not_carried_across",
       std::string("wall work, dissipation and energy residual (NaN: LAMMPS's frames do not carry the engine's ledger); "
                   "stored spring energy; contact histories; bit-exact resume")}};
  file_.emplace(RunFile::create(o_.output, o_.force, attrs));
  if (o_.force)
    for (const std::string& s : side_outputs(o_.output, c_.rpm)) fs::remove(s);
  const FreeSurface s0 = fit_free_surface(p, c_.radius);
  file_->set_attribute("achieved_fill", fill_below(s0.z0, c_.radius));
  if (const BulkSurface b0 = bulk_surface(p, s0, c_.radius); b0.valid) file_->set_attribute("bulk_surface_shift_mm", 1e3 * b0.shift);
  r_.summary.achieved_fill = fill_below(s0.z0, c_.radius);
  energy0_ = kinetic_plus_potential(p);
  tracker_.emplace(p.size(), -c_.radius, c_.radius, 20, PassCriterion::for_tumbler(c_.omega(), c_.radius));
  for (const auto& w : standard_windows(c_.rpm)) tracker_->add_window(w);
  traj_.emplace(p.size(), traj_settings_);
  write_profile(0, p);
  file_->write_snapshot(0, 0.0, p);
  ++r_.used;
}

void Import::check(const LammpsDumpFrame& f, const std::string& path) const {
  const std::string at = path + ":" + std::to_string(f.line) + ": the frame of step " + std::to_string(f.step);
  if (f.has_time && std::fabs(f.time - tk(static_cast<std::uint64_t>(f.step))) > 1e-6 * std::max(c_.dt(), f.time))
    throw std::runtime_error(at + " has ITEM: TIME " + num(f.time) + " s, not step × Δt = " +
                             num(tk(static_cast<std::uint64_t>(f.step))) + " s: the run's time step is not the case's Δt = " +
                             num(c_.dt()) + " s (contact.collision_time_s / contact.dt_ratio)");
  if (!ids0_.empty() && f.ids != ids0_)
    throw std::runtime_error(at + " holds " + std::to_string(f.ids.size()) + " atoms, not the " + std::to_string(ids0_.size()) +
                             " of step 0 (atoms lost, or another run's dump)");
  if (!f.spins) throw std::runtime_error(at + " has no omegax omegay omegaz: the layout is that of export-lammps's deck");
}

void Import::process(std::uint64_t k, const LammpsDumpFrame& f) {
  const Particles& p = f.particles;
  if (k % k_.series == 0) sample_series(series_, tk(k), p, c_, energy0_);
  if (k % k_.drift == 0) {
    tracker_->observe(tk(k), p, c_.omega());
    traj_->observe(k / k_.drift, p, c_.omega());
  }
  if (k % k_.profile == 0) write_profile(k, p);
  if (k % k_.snapshot == 0) file_->write_snapshot(k, tk(k), p);
  ++r_.used;
}

ImportLammpsResult Import::run() {
  if (o_.dumps.empty()) throw std::invalid_argument("DUMP: give at least one LAMMPS dump (tumbler.dump of an exported deck)");
  for (const auto& d : o_.dumps)
    if (!fs::is_regular_file(d)) throw std::runtime_error("DUMP " + d + ": no such file");
  if (o_.output.empty()) throw std::invalid_argument("--out: required (the run file to write)");
  claim_outputs(o_, c_);
  OutputLock lock(o_.output);
  const SpeciesOf species = species_by_size(c_);
  LammpsDumpFrame f, last;  // last: the latest frame read (the final state at the end)
  bool started = false, last_processed = false;
  std::uint64_t k_done = 0;  // the latest step processed
  auto progress_at = std::chrono::steady_clock::now();
  for (const std::string& path : o_.dumps) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("DUMP " + path + ": cannot open it");
    LammpsDumpReader reader(in, path, species);
    while (reader.next(f)) {
      ++r_.frames;
      if (!started) {
        start(f, path);
        started = true;
        std::swap(last, f);
        last_processed = true;
        continue;
      }
      if (f.step <= last.step) {
        if (f.step == last.step) {
          ++r_.repeated;
          continue;
        }
        throw std::runtime_error(path + ":" + std::to_string(f.line) + ": the frame of step " + std::to_string(f.step) +
                                 " comes after step " + std::to_string(last.step) + ": give the dumps in the order they were written");
      }
      check(f, path);
      const auto k = static_cast<std::uint64_t>(f.step);
      if (r_.frames == 2) r_.dump_interval = tk(k);
      if (k > k_.next_due(k_done))
        throw std::runtime_error(path + ":" + std::to_string(f.line) + ": no frame at step " + std::to_string(k_.next_due(k_done)) +
                                 " (t = " + num(tk(k_.next_due(k_done))) + " s), where the analysis samples; the next is step " +
                                 std::to_string(k) + ". The deck's dump_every must divide " + std::to_string(k_.stride()) +
                                 " steps (the drift tracker's " + num(kDriftObservationSeconds) + " s and the output intervals)");
      last_processed = k_.due(k);
      if (last_processed) {
        process(k, f);
        k_done = k;
      } else {
        ++r_.skipped;
      }
      std::swap(last, f);
      if (o_.progress && std::chrono::steady_clock::now() - progress_at > std::chrono::seconds(5)) {
        std::fprintf(stderr, "import-lammps: t = %.4g s (%zu frames)\n", tk(k), r_.frames);
        progress_at = std::chrono::steady_clock::now();
      }
    }
  }
  if (!started) throw std::runtime_error("DUMP: no frames in " + o_.dumps.front());
  if (last.step == 0) throw std::runtime_error("DUMP: only the frame at step 0; nothing was run to analyse");
  finish(static_cast<std::uint64_t>(last.step), last.particles, last_processed);
  return r_;
}

// The end of the run (CaseRun::finish and write_outputs): the final state sampled, profiled and
// kept; the results, drift tables, trajectories and pictures.
void Import::finish(std::uint64_t k_end, const Particles& p, bool processed) {
  if (!processed) ++r_.used, --r_.skipped;
  if (!processed || k_end % k_.series != 0) sample_series(series_, tk(k_end), p, c_, energy0_);
  if (!processed || k_end % k_.profile != 0) write_profile(k_end, p);
  if (!processed || k_end % k_.snapshot != 0) file_->write_snapshot(k_end, tk(k_end), p);
  c_.duration = tk(k_end);  // the imported span: what `combine` compares with our runs
  file_->set_attribute("case_toml", to_toml(c_));
  file_->set_attribute("import_frames", std::to_string(r_.used) + " of " + std::to_string(r_.frames) + " frames used, " +
                                            std::to_string(r_.skipped) + " between the samples skipped, " +
                                            std::to_string(r_.repeated) + " repeated steps skipped");
  RunSummary& s = r_.summary;
  for (std::size_t i = 0; i < p.size(); ++i) (p.species[i] == kLarge ? s.large : s.small) += 1;
  summarise_series(s, series_, c_);
  file_->write_series(series_);
  for (const auto& [k, v] : result_attributes(s)) file_->set_attribute(k, v);
  const DriftColumns drift = tracker_->table();
  s.passes = tracker_->passes();
  file_->write_table("drift", drift_columns(drift), {{"passes", static_cast<std::int64_t>(s.passes)}});
  const std::string b = run_base(o_.output);
  if (!drift.x_m.empty()) write_drift_csv(b + "_drift.csv", drift);
  for (std::size_t w = 0; w < tracker_->windows().size(); ++w) {
    const EntryWindow& win = tracker_->windows()[w];
    file_->set_attribute(win.name + "_from_s", win.from);
    file_->set_attribute(win.name + "_to_s", win.to);
    file_->set_attribute(win.name + "_passes", static_cast<std::int64_t>(tracker_->window_passes(w)));
    (w == 0 ? s.early_passes : s.late_passes) = tracker_->window_passes(w);
    const DriftColumns d = tracker_->window_table(w);
    file_->write_table(win.name, drift_columns(d), {{"passes", static_cast<std::int64_t>(tracker_->window_passes(w))}});
    if (!d.x_m.empty()) write_drift_csv(b + "_" + win.name + ".csv", d);
  }
  write_state_drift(*file_, *tracker_, b);
  const std::vector<AveragedTrajectory> trajectories = traj_->result();
  for (const auto& a : trajectories) s.trajectories += static_cast<std::uint64_t>(a.started);
  const Attributes started{{"started", static_cast<std::int64_t>(s.trajectories)}};
  file_->write_table("trajectories", trajectory_curves(trajectories), started);
  file_->write_table("trajectory_starts", trajectory_starts(trajectories), started);
  file_->set_attribute("trajectory_depth_m", traj_settings_.depth);
  file_->set_attribute("trajectory_start_radius_m", traj_settings_.radius);
  file_->set_attribute("trajectory_start_from_s", traj_settings_.from);
  file_->set_attribute("trajectory_start_to_s", traj_settings_.to);
  file_->set_attribute("trajectory_follow_s", traj_settings_.follow);
  if (o_.pictures && c_.pictures) {
    try {
      Particles shown = p;
      if (c_.wall == WallKind::rough) add_rough_wall(shown, c_, c_.omega() * tk(k_end));
      const auto prof = axial_profile(p, planes_);
      surface_view_png(b + "_surface.png", shown, c_.radius);
      cross_section_png(b + "_section.png", shown, c_.radius);
      plot_series_png(b + "_index.png", "axial segregation index (LAMMPS)", "t [s]", "I", series_.at("time"),
                      {{"I(t)", series_.at("segregation_index")}});
      plot_profiles_png(b + "_profiles.png", prof.x, prof.c_small, prof.c_large);
      if (s.trajectories > 0) trajectories_png(b + "_trajectories", trajectories, "averaged trajectories, " + c_.name + " (LAMMPS)");
    } catch (const std::exception& e) {
      s.pictures_error = e.what();
      file_->set_attribute("pictures_error", s.pictures_error);
      log_ << "pictures not drawn (the run file is complete): " << e.what() << "\n";
    }
  }
  file_->finish();
  s.completed = true;
}
}  // namespace

ImportLammpsResult import_lammps(const ImportLammpsOptions& o, std::ostream& log) { return Import(o, log).run(); }

}  // namespace dem
