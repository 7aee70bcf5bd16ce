#include "bench/throughput.hpp"
#include "dem/peers/lammps_data.hpp"
#include "dem/peers/shared_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <map>
#include <numeric>
#include <random>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "dem/analysis/analysis.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/engine/cell_list.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/analysis/median_interval.hpp"
#include "dem/io/provenance.hpp"
#include "dem/tumbler/rough_wall.hpp"
#include "dem/tumbler/scene.hpp"
#include "dem/engine/simulation.hpp"

namespace dem {

// ---- the benchmark -----------------------------------------------------------------------

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double rss_bytes() {
  std::ifstream f("/proc/self/statm");
  long size = 0, resident = 0;
  f >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

}  // namespace

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// The middle value (the upper of the two middle ones for an even count).
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

namespace {
// ns per particle-step in three memory orders of the same bed, interleaved (the bed moves on, and
// its cost with it): sorted by x (the build's order), shuffled (a long run's decayed order, in
// the extreme), re-sorted by Simulation::resort (timed). --repeat rounds of the three, medians;
// re-sorting is off while measuring.
void order_study(Simulation& sim, const BenchOptions& o, std::size_t nfree, std::ostream& log) {
  const std::uint64_t every = sim.settings().resort_every;
  sim.set_resort_every(0);
  log << "bench: order study starts\n" << std::flush;
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (!sim.particles().fixed(i)) free.push_back(i);
  const auto into_free = [&](const std::vector<std::size_t>& sorted) {
    std::vector<std::size_t> order(sim.particles().size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t k = 0; k < free.size(); ++k) order[free[k]] = sorted[k];
    sim.reorder(order);
  };
  std::mt19937_64 rng(12345);
  const char* names[3] = {"x-sorted", "shuffled", "re-sorted"};
  std::vector<double> ns[3], resort_s;
  for (int r = 0; r < o.repeat; ++r)
    for (int k = 0; k < 3; ++k) {
      std::vector<std::size_t> to = free;
      const auto& p = sim.particles();
      if (k == 0) std::stable_sort(to.begin(), to.end(), [&](std::size_t a, std::size_t b) { return p.x[a] < p.x[b]; });
      if (k == 1) std::shuffle(to.begin(), to.end(), rng);
      if (k < 2) into_free(to);
      if (k == 2) {  // from the shuffled order
        const auto t0 = Clock::now();
        sim.resort();
        resort_s.push_back(since(t0));
      }
      const auto t0 = Clock::now();
      sim.run(o.steps);
      ns[k].push_back(1e9 * since(t0) * o.threads / (static_cast<double>(nfree) * static_cast<double>(o.steps)));
      log << "bench: round " << r + 1 << " " << names[k] << fmt(": %.1f ns/particle-step", ns[k].back())
          << fmt(", %.0f contacts\n", static_cast<double>(sim.contact_count())) << std::flush;
    }
  for (int k = 0; k < 3; ++k) {
    const auto [lo, hi] = std::minmax_element(ns[k].begin(), ns[k].end());
    log << "bench: order " << names[k] << fmt(": median %.1f ns/particle-step (min %.1f, max %.1f)\n",
                                              median_of(ns[k]), *lo, *hi);
  }
  log << fmt("bench: one re-sort of the shuffled bed: median %.4g s\n", median_of(resort_s));
  log << "bench: order study ends\n" << std::flush;
  sim.set_resort_every(every);
}

// Parallel efficiency with the host's noise in common: --repeat rounds of (1 thread, --threads
// threads), --steps each, on the same bed as it moves on (switching threads changes no bit).
// Each round's efficiency divides its T-thread rate by T times the mean of the 1-thread rates
// before and after it, so a drift of the bed's cost or of the host's load cancels to first order.
void thread_study(Simulation& sim, const BenchOptions& o, std::size_t nfree, std::ostream& log) {
  const int threads = sim.settings().threads;
  const double skin = sim.settings().skin;
  // Wall seconds of o.steps on t threads, and the threads' summed waits for one another.
  struct Round {
    double seconds, wait_threads, wait0;  // wait0: thread 0's own
  };
  const auto round = [&](int t) {
    sim.set_cost_settings(skin, t);
    sim.reset_timers();
    sim.set_timing(true);
    const auto t0 = Clock::now();
    sim.run(o.steps);
    const Round r{since(t0), sim.timers().wait_threads, sim.timers().wait};
    sim.set_timing(false);
    return r;
  };
  const auto rate = [&](const Round& r) { return static_cast<double>(nfree) * static_cast<double>(o.steps) / r.seconds; };
  log << "bench: thread study starts (1 against " << threads << " threads)\n" << std::flush;
  // The loss splits into waiting (a thread blocked for another: imbalance, serial sections, a
  // slowed core) and work inflation (the threads' working time over the one thread's: shared
  // caches and memory, data crossing between cores).
  std::vector<Round> one{round(1)}, many;
  std::vector<double> eff, waiting, inflation, waiting0;
  for (int r = 0; r < o.repeat; ++r) {
    many.push_back(round(threads));
    one.push_back(round(1));
    const double t1 = 0.5 * (one[one.size() - 2].seconds + one.back().seconds);
    const Round& m = many.back();
    eff.push_back(t1 / (threads * m.seconds));
    waiting.push_back(m.wait_threads / (threads * m.seconds));
    waiting0.push_back(m.wait0 / m.seconds);
    inflation.push_back((threads * m.seconds - m.wait_threads) / t1);
    log << "bench: round " << r + 1
        << fmt(": 1 thread %.4g, %.0f threads %.4g particle-steps/s", rate(one[one.size() - 2]), threads, rate(m))
        << fmt(", efficiency %.3f (waiting %.1f %% of the threads' time, thread 0 %.1f %%;", eff.back(),
               100 * waiting.back(), 100 * waiting0.back())
        << fmt(" work inflation %.3f)\n", inflation.back())
        << std::flush;
  }
  const auto [lo, hi] = std::minmax_element(eff.begin(), eff.end());
  const MedianInterval ci = median_interval(eff);
  log << fmt("bench: thread study: efficiency median %.3f (min %.3f, max %.3f)", median_of(eff), *lo, *hi)
      << fmt(" over %.0f rounds; ", static_cast<double>(eff.size()))
      << (ci.valid ? fmt("%.0f %% interval for the median %.3f-%.3f; ", 100 * ci.confidence, ci.lo, ci.hi)
                   : std::string("too few rounds for a 95 % interval of the median (6 or more); "))
      << fmt("median waiting %.1f %% (thread 0 %.1f %%), median work inflation %.3f\n", 100 * median_of(waiting),
             100 * median_of(waiting0), median_of(inflation));
  log << "bench: thread study ends\n" << std::flush;
  sim.set_cost_settings(skin, threads);
}
}  // namespace

BenchResult run_bench(const BenchOptions& o, std::ostream& log) {
  check_bench_options(o);
  BenchResult r;
  r.options = o;
  const auto t_setup = Clock::now();
  Case c = scaled_bench_case(o.threads);
  c.skin = o.skin;
  if (o.collision_time > 0.0) c.contact.collision_time = o.collision_time;
  if (o.dt_ratio > 0.0) c.dt_ratio = o.dt_ratio;
  Particles bed;
  double rss0 = 0;
  std::string desc;
  if (o.scene == "scaled-smooth" || o.scene == "scaled-rough") {
    const std::string path = o.bed_data.empty() ? default_bed_data(o.repo_root) : o.bed_data;
    LammpsBed lb = read_lammps_data_file(path);
    desc = "LAMMPS settled bed " + path + ": " + std::to_string(lb.small) + " small + " +
           std::to_string(lb.large) + " large" +
           (lb.velocities ? ", with its velocities and spins" : ", at rest (no Velocities section)");
    bed = std::move(lb.particles);
    if (o.scene == "scaled-rough") {
      c.wall = WallKind::rough;
      c.wall_particle_diameter = 2e-3;
      // The LAMMPS bed lies inside the smooth sphere R; the rough wall's particles lie outside
      // it (inner envelope R), so a bed particle overlaps one only as much as it overlapped
      // LAMMPS's wall. Measured, and any particle overlapping by more than 1 % of its diameter
      // would be dropped.
      const RoughWall w = make_rough_wall(c.radius, c.wall_particle_diameter, c.wall_lattice);
      Particles kept;
      double worst = 0;
      std::size_t dropped = 0;
      for (std::size_t i = 0; i < bed.size(); ++i) {
        double ov = 0;
        const Vec3 q = bed.position(i);
        if (norm(q) + bed.radius[i] > c.radius - 1e-3)
          for (const Vec3& cw : w.centres) ov = std::max(ov, bed.radius[i] + w.particle_radius - norm(q - cw));
        worst = std::max(worst, ov / (2 * bed.radius[i]));
        if (ov > 0.01 * 2 * bed.radius[i]) {
          ++dropped;
          continue;
        }
        const double density = bed.mass[i] / (4.0 / 3.0 * 3.14159265358979323846 * std::pow(bed.radius[i], 3));
        const auto k = kept.add(q, bed.radius[i], density, bed.species[i]);
        kept.set_velocity(k, bed.velocity(i));
        kept.set_spin(k, bed.spin(i));
      }
      bed = std::move(kept);
      desc += fmt("; rough wall d_w = 2 mm: largest overlap of the bed with a wall particle %.3g d, ", worst) +
              std::to_string(dropped) + " particle(s) overlapping by more than 0.01 d dropped (the bed, "
              "released from LAMMPS's smooth wall, settles into the wall's hollows during the warm-up)";
    }
  } else if (o.scene == "paper-smooth") {
    c.radius = 0.07;
    c.settle_time = o.settle_soft ? 0.05 : 0.5;
    bed = fill_loose_bed(c, 1);
    desc = "R = 7 cm loose bed (fill_loose_bed, seed 1), settled by dem::settle for " +
           fmt("%.3g s", c.settle_time) + (o.settle_soft ? " (--settle-soft: short, not a settled bed)" : "");
  } else if (o.scene == "loose") {
    c.radius = o.radius;
    if (!o.bed_in.empty()) {
      bed = read_bed_file(o.bed_in, c.density);
      desc = fmt("bed of R = %.4g m read from ", o.radius) + o.bed_in + ": cost against N";
    } else {
      bed = fill_loose_bed(c, 1);
      desc = o.settle > 0.0
                 ? fmt("loose bed of R = %.4g m (fill_loose_bed, seed 1), settled by dem::settle for %.3g s "
                       "(--settle): cost against N", o.radius, o.settle)
                 : fmt("loose bed of R = %.4g m (fill_loose_bed, seed 1), not settled: cost against N", o.radius);
      c.settle_time = o.settle;
    }
  } else {
    throw std::invalid_argument("unknown scene '" + o.scene +
                                "' (scaled-smooth, scaled-rough, paper-smooth, loose)");
  }
  rss0 = rss_bytes();
  Simulation sim = build_scene(c, std::move(bed));
  if (o.resort_every >= 0) sim.set_resort_every(static_cast<std::uint64_t>(o.resort_every));
  if (o.near_share > 0.0) sim.set_near_skin_share(o.near_share);
  if (o.prefetch_from >= 0) sim.set_prefetch_from(static_cast<std::size_t>(o.prefetch_from));
  // A bed read from a file is in its writer's order (LAMMPS's, or ids): measured in that order,
  // the first steps until a re-sort would cost what no run of ours costs (runs re-sort).
  const bool bed_from_file = o.scene == "scaled-smooth" || o.scene == "scaled-rough" || !o.bed_in.empty();
  if (bed_from_file) {
    sim.resort();
    desc += "; re-sorted in space when read";
  }
  if (o.scene == "paper-smooth" || (o.scene == "loose" && o.bed_in.empty() && o.settle > 0.0)) {
    log << "bench: settling " << sim.particles().size() << " particles for " << c.settle_time << " s ...\n";
    settle(sim, c);
  }
  if (!o.bed_out.empty()) {
    write_bed_file(o.bed_out, sim.particles_by_id());
    log << "bench: bed written to " << o.bed_out << "\n";
  }
  start_rotation(sim, c);
  sim.set_energy_tracking(o.energy);
  if (o.shuffle) {  // a fixed shuffle of the free slots (fixed particles keep theirs)
    std::vector<std::size_t> order(sim.particles().size()), free;
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t i = 0; i < order.size(); ++i)
      if (!sim.particles().fixed(i)) free.push_back(i);
    std::vector<std::size_t> to = free;
    std::shuffle(to.begin(), to.end(), std::mt19937_64(12345));
    for (std::size_t k = 0; k < free.size(); ++k) order[free[k]] = to[k];
    sim.reorder(order);
    desc += "; memory order shuffled at the start of rotation";
  }
  desc += fmt("; contact tc = %.3g s, dt = tc/%.3g", c.contact.collision_time, c.dt_ratio);
  desc += "; re-sort every " + std::to_string(sim.settings().resort_every) + " steps";
  desc += sim.prefetches() ? "; pair loop prefetches" : "; no prefetch";
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) (p.fixed(i) ? r.fixed : r.particles) += 1;

  const double dl = c.large.diameter;
  auto analyse = [&] {
    const FreeSurface fs = fit_free_surface(p, c.radius);
    volatile double sink = segregation_index(p, c.radius) + flowing_layer_thickness(p, fs, 0.5 * dl) +
                           surface_velocity(p, fs, dl) + radial_segregation(p, fs, 0.5 * c.small.diameter) +
                           wall_corotation(p, fs, c.radius, dl, c.omega()) + sim.mechanical_energy();
    (void)sink;
  };

  const std::uint64_t warmup = o.warmup >= 0 ? static_cast<std::uint64_t>(o.warmup)
                               : o.scene == "scaled-rough" ? 25000 : o.scene == "loose" ? 5000 : 2000;
  sim.run(warmup);
  if (o.order_study) order_study(sim, o, r.particles, log);
  if (o.thread_study) thread_study(sim, o, r.particles, log);
  const double rss1 = rss_bytes();
  r.setup_seconds = since(t_setup);
  r.description = desc + "; " + std::to_string(warmup) + " warm-up steps after the start of rotation";

  // Counted bytes: particle arrays (19 doubles + species), the simulation's per-particle arrays
  // (positions at the last rebuild and at the last near build, include flags, the two lanes'
  // force buffers, rough-wall reference positions), the cell list's per-particle arrays, per
  // neighbour pair the pair, its history, its constants and the rebuild's scratch copy, per near
  // pair its index and what the pair loop reads beside it (i, j, wall side, reduced mass,
  // friction, a copy of the history); per wall candidate its record.
  std::vector<Pair> pairs;
  CellList cl;
  cl.find_pairs(p, sim.settings().skin, pairs);
  std::size_t wall_cand = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i) && c.wall == WallKind::smooth && norm(p.position(i)) + p.radius[i] + sim.settings().skin > c.radius)
      ++wall_cand;
  r.neighbour_pairs = pairs.size();
  const double per_particle = 19 * 8 + 4 + 2 * 3 * 8 + 1 + 2 * 6 * 8 + (r.fixed ? 3 * 8 : 0) + 2 * 4;
  std::size_t near_pairs = 0;
  for (const auto& lane : sim.lane_loads()) near_pairs += lane.near;
  const double bytes = per_particle * static_cast<double>(p.size()) +
                       static_cast<double>(pairs.size()) * (8 + 24 + 8 + 24) +
                       static_cast<double>(near_pairs) * (4 + 3 * 4 + 5 * 8) + static_cast<double>(wall_cand) * 32;
  r.array_bytes_per_particle = bytes / static_cast<double>(r.particles);
  r.rss_bytes_per_particle = (rss1 - rss0) / static_cast<double>(r.particles);

  for (int k = 0; k < o.repeat; ++k) {
    BenchRepeat rep;
    sim.reset_timers();
    sim.set_timing(true);
    const std::uint64_t rebuilds0 = sim.rebuilds(), near0 = sim.near_builds();
    const auto t0 = Clock::now();
    for (std::uint64_t s = 0; s < o.steps;) {
      // As `tumbler run`: the steps between two analyses in one call (one parallel region).
      const std::uint64_t chunk = o.analysis_every > 0 ? o.analysis_every - s % o.analysis_every : o.steps;
      sim.run(std::min(chunk, o.steps - s));
      s += std::min(chunk, o.steps - s);
      if (o.analysis_every > 0 && s % o.analysis_every == 0) {
        const auto ta = Clock::now();
        analyse();
        rep.analysis += since(ta);
      }
    }
    rep.seconds = since(t0);
    sim.set_timing(false);
    const StepTimers& t = sim.timers();
    rep.forces = t.forces;
    rep.walls = t.walls;
    rep.rebuild = t.rebuild;
    rep.integrate = t.integrate;
    rep.wait = t.wait;
    rep.lanes = t.lanes;
    rep.rebuilds = sim.rebuilds() - rebuilds0;
    rep.near_builds = sim.near_builds() - near0;
    rep.particle_steps_per_second = static_cast<double>(r.particles) * static_cast<double>(o.steps) / rep.seconds;
    r.repeats.push_back(rep);
    log << fmt("bench: repeat %.0f: %.4g particle-steps/s", k + 1, rep.particle_steps_per_second) << "\n";
  }
  std::vector<BenchRepeat> sorted = r.repeats;
  std::sort(sorted.begin(), sorted.end(), [](const BenchRepeat& a, const BenchRepeat& b) {
    return a.particle_steps_per_second < b.particle_steps_per_second;
  });
  r.median = sorted[(sorted.size() - 1) / 2];
  if (sorted.size() % 2 == 0)  // the mean of the two middle ones; the split of the lower
    r.median.particle_steps_per_second =
        0.5 * (sorted[sorted.size() / 2 - 1].particle_steps_per_second + sorted[sorted.size() / 2].particle_steps_per_second);
  r.ns_per_particle_step_per_thread = 1e9 * o.threads / r.median.particle_steps_per_second;
  r.contacts = sim.contact_count();
  const auto lanes = sim.lane_loads();
  for (std::size_t l = 0; l < 2; ++l) {
    r.lane_pairs[l] = lanes[l].pairs;
    r.lane_near[l] = lanes[l].near;
    r.lane_contacts[l] = lanes[l].contacts;
    r.lane_lo[l] = lanes[l].lo;
    r.lane_hi[l] = lanes[l].hi;
  }
  r.max_overlap = sim.max_overlap();
  r.active_fixed = sim.active_fixed();
  return r;
}

void print_bench(std::ostream& out, const BenchResult& r) {
  const auto& b = build_info();
  const auto& m = r.median;
  const double other = std::max(0.0, m.seconds - m.forces - m.walls - m.rebuild - m.integrate - m.wait - m.analysis);
  auto pct = [&](double s) { return 100.0 * s / m.seconds; };
  char line[512];
  out << "scene " << r.options.scene << ": " << r.description << "\n";
  std::snprintf(line, sizeof line,
                "  %zu free particles, %zu fixed (%zu active), %zu contacts, %zu neighbour pairs, largest overlap %.3g\n",
                r.particles, r.fixed, r.active_fixed, r.contacts, r.neighbour_pairs, r.max_overlap);
  out << line;
  std::snprintf(line, sizeof line,
                "  force lanes (the threads' shares): pairs %zu / %zu, near %zu / %zu, contacts %zu / %zu, time %.1f %% / %.1f %%, "
                "slots [%zu, %zu) / [%zu, %zu)\n",
                r.lane_pairs[0], r.lane_pairs[1], r.lane_near[0], r.lane_near[1], r.lane_contacts[0], r.lane_contacts[1],
                pct(m.lanes[0]), pct(m.lanes[1]),
                r.lane_lo[0], r.lane_hi[0], r.lane_lo[1], r.lane_hi[1]);
  out << line;
  std::snprintf(line, sizeof line, "  %llu steps x %d repeats on %d thread(s), energy tracking %s, analysis every %llu steps\n",
                static_cast<unsigned long long>(r.options.steps), r.options.repeat, r.options.threads,
                r.options.energy ? "on" : "off", static_cast<unsigned long long>(r.options.analysis_every));
  out << line;
  out << "  build: " << b.git_revision << ", " << b.build_type << ", " << b.compiler << ", " << b.compiler_flags << "\n";
  out << "  repeats (particle-steps/s):";
  for (const auto& rep : r.repeats) {
    std::snprintf(line, sizeof line, " %.4g", rep.particle_steps_per_second);
    out << line;
  }
  out << "\n";
  std::snprintf(line, sizeof line, "particle-steps/s (median)   %.4g\n", m.particle_steps_per_second);
  out << line;
  std::snprintf(line, sizeof line, "ns per particle-step/thread %.4g\n", r.ns_per_particle_step_per_thread);
  out << line;
  std::snprintf(line, sizeof line, "memory per particle         %.0f B counted (arrays + pairs + histories), %.0f B RSS growth\n",
                r.array_bytes_per_particle, r.rss_bytes_per_particle);
  out << line;
  std::snprintf(line, sizeof line,
                "time split (thread 0)       contacts %.1f %%, neighbour search %.1f %% (%llu rebuilds, %llu near builds), walls %.1f %%, "
                "integration %.1f %%, waiting for other threads %.1f %%, analysis %.2f %%, other %.1f %%\n",
                pct(m.forces), pct(m.rebuild), static_cast<unsigned long long>(m.rebuilds),
                static_cast<unsigned long long>(m.near_builds), pct(m.walls),
                pct(m.integrate), pct(m.wait), pct(m.analysis), pct(other));
  out << line;
}

void print_bench_json(std::ostream& out, const BenchResult& r) {
  const auto& m = r.median;
  const auto& b = build_info();
  nlohmann::ordered_json j;
  j["scene"] = r.options.scene;
  j["description"] = r.description;
  j["build"] = {{"revision", b.git_revision}, {"type", b.build_type}, {"compiler", b.compiler}, {"flags", b.compiler_flags}};
  j["particles"] = r.particles;
  j["fixed"] = r.fixed;
  j["active_fixed"] = r.active_fixed;
  j["contacts"] = r.contacts;
  j["neighbour_pairs"] = r.neighbour_pairs;
  j["lane_pairs"] = r.lane_pairs;
  j["lane_near"] = r.lane_near;
  j["lane_contacts"] = r.lane_contacts;
  j["steps"] = r.options.steps;
  j["repeat"] = r.options.repeat;
  j["threads"] = r.options.threads;
  j["energy_tracking"] = r.options.energy;
  j["analysis_every"] = r.options.analysis_every;
  j["particle_steps_per_second"] = m.particle_steps_per_second;
  j["ns_per_particle_step_per_thread"] = r.ns_per_particle_step_per_thread;
  j["memory_bytes_per_particle"] = {{"counted", r.array_bytes_per_particle}, {"rss_growth", r.rss_bytes_per_particle}};
  j["split_s"] = {{"total", m.seconds},   {"contacts", m.forces}, {"neighbour_search", m.rebuild},
                  {"walls", m.walls},     {"integration", m.integrate}, {"waiting", m.wait},
                  {"analysis", m.analysis}};
  j["rebuilds"] = m.rebuilds;
  j["near_builds"] = m.near_builds;
  auto& repeats = j["repeats"] = nlohmann::ordered_json::array();
  for (const auto& rep : r.repeats) repeats.push_back(rep.particle_steps_per_second);
  out << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
}

}  // namespace dem
