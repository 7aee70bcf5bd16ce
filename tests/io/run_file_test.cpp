// The run's HDF5 file: complete only after finish(); a run that died leaves only `.partial`
// with complete = 0; no overwrite without force; reopen drops what came after the checkpoint;
// series are replaced in place; the XDMF sidecar points at datasets that exist.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "dem/io/run_file.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

dem::Particles three_particles() {
  dem::Particles p;
  p.add({0.01, 0.0, -0.02}, 2e-3, 1308.0, 1);
  p.add({-0.01, 0.005, -0.025}, 1e-3, 1308.0, 0);
  p.add_fixed({0.0, 0.0, -0.035}, 1e-3, {0.0, 0.1, 0.0});  // a rough-wall particle
  p.set_velocity(0, {0.1, -0.2, 0.3});
  p.set_spin(1, {1.0, 2.0, 3.0});
  return p;
}

dem::Attributes attrs() {
  return {{"case_toml", std::string("[case]\nname = \"x\"\n")},
          {"dt_s", 2e-6},
          {"particles", std::int64_t{3}}};
}

TEST(RunFile, FinishProducesACompleteFileWithSeriesSnapshotsAndSidecar) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    auto f = dem::RunFile::create(path, false, attrs());
    EXPECT_TRUE(fs::exists(path + ".partial"));
    EXPECT_FALSE(fs::exists(path));
    const auto p = three_particles();
    f.write_snapshot(0, 0.0, p);
    f.write_snapshot(500, 1.0, p, dem::free_particles_only());
    f.write_profile(1.0, {-0.01, 0.0, 0.01}, {0.2, 0.5, 0.8}, {0.8, 0.5, 0.2});
    f.write_series({{"time", {0.0, 0.5, 1.0}}, {"segregation_index", {0.0, -0.01, -0.02}}});
    f.set_attribute("asymptotic_I", -0.02);
    f.finish();
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_EQ(dem::read_attribute_int(path, "complete"), 1);
  EXPECT_EQ(dem::read_attribute_string(path, "case_toml"), "[case]\nname = \"x\"\n");
  EXPECT_EQ(dem::read_attribute_double(path, "dt_s"), 2e-6);
  EXPECT_EQ(dem::read_attribute_double(path, "particles"), 3.0);
  EXPECT_EQ(dem::read_attribute_double(path, "asymptotic_I"), -0.02);
  EXPECT_EQ(dem::read_series(path, "time"), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(dem::read_series(path, "segregation_index"), (std::vector<double>{0.0, -0.01, -0.02}));
  EXPECT_EQ(dem::read_dataset(path, "/profiles/000000/c_small"),
            (std::vector<double>{0.2, 0.5, 0.8}));

  const auto snaps = dem::list_snapshots(path);
  ASSERT_EQ(snaps.size(), 2u);
  EXPECT_EQ(snaps[0].group, "/snapshots/000000");
  EXPECT_EQ(snaps[0].particles, 3u);
  EXPECT_EQ(snaps[1].step, 500u);
  EXPECT_EQ(snaps[1].time, 1.0);
  EXPECT_EQ(snaps[1].particles, 2u) << "the fixed wall particle was not skipped";
  EXPECT_EQ(dem::read_dataset(path, "/snapshots/000000/vz"), (std::vector<double>{0.3, 0.0, 0.0}));
  EXPECT_EQ(dem::read_dataset(path, "/snapshots/000000/wy"), (std::vector<double>{0.0, 2.0, 0.0}));
  EXPECT_EQ(dem::read_int_dataset(path, "/snapshots/000000/species"),
            (std::vector<std::int32_t>{1, 0, -1}));
  EXPECT_EQ(dem::read_dataset(path, "/snapshots/000001/radius"), (std::vector<double>{2e-3, 1e-3}));

  // The sidecar: one grid per snapshot, each data item a dataset of the stated length.
  const std::string xmf = dem::xdmf_path(path);
  EXPECT_EQ(xmf, dir.file("run.xmf"));
  std::ifstream in(xmf);
  ASSERT_TRUE(in) << "no XDMF sidecar";
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::regex grid("<Grid Name=\"\\d{6}\" GridType=\"Uniform\">");
  EXPECT_EQ(std::distance(std::sregex_iterator(s.begin(), s.end(), grid), std::sregex_iterator()), 2);
  EXPECT_NE(s.find("TopologyType=\"Polyvertex\" NumberOfElements=\"2\""), std::string::npos);
  EXPECT_NE(s.find("<Time Value=\"1\"/>"), std::string::npos);
  const std::regex item("Dimensions=\"(\\d+)\"[^>]*Format=\"HDF\">run\\.h5:(/[^<]+)</DataItem>");
  int items = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), item); it != std::sregex_iterator(); ++it) {
    ++items;
    const std::string dataset = (*it)[2];
    const std::size_t n = std::stoul((*it)[1]);
    if (dataset.ends_with("species"))
      EXPECT_EQ(dem::read_int_dataset(path, dataset).size(), n) << dataset;
    else
      EXPECT_EQ(dem::read_dataset(path, dataset).size(), n) << dataset;
  }
  EXPECT_EQ(items, 2 * 12) << "x y z radius species index + 3 velocity + 3 spin per snapshot";
}

TEST(RunFile, RunThatDiesLeavesOnlyAnIncompletePartialFile) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    auto f = dem::RunFile::create(path, false, attrs());
    f.write_snapshot(0, 0.0, three_particles());
    f.write_series({{"time", {0.0}}, {"segregation_index", {0.0}}});
  }  // destroyed without finish(): the run died
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dem::xdmf_path(path)));
  EXPECT_EQ(dir.entries(), std::set<std::string>{"run.h5.partial"});
  EXPECT_EQ(dem::read_attribute_int(path + ".partial", "complete"), 0);
  EXPECT_EQ(dem::read_series(path + ".partial", "time"), std::vector<double>{0.0});
}

TEST(RunFile, CreateRefusesToOverwriteWithoutForce) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  dem::RunFile::create(path, false, attrs()).finish();
  try {
    dem::RunFile::create(path, false, attrs());
    FAIL() << "overwrote " << path;
  } catch (const dem::RunFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  }
  EXPECT_EQ(dem::read_attribute_int(path, "complete"), 1) << "the old run was touched";
  // With force the old run is removed at once, so a forced run that dies leaves no stale file.
  { auto f = dem::RunFile::create(path, true, {{"generation", std::int64_t{2}}}); }
  EXPECT_EQ(dir.entries(), std::set<std::string>{"run.h5.partial"});
  EXPECT_EQ(dem::read_attribute_int(path + ".partial", "generation"), 2);
}

TEST(RunFile, CreateRefusesToStartOverAnUnfinishedRunWithoutForce) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  { auto f = dem::RunFile::create(path, false, attrs()); }
  try {
    dem::RunFile::create(path, false, attrs());
    FAIL() << "replaced an unfinished run";
  } catch (const dem::RunFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ".partial"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--resume"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  }
}

TEST(RunFile, ReopenDropsSnapshotsAndProfilesAfterTheResumeTime) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  const auto p = three_particles();
  {
    auto f = dem::RunFile::create(path, false, attrs());
    for (int k = 1; k <= 3; ++k) {
      f.write_snapshot(static_cast<std::uint64_t>(k) * 100, k, p);
      f.write_profile(k, {0.0}, {0.5}, {0.5});
    }
  }  // killed after t = 3; last checkpoint at t = 2
  {
    auto f = dem::RunFile::reopen(path, 2.0);
    EXPECT_EQ(f.snapshot_count(), 2u);
    EXPECT_EQ(f.profile_count(), 2u);
    f.write_snapshot(250, 2.5, p);
    f.write_profile(2.5, {0.0}, {0.4}, {0.6});
    f.finish();
  }
  const auto snaps = dem::list_snapshots(path);
  ASSERT_EQ(snaps.size(), 3u);
  EXPECT_EQ(snaps[0].time, 1.0);
  EXPECT_EQ(snaps[1].time, 2.0);
  EXPECT_EQ(snaps[2].time, 2.5);
  EXPECT_EQ(snaps[2].group, "/snapshots/000002");
  EXPECT_EQ(dem::read_dataset(path, "/profiles/000002/c_small"), std::vector<double>{0.4});
  EXPECT_EQ(dem::read_attribute_int(path, "complete"), 1);
}

TEST(RunFile, ReopenNeedsAPartialFile) {
  io_test::TempDir dir;
  EXPECT_THROW(dem::RunFile::reopen(dir.file("none.h5"), 1.0), dem::RunFileError);
}

TEST(RunFile, SeriesAreReplacedInPlaceWithoutGrowingTheFile) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  auto f = dem::RunFile::create(path, false, attrs());
  std::vector<double> t(2000), i(2000);
  f.write_series({{"time", t}, {"segregation_index", i}});
  f.flush();
  const auto size_after_first = fs::file_size(path + ".partial");
  for (int k = 0; k < 50; ++k) {
    for (std::size_t n = 0; n < t.size(); ++n) t[n] = k + 1e-3 * static_cast<double>(n);
    f.write_series({{"time", t}, {"segregation_index", i}});
  }
  f.write_series({{"time", {1.0, 2.0}}, {"segregation_index", {0.1, 0.2}}});  // shorter: resized
  f.finish();
  EXPECT_LT(fs::file_size(path), size_after_first + 64 * 1024) << "series rewrites grew the file";
  EXPECT_EQ(dem::read_series(path, "time"), (std::vector<double>{1.0, 2.0}));
}

TEST(RunFile, SeriesAndTablesAreChecked) {
  io_test::TempDir dir;
  auto f = dem::RunFile::create(dir.file("run.h5"), false, attrs());
  EXPECT_THROW(f.write_series({{"time", {0.0}}}), dem::RunFileError);  // no segregation_index
  EXPECT_THROW(f.write_series({{"time", {0.0, 1.0}}, {"segregation_index", {0.0}}}),
               dem::RunFileError);
  EXPECT_THROW(f.write_profile(0.0, {0.0, 1.0}, {0.5}, {0.5, 0.5}), dem::RunFileError);
  EXPECT_THROW(f.write_table("snapshots", {{"a", {1.0}}}), dem::RunFileError);
  f.write_table("drift", {{"x", {0.0, 0.01}}, {"mu_small", {1e-4, 2e-4}}});
  f.finish();
  EXPECT_EQ(dem::read_dataset(dir.file("run.h5"), "/drift/mu_small"),
            (std::vector<double>{1e-4, 2e-4}));
  EXPECT_THROW(f.write_snapshot(0, 0.0, three_particles()), dem::RunFileError);
  EXPECT_THROW(dem::RunFile::create(dir.file("x.h5"), false, {{"complete", 1.0}}),
               dem::RunFileError);
}

}  // namespace
