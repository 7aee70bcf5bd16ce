// A run killed by SIGKILL (no destructor, no flush on exit) leaves only `<path>.partial` with
// complete = 0, and reopen() continues it; a damaged `.partial` is refused with advice. Also
// checks the build provenance that every run file records.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "dem/io/provenance.hpp"
#include "dem/io/run_file.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

dem::Particles some_particles(int n) {
  dem::Particles p;
  for (int i = 0; i < n; ++i) p.add({1e-3 * i, 0.0, -0.01}, 1e-3, 1308.0, i % 2);
  return p;
}

TEST(RunFileCrash, SigkillLeavesAResumablePartialFile) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto f = dem::RunFile::create(path, false, {{"case_toml", std::string("x")}});
    const auto p = some_particles(1000);
    for (int k = 0; k < 4; ++k) f.write_snapshot(static_cast<std::uint64_t>(k), k, p);
    f.write_series({{"time", {0.0, 1.0, 2.0, 3.0}}, {"segregation_index", {0.0, -0.1, -0.2, -0.3}}});
    raise(SIGKILL);  // dies without unwinding: no destructor, no HDF5 close
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child did not die by SIGKILL";

  EXPECT_EQ(dir.entries(), std::set<std::string>{"run.h5.partial"});
  EXPECT_EQ(dem::read_attribute_int(path + ".partial", "complete"), 0);
  EXPECT_EQ(dem::read_series(path + ".partial", "segregation_index").size(), 4u);
  EXPECT_EQ(dem::list_snapshots(path + ".partial").size(), 4u);

  auto f = dem::RunFile::reopen(path, 1.5);
  EXPECT_EQ(f.snapshot_count(), 2u);
  f.finish();
  EXPECT_EQ(dem::read_attribute_int(path, "complete"), 1);
  EXPECT_EQ(dem::list_snapshots(path).size(), 2u);
}

TEST(RunFileCrash, DamagedPartialFileIsRefusedWithAdvice) {
  io_test::TempDir dir;
  const std::string path = dir.file("run.h5");
  std::ofstream(path + ".partial") << "not an HDF5 file";
  try {
    dem::RunFile::reopen(path, 0.0);
    FAIL() << "reopened a damaged file";
  } catch (const dem::RunFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".partial"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
}

TEST(Provenance, BuildInfoIsRecorded) {
  const auto& b = dem::build_info();
  EXPECT_FALSE(b.git_revision.empty());
  EXPECT_NE(b.git_revision, "unknown") << "built outside a git checkout?";
  EXPECT_FALSE(b.build_type.empty());
  EXPECT_FALSE(b.compiler.empty());
  EXPECT_NE(b.compiler_flags.find("-std=c++20"), std::string::npos) << b.compiler_flags;
}

}  // namespace
