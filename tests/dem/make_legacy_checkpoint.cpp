// Writes tests/dem/data/checkpoint_v1.bin (the scene after 3000 steps, saved by this build) and
// checkpoint_v1_after.bin (x, y, z, vx, vy, vz, wx, wy, wz after 3000 more steps). Built by hand
// against the libdem.a of commit 0483c58: g++ -std=c++20 -O2 -fopenmp -ffp-contract=off
//   -Idem/include -Itests/dem make_legacy_checkpoint.cpp libdem.a -lpng; run with tests/dem/data.
#include <fstream>
#include "legacy_scene.hpp"
#include "dem/engine/binary_io.hpp"
int main(int, char** argv) {
  auto sim = legacy::scene();
  sim.run(3000);
  { std::ofstream f(std::string(argv[1]) + "/checkpoint_v1.bin", std::ios::binary); sim.save(f); }
  sim.run(3000);
  std::ofstream f(std::string(argv[1]) + "/checkpoint_v1_after.bin", std::ios::binary);
  const auto& q = sim.particles();
  for (const auto* a : {&q.x, &q.y, &q.z, &q.vx, &q.vy, &q.vz, &q.wx, &q.wy, &q.wz}) dem::binary::put_vec(f, *a);
  return 0;
}
