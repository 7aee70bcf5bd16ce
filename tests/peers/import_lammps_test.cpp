// `tumbler import-lammps` (dem/peers/import_lammps.hpp) gives the run driver's analysis: our own
// engine's trajectory, written as LAMMPS frames and imported, reads as `tumbler run` of the same
// bed reads it (series, drift tables, snapshots, profiles), up to the order of summation (the
// run sums in its sorted slot order, the import in id order). And the import's refusals: a
// missing sample, a first frame that is not step 0, a dump of another case, an existing output.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "../io/temp_dir.hpp"
#include "dem/io/run_file.hpp"
#include "dem/peers/frame_series.hpp"
#include "dem/peers/import_lammps.hpp"
#include "dem/peers/lammps_dump.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/tumbler/run.hpp"
#include "dem/tumbler/scene.hpp"

namespace {

const std::string kCase = std::string(TUMBLER_SOURCE_DIR) + "/cases/ci-smooth.toml";

std::string message_of(const dem::ImportLammpsOptions& o) {
  std::ostringstream log;
  try {
    dem::import_lammps(o, log);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no refusal";
}

dem::ImportLammpsOptions options(const std::string& dump, const std::string& out) {
  dem::ImportLammpsOptions o;
  o.dumps = {dump};
  o.case_path = kCase;
  o.output = out;
  o.pictures = false;
  o.progress = false;
  return o;
}

TEST(ImportLammps, OurOwnTrajectoryImportedReadsAsOurRun) {
  io_test::TempDir dir;
  std::ostringstream log;
  const double seconds = 2.5;  // passes take about 1.5 s at R = 2 cm: a few enter the early window
  // A settled bed, from the run driver (as export-lammps takes it).
  dem::RunOptions settle;
  settle.case_path = kCase;
  settle.overrides = {"run.duration_s=2.5e-05"};
  settle.output = dir.file("settle.h5");
  settle.bed_out = dir.file("bed.txt");
  settle.pictures = settle.progress = false;
  dem::run_case(settle, log);
  // Our run from it.
  dem::RunOptions run = settle;
  run.overrides = {"run.duration_s=" + std::to_string(seconds)};
  run.output = dir.file("ours.h5");
  run.bed_out.clear();
  run.bed_in = dir.file("bed.txt");
  dem::run_case(run, log);
  // The same trajectory, stepped here and written as the deck's frames.
  const dem::Case c = dem::load_case(kCase);
  dem::Simulation sim = dem::build_scene(c, dem::read_bed_file(dir.file("bed.txt"), c.density));
  dem::start_rotation(sim, c);
  sim.set_energy_tracking(c.energy_budget);
  const std::uint64_t stride = dem::sample_steps(c).stride(), total = std::llround(seconds / c.dt());
  {
    std::ofstream dump(dir.file("frames.dump"));
    for (std::uint64_t k = 0; k <= total; k += stride) {
      if (k > 0) sim.run(stride);
      dem::write_lammps_dump_frame(dump, static_cast<long long>(k), static_cast<double>(k) * c.dt(), sim.particles_by_id(), 0.03);
    }
  }
  const dem::ImportLammpsResult r = dem::import_lammps(options(dir.file("frames.dump"), dir.file("lmp.h5")), log);
  EXPECT_EQ(r.skipped, 0u);
  const std::string a = dir.file("ours.h5"), b = dir.file("lmp.h5");
  ASSERT_EQ(dem::read_series(a, "time"), dem::read_series(b, "time"));
  for (const char* name : {"segregation_index", "angle_of_repose_deg", "flowing_layer_m", "surface_speed_m_s",
                           "core_segregation", "radial_segregation", "wall_corotation", "bed_corotation"}) {
    const auto x = dem::read_series(a, name), y = dem::read_series(b, name);
    ASSERT_EQ(x.size(), y.size()) << name;
    double worst = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (std::isfinite(x[k]) || std::isfinite(y[k])) worst = std::max(worst, std::fabs(x[k] - y[k]) / (1e-6 + std::fabs(x[k])));
    EXPECT_LT(worst, 1e-6) << name;
  }
  // The engine's largest overlap is over its contacts, ours over the frame's geometry: the same.
  const auto ox = dem::read_series(a, "max_overlap"), oy = dem::read_series(b, "max_overlap");
  for (std::size_t k = 0; k < ox.size(); ++k) EXPECT_NEAR(ox[k], oy[k], 1e-3 * ox[k] + 1e-12) << k;
  EXPECT_TRUE(std::isnan(dem::read_series(b, "wall_work_J").back())) << "not carried: NaN, not 0";
  // Kinetic + potential only: ours adds the springs' stored energy, a few per cent of the change.
  const auto ex = dem::read_series(a, "mechanical_energy_change_J"), ey = dem::read_series(b, "mechanical_energy_change_J");
  EXPECT_NEAR(ex.back(), ey.back(), 0.2 * std::fabs(ex.back()));
  for (const char* passes : {"drift_early_passes", "drift_late_passes"})
    EXPECT_EQ(dem::read_attribute_int(a, passes), dem::read_attribute_int(b, passes)) << passes;
  for (const std::string group : {"/drift"}) {  // (2.5 s leave the early table's bins under 5 passes)
    const auto x = dem::read_dataset(a, group + "/mean_dx_small_m"), y = dem::read_dataset(b, group + "/mean_dx_small_m");
    ASSERT_EQ(x.size(), y.size()) << group;
    EXPECT_FALSE(x.empty()) << group;
    for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], y[k], 1e-9) << group << " row " << k;
  }
  EXPECT_EQ(dem::list_snapshots(a).size(), dem::list_snapshots(b).size());
  EXPECT_EQ(dem::read_attribute_double(a, "achieved_fill"), dem::read_attribute_double(b, "achieved_fill"));
  EXPECT_EQ(dem::read_attribute_string(b, "source"), "LAMMPS");
  EXPECT_EQ(dem::read_attribute_int(b, "complete"), 1);
}

// Frames of one loose bed at the given steps (no dynamics: only the reading is tested).
std::string frames(const io_test::TempDir& dir, const std::string& name, std::initializer_list<long long> steps,
                   double scale = 1.0) {
  dem::Case c = dem::load_case(kCase);
  dem::Particles p = dem::fill_loose_bed(c, 1);
  for (double& r : p.radius) r *= scale;
  std::ofstream out(dir.file(name));
  for (const long long s : steps) dem::write_lammps_dump_frame(out, s, static_cast<double>(s) * c.dt(), p, 0.03);
  return dir.file(name);
}

TEST(ImportLammps, RefusesGapsAWrongStartAnotherCaseAndAnExistingOutput) {
  io_test::TempDir dir;
  std::ostringstream log;
  // Every 200 steps (5 ms) is needed; 400 misses the tracker's.
  const std::string gap = message_of(options(frames(dir, "gap.dump", {0, 400}), dir.file("a.h5")));
  EXPECT_NE(gap.find("no frame at step 200 (t = 0.005 s), where the analysis samples"), std::string::npos) << gap;
  const std::string late = message_of(options(frames(dir, "late.dump", {200, 400}), dir.file("b.h5")));
  EXPECT_NE(late.find("the first frame is step 200"), std::string::npos) << late;
  const std::string other = message_of(options(frames(dir, "other.dump", {0, 200}, 1.5), dir.file("c.h5")));
  EXPECT_NE(other.find("in neither species' range of ci-smooth"), std::string::npos) << other;
  // A repeated step (a continued run's first frame) is skipped; off-grid frames are skipped; the
  // last frame, off the grid, is the final state.
  const auto ok = options(frames(dir, "ok.dump", {0, 100, 200, 200, 300}), dir.file("ok.h5"));
  const dem::ImportLammpsResult r = dem::import_lammps(ok, log);
  EXPECT_EQ(r.repeated, 1u);
  EXPECT_EQ(r.used, 3u);  // 0, 200, and 300 as the end
  EXPECT_EQ(dem::read_series(dir.file("ok.h5"), "time").back(), 300 * 2.5e-5);
  const std::string again = message_of(ok);
  EXPECT_NE(again.find("exists; refusing to overwrite it (use --force"), std::string::npos) << again;
  auto forced = ok;
  forced.force = true;
  EXPECT_NO_THROW(dem::import_lammps(forced, log));
}

}  // namespace
