// Seeds combined with error bars: mean and standard error of known series.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/tumbler/case.hpp"
#include "dem/tumbler/combine.hpp"
#include "dem/io/run_file.hpp"

namespace {
std::string fake_run(const std::string& dir, std::uint64_t seed, double offset, double i_inf, double radius = 0.035,
                     const std::string& name = "combine", void (*edit)(dem::Case&) = nullptr,
                     const std::string& tag = "") {
  dem::Case c;
  c.name = name;
  c.seed = seed;
  c.radius = radius;
  if (edit) edit(c);
  const std::string path = dir + "/run" + std::to_string(seed) + "_" + std::to_string(radius) + tag + ".h5";
  auto f = dem::RunFile::create(path, true, {{"case_toml", dem::to_toml(c)}});
  f.write_series({{"time", {0.0, 1.0, 2.0}}, {"segregation_index", {offset, offset - 0.1, offset - 0.2}}});
  f.set_attribute("I_inf", i_inf);
  f.finish();
  return path;
}
}  // namespace

TEST(Combine, MeanAndStandardErrorAcrossSeeds) {
  const auto dir = std::filesystem::temp_directory_path() / "tumbler_combine_test";
  std::filesystem::create_directories(dir);
  const auto a = fake_run(dir, 1, 0.0, -0.20), b = fake_run(dir, 2, 0.02, -0.24), c = fake_run(dir, 3, 0.04, -0.22);
  const auto r = dem::combine_runs({a, b, c});  // the valid set is accepted
  EXPECT_EQ(r.runs, 3u);
  EXPECT_NEAR(r.mean_index[2], -0.18, 1e-12);
  EXPECT_NEAR(r.standard_error[2], 0.02 / std::sqrt(3.0), 1e-12);  // sample sd 0.02 over √3
  EXPECT_NEAR(r.i_inf_mean, -0.22, 1e-12);
  EXPECT_NEAR(r.i_inf_error, 0.02 / std::sqrt(3.0), 1e-12);
  // A different case (another radius) is refused.
  const auto other = fake_run(dir, 4, 0.0, 0.0, 0.05);
  EXPECT_THROW(dem::combine_runs({a, other}), std::runtime_error);
  // Cases named per seed (as scripts/study.sh's are) are one scene.
  const auto named = fake_run(dir, 5, 0.0, -0.22, 0.035, "combine-s5");
  EXPECT_EQ(dem::combine_runs({a, named}).runs, 2u);
  std::filesystem::remove_all(dir);
}

namespace {
std::string refusal(const std::vector<std::string>& files) {
  try {
    dem::combine_runs(files);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

struct Dir {
  std::filesystem::path path = std::filesystem::temp_directory_path() / "tumbler_combine_refusals";
  Dir() {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~Dir() { std::filesystem::remove_all(path); }
};
}  // namespace

// One run given twice would count one sample as two and shrink the error bar.
TEST(Combine, RefusesTheSameFileTwiceAlsoUnderAnotherPath) {
  Dir dir;
  const auto a = fake_run(dir.path, 1, 0.0, -0.2), b = fake_run(dir.path, 2, 0.0, -0.2);
  EXPECT_EQ(dem::combine_runs({a, b}).runs, 2u);
  const std::string twice = refusal({a, b, a});
  EXPECT_NE(twice.find(a + " is the same file as " + a + ": give each run once"), std::string::npos) << twice;
  const std::string dotted = (dir.path / "." / std::filesystem::path(a).filename()).string();
  const std::string other = refusal({a, dotted});
  EXPECT_NE(other.find(dotted + " is the same file as " + a + " (another path to it)"), std::string::npos) << other;
  const auto link = dir.path / "link.h5";
  std::filesystem::create_symlink(a, link);
  EXPECT_NE(refusal({link.string(), a}).find("(another path to it)"), std::string::npos);
  std::filesystem::create_hard_link(b, dir.path / "hard.h5");
  EXPECT_NE(refusal({b, (dir.path / "hard.h5").string()}).find("is the same file as"), std::string::npos);
}

// Runs of different cases are refused naming the key and both values; what changes no physics
// (threads, skin, re-sorts, checkpoints, the output switches) may differ.
TEST(Combine, RefusesDifferentCasesNamingTheKey) {
  Dir dir;
  const auto a = fake_run(dir.path, 1, 0.0, -0.2);
  const auto rpm = fake_run(dir.path, 2, 0.0, -0.2, 0.035, "combine", [](dem::Case& c) { c.rpm = 20; });
  const std::string e = refusal({a, rpm});
  EXPECT_NE(e.find(rpm + " is a different case from " + a + ": tumbler.rpm = 20.0 in " + rpm + ", 15.0 in " + a),
            std::string::npos)
      << e;
  const auto rough = fake_run(dir.path, 3, 0.0, -0.2, 0.035, "combine", [](dem::Case& c) {
    c.wall = dem::WallKind::rough;
  });
  const std::string w = refusal({a, rough});
  EXPECT_NE(w.find("tumbler.wall = \"rough\" in " + rough), std::string::npos) << w;
  const auto cost = fake_run(dir.path, 4, 0.0, -0.2, 0.035, "combine", [](dem::Case& c) {
    c.threads = 2;
    c.skin = 3e-4;
    c.resort_every = 0;
    c.checkpoint_wall_seconds = 60;
    c.pictures = false;
    c.energy_budget = false;
  });
  EXPECT_EQ(dem::combine_runs({a, cost}).runs, 2u) << refusal({a, cost});
}

// Two runs of one seed are one trajectory (bit-identical whatever the threads), not two samples.
TEST(Combine, RefusesEqualSeeds) {
  Dir dir;
  const auto a = fake_run(dir.path, 7, 0.0, -0.2);
  const auto b = fake_run(dir.path, 8, 0.0, -0.2);
  const auto again = fake_run(dir.path, 7, 0.0, -0.2, 0.035, "combine-copy", [](dem::Case& c) { c.threads = 2; }, "-copy");
  EXPECT_EQ(dem::combine_runs({a, b}).runs, 2u);
  const std::string e = refusal({a, b, again});
  EXPECT_NE(e.find(again + " and " + a + " have the same run.seed = 7"), std::string::npos) << e;
}
