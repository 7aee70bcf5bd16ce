// Case files: a valid file loads with the documented defaults; each of many distinct mistakes is
// refused with a message naming the key (full dotted path), the value and the allowed range,
// and loading writes nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "case_text.hpp"
#include "dem/tumbler/case.hpp"
#include "temp_dir.hpp"

namespace {

using io_test::kValidCase;
using io_test::with;

TEST(CaseFile, ValidFileLoadsInSIUnitsWithDefaults) {
  const dem::Case c = dem::parse_case(kValidCase);
  EXPECT_EQ(c.name, "test-scene");
  EXPECT_EQ(c.radius, 0.035);
  EXPECT_EQ(c.fill, 0.3);
  EXPECT_EQ(c.rpm, 15.0);
  EXPECT_EQ(c.wall, dem::WallKind::smooth);
  EXPECT_EQ(c.small.diameter, 0.002);  // d_mm = 2 is exactly the double 0.002
  EXPECT_EQ(c.large.diameter, 0.004);
  EXPECT_EQ(c.small.name, "small");
  EXPECT_EQ(c.large.name, "large");
  EXPECT_EQ(c.contact.collision_time, 1e-4);
  EXPECT_EQ(c.dt_ratio, 50.0);
  EXPECT_DOUBLE_EQ(c.dt(), 2e-6);
  EXPECT_EQ(c.seed, 7u);
  // Optional keys take their documented defaults.
  EXPECT_EQ(c.packing_fraction, 0.6);
  EXPECT_EQ(c.contact.stiffness_ratio, 2.0 / 7.0);
  EXPECT_EQ(c.contact.tangential, dem::TangentialModel::cundall_strack);
  EXPECT_FALSE(c.contact.clamp_attraction);
  EXPECT_EQ(c.skin, 0.0);
  EXPECT_EQ(c.resort_every, 2000u);
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.checkpoint_wall_seconds, 300.0);
  EXPECT_TRUE(c.pictures);
}

TEST(CaseFile, RoughWallReadsItsParticleDiameter) {
  const dem::Case c = dem::parse_case(
      with("wall = \"smooth\"", "wall = \"rough\"\nwall_particle_d_mm = 1.5"));
  EXPECT_EQ(c.wall, dem::WallKind::rough);
  EXPECT_EQ(c.wall_particle_diameter, 0.0015);
  EXPECT_EQ(c.wall_lattice, dem::RoughLattice::rings);  // the default: no handedness
  const dem::Case f = dem::parse_case(
      with("wall = \"smooth\"", "wall = \"rough\"\nwall_particle_d_mm = 2\nwall_lattice = \"fibonacci\""));
  EXPECT_EQ(f.wall_lattice, dem::RoughLattice::fibonacci);
  EXPECT_NE(dem::to_toml(f).find("wall_lattice = \"fibonacci\""), std::string::npos);
  EXPECT_EQ(dem::parse_case(dem::to_toml(f)).wall_lattice, dem::RoughLattice::fibonacci);
}

struct BadCase {
  const char* what;
  std::string text;
  std::vector<std::string> must_mention;  // key, value, range
};

std::vector<BadCase> bad_cases() {
  const std::string rough = "wall = \"rough\"";
  return {
      {"unknown key", with("rpm = 15", "rpm = 15\ncolour = \"red\""),
       {"tumbler.colour", "\"red\"", "unknown key", "radius_m"}},
      {"unknown table", std::string(kValidCase) + "\n[extra]\nx = 1\n", {"extra", "unknown key"}},
      {"misspelt key", with("radius_m = 0.035", "radius = 0.035"),
       {"tumbler.radius = 0.035", "unknown key"}},
      {"missing key", with("rpm = 15\n", ""), {"tumbler.rpm", "missing", "(0, 60]"}},
      {"missing table", with("[contact]\ncollision_time_s = 1e-4\nrestitution = 0.87\ndt_ratio = 50\n", ""),
       {"contact.collision_time_s", "missing", "[1e-06, 0.01]"}},
      {"wrong type: string for a number", with("fill = 0.3", "fill = \"half\""),
       {"tumbler.fill = \"half\"", "wrong type", "(0, 0.95]"}},
      {"fill above range", with("fill = 0.3", "fill = 1.3"),
       {"tumbler.fill = 1.3", "must be in (0, 0.95]"}},
      {"fill zero", with("fill = 0.3", "fill = 0"), {"tumbler.fill = 0", "(0, 0.95]"}},
      {"fill not a number", with("fill = 0.3", "fill = nan"), {"tumbler.fill = nan", "(0, 0.95]"}},
      {"radius out of range", with("radius_m = 0.035", "radius_m = 5"),
       {"tumbler.radius_m = 5", "[0.005, 1]"}},
      {"rpm negative", with("rpm = 15", "rpm = -3"), {"tumbler.rpm = -3", "(0, 60]"}},
      {"restitution above 1", with("restitution = 0.87", "restitution = 1.5"),
       {"contact.restitution = 1.5", "(0, 1]"}},
      {"dt_ratio too small", with("dt_ratio = 50", "dt_ratio = 2"),
       {"contact.dt_ratio = 2", "[5, 10000]"}},
      {"collision time too long", with("collision_time_s = 1e-4", "collision_time_s = 1"),
       {"contact.collision_time_s = 1", "[1e-06, 0.01]"}},
      {"unknown tangential model", with("dt_ratio = 50", "dt_ratio = 50\ntangential = \"sign\""),
       {"contact.tangential = \"sign\"", "\"cundall-strack\", \"literal-sign\""}},
      {"negative re-sort interval", with("dt_ratio = 50", "dt_ratio = 50\nresort_every = -5"),
       {"contact.resort_every = -5", "[0, 1000000000]"}},
      {"threads zero", with("seed = 7", "seed = 7\nthreads = 0"), {"run.threads = 0", "[1, 256]"}},
      {"threads not an integer", with("seed = 7", "seed = 7\nthreads = 2.5"),
       {"run.threads = 2.5", "wrong type", "integer"}},
      {"seed negative", with("seed = 7", "seed = -1"), {"run.seed = -1", "[0, "}},
      {"shares not summing to 1",
       with("d_mm = 4\npolydispersity = 0.05\nvolume_share = 0.5",
            "d_mm = 4\npolydispersity = 0.05\nvolume_share = 0.6"),
       {"particles.small.volume_share + particles.large.volume_share", "0.5 + 0.6", "1.1",
        "within 1e-9"}},
      {"small not smaller than large", with("d_mm = 2", "d_mm = 5"),
       {"particles.small.d_mm = 5", "less than particles.large.d_mm = 4"}},
      {"polydispersity too large",
       with("d_mm = 4\npolydispersity = 0.05", "d_mm = 4\npolydispersity = 0.7"),
       {"particles.large.polydispersity = 0.7", "[0, 0.5)"}},
      {"large particle too big for the tumbler",
       with("d_mm = 4", "d_mm = 8", with("radius_m = 0.035", "radius_m = 0.02")),
       {"particles.large.d_mm = 8", "tumbler.radius_m / 4 = 5 mm"}},
      {"rough wall without d_w", with("wall = \"smooth\"", rough),
       {"tumbler.wall_particle_d_mm", "missing", "[0.1, 10]"}},
      {"smooth wall with d_w", with("wall = \"smooth\"", "wall = \"smooth\"\nwall_particle_d_mm = 2"),
       {"tumbler.wall_particle_d_mm = 2", "not allowed for wall = \"smooth\""}},
      {"unknown wall lattice", with("wall = \"smooth\"", "wall = \"rough\"\nwall_particle_d_mm = 2\nwall_lattice = \"spiral\""),
       {"tumbler.wall_lattice = \"spiral\"", "\"rings\", \"fibonacci\""}},
      {"smooth wall with a lattice", with("wall = \"smooth\"", "wall = \"smooth\"\nwall_lattice = \"rings\""),
       {"tumbler.wall_lattice = \"rings\"", "not allowed for wall = \"smooth\""}},
      {"unknown wall", with("wall = \"smooth\"", "wall = \"bumpy\""),
       {"tumbler.wall = \"bumpy\"", "\"smooth\", \"rough\""}},
      {"negative interval", with("series_interval_s = 0.01", "series_interval_s = -1"),
       {"output.series_interval_s = -1", "(0, 1e+06]"}},
      {"interval shorter than the time step",
       with("series_interval_s = 0.01", "series_interval_s = 1e-7"),
       {"output.series_interval_s = 1e-07", "time step", "2e-06"}},
      {"boolean given as a string", with("snapshot_interval_s = 5", "snapshot_interval_s = 5\npictures = \"yes\""),
       {"output.pictures = \"yes\"", "true or false"}},
      {"bad case name", with("name = \"test-scene\"", "name = \"my scene\""),
       {"case.name = \"my scene\"", "A-Z a-z 0-9"}},
      {"density zero", with("density = 1308", "density = 0"), {"particles.density = 0", "[100, 20000]"}},
      {"table given as a value", with("[case]\nname = \"test-scene\"", "case = 3"),
       {"case = 3", "expected a table"}},
      {"TOML syntax error", with("fill = 0.3", "fill = = 0.3"), {"bad.toml:7", "TOML syntax error"}},
  };
}

TEST(CaseFile, EveryMistakeIsRefusedNamingKeyValueAndRangeAndNothingIsWritten) {
  const auto cases = bad_cases();
  ASSERT_GE(cases.size(), 15u);
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.what);
    io_test::TempDir dir;
    const std::string path = dir.write("bad.toml", bad.text);
    try {
      dem::load_case(path);
      ADD_FAILURE() << "accepted: " << bad.what;
    } catch (const dem::CaseError& e) {
      const std::string msg = e.what();
      for (const auto& part : bad.must_mention)
        EXPECT_NE(msg.find(part), std::string::npos) << "message lacks '" << part << "':\n" << msg;
      EXPECT_NE(msg.find(path), std::string::npos) << "message lacks the file name:\n" << msg;
    }
    EXPECT_EQ(dir.entries(), std::set<std::string>{"bad.toml"}) << "loading wrote a file";
  }
}

TEST(CaseFile, ErrorsCarryTheLineOfTheOffendingKey) {
  try {
    dem::parse_case(with("fill = 0.3", "fill = 1.3"), "scene.toml");
    FAIL() << "accepted fill = 1.3";
  } catch (const dem::CaseError& e) {
    EXPECT_EQ(std::string(e.what()), "scene.toml:7: tumbler.fill = 1.3: must be in (0, 0.95]");
  }
}

TEST(CaseFile, AllMistakesOfOneFileAreReportedTogether) {
  const std::string text = with("rpm = 15", "rpm = 0", with("fill = 0.3", "fill = 2"));
  try {
    dem::parse_case(text);
    FAIL() << "accepted";
  } catch (const dem::CaseError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tumbler.fill = 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("tumbler.rpm = 0"), std::string::npos) << msg;
  }
}

TEST(CaseFile, MissingFileIsACaseErrorNamingThePath) {
  io_test::TempDir dir;
  const std::string path = dir.file("absent.toml");
  try {
    dem::load_case(path);
    FAIL() << "loaded a missing file";
  } catch (const dem::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(CaseFile, IntegersAreAcceptedForRealValuedKeysButNotViceVersa) {
  EXPECT_EQ(dem::parse_case(with("radius_m = 0.035", "radius_m = 1")).radius, 1.0);
  EXPECT_THROW(dem::parse_case(with("seed = 7", "seed = 7.0")), dem::CaseError);
}

}  // namespace

namespace {
dem::Case load_with(const std::vector<std::string>& overrides) {
  io_test::TempDir dir;
  return dem::load_case(dir.write("scene.toml", kValidCase), overrides);
}
std::string error_with(const std::vector<std::string>& overrides) {
  try {
    load_with(overrides);
  } catch (const dem::CaseError& e) {
    return e.what();
  }
  return "accepted";
}
}  // namespace

TEST(CaseOverrides, SetReplacesKeysAndTheResolvedCaseRecordsThem) {
  const dem::Case c = load_with({"run.seed=2", "tumbler.fill=0.4", "tumbler.wall=rough",
                                 "tumbler.wall_particle_d_mm=2", "run.threads=2"});
  EXPECT_EQ(c.seed, 2u);
  EXPECT_EQ(c.fill, 0.4);
  EXPECT_EQ(c.wall, dem::WallKind::rough);
  EXPECT_EQ(c.wall_particle_diameter, 0.002);
  EXPECT_EQ(c.threads, 2);
  const dem::Case back = dem::parse_case(dem::to_toml(c));
  EXPECT_TRUE(dem::same_case(back, c));
  // The last of two assignments of one key wins, as on a command line.
  EXPECT_EQ(load_with({"run.seed=3", "run.seed=4"}).seed, 4u);
}

TEST(CaseOverrides, ABadSetIsRefusedNamingItAsAKeyOfTheFileWouldBe) {
  EXPECT_EQ(error_with({"tumbler.fill=1.5"}), "--set tumbler.fill=1.5: tumbler.fill = 1.5: must be in (0, 0.95]");
  EXPECT_NE(error_with({"tumbler.colour=3"}).find("tumbler.colour"), std::string::npos);
  EXPECT_NE(error_with({"fill=0.4"}).find("names no section"), std::string::npos);
  EXPECT_NE(error_with({"tumbler.fill"}).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(error_with({"tumbler..fill=1"}).find("empty part"), std::string::npos);
  EXPECT_NE(error_with({"tumbler.fill.x=1"}).find("'fill' is a value, not a section"), std::string::npos);
  EXPECT_NE(error_with({"run.seed=two"}).find("run.seed"), std::string::npos);
}

// /dev/zero, an endless pipe or a large file given as the case: refused after 1 MiB, not read
// into memory (a case file is a few kB).
TEST(CaseFile, StopsReadingAFileLongerThanACaseFile) {
  try {
    dem::load_case("/dev/zero");
    ADD_FAILURE() << "accepted /dev/zero";
  } catch (const dem::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: longer than 1 MiB: not a case file"), std::string::npos) << e.what();
  }
  io_test::TempDir dir;
  // A valid case padded with comments to just under the limit is still read; one byte more is not.
  std::string text = kValidCase;
  text += "#" + std::string((1u << 20) - text.size() - 2, 'x') + "\n";
  ASSERT_EQ(text.size(), 1u << 20);
  EXPECT_NO_THROW(dem::load_case(dir.write("long.toml", text)));
  EXPECT_THROW(dem::load_case(dir.write("longer.toml", text + "\n")), dem::CaseError);
}
