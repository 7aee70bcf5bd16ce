// `tumbler bench --save-bed` / `--bed` (bench/throughput.hpp): a settled bed saved by one bench run
// starts the next one with the same particles, so the cost-against-N series can settle its large
// beds once and measure them later (scripts/bench-scaling.sh).
#include <gtest/gtest.h>

#include <sstream>

#include "../io/temp_dir.hpp"
#include "bench/throughput.hpp"
#include "dem/peers/lammps_data.hpp"
#include "dem/peers/shared_scene.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/tumbler/scene.hpp"

namespace {

dem::BenchOptions small_loose_bed() {
  dem::BenchOptions o;
  o.scene = "loose";
  o.radius = 0.022;
  o.settle = 0.02;
  o.collision_time = 2e-4;
  o.dt_ratio = 10;
  o.warmup = 0;
  o.steps = 20;
  o.repeat = 1;
  o.analysis_every = 0;
  return o;
}

TEST(BenchBed, SavedBedStartsTheNextBenchWithTheSameParticles) {
  io_test::TempDir dir;
  std::ostringstream log;
  dem::BenchOptions o = small_loose_bed();
  o.bed_out = dir.file("bed.txt");
  const dem::BenchResult saved = dem::run_bench(o, log);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"bed.txt"}) << "a temporary file was left behind";

  const dem::Particles bed = dem::read_bed_file(o.bed_out, dem::Case{}.density);
  EXPECT_EQ(bed.size(), saved.particles);

  dem::BenchOptions again = small_loose_bed();
  again.bed_in = o.bed_out;
  const dem::BenchResult reread = dem::run_bench(again, log);
  EXPECT_EQ(reread.particles, saved.particles);
  EXPECT_NE(reread.description.find("read from " + o.bed_out), std::string::npos) << reread.description;
  EXPECT_NE(reread.description.find("tc = 0.0002 s, dt = tc/10"), std::string::npos) << reread.description;
}

TEST(BenchBed, BedOnlyForTheLooseScene) {
  dem::BenchOptions o;
  o.scene = "scaled-smooth";
  o.bed_in = "bed.txt";
  std::ostringstream log;
  EXPECT_THROW(dem::run_bench(o, log), std::invalid_argument);
}

}  // namespace
