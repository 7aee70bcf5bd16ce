// Every case file shipped in cases/ loads (the directory is scanned, so a new file is checked
// the day it lands), and the named scenes say what their comments claim.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "dem/tumbler/case.hpp"
#include "dem/tumbler/rough_wall.hpp"
#include "dem/tumbler/scene.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kCases = fs::path(TUMBLER_SOURCE_DIR) / "cases";

// Sweep files (docs/sweeps.md) live beside their base cases; tests/app expands them.
bool is_sweep_file(const fs::path& p) {
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("[sweep]", 0) == 0) return true;
  return false;
}

std::map<std::string, dem::Case> load_all() {
  std::map<std::string, dem::Case> out;
  for (const auto& e : fs::recursive_directory_iterator(kCases))
    if (e.path().extension() == ".toml" && !is_sweep_file(e.path()))
      out.emplace(fs::relative(e.path(), kCases).string(), dem::load_case(e.path().string()));
  return out;
}

TEST(ShippedCases, EveryCaseFileLoads) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(kCases)) {
    if (e.path().extension() != ".toml" || is_sweep_file(e.path())) continue;
    ++n;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(dem::load_case(e.path().string()));
  }
  EXPECT_GE(n, 14u);
}

TEST(ShippedCases, ScenesMatchTheirDescriptions) {
  const auto all = load_all();
  for (const char* name : {"scaled-smooth.toml", "scaled-rough.toml", "ci-smooth.toml",
                           "paper/smooth-f30.toml", "paper/rough1.5-f30.toml",
                           "paper/rough2-f30.toml"})
    ASSERT_TRUE(all.count(name)) << "missing " << name;

  const auto& s = all.at("scaled-smooth.toml");
  EXPECT_EQ(s.radius, 0.035);
  EXPECT_EQ(s.fill, 0.3);
  EXPECT_EQ(s.wall, dem::WallKind::smooth);
  EXPECT_EQ(s.contact.collision_time, 1e-4);
  EXPECT_EQ(s.dt_ratio, 50.0);
  const auto& r = all.at("scaled-rough.toml");
  EXPECT_EQ(r.wall, dem::WallKind::rough);
  EXPECT_EQ(r.wall_particle_diameter, 0.002);
  const auto& ci = all.at("ci-smooth.toml");
  EXPECT_EQ(ci.radius, 0.02);
  EXPECT_EQ(ci.contact.collision_time, 5e-4);
  EXPECT_EQ(ci.dt_ratio, 20.0);

  // The paper's scale: R = 7 cm, 15 rpm, the fill sweep 20-60 % for smooth, 1.5 mm and 2 mm
  // rough walls (paper Fig. 6).
  for (const char* wall : {"smooth", "rough1.5", "rough2"})
    for (int f : {20, 30, 40, 50, 60}) {
      const std::string name = std::string("paper/") + wall + "-f" + std::to_string(f) + ".toml";
      ASSERT_TRUE(all.count(name)) << "missing " << name;
      const auto& c = all.at(name);
      EXPECT_EQ(c.radius, 0.07) << name;
      EXPECT_EQ(c.rpm, 15.0) << name;
      EXPECT_EQ(c.fill, f / 100.0) << name;
      EXPECT_EQ(c.wall == dem::WallKind::rough, std::string(wall) != "smooth") << name;
      if (c.wall == dem::WallKind::rough) {
        EXPECT_EQ(c.wall_particle_diameter, std::string(wall) == "rough2" ? 0.002 : 0.0015) << name;
      }
    }
}

TEST(ShippedCases, NoRoughWallHasAHoleItsParticlesCouldPass) {
  // What build_scene refuses (tumbler.wall_particle_d_mm): checked here for every shipped rough
  // wall, at its own radius and for its own smallest particle.
  std::map<std::pair<double, double>, dem::RoughWallStats> seen;  // (R, d_w): one wall each
  for (const auto& [name, c] : load_all()) {
    if (c.wall != dem::WallKind::rough) continue;
    SCOPED_TRACE(name);
    const auto key = std::make_pair(c.radius, c.wall_particle_diameter);
    if (!seen.count(key)) seen.emplace(key, dem::rough_wall_stats(dem::make_rough_wall(c.radius, c.wall_particle_diameter)));
    const auto& st = seen.at(key);
    EXPECT_LT(st.largest_hole_radius, dem::kHoleMargin * dem::smallest_flowing_radius(c));
    EXPECT_NO_THROW(dem::refuse_leaky_wall(c, st));
  }
  EXPECT_GE(seen.size(), 3u);
}

}  // namespace
