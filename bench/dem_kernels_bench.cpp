// Kernel-level speed of the DEM (docs/performance.md): one contact-law evaluation, a cell-list
// pair search over the 4,330 particles of the shared settled bed, and one Simulation::step of
// the scaled smooth scene on 1 and 2 threads (items/s = particle-steps/s).
// Run: dem_kernels_bench --benchmark_min_time=0.5 (under the build lock on shared machines).
#include <benchmark/benchmark.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "bench/throughput.hpp"
#include "dem/peers/lammps_data.hpp"
#include "dem/peers/shared_scene.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/engine/cell_list.hpp"
#include "dem/engine/contact/law.hpp"
#include "dem/tumbler/scene.hpp"

namespace {

const dem::Particles& shared_bed() {
  static const dem::Particles bed =
      dem::read_lammps_data_file(dem::default_bed_data(TUMBLER_SOURCE_DIR)).particles;
  return bed;
}

void contact_law_evaluate(benchmark::State& state) {
  const dem::ContactLaw law(dem::ContactParameters{});
  const double m = 1308.0 * 3.14159265358979 / 6.0 * 8e-9 / 2.0;  // two 2 mm spheres
  dem::ContactLaw::Input in{{0.0, 0.0, 1.0}, 2e-6, {0.01, -0.02, -0.05}, m, 0.7};
  dem::Vec3 history{1e-7, 0.0, 0.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(in);
    const auto out = law.evaluate(in, history, 2e-6);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(contact_law_evaluate);

void cell_list_build(benchmark::State& state) {
  const dem::Particles& p = shared_bed();
  dem::CellList cells;
  std::vector<dem::Pair> pairs;
  for (auto _ : state) {
    cells.find_pairs(p, 2e-4, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
}
BENCHMARK(cell_list_build)->Unit(benchmark::kMicrosecond);

void simulation_step(benchmark::State& state) {
  dem::Case c;  // the defaults are the shared scaled scene (R = 3.5 cm, Δt_c = 1e-4 s, Δt = 2 µs)
  c.threads = static_cast<int>(state.range(0));
  dem::Simulation sim = dem::build_scene(c, shared_bed());
  dem::start_rotation(sim, c);
  sim.set_energy_tracking(state.range(1) != 0);
  sim.run(500);
  for (auto _ : state) sim.step();
  state.counters["threads"] = static_cast<double>(c.threads);
  state.counters["contacts"] = static_cast<double>(sim.contact_count());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sim.particles().size()));
}
BENCHMARK(simulation_step)->ArgsProduct({{1, 2}, {0, 1}})->ArgNames({"threads", "energy"})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
