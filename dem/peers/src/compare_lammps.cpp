#include "dem/peers/compare_lammps.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "dem/peers/lammps_data.hpp"
#include "dem/peers/shared_scene.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/peers/lammps_dump.hpp"
#include "dem/io/provenance.hpp"
#include "dem/tumbler/scene.hpp"
#include "dem/engine/simulation.hpp"

namespace dem {

namespace {
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// n = a / b if a is a whole multiple of b (to 1e-9 relative), else -1.
long long whole_ratio(double a, double b) {
  const double q = a / b;
  const double r = std::round(q);
  return std::fabs(q - r) <= 1e-9 * std::max(1.0, r) ? static_cast<long long>(r) : -1;
}

ObservableSettings observable_settings_of(const Case& c) { return {c.radius, c.large.diameter}; }

double window_end(const CompareLammpsOptions& o) { return o.window_end < 0 ? o.duration : o.window_end; }
}  // namespace

void validate(const CompareLammpsOptions& o, double dt) {
  auto bad = [](const std::string& key, double v, const std::string& range) {
    throw std::invalid_argument(key + " = " + num(v) + ": " + range);
  };
  if (!(o.duration > 0 && o.duration <= 1000)) bad("--duration", o.duration, "must be in (0, 1000] s");
  if (!(o.every > 0 && o.every <= o.duration)) bad("--every", o.every, "must be in (0, --duration = " + num(o.duration) + "] s");
  if (whole_ratio(o.every, dt) < 1)
    bad("--every", o.every, "must be a whole number of time steps (Δt = " + num(dt) + " s)");
  if (whole_ratio(o.duration, o.every) < 1)
    bad("--duration", o.duration, "must be a whole multiple of --every = " + num(o.every) + " s");
  if (!(o.print_every > 0) || whole_ratio(o.print_every, o.every) < 1)
    bad("--print-every", o.print_every, "must be a whole multiple of --every = " + num(o.every) + " s");
  const double we = window_end(o);
  if (!(o.window_start >= 0 && o.window_start < o.duration))
    bad("--window-start", o.window_start, "must be in [0, --duration = " + num(o.duration) + ") s");
  if (!(we > o.window_start && we <= o.duration * (1 + 1e-12)))
    bad("--window-end", o.window_end,
        "must be in (--window-start = " + num(o.window_start) + ", --duration = " + num(o.duration) + "] s, or < 0 for the duration");
  if (o.blocks < 2 || o.blocks > 1000) bad("--blocks", o.blocks, "must be in [2, 1000]");
  // Every block must hold at least one sample.
  if ((we - o.window_start) / o.blocks < o.every * (1 - 1e-9))
    bad("--blocks", o.blocks,
        "leaves blocks shorter than --every = " + num(o.every) + " s in the window of " + num(we - o.window_start) + " s");
  if (o.threads < 1 || o.threads > 256) bad("--threads", o.threads, "must be in [1, 256]");
  if (o.lammps_dump.empty()) throw std::invalid_argument("--lammps-dump: required (a LAMMPS text dump, scripts/lammps/physics.in)");
  if (!o.ours_dump.empty() && !o.write_dump.empty())
    throw std::invalid_argument("--ours-dump and --write-dump: give one or the other (read our series, or run and write it)");
}

ObservableSeries run_ours(const CompareLammpsOptions& o, std::ostream& log) {
  const Case c = scaled_bench_case(o.threads);
  validate(o, c.dt());
  const std::string path = o.bed_data.empty() ? default_bed_data(o.repo_root) : o.bed_data;
  LammpsBed lb = read_lammps_data_file(path);
  ObservableSeries s;
  s.description = "tumbler (" + build_info().git_revision + "), scaled-smooth from " + path + " (" +
                  std::to_string(lb.small) + " small + " + std::to_string(lb.large) + " large" +
                  (lb.velocities ? ", with its velocities and spins" : ", at rest") +
                  "; no contact histories at t = 0), Δt = " + num(c.dt()) + " s, " + std::to_string(o.threads) +
                  " thread(s)";
  Simulation sim = build_scene(c, std::move(lb.particles));
  start_rotation(sim, c);
  sim.set_energy_tracking(false);  // not needed here; the trajectory is the same without it
  std::unique_ptr<std::ofstream> dump;
  if (!o.write_dump.empty()) {
    dump = std::make_unique<std::ofstream>(o.write_dump);
    if (!*dump) throw std::runtime_error("--write-dump: cannot write '" + o.write_dump + "'");
  }
  const ObservableSettings set = observable_settings_of(c);
  const long long every = whole_ratio(o.every, c.dt()), n = whole_ratio(o.duration, o.every);
  const auto wall0 = std::chrono::steady_clock::now();
  std::size_t nfree = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) nfree += sim.particles().fixed(i) ? 0 : 1;
  for (long long k = 0; k <= n; ++k) {
    if (k > 0) sim.run(static_cast<std::uint64_t>(every));
    const double t = static_cast<double>(k * every) * c.dt();
    s.t.push_back(t);
    s.obs.push_back(observe_tumbler(sim.particles(), set));
    s.atoms.push_back(nfree);
    if (dump) write_lammps_dump_frame(*dump, k * every, t, sim.particles_by_id(), c.radius + 1e-3);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (k > 0 && (k % std::max<long long>(1, n / 10) == 0 || k == n)) {
      char line[200];
      std::snprintf(line, sizeof line, "ours: t = %.3f s of %.3f, %.0f s wall, %.3g particle-steps/s\n", t, o.duration,
                    wall, static_cast<double>(nfree) * static_cast<double>(k * every) / wall);
      log << line << std::flush;
    }
  }
  if (dump && !*dump) throw std::runtime_error("--write-dump: writing '" + o.write_dump + "' failed");
  return s;
}

ObservableSeries read_series(const std::string& path, long long step0, double dt, const CompareLammpsOptions& o,
                             std::ostream& log) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the dump '" + path + "'");
  const Case c = scaled_bench_case(1);
  const ObservableSettings set = observable_settings_of(c);
  const long long every = whole_ratio(o.every, dt), n = whole_ratio(o.duration, o.every);
  LammpsDumpReader reader(in, path);
  LammpsDumpFrame f;
  std::vector<bool> have(static_cast<std::size_t>(n + 1), false);
  std::vector<TumblerObservables> obs(have.size());
  std::vector<std::size_t> atoms(have.size(), 0);
  std::size_t off_grid = 0, beyond = 0, frames = 0, nospin = 0;
  bool first = true;
  double time0 = NAN;
  while (reader.next(f)) {
    ++frames;
    if (first && step0 < 0) step0 = f.step;
    if (first && f.has_time && f.step == step0) time0 = f.time;
    first = false;
    const long long ds = f.step - step0;
    if (ds < 0 || ds % every != 0) {
      ++off_grid;
      continue;
    }
    const long long k = ds / every;
    if (k > n) {
      ++beyond;
      continue;
    }
    if (f.has_time && std::isfinite(time0) &&
        std::fabs((f.time - time0) - static_cast<double>(ds) * dt) > 1e-6 * dt * static_cast<double>(std::max(1LL, ds)) + 1e-12)
      throw std::runtime_error(path + ":" + std::to_string(f.line) + ": the frame's time " + num(f.time) +
                               " s is not t0 + (step − step0)·Δt = " + num(time0 + static_cast<double>(ds) * dt) +
                               " s: the dump was not written with Δt = " + num(dt) + " s");
    const auto kk = static_cast<std::size_t>(k);
    if (have[kk]) throw std::runtime_error(path + ":" + std::to_string(f.line) + ": a second frame of step " + std::to_string(f.step));
    have[kk] = true;
    if (!f.spins) ++nospin;
    obs[kk] = observe_tumbler(f.particles, set);
    if (!f.spins) obs[kk].ke_rotational = NAN;  // unknown, not zero
    atoms[kk] = f.particles.size();
  }
  for (std::size_t k = 0; k < have.size(); ++k)
    if (!have[k])
      throw std::runtime_error(path + ": no frame at t = " + num(static_cast<double>(k) * o.every) + " s (step " +
                               std::to_string(step0 + static_cast<long long>(k) * every) + " = step0 " + std::to_string(step0) +
                               " + " + std::to_string(k) + " × " + std::to_string(every) + "); the series must cover --duration = " +
                               num(o.duration) + " s every --every = " + num(o.every) + " s");
  ObservableSeries s;
  s.description = path + ": step0 = " + std::to_string(step0) + ", " + std::to_string(have.size()) + " of " +
                  std::to_string(frames) + " frames used (" + std::to_string(off_grid) + " off the grid, " +
                  std::to_string(beyond) + " beyond the duration)" + (nospin ? ", no spins (rotational KE unknown)" : "");
  for (std::size_t k = 0; k < have.size(); ++k) s.t.push_back(static_cast<double>(static_cast<long long>(k) * every) * dt);
  s.obs = std::move(obs);
  s.atoms = std::move(atoms);
  log << "read " << s.description << "\n";
  return s;
}

std::vector<ObservableComparison> compare_series(const ObservableSeries& ours, const ObservableSeries& lammps,
                                                 const CompareLammpsOptions& o) {
  std::vector<ObservableComparison> rows;
  for (const auto& info : observable_list()) {
    std::vector<double> a, b;
    for (const auto& x : ours.obs) a.push_back(x.*info.member);
    for (const auto& x : lammps.obs) b.push_back(x.*info.member);
    ObservableComparison r;
    r.key = info.key;
    r.unit = info.unit;
    r.ours = block_mean(ours.t, a, o.window_start, window_end(o), o.blocks);
    r.lammps = block_mean(lammps.t, b, o.window_start, window_end(o), o.blocks);
    r.difference = r.ours.mean - r.lammps.mean;
    r.difference_in_se = difference_in_se(r.ours, r.lammps);
    rows.push_back(r);
  }
  return rows;
}

CompareLammpsResult compare_lammps(const CompareLammpsOptions& o, std::ostream& log) {
  CompareLammpsResult r;
  r.options = o;
  const Case c = scaled_bench_case(o.threads);
  r.dt = c.dt();
  validate(o, r.dt);
  // Read LAMMPS first: a bad dump fails in seconds, not after the run.
  r.lammps = read_series(o.lammps_dump, o.lammps_step0, r.dt, o, log);
  r.lammps.description = "LAMMPS dump " + r.lammps.description;
  if (!o.ours_dump.empty()) {
    r.ours = read_series(o.ours_dump, -1, r.dt, o, log);
    r.ours.description = "ours, read back from " + r.ours.description;
  } else {
    r.ours = run_ours(o, log);
  }
  r.rows = compare_series(r.ours, r.lammps, o);
  return r;
}

namespace {
// Display scale and unit per observable key (SI in JSON).
struct Display {
  double scale;
  const char* unit;
};
Display display(const std::string& unit) {
  if (unit == "J") return {1e3, "mJ"};
  if (unit == "m/s") return {1e3, "mm/s"};
  if (unit == "m") return {1e3, "mm"};
  return {1.0, unit.c_str()};
}
}  // namespace

void print_compare_lammps(std::ostream& out, const CompareLammpsResult& r) {
  const auto& o = r.options;
  char line[512];
  std::snprintf(line, sizeof line, "physics beside LAMMPS: %.4g s from the same settled bed, samples every %.4g s\n",
                o.duration, o.every);
  out << line << "  ours:   " << r.ours.description << "\n  LAMMPS: " << r.lammps.description << "\n";
  std::size_t amin = SIZE_MAX, amax = 0;
  for (auto a : r.lammps.atoms) amin = std::min(amin, a), amax = std::max(amax, a);
  std::snprintf(line, sizeof line, "  atoms: ours %zu, LAMMPS %zu-%zu\n", r.ours.atoms.empty() ? 0 : r.ours.atoms[0], amin, amax);
  out << line;
  out << "time series (ours | LAMMPS), every " << o.print_every << " s:\n";
  std::snprintf(line, sizeof line, "%7s %17s %17s %15s %15s %17s %15s\n", "t [s]", "KE_tr [mJ]", "KE_rot [mJ]",
                "angle [deg]", "centroid [deg]", "u_surf [mm/s]", "layer [mm]");
  out << line;
  const long long pe = whole_ratio(o.print_every, o.every);
  for (std::size_t k = 0; k < r.ours.t.size() && k < r.lammps.t.size(); k += static_cast<std::size_t>(pe)) {
    const auto& a = r.ours.obs[k];
    const auto& b = r.lammps.obs[k];
    std::snprintf(line, sizeof line, "%7.4g %8.4f|%8.4f %8.4f|%8.4f %7.2f|%7.2f %7.2f|%7.2f %8.1f|%8.1f %7.2f|%7.2f\n",
                  r.ours.t[k], 1e3 * a.ke_translational, 1e3 * b.ke_translational, 1e3 * a.ke_rotational,
                  1e3 * b.ke_rotational, a.angle_deg, b.angle_deg, a.centroid_angle_deg, b.centroid_angle_deg,
                  1e3 * a.surface_velocity, 1e3 * b.surface_velocity, 1e3 * a.flowing_layer, 1e3 * b.flowing_layer);
    out << line;
  }
  const double we = window_end(o);
  std::snprintf(line, sizeof line,
                "time means over [%.4g, %.4g) s, %d blocks of %.4g s (SE = sd of the block means / sqrt(%d)); every %.4g s sampled:\n",
                o.window_start, we, o.blocks, (we - o.window_start) / o.blocks, o.blocks, o.every);
  out << line;
  std::snprintf(line, sizeof line, "%-22s %-7s %22s %22s %12s %10s\n", "observable", "unit", "ours mean ± SE",
                "LAMMPS mean ± SE", "ours-LAMMPS", "in SE");
  out << line;
  for (const auto& row : r.rows) {
    const Display d = display(row.unit);
    std::snprintf(line, sizeof line, "%-22s %-7s %11.5g ± %-8.3g %11.5g ± %-8.3g %12.4g %10.2f%s\n", row.key.c_str(), d.unit,
                  d.scale * row.ours.mean, d.scale * row.ours.se, d.scale * row.lammps.mean, d.scale * row.lammps.se,
                  d.scale * row.difference, row.difference_in_se,
                  row.ours.skipped + row.lammps.skipped ? "  (NaN samples skipped)" : "");
    out << line;
  }
}

void print_compare_lammps_json(std::ostream& out, const CompareLammpsResult& r) {
  using json = nlohmann::ordered_json;
  const auto& o = r.options;
  json j;
  j["duration_s"] = o.duration;
  j["every_s"] = o.every;
  j["dt_s"] = r.dt;
  j["window_s"] = {o.window_start, window_end(o)};
  j["blocks"] = o.blocks;
  j["ours"] = r.ours.description;
  j["lammps"] = r.lammps.description;
  auto block = [](const BlockMean& b) {
    return json{{"mean", b.mean}, {"se", b.se}, {"samples", b.samples}, {"skipped", b.skipped}};
  };
  auto& summary = j["summary"] = json::array();
  for (const auto& row : r.rows)
    summary.push_back({{"observable", row.key}, {"unit", row.unit}, {"ours", block(row.ours)},
                       {"lammps", block(row.lammps)}, {"difference", row.difference},
                       {"difference_in_se", row.difference_in_se}});
  auto& series = j["series"];
  series["t_s"] = r.ours.t;
  for (const auto* s : {&r.ours, &r.lammps}) {
    json& side = series[s == &r.ours ? "ours" : "lammps"];
    for (const auto& info : observable_list()) {
      json& values = side[info.key] = json::array();
      for (const auto& obs : s->obs) values.push_back(obs.*info.member);
    }
  }
  out << j.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
}

}  // namespace dem
