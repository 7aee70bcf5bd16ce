// Checkpoints that cannot crash or lie (docs/reliability.md). The checkpoints of real runs, with
// bits flipped, bytes swapped or cut off, are refused every time with a CheckpointError that names
// the fault, and nothing on disk changes; a checkpoint of another case, seed or run file is
// refused naming what differs; a payload damaged behind a valid checksum (as a checkpoint from
// before the checksum could be) is refused or resumed, never read out of bounds: this is a
// fast-tier test, so the sanitizer build runs it too.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "dem/engine/checkpoint_file.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/tumbler/run.hpp"

namespace {

namespace fs = std::filesystem;
using dem::CheckpointFault;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A small, fast scene (R = 2 cm, the CI tier's soft contact): its rotation lasts 800 steps.
dem::Case tiny_case(std::uint64_t seed, double fill) {
  dem::Case c;
  c.name = "checkpoint-integrity";
  c.radius = 0.02;
  c.fill = fill;
  c.contact.collision_time = 5e-4;
  c.dt_ratio = 20;
  c.settle_time = 1.0;  // its soft first stage has 2400 steps: --stop-after stops it at 2000
  c.duration = 0.02;
  c.seed = seed;
  c.pictures = false;
  return c;
}

const fs::path& dir() {
  static const fs::path d = fs::temp_directory_path() / ("tumbler-ckpt-integrity-" + std::to_string(::getpid()));
  return d;
}
fs::path case_file(const std::string& name) { return dir() / (name + ".toml"); }

dem::RunOptions options(const std::string& case_name, const fs::path& output) {
  dem::RunOptions o;
  o.case_path = case_file(case_name).string();
  o.output = output.string();
  o.progress = false;
  o.pictures = false;
  return o;
}

// What a --resume from the files at `output` did: the refusal, or nothing (it resumed).
struct Outcome {
  std::optional<CheckpointFault> fault;
  std::string message, log;
};
Outcome resume(const std::string& case_name, const fs::path& output,
               dem::RunOptions::Sabotage sabotage = dem::RunOptions::Sabotage::none) {
  auto o = options(case_name, output);
  o.resume = true;
  o.sabotage = sabotage;
  std::ostringstream log;
  Outcome r;
  try {
    dem::run_case(o, log);
  } catch (const dem::CheckpointError& e) {
    r.fault = e.fault();
    r.message = e.what();
  } catch (const std::runtime_error& e) {
    r.message = e.what();
  }
  r.log = log.str();
  return r;
}

// A fresh folder holding a copy of run `from`'s partial run file and the given checkpoint bytes.
fs::path scratch_run(const std::string& from, const std::string& ckpt_suffix, const std::string& ckpt_bytes) {
  static int n = 0;
  const fs::path d = dir() / ("scratch-" + std::to_string(n++));
  fs::create_directories(d);
  fs::copy_file(dir() / (from + ".h5.partial"), d / "x.h5.partial");
  spit(d / ("x.h5" + ckpt_suffix), ckpt_bytes);
  return d / "x.h5";
}

// Resumes a scratch copy and requires a refusal that changed nothing; returns its fault.
::testing::AssertionResult refused_without_change(const std::string& case_name, const fs::path& output,
                                                  const std::string& ckpt_suffix, CheckpointFault* fault = nullptr) {
  const std::string partial = slurp(output.string() + ".partial"), ckpt = slurp(output.string() + ckpt_suffix);
  const Outcome r = resume(case_name, output);
  if (!r.fault) return ::testing::AssertionFailure() << "not refused as a checkpoint: '" << r.message << "'";
  if (slurp(output.string() + ".partial") != partial || slurp(output.string() + ckpt_suffix) != ckpt)
    return ::testing::AssertionFailure() << "the refusal changed a file: " << r.message;
  if (fs::exists(output)) return ::testing::AssertionFailure() << "a run file appeared";
  if (fault) *fault = *r.fault;
  return ::testing::AssertionSuccess() << r.message;
}

// The runs every test reads, made on first use (the RapidCheck properties are a test suite of
// their own): a rotation checkpoint (run a, stopped by a sabotaged particle right after its
// first checkpoint), a settling checkpoint (run s, stopped by --stop-after at the settle's
// first chunk), and partial run files of another fill (b), another seed (c) and the same case
// (a2). The folder goes when the program ends.
struct Runs {
  Runs() {
    fs::remove_all(dir());
    fs::create_directories(dir());
    std::ofstream(case_file("a")) << dem::to_toml(tiny_case(1, 0.30));
    std::ofstream(case_file("b")) << dem::to_toml(tiny_case(1, 0.35));
    std::ofstream(case_file("c")) << dem::to_toml(tiny_case(2, 0.30));
    auto a = options("a", dir() / "a.h5");
    a.sabotage = dem::RunOptions::Sabotage::non_finite_velocity;
    try {
      dem::run_case(a, log);
    } catch (const std::runtime_error&) {
    }
    for (const auto& [name, c] : {std::pair{"s", "a"}, {"b", "b"}, {"c", "c"}, {"a2", "a"}}) {
      auto o = options(c, dir() / (std::string(name) + ".h5"));
      o.stop_after_wall_seconds = 1e-4;
      dem::run_case(o, log);
    }
    rotation = slurp(dir() / "a.h5.ckpt");
    settling = slurp(dir() / "s.h5.settle.ckpt");
  }
  ~Runs() { fs::remove_all(dir()); }
  std::ostringstream log;
  std::string rotation, settling;
};
const Runs& runs() {
  static const Runs r;
  return r;
}

class CheckpointIntegrity : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(runs().rotation.empty()) << runs().log.str();
    ASSERT_FALSE(runs().settling.empty()) << runs().log.str();
  }
  static const std::string& rotation() { return runs().rotation; }
  static const std::string& settling() { return runs().settling; }
};

TEST_F(CheckpointIntegrity, IntactCheckpointsResume) {
  const fs::path r = scratch_run("a", ".ckpt", rotation());
  const Outcome ok = resume("a", r);
  EXPECT_FALSE(ok.fault) << ok.message;
  EXPECT_TRUE(ok.message.empty()) << ok.message;
  EXPECT_TRUE(fs::exists(r)) << ok.log;
  const fs::path s = scratch_run("s", ".settle.ckpt", settling());
  const Outcome settled = resume("a", s);
  EXPECT_TRUE(settled.message.empty()) << settled.message;
  EXPECT_TRUE(fs::exists(s)) << settled.log;
}

// A flipped bit anywhere: refused (in the 8 bytes of the magic it is no tumbler checkpoint, a
// foreign file; everywhere else, the format and kind fields included, it is damage).
RC_GTEST_FIXTURE_PROP(CheckpointIntegrity, AFlippedBitIsRefused, ()) {
  for (const auto& [bytes, suffix, from] : {std::tuple{rotation(), ".ckpt", "a"}, {settling(), ".settle.ckpt", "s"}}) {
    std::string b = bytes;
    const auto at = *rc::gen::inRange<std::size_t>(0, b.size());
    b[at] = static_cast<char>(b[at] ^ (1 << *rc::gen::inRange(0, 8)));
    CheckpointFault f{};
    const auto r = refused_without_change("a", scratch_run(from, suffix, b), suffix, &f);
    RC_ASSERT(r);
    if (at >= 8) RC_ASSERT(f == CheckpointFault::damaged);
  }
}

RC_GTEST_FIXTURE_PROP(CheckpointIntegrity, TwoSwappedBytesAreRefused, ()) {
  std::string b = rotation();
  const auto i = *rc::gen::inRange<std::size_t>(16, b.size());
  const auto j = *rc::gen::inRange<std::size_t>(16, b.size());
  RC_PRE(b[i] != b[j]);  // a swap that changes the bytes
  std::swap(b[i], b[j]);
  CheckpointFault f{};
  RC_ASSERT(refused_without_change("a", scratch_run("a", ".ckpt", b), ".ckpt", &f));
  RC_ASSERT(f == CheckpointFault::damaged);
}

RC_GTEST_FIXTURE_PROP(CheckpointIntegrity, ACutCheckpointIsRefusedAsTruncated, ()) {
  const std::string b = rotation();
  const auto keep = *rc::gen::inRange<std::size_t>(0, b.size());
  CheckpointFault f{};
  RC_ASSERT(refused_without_change("a", scratch_run("a", ".ckpt", b.substr(0, keep)), ".ckpt", &f));
  RC_ASSERT(f == CheckpointFault::truncated);
}

TEST_F(CheckpointIntegrity, BytesAfterTheEndAreRefused) {
  CheckpointFault f{};
  EXPECT_TRUE(refused_without_change("a", scratch_run("a", ".ckpt", rotation() + '\0'), ".ckpt", &f));
  EXPECT_EQ(f, CheckpointFault::damaged);
}

// Behind a valid checksum (written by another program, or before format 1 had one), damaged
// state is refused or resumed, and never crashes or reads out of bounds (ASan, UBSan).
RC_GTEST_FIXTURE_PROP(CheckpointIntegrity, DamageBehindAValidChecksumNeverCrashes, ()) {
  const std::string file = rotation();
  const dem::CheckpointIdentity id = dem::checkpoint_identity_of(file);
  std::string payload = dem::checkpoint_payload(file, "a.h5.ckpt", dem::CheckpointKind::rotation, id);
  const int flips = *rc::gen::inRange(1, 9);
  for (int k = 0; k < flips; ++k) {
    const auto at = *rc::gen::inRange<std::size_t>(0, payload.size());
    payload[at] = static_cast<char>(*rc::gen::arbitrary<unsigned char>());
  }
  const fs::path r = scratch_run("a", ".ckpt", dem::checkpoint_bytes(dem::CheckpointKind::rotation, id, payload));
  const Outcome o = resume("a", r);
  // Resumed (a value changed within its range: the run file is complete), refused by the checks
  // (a CheckpointError), or stopped by the run's monitors. Any other error (an exception from
  // the standard library, an HDF5 error) fails, and so does a crash.
  if (o.message.empty()) {
    RC_ASSERT(fs::exists(r));
  } else if (!o.fault) {
    RC_ASSERT(o.message.find("outside the tumbler") != std::string::npos ||
              o.message.find("non-finite") != std::string::npos ||
              o.message.find("averaged trajectories") != std::string::npos);
  }
}

TEST_F(CheckpointIntegrity, ACheckpointOfAnotherSeedCaseOrRunFileIsRefusedNamingWhatDiffers) {
  const std::string ckpt = rotation();
  struct Foreign {
    const char* run;
    const char* says;
  };
  for (const Foreign& f : {Foreign{"c", "run.seed (1 in the checkpoint, 2 in this run's case)"},
                           Foreign{"b", "tumbler.fill (0.3 in the checkpoint, 0.35 in this run's case)"},
                           Foreign{"a2", "checkpoint of another run file"}}) {
    const std::string case_name = f.run == std::string("a2") ? "a" : f.run;
    CheckpointFault fault{};
    const auto refused = refused_without_change(case_name, scratch_run(f.run, ".ckpt", ckpt), ".ckpt", &fault);
    EXPECT_TRUE(refused) << f.run;
    EXPECT_EQ(fault, CheckpointFault::foreign) << refused.message();
    EXPECT_NE(std::string(refused.message()).find(f.says), std::string::npos) << refused.message();
  }
  // A settling checkpoint where a rotation checkpoint belongs: another kind.
  const fs::path k = scratch_run("a", ".ckpt", settling());
  CheckpointFault fault{};
  EXPECT_TRUE(refused_without_change("a", k, ".ckpt", &fault));
  EXPECT_EQ(fault, CheckpointFault::foreign);
}

TEST_F(CheckpointIntegrity, AFormatThisBuildDoesNotReadIsRefusedAsIncompatible) {
  // Format 2, as a later build would write it: the format field, and the checksum over it.
  std::string b = rotation();
  b[8] = static_cast<char>(dem::kCheckpointFormat + 1);
  const std::uint64_t sum = dem::fnv1a64(std::string_view(b).substr(32), dem::fnv1a64(std::string_view(b).substr(0, 24)));
  std::memcpy(b.data() + 24, &sum, sizeof sum);
  CheckpointFault fault{};
  const auto r = refused_without_change("a", scratch_run("a", ".ckpt", b), ".ckpt", &fault);
  EXPECT_TRUE(r);
  EXPECT_EQ(fault, CheckpointFault::incompatible);
  EXPECT_NE(std::string(r.message()).find("this build reads format 1"), std::string::npos) << r.message();
}

// Checkpoints from before the envelope are the bare payload. They resume only a run file from
// before run ids (its identity is then checked against the run file's case alone); beside a run
// file with a run_id they are refused.
TEST_F(CheckpointIntegrity, ACheckpointWithoutEnvelopeResumesOnlyARunFileWithoutRunId) {
  const std::string file = rotation();
  const dem::CheckpointIdentity id = dem::checkpoint_identity_of(file);
  const std::string bare = dem::checkpoint_payload(file, "a.h5.ckpt", dem::CheckpointKind::rotation, id);
  CheckpointFault fault{};
  const fs::path with_id = scratch_run("a", ".ckpt", bare);
  EXPECT_TRUE(refused_without_change("a", with_id, ".ckpt", &fault));
  EXPECT_EQ(fault, CheckpointFault::foreign);

  const fs::path old = scratch_run("a", ".ckpt", bare);
  const hid_t h = H5Fopen((old.string() + ".partial").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(h, 0);
  ASSERT_GE(H5Adelete(h, "run_id"), 0);
  H5Fclose(h);
  const Outcome o = resume("a", old);
  EXPECT_TRUE(o.message.empty()) << o.message;
  EXPECT_NE(o.log.find("predates checkpoint format 1"), std::string::npos) << o.log;
  EXPECT_TRUE(fs::exists(old));
}

// After a failure, the diagnostic never calls the checkpoint the run resumed from good when the
// run failed before writing its next one (resuming it replays the failure).
TEST_F(CheckpointIntegrity, AFailureRightAfterAResumeDoesNotCallItsStartGood) {
  const fs::path r = scratch_run("a", ".ckpt", rotation());
  const Outcome o = resume("a", r, dem::RunOptions::Sabotage::non_finite_velocity);
  EXPECT_NE(o.message.find("non-finite"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("failed before its next checkpoint: this failure starts there"), std::string::npos)
      << o.message;
  EXPECT_EQ(o.message.find("the last good checkpoint is"), std::string::npos) << o.message;
}

TEST(CheckpointFile, AReplacedCheckpointIsKeptAsPrev) {
  const fs::path p = fs::temp_directory_path() / ("tumbler-prev-" + std::to_string(::getpid()) + ".ckpt");
  const dem::CheckpointIdentity id{7, "[run]\nseed = 7\n", "abc"};
  dem::write_checkpoint_file(p.string(), dem::CheckpointKind::rotation, id, "first", true);
  dem::write_checkpoint_file(p.string(), dem::CheckpointKind::rotation, id, "second", true);
  const auto read = [&](const fs::path& f) {
    return dem::checkpoint_payload(slurp(f), f.string(), dem::CheckpointKind::rotation, id);
  };
  EXPECT_EQ(read(p), "second");
  EXPECT_EQ(read(p.string() + ".prev"), "first");
  fs::remove(p);
  fs::remove(p.string() + ".prev");
}

}  // namespace
