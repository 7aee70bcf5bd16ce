#include "dem/peers/shared_scene.hpp"

namespace dem {

Case scaled_bench_case(int threads) {
  Case c;  // the defaults are the shared scaled scene; spelled out here for the reader
  c.name = "bench";
  c.radius = 0.035;
  c.fill = 0.30;
  c.rpm = 15.0;
  c.wall = WallKind::smooth;
  c.mu_wall = 0.7;
  c.density = 1308.0;
  c.mu = 0.7;
  c.small = {"small", 2e-3, 0.05, 0.5};
  c.large = {"large", 4e-3, 0.05, 0.5};
  c.contact.collision_time = 1e-4;
  c.contact.restitution = 0.87;
  c.contact.stiffness_ratio = 2.0 / 7.0;
  c.dt_ratio = 50.0;
  c.skin = 0.0;  // automatic: 0.1 d_small = 0.2 mm
  c.threads = threads;
  return c;
}

std::string default_bed_data(const std::string& repo_root) {
  return repo_root + "/bench/data/lammps/tumbler/settled_R0.035.data";
}

}  // namespace dem
