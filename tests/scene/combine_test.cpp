// Seeds combined with error bars: mean and standard error of known series.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dem/tumbler/case.hpp"
#include "dem/tumbler/combine.hpp"
#include "dem/io/run_file.hpp"

namespace {
std::string fake_run(const std::string& dir, std::uint64_t seed, double offset, double i_inf, double radius = 0.035,
                     const std::string& name = "combine") {
  dem::Case c;
  c.name = name;
  c.seed = seed;
  c.radius = radius;
  const std::string path = dir + "/run" + std::to_string(seed) + "_" + std::to_string(radius) + ".h5";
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
  const auto r = dem::combine_runs({a, b, c});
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
