#include "dem/tumbler/run_cost.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "dem/tumbler/filling.hpp"

namespace dem {

namespace {
std::string gib(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return b;
}
constexpr double kSeries = 20;  // series sampled per time (run.cpp, sample())
}  // namespace

RunCost estimate_cost(const Case& c) {
  RunCost r;
  const BedCounts n = bed_counts(c);
  r.free_particles = static_cast<double>(n.small) + static_cast<double>(n.large);
  if (c.wall == WallKind::rough) {
    const double rc = c.radius + 0.5 * c.wall_particle_diameter;  // rough_wall.hpp
    r.wall_particles = std::round(4.0 * std::numbers::pi * rc * rc / (std::sqrt(3.0) / 2.0 * c.wall_particle_diameter * c.wall_particle_diameter));
  }
  // settle(): 60 % of settle_s at the soft stage's step (10 t_c / 20), the rest at most at the case's.
  r.settle_steps = 0.6 * c.settle_time / (10.0 * c.contact.collision_time / 20.0) + 0.4 * c.settle_time / c.dt();
  r.rotation_steps = c.duration / c.dt();
  r.particle_bytes = kBaseBytes + kBytesPerParticle * (r.free_particles + r.wall_particles);
  r.series_bytes = kSeries * 8.0 * (c.duration / c.series_interval);
  // TrajectoryAverager: per start point and species, 4 sums over one turn sampled every 0.005 s.
  const double points = c.upstream_trajectories ? 8 : 4;
  r.trajectory_bytes = points * 2 * 4 * 8.0 * (60.0 / c.rpm / 0.005);
  return r;
}

std::string RunCost::describe() const {
  std::ostringstream o;
  o.precision(3);
  o << "estimate: " << free_particles << " free + " << wall_particles << " wall particles, about "
    << gib(bytes()) << " of memory, " << settle_steps << " settling + " << rotation_steps << " rotation steps";
  return o.str();
}

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return 0;
}

void check_makes_a_scene(const Case& c) {
  const BedCounts n = bed_counts(c);
  if (n.small > 0 && n.large > 0) return;
  std::ostringstream o;
  o.precision(6);
  o << "this case gives " << n.small << " small and " << n.large << " large particles (tumbler.fill = " << c.fill
    << " of a sphere of tumbler.radius_m = " << c.radius << ", particles.small.d_mm = " << c.small.diameter * 1e3
    << ", particles.large.d_mm = " << c.large.diameter * 1e3 << ", volume shares " << c.small.volume_share << " / "
    << c.large.volume_share << "): a segregation run needs particles of both species; raise tumbler.fill or "
    << "tumbler.radius_m, or use smaller particles";
  throw CaseError(o.str());
}

void check_fits_memory(const RunCost& cost, double available) {
  if (available <= 0 || cost.bytes() <= available) return;
  std::string drivers;
  if (cost.particle_bytes >= cost.series_bytes && cost.particle_bytes >= cost.trajectory_bytes)
    drivers = "the particle count (tumbler.radius_m, tumbler.fill, particles.small.d_mm, particles.large.d_mm" +
              std::string(cost.wall_particles > 0 ? ", tumbler.wall_particle_d_mm" : "") + ")";
  else if (cost.trajectory_bytes >= cost.series_bytes)
    drivers = "tumbler.rpm (the averaged trajectories hold one turn, 60/rpm s, of samples)";
  else
    drivers = "run.duration_s / output.series_interval_s (the time series kept for the settled test)";
  std::ostringstream o;
  o.precision(3);
  o << "this case needs about " << gib(cost.bytes()) << " of memory (" << cost.free_particles << " free + "
    << cost.wall_particles << " wall particles: " << gib(cost.particle_bytes) << "; time series: " << gib(cost.series_bytes)
    << "; averaged trajectories: " << gib(cost.trajectory_bytes) << "), and this machine has " << gib(available)
    << " available; the largest part is driven by " << drivers;
  throw CaseError(o.str());
}

}  // namespace dem
