#include "dem/tumbler/scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <numeric>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "dem/analysis/analysis.hpp"
#include "dem/engine/cell_list.hpp"
#include "dem/tumbler/filling.hpp"

namespace dem {

SimulationSettings settings_of(const Case& c) {
  SimulationSettings s;
  s.dt = c.dt();
  s.gravity = {0.0, 0.0, -9.81};
  s.friction = c.mu;
  s.friction_fixed = c.mu_wall;  // particles against rough-wall particles
  s.threads = c.threads;
  s.skin = c.skin > 0.0 ? c.skin : 0.1 * c.small.diameter;
  s.resort_every = c.resort_every;
  return s;
}

Simulation build_scene(const Case& c, Particles bed) {
  // Particles in order along the axis (a stable sort by x): pairs, which are sorted by their
  // first index, then fall into the two force lanes by axial half, so each lane touches mostly
  // the particles of its own half, and so does each thread in the kicks. Axial motion is the
  // slow one (segregation), so the order lasts (docs/performance.md).
  std::vector<std::size_t> order(bed.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return bed.x[a] < bed.x[b]; });
  bed.permute(order);
  if (c.wall == WallKind::rough) {
    RoughWall w = make_rough_wall(c.radius, c.wall_particle_diameter, c.wall_lattice);
    refuse_leaky_wall(c, rough_wall_stats(w));
    std::stable_sort(w.centres.begin(), w.centres.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
    for (const Vec3& q : w.centres) bed.add_fixed(q, w.particle_radius, {}, kWall);
  }
  Simulation sim(std::move(bed), c.contact, settings_of(c));
  if (c.wall == WallKind::smooth) sim.add_wall(SphereWall{{0, 0, 0}, c.radius, 0.0, c.mu_wall});
  return sim;
}

namespace {
void stop_free_particles(Simulation& sim) {
  auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i)) {
      p.set_velocity(i, {});
      p.set_spin(i, {});
    }
}
}  // namespace

bool settle(Simulation& sim, const Case& c, const std::function<void(double)>& progress,
            const std::function<bool(const SettlePoint&)>& at_chunk, SettlePoint from) {
  const double total = c.settle_time;
  ContactParameters soft = c.contact;
  soft.collision_time = 10.0 * c.contact.collision_time;
  struct Stage {
    double tc, dt, seconds;
  };
  std::vector<Stage> stages{{soft.collision_time, soft.collision_time / 20.0, 0.6 * total}};
  const std::uint32_t ramp = kLastSettleStage - 1;
  for (std::uint32_t k = 1; k <= ramp; ++k) {
    const double tc = soft.collision_time * std::pow(c.contact.collision_time / soft.collision_time, double(k) / ramp);
    const double ratio = 20.0 + (c.dt_ratio - 20.0) * k / ramp;
    stages.push_back({tc, tc / ratio, 0.2 * total / ramp});
  }
  stages.push_back({c.contact.collision_time, c.dt(), 0.2 * total});
  if (from.stage >= stages.size()) throw std::invalid_argument("settle: no stage " + std::to_string(from.stage));
  double done = 0.0;
  for (std::uint32_t s = 0; s < stages.size(); ++s) {
    const Stage& st = stages[s];
    const auto steps = static_cast<std::uint64_t>(std::ceil(st.seconds / st.dt));
    if (s < from.stage) {
      done += st.seconds;
      continue;
    }
    // A stage resumed in its middle has its contact already (the checkpoint holds it): setting it
    // again would work the forces out once more and change the bits.
    const std::uint64_t k0 = s == from.stage ? from.step : 0;
    if (k0 == 0) {
      ContactParameters cp = c.contact;
      cp.collision_time = st.tc;
      sim.set_contact(cp, st.dt);
    }
    for (std::uint64_t k = k0; k < steps; k += 2000) {
      if (at_chunk && k > k0 && !at_chunk({s, k})) return false;
      if (progress) progress((done + static_cast<double>(k) * st.dt) / total);
      sim.run(std::min<std::uint64_t>(2000, steps - k));
    }
    done += st.seconds;
  }
  stop_free_particles(sim);  // so that rotation starts from rest
  sim.set_contact(c.contact, c.dt());
  return true;
}

namespace {
double fill_of(const Particles& p, double R) { return fill_below(fit_free_surface(p, R).z0, R); }
// The free particles of `p` but those marked, at rest.
Particles without(const Particles& p, const std::vector<char>& removed, double density) {
  Particles q;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i) && !removed[i]) q.add(p.position(i), p.radius[i], density, p.species[i]);
  return q;
}
}  // namespace

PouredBed pour_loose_bed(const Case& c, std::uint64_t seed, std::ostream& log, const std::function<bool()>& stop) {
  const LooseBlocks blocks = loose_blocks(c, seed);
  PouredBed out;
  Particles& bed = out.bed;
  std::size_t placed = place_blocks(bed, blocks, 0, c, -2.0 * c.radius);
  out.description = "placed at once";
  if (placed == blocks.blocks.size()) return out;  // all at once: fill_loose_bed's bed
  // What is in falls and packs under gravity with settle()'s soft contact for twice the time of a
  // fall through the sphere, comes to rest, and the next blocks go above its highest particle.
  ContactParameters soft = c.contact;
  soft.collision_time = 10.0 * c.contact.collision_time;
  const double seconds = 2.0 * std::sqrt(4.0 * c.radius / 9.81);
  const auto steps = static_cast<std::uint64_t>(std::ceil(seconds / (soft.collision_time / 20.0)));
  std::string stages = std::to_string(placed);
  for (int stage = 2; placed < blocks.blocks.size(); out.stages = stage++) {
    if (stage > kMaxPourStages)
      throw std::invalid_argument("fill = " + std::to_string(c.fill) + ": poured in " + std::to_string(kMaxPourStages) +
                                  " stages, " + std::to_string(placed) + " of " + std::to_string(blocks.blocks.size()) +
                                  " blocks placed; lower tumbler.fill");
    Simulation sim = build_scene(c, std::move(bed));
    sim.set_contact(soft, soft.collision_time / 20.0);
    for (std::uint64_t k = 0; k < steps; k += 2000) {  // in chunks, so that --stop-after holds here too
      if (stop && stop()) {
        out.stopped = true;
        return out;
      }
      sim.run(std::min<std::uint64_t>(2000, steps - k));
    }
    bed = without(sim.particles(), std::vector<char>(sim.particles().size(), 0), c.density);
    double top = -c.radius;
    for (std::size_t i = 0; i < bed.size(); ++i) top = std::max(top, bed.z[i] + bed.radius[i]);
    out.last_stage_first = bed.size();  // (the scene's spatial order mixes the earlier stages)
    const std::size_t more = place_blocks(bed, blocks, placed, c, top + 0.01 * blocks.block);
    if (more == 0)
      throw std::invalid_argument("fill = " + std::to_string(c.fill) + ": no room above the poured bed for the " +
                                  std::to_string(blocks.blocks.size() - placed) + " blocks left; lower tumbler.fill");
    placed += more;
    stages += " + " + std::to_string(more);
  }
  out.description = "poured in stages of " + stages + " blocks";
  log << "poured the loose bed in stages of " << stages << " blocks\n";
  return out;
}

TrimmedBed trim_to_fill(const Particles& settled, const Case& c) {
  // Removal order: the highest particle of the species whose removed volume lags its share.
  std::vector<std::size_t> by_height[2];
  for (std::size_t i = 0; i < settled.size(); ++i)
    if (!settled.fixed(i) && settled.species[i] >= 0) by_height[settled.species[i] == kLarge ? 1 : 0].push_back(i);
  for (auto& v : by_height)
    std::stable_sort(v.begin(), v.end(), [&](std::size_t a, std::size_t b) { return settled.z[a] > settled.z[b]; });
  const double share[2] = {c.small.volume_share, c.large.volume_share};
  double removed_volume[2] = {0.0, 0.0};
  std::size_t next[2] = {0, 0};
  std::vector<std::size_t> order;
  while (next[0] < by_height[0].size() || next[1] < by_height[1].size()) {
    const int s = next[0] == by_height[0].size()   ? 1
                  : next[1] == by_height[1].size() ? 0
                  : removed_volume[0] / share[0] <= removed_volume[1] / share[1] ? 0
                                                                                  : 1;
    const std::size_t i = by_height[s][next[s]++];
    order.push_back(i);
    removed_volume[s] += std::pow(settled.radius[i], 3);
  }
  const auto fill_after_removing = [&](std::size_t m, Particles* out) {
    std::vector<char> removed(settled.size(), 0);
    for (std::size_t k = 0; k < m; ++k) removed[order[k]] = 1;
    Particles q = without(settled, removed, c.density);
    const double f = fill_of(q, c.radius);
    if (out) *out = std::move(q);
    return f;
  };
  TrimmedBed t;
  t.fill_before = fill_after_removing(0, nullptr);
  if (!(t.fill_before > c.fill)) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "particles.trim_to_fill: the settled bed fills %.4g, not above tumbler.fill = %.4g, so there is "
                  "nothing to trim; raise particles.packing_fraction = %.4g (allowed [0.3, 0.74]) so that the "
                  "counts overfill",
                  t.fill_before, c.fill, c.packing_fraction);
    throw std::runtime_error(msg);
  }
  // The fewest removals that bring the fill to the case's (it falls steadily as the top goes,
  // by 0.001 for one large particle at R = 2.5 cm); never more than half the bed.
  std::size_t lo = 0, hi = order.size() / 2;
  while (lo + 1 < hi) {
    const std::size_t mid = (lo + hi) / 2;
    (fill_after_removing(mid, nullptr) > c.fill ? lo : hi) = mid;
  }
  t.fill_after = fill_after_removing(hi, &t.bed);
  for (std::size_t k = 0; k < hi; ++k) (settled.species[order[k]] == kLarge ? t.large_removed : t.small_removed)++;
  return t;
}

void resettle(Simulation& sim, const Case& c) { settle(sim, c, {}, {}, {kLastSettleStage, 0}); }

void start_rotation(Simulation& sim, const Case& c) {
  if (c.wall == WallKind::smooth) {
    for (std::size_t k = 0; k < sim.walls().size(); ++k)
      if (auto* s = std::get_if<SphereWall>(&sim.wall(k))) s->omega_x = c.omega();
    sim.compute_forces();
  } else {
    sim.set_fixed_rotation(c.omega());
  }
}

double smallest_flowing_radius(const Case& c) {
  return 0.5 * std::min(c.small.diameter * (1 - c.small.polydispersity), c.large.diameter * (1 - c.large.polydispersity));
}

void refuse_leaky_wall(const Case& c, const RoughWallStats& st) {
  // With a margin for overlaps: the largest our runs record is 1.75 % of r_i + r_j, so a particle
  // pressed into a hole by its three neighbours passes one about 7 % narrower than itself.
  const double r_min = smallest_flowing_radius(c);
  if (st.largest_hole_radius < kHoleMargin * r_min) return;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "tumbler.wall_particle_d_mm = %.4g: this rough wall's largest hole passes a sphere of radius %.3g mm, "
                "and the smallest flowing particle has radius %.3g mm (it would leave the tumbler); allowed: a d_w "
                "whose largest hole is below %.2g of that radius (holes measure about 0.21 d_w: d_w up to about "
                "%.3g mm)",
                c.wall_particle_diameter * 1e3, st.largest_hole_radius * 1e3, r_min * 1e3, kHoleMargin,
                kHoleMargin * r_min / 0.21 * 1e3);
  throw CaseError(msg);
}

RoughWallStats rough_wall_stats_of(const Case& c, const Simulation& sim) {
  RoughWall w;
  w.inner_radius = c.radius;
  w.particle_radius = 0.5 * c.wall_particle_diameter;
  w.centre_radius = c.radius + w.particle_radius;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.fixed(i)) w.centres.push_back(p.position(i));
  return rough_wall_stats(w);
}

std::string describe_scene(const Case& c, const Simulation& sim) {
  std::ostringstream o;
  char line[256];
  const auto& law = sim.law();
  auto mass = [&](double d) { return c.density * std::numbers::pi / 6.0 * d * d * d; };
  const double ms = mass(c.small.diameter), ml = mass(c.large.diameter);
  std::size_t ns = 0, nl = 0, nw = 0;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed(i)) ++nw;
    else if (p.species[i] == kLarge) ++nl;
    else ++ns;
  }
  std::snprintf(line, sizeof line, "case %s: R = %.4g m, fill %.3g, %.4g rpm (omega %.4g rad/s), %s wall\n",
                c.name.c_str(), c.radius, c.fill, c.rpm, c.omega(),
                c.wall == WallKind::smooth ? "smooth" : "rough");
  o << line;
  if (c.wall == WallKind::rough) {
    std::snprintf(line, sizeof line,
                  "  rough wall: %zu fixed particles d_w = %.4g mm, centres at R + d_w/2 = %.5g m, %s lattice\n", nw,
                  c.wall_particle_diameter * 1e3, c.radius + 0.5 * c.wall_particle_diameter,
                  c.wall_lattice == RoughLattice::fibonacci ? "Fibonacci (chiral)" : "ring");
    o << line;
    const RoughWallStats st = rough_wall_stats_of(c, sim);
    std::snprintf(line, sizeof line,
                  "  rough wall: coverage %.3f of the centre sphere, largest hole passes radius %.3g mm < smallest "
                  "flowing particle's %.3g mm: none can pass\n",
                  st.coverage, st.largest_hole_radius * 1e3, smallest_flowing_radius(c) * 1e3);
    o << line;
  }
  std::snprintf(line, sizeof line,
                "  particles: %zu small (d %.3g mm +-%.0f%%), %zu large (d %.3g mm +-%.0f%%), rho %.5g kg/m3\n",
                ns, c.small.diameter * 1e3, c.small.polydispersity * 100, nl, c.large.diameter * 1e3,
                c.large.polydispersity * 100, c.density);
  o << line;
  std::snprintf(line, sizeof line,
                "  contact: tc = %.4g s, e = %.4g, mu = %.3g, mu_wall = %.3g, k_s/k_n = %.4g, gamma_n = %.6g 1/s%s\n",
                c.contact.collision_time, c.contact.restitution, c.mu, c.mu_wall, c.contact.stiffness_ratio,
                law.gamma(), c.contact.clamp_attraction ? ", F_n >= 0 clamped" : "");
  o << line;
  const struct {
    const char* name;
    double m;
  } classes[] = {{"small-small", ms / 2}, {"small-large", ms * ml / (ms + ml)}, {"large-large", ml / 2},
                 {"small-wall", ms}, {"large-wall", ml}};
  for (const auto& k : classes) {
    std::snprintf(line, sizeof line, "    %-12s m_eff %.4g kg  k_n %.5g N/m  2 gamma_n m_eff %.4g kg/s\n",
                  k.name, k.m, law.normal_stiffness(k.m), 2 * law.gamma() * k.m);
    o << line;
  }
  std::snprintf(line, sizeof line, "  dt = %.4g s = tc/%.4g (stable bound tc/%.3g), skin %.3g mm, re-sort every %llu steps\n",
                sim.settings().dt, c.dt_ratio, c.contact.collision_time / law.stable_time_step(),
                sim.settings().skin * 1e3, static_cast<unsigned long long>(sim.settings().resort_every));
  o << line;
  return o.str();
}

void write_bed(std::ostream& out, const Particles& p) {
  out << kBedHeader << "\n";
  char line[512];
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed(i)) continue;
    std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  p.species[i], p.radius[i], p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i],
                  p.wy[i], p.wz[i]);
    out << line;
  }
}

namespace {
// Two particles of a bed overlapping by more than this share of r_i + r_j are not a settled bed
// (one settles to overlaps of a few per cent at most: the run's "largest overlap").
constexpr double kBedOverlapLimit = 0.1;
// A bed's particles lie within the largest tumbler a case allows (radius_m <= 1 m) and are no
// larger than its largest particle (d_mm <= 50, polydispersity < 1).
constexpr double kMaxBedCoordinate = 2.0, kMaxBedRadius = 0.05;

void check_bed_overlaps(const Particles& p, const std::vector<long>& line_of, const std::string& source) {
  double rmax = 0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  const double w = 2.0 * rmax;
  const auto cell = [&](double v) { return static_cast<long>(std::floor(v / w)); };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < p.size(); ++i) cells[sparse_cell_key(cell(p.x[i]), cell(p.y[i]), cell(p.z[i]))].push_back(i);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long c = -1; c <= 1; ++c) {
          const auto it = cells.find(sparse_cell_key(cell(p.x[i]) + a, cell(p.y[i]) + b, cell(p.z[i]) + c));
          if (it == cells.end()) continue;
          for (const std::size_t j : it->second) {
            if (j <= i) continue;
            const double sum = p.radius[i] + p.radius[j], d = norm(p.position(i) - p.position(j));
            if (sum - d > kBedOverlapLimit * sum) {
              char msg[512];
              std::snprintf(msg, sizeof msg,
                            "%s:%ld and line %ld: particles %zu and %zu overlap by %.3g of r_i + r_j; a settled bed "
                            "overlaps by less than %.2g",
                            source.c_str(), line_of[i], line_of[j], i, j, (sum - d) / sum, kBedOverlapLimit);
              throw CaseError(msg);
            }
          }
        }
}
}  // namespace

Particles read_bed(std::istream& in, const std::string& source, double density) {
  Particles p;
  std::vector<long> line_of;
  std::string line;
  long lineno = 0;
  static const char* const names[] = {"species", "radius_m", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    const std::string at = source + ":" + std::to_string(lineno) + ": ";
    std::istringstream ls(line);
    std::string tok;
    double f[11];
    int n = 0;
    for (; n < 11 && ls >> tok; ++n) {
      char* end = nullptr;
      errno = 0;
      f[n] = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(f[n]))
        throw std::runtime_error(at + names[n] + " = '" + tok + "' is not a finite number");
    }
    if (n < 11 || ls >> tok)
      throw std::runtime_error(at + "expected the 11 columns 'species(0|1) radius_m x y z vx vy vz wx wy wz', found " +
                               std::to_string(n < 11 ? n : 12) + (n < 11 ? "" : " or more"));
    if (f[0] != kSmall && f[0] != kLarge)
      throw std::runtime_error(at + "species = " + std::to_string(f[0]) + ": must be 0 (small) or 1 (large)");
    const int s = static_cast<int>(f[0]);
    const double r = f[1], *v = f + 2;
    if (!(r > 0 && r <= kMaxBedRadius))
      throw std::runtime_error(at + "radius_m = " + std::to_string(r) + ": must be in (0, " + std::to_string(kMaxBedRadius) + "] m");
    // (Before the overlap check bins them: no tumbler is this large, and beyond it the bins overflow.)
    for (int k = 0; k < 3; ++k)
      if (std::fabs(v[k]) > kMaxBedCoordinate)
        throw std::runtime_error(at + names[2 + k] + " = " + std::to_string(v[k]) + ": beyond " +
                                 std::to_string(kMaxBedCoordinate) + " m from the centre (no tumbler is that large)");
    const auto i = p.add({v[0], v[1], v[2]}, r, density, s);
    p.set_velocity(i, {v[3], v[4], v[5]});
    p.set_spin(i, {v[6], v[7], v[8]});
    line_of.push_back(lineno);
  }
  if (p.size() == 0) throw std::runtime_error(source + ": no particles");
  check_bed_overlaps(p, line_of, source);
  return p;
}

void check_bed(const Particles& bed, const Case& c, const std::string& source) {
  // Inside the tumbler, and of the case's species and sizes (a bed from another case would run
  // as a different scene under this one's name).
  char msg[512];
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const Species& sp = bed.species[i] == kLarge ? c.large : c.small;
    const double lo = 0.5 * sp.diameter * (1 - sp.polydispersity), hi = 0.5 * sp.diameter * (1 + sp.polydispersity);
    const double r = bed.radius[i], reach = norm(bed.position(i)) + r;
    if (r < lo * (1 - 1e-9) || r > hi * (1 + 1e-9)) {
      std::snprintf(msg, sizeof msg,
                    "%s: particle %zu (%s) has radius %.4g mm; this case's %s particles have radii in "
                    "[%.4g, %.4g] mm (the bed belongs to another case)",
                    source.c_str(), i, bed.species[i] == kLarge ? "large" : "small", r * 1e3,
                    bed.species[i] == kLarge ? "large" : "small", lo * 1e3, hi * 1e3);
      throw CaseError(msg);
    }
    // A settled bed presses into its wall: half a radius into a smooth one, or into the hollows
    // of a rough one (up to d_w), is still this tumbler; farther is another.
    const double allowed = c.radius + (c.wall == WallKind::rough ? c.wall_particle_diameter : 0.5 * r);
    if (reach > allowed) {
      std::snprintf(msg, sizeof msg,
                    "%s: particle %zu reaches %.5g m from the centre, outside tumbler.radius_m = %.5g "
                    "(the bed belongs to another case)",
                    source.c_str(), i, reach, c.radius);
      throw CaseError(msg);
    }
  }
}

Particles read_bed_file(const std::string& path, double density) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("--bed: cannot read " + path);
  return read_bed(f, path, density);
}

void write_bed_file(const std::string& path, const Particles& p) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    write_bed(f, p);
    if (!f) throw std::runtime_error("cannot write the bed " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace dem
