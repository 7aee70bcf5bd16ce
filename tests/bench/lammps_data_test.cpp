// The LAMMPS data-file reader of `tumbler bench` (dem/peers/lammps_data.hpp): the shared settled
// bed is read as LAMMPS wrote it. Speed is never asserted here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dem/peers/lammps_data.hpp"
#include "dem/peers/shared_scene.hpp"
#include "dem/tumbler/filling.hpp"

namespace {

const char* kData = R"(LAMMPS data file via write_data, version 29 Sep 2021, timestep = 51880

3 atoms
2 atom types

-0.036 0.036 xlo xhi
-0.036 0.036 ylo yhi
-0.036 0.036 zlo zhi

Atoms # sphere

7 2 0.004 1308 0.01 0.02 -0.03 0 0 0
2 1 0.002 1308 -0.001 0.002 -0.003 0 0 0
5 1 0.0021 1000 1e-3 2e-3 3e-3 0 0 0

Velocities

5 0.1 0.2 0.3 1 2 3
2 -0.1 0 0 0 0 -4
7 0 0 0.5 0 0 0
)";

TEST(LammpsData, ReadsAtomsAndVelocitiesInIdOrder) {
  std::istringstream in(kData);
  const auto bed = dem::read_lammps_data(in, "test.data");
  const auto& p = bed.particles;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(bed.small, 2u);
  EXPECT_EQ(bed.large, 1u);
  EXPECT_TRUE(bed.velocities);
  // id order 2, 5, 7
  EXPECT_EQ(p.species[0], dem::kSmall);
  EXPECT_EQ(p.species[1], dem::kSmall);
  EXPECT_EQ(p.species[2], dem::kLarge);
  EXPECT_DOUBLE_EQ(p.radius[0], 0.001);
  EXPECT_DOUBLE_EQ(p.radius[1], 0.00105);
  EXPECT_DOUBLE_EQ(p.x[1], 1e-3);
  EXPECT_DOUBLE_EQ(p.z[2], -0.03);
  EXPECT_DOUBLE_EQ(p.vx[0], -0.1);
  EXPECT_DOUBLE_EQ(p.wz[0], -4.0);
  EXPECT_DOUBLE_EQ(p.vz[1], 0.3);
  EXPECT_DOUBLE_EQ(p.wy[1], 2.0);
  EXPECT_DOUBLE_EQ(p.vz[2], 0.5);
  // mass from the file's density
  const double m = 1000.0 * std::numbers::pi / 6.0 * std::pow(0.0021, 3);
  EXPECT_NEAR(p.mass[1], m, 1e-15 * m);
}

TEST(LammpsData, WithoutVelocitiesTheBedIsAtRest) {
  std::string s = kData;
  s.erase(s.find("Velocities"));
  std::istringstream in(s);
  const auto bed = dem::read_lammps_data(in, "test.data");
  EXPECT_FALSE(bed.velocities);
  for (std::size_t i = 0; i < bed.particles.size(); ++i) EXPECT_EQ(bed.particles.vx[i], 0.0);
}

TEST(LammpsData, RejectsWhatItCannotRead) {
  auto bad = [](const std::string& text) {
    std::istringstream in(text);
    dem::read_lammps_data(in, "bad.data");
  };
  std::string s = kData;
  std::string wrong_style = s;
  wrong_style.replace(wrong_style.find("# sphere"), 8, "# atomic");
  EXPECT_THROW(bad(wrong_style), std::runtime_error);
  std::string wrong_type = s;
  wrong_type.replace(wrong_type.find("7 2 0.004"), 9, "7 3 0.004");
  EXPECT_THROW(bad(wrong_type), std::runtime_error);
  std::string short_atoms = s;
  short_atoms.replace(short_atoms.find("3 atoms"), 7, "4 atoms");
  EXPECT_THROW(bad(short_atoms), std::runtime_error);
  EXPECT_THROW(bad("title\n\n"), std::runtime_error);
  EXPECT_THROW(dem::read_lammps_data_file("/nonexistent/settled.data"), std::runtime_error);
}

TEST(LammpsData, TheSharedSettledBedIfPresent) {
  const std::string path = dem::default_bed_data(TUMBLER_SOURCE_DIR);
  std::ifstream probe(path);
  if (!probe) GTEST_SKIP() << "no shared bed at " << path;
  const auto bed = dem::read_lammps_data_file(path);
  EXPECT_EQ(bed.particles.size(), 4330u);
  EXPECT_EQ(bed.small, 3849u);
  EXPECT_EQ(bed.large, 481u);
  EXPECT_TRUE(bed.velocities);
  for (std::size_t i = 0; i < bed.particles.size(); ++i)
    EXPECT_LT(std::hypot(bed.particles.x[i], bed.particles.y[i], bed.particles.z[i]), 0.035);
}

}  // namespace
