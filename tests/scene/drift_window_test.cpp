// Drift windows: passes are counted in a window by their entry time. Synthetic trajectories whose
// prescribed drift changes at t = 6 s: the early window (entries in 2–6 s) must return the early
// drift and the late one the late drift; the whole-run table mixes both. The tracker's checkpoint
// (with its windows) must continue exactly, and one written before windows existed must load with
// the windows marked as not recorded. The drift by state: synthetic drift that follows the local
// composition must come back per composition bin, and its checkpoint section must continue
// exactly or, absent, load as not recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <sstream>

#include "dem/engine/binary_io.hpp"
#include "dem/analysis/drift.hpp"
#include "dem/tumbler/filling.hpp"

using dem::Vec3;

namespace {
constexpr double kOmega = 1.5707963, kR = 0.035;

// Each particle cycles through a bed phase (exact solid-body velocity) and a flowing phase during
// which x moves by a_s, with a_s = before[s] for entries before t_change and after[s] from then
// on, plus uniform noise ±h.
struct Field {
  double bed = 0.3, flow = 0.1, h = 0.3e-3, t_change = 6.0;
  double before[2] = {0.4e-3, -0.3e-3}, after[2] = {-0.5e-3, 0.6e-3};  // small, large
  // by_state: the drift depends on the side of the entry instead of the time, as it would on a
  // composition c_large = 0.1 for x < 0 and 0.9 for x > 0 (step_profile()).
  bool by_state = false;
  double poor[2] = {0.7e-3, -0.2e-3}, rich[2] = {-0.4e-3, 0.5e-3};
};

// The composition the by_state field's drift follows, on planes 0.35 mm apart, stepping at x = 0.
void step_profile(dem::PassTracker& t) {
  std::vector<double> x, c;
  for (int k = 0; k <= 200; ++k) {
    if (k == 100) {  // a sharp step: the planes just below and at x = 0
      x.push_back(-1e-9);
      c.push_back(0.1);
    }
    x.push_back(-kR + 2 * kR * k / 200.0);
    c.push_back(x.back() < 0 ? 0.1 : 0.9);
  }
  t.set_composition(x, c);
}

class Driver {
 public:
  Driver(const Field& f, int n, unsigned seed) : f_(f), rng_(seed), u_(-1.0, 1.0) {
    for (int i = 0; i < n; ++i) {
      p_.add({0.02 * u_(rng_), 0.0, -0.02}, 1e-3, 1000.0, i % 2 ? dem::kLarge : dem::kSmall);
      phase_.push_back(0.5 * (1 + u_(rng_)) * (f.bed + f.flow));
      x0_.push_back(p_.x.back());
      x1_.push_back(p_.x.back());
      start_.push_back(0);
    }
  }
  // Advances to step k (t = k dt) and lets the tracker observe.
  void step(long k, dem::PassTracker& tracker) {
    const double dt = 0.002, t = static_cast<double>(k) * dt, cycle = f_.bed + f_.flow;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double tau = std::fmod(t + phase_[i], cycle);
      const int sp = p_.species[i] == dem::kLarge ? 1 : 0;
      const Vec3 r = p_.position(i);
      Vec3 v{0.0, -kOmega * r.z, kOmega * r.y};
      if (tau >= f_.bed) {
        if (tau - dt < f_.bed) {
          start_[i] = k;
          x0_[i] = p_.x[i];
          const double a = f_.by_state ? (p_.x[i] < 0 ? f_.poor[sp] : f_.rich[sp])
                                       : (t < f_.t_change ? f_.before[sp] : f_.after[sp]);
          x1_[i] = p_.x[i] + a + f_.h * u_(rng_);
        }
        v.y -= 0.1;
        // From the entry's position on, in whole steps (the tracker sees the entry at x0 and the
        // next one at x1: the pass's drift is exactly a plus the noise).
        const double flow_steps = std::floor(f_.flow / dt) - 1.0;
        p_.x[i] = x0_[i] + (x1_[i] - x0_[i]) * std::min(1.0, static_cast<double>(k - start_[i]) / flow_steps);
      }
      p_.set_velocity(i, v);
    }
    tracker.observe(t, p_, kOmega);
  }
  // The driver's own state (so a restarted driver continues identically).
  Driver(const Driver&) = default;

 private:
  Field f_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_;
  dem::Particles p_;
  std::vector<double> phase_, x0_, x1_;
  std::vector<long> start_;  // the step of the current flowing phase's entry
};

dem::PassTracker make_tracker(std::size_t n) {
  dem::PassTracker t(n, -kR, kR, 20, dem::PassCriterion::for_tumbler(kOmega, kR));
  t.add_window({"drift_early", 2.0, 6.0});
  t.add_window({"drift_late", 6.0, INFINITY});
  return t;
}

}  // namespace

TEST(DriftWindows, StandardWindowsAreTheStatedOnes) {
  const auto w = dem::standard_windows(15.0);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].name, "drift_early");
  EXPECT_DOUBLE_EQ(w[0].from, 2.0);
  EXPECT_DOUBLE_EQ(w[0].to, 6.0);
  EXPECT_EQ(w[1].name, "drift_late");
  EXPECT_DOUBLE_EQ(w[1].from, 12.0);  // three turns at 15 rpm
  EXPECT_TRUE(std::isinf(w[1].to));
  EXPECT_DOUBLE_EQ(dem::standard_windows(30.0)[1].from, 6.0);
  EXPECT_THROW(dem::standard_windows(0.0), std::invalid_argument);
}

TEST(DriftWindows, EachWindowReturnsTheDriftOfItsEntries) {
  const Field f;
  const int n = 3000;
  Driver d(f, n, 11);
  dem::PassTracker tracker = make_tracker(n);
  for (long k = 0; k < 5500; ++k) d.step(k, tracker);
  const auto early = tracker.window_table(0, 20), late = tracker.window_table(1, 20), all = tracker.table(20);
  ASSERT_GE(early.x_m.size(), 3u);
  ASSERT_GE(late.x_m.size(), 3u);
  for (int sp = 0; sp < 2; ++sp) {
    const auto& em = sp ? early.mean_dx_large_m : early.mean_dx_small_m;
    const auto& ese = sp ? early.se_dx_large_m : early.se_dx_small_m;
    const auto& lm = sp ? late.mean_dx_large_m : late.mean_dx_small_m;
    const auto& lse = sp ? late.se_dx_large_m : late.se_dx_small_m;
    for (std::size_t k = 0; k < em.size(); ++k)
      EXPECT_NEAR(em[k], f.before[sp], 4 * ese[k] + 1e-12) << sp << " " << k;
    for (std::size_t k = 0; k < lm.size(); ++k)
      EXPECT_NEAR(lm[k], f.after[sp], 4 * lse[k] + 1e-12) << sp << " " << k;
  }
  // The whole run mixes both: in a bin all three tables share, its mean lies between the two.
  int shared = 0;
  for (std::size_t i = 0; i < all.x_m.size(); ++i)
    for (std::size_t j = 0; j < early.x_m.size(); ++j)
      for (std::size_t k = 0; k < late.x_m.size(); ++k)
        if (all.x_m[i] == early.x_m[j] && all.x_m[i] == late.x_m[k]) {
          ++shared;
          const double lo = std::min(early.mean_dx_small_m[j], late.mean_dx_small_m[k]);
          const double hi = std::max(early.mean_dx_small_m[j], late.mean_dx_small_m[k]);
          EXPECT_GT(all.mean_dx_small_m[i], lo + 1e-4) << all.x_m[i];
          EXPECT_LT(all.mean_dx_small_m[i], hi - 1e-4) << all.x_m[i];
        }
  EXPECT_GE(shared, 1);
  // Counts: windows hold only their entries, never more than the whole run.
  EXPECT_GT(tracker.window_passes(0), 0u);
  EXPECT_LT(tracker.window_passes(0) + tracker.window_passes(1), tracker.passes());
  // Entries in [0, 2) belong to neither window, so the sum is short by about 2/11 of the passes.
  const double share = static_cast<double>(tracker.window_passes(0) + tracker.window_passes(1)) /
                       static_cast<double>(tracker.passes());
  EXPECT_NEAR(share, 9.0 / 11.0 - 0.4 / 11.0, 0.05);
}

TEST(DriftWindows, CheckpointContinuesExactly) {
  const Field f;
  const int n = 400;
  Driver d1(f, n, 5);
  dem::PassTracker uninterrupted = make_tracker(n);
  std::stringstream ckpt;
  std::optional<Driver> saved_driver;
  const long stop = 2600;  // t = 5.2 s: inside the early window
  for (long k = 0; k < 4500; ++k) {
    d1.step(k, uninterrupted);
    if (k == stop) {
      uninterrupted.save(ckpt);
      saved_driver.emplace(d1);
    }
  }
  ASSERT_TRUE(saved_driver.has_value());
  dem::PassTracker resumed = make_tracker(0);
  resumed.load(ckpt);
  EXPECT_TRUE(resumed.windows_recorded());
  for (long k = stop + 1; k < 4500; ++k) saved_driver->step(k, resumed);
  for (std::size_t w = 0; w < 2; ++w) {
    const auto a = uninterrupted.window_table(w, 1), b = resumed.window_table(w, 1);
    ASSERT_EQ(a.x_m.size(), b.x_m.size());
    for (std::size_t k = 0; k < a.x_m.size(); ++k) {
      EXPECT_EQ(a.mean_dx_small_m[k], b.mean_dx_small_m[k]);  // bit for bit
      EXPECT_EQ(a.var_dx_large_m2[k], b.var_dx_large_m2[k]);
      EXPECT_EQ(a.n_large[k], b.n_large[k]);
    }
    EXPECT_EQ(uninterrupted.window_passes(w), resumed.window_passes(w));
  }
  // A checkpoint with other windows is refused, naming the mismatch.
  std::stringstream again;
  uninterrupted.save(again);
  dem::PassTracker other(0, -kR, kR, 20, dem::PassCriterion::for_tumbler(kOmega, kR));
  other.add_window({"drift_early", 2.0, 5.0});
  other.add_window({"drift_late", 6.0, INFINITY});
  EXPECT_THROW(other.load(again), std::runtime_error);
}

TEST(DriftWindows, CheckpointFromBeforeWindowsLoadsWithoutThem) {
  // The old layout: the tracker's fields, then the next section (here a stand-in tag).
  const Field f;
  Driver d(f, 50, 2);
  dem::PassTracker old(50, -kR, kR, 20, dem::PassCriterion::for_tumbler(kOmega, kR));
  for (long k = 0; k < 500; ++k) d.step(k, old);
  std::stringstream full;
  old.save(full);
  // Strip the windows section and everything after it (the drift by state): cut at its tag.
  std::string bytes = full.str();
  const auto at = bytes.find("DRTWINW1");
  ASSERT_NE(at, std::string::npos);
  bytes.resize(at);
  const std::uint64_t next = 0x1234567812345678ULL;
  std::stringstream legacy;
  legacy.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  dem::binary::put(legacy, next);
  dem::PassTracker loaded = make_tracker(0);
  loaded.load(legacy);
  EXPECT_FALSE(loaded.windows_recorded());
  EXPECT_FALSE(loaded.state_recorded());
  EXPECT_EQ(loaded.passes(), old.passes());
  std::uint64_t after = 0;
  dem::binary::get(legacy, after);
  EXPECT_EQ(after, next);  // the stream is left at the next section
}

TEST(DriftByState, EachCompositionBinReturnsTheDriftOfItsEntries) {
  Field f;
  f.by_state = true;
  const int n = 3000;
  Driver d(f, n, 17);
  dem::PassTracker tracker = make_tracker(n);
  for (long k = 0; k < 1000; ++k) d.step(k, tracker);  // 2 s without a profile: not in the state table
  const std::uint64_t before = tracker.passes();
  EXPECT_EQ(tracker.state_passes(), 0u);
  step_profile(tracker);
  for (long k = 1000; k < 4500; ++k) d.step(k, tracker);
  const auto st = tracker.state_table(20);
  int poor = 0, rich = 0;
  for (std::size_t r = 0; r < st.c_large.size(); ++r) {
    const bool is_poor = st.c_large[r] == 0.1, is_rich = st.c_large[r] == 0.9;
    // c = 0.1 is bin 0 (centre 0.1) and 0.9 bin 4 (centre 0.9); the step's neighbourhood (one
    // plane wide) falls in between and gives too few passes for a row.
    ASSERT_TRUE(is_poor || is_rich) << st.c_large[r];
    EXPECT_EQ(is_poor, st.drift.x_m[r] < 0) << st.drift.x_m[r];
    poor += is_poor;
    rich += is_rich;
    for (int sp = 0; sp < 2; ++sp) {
      const double want = is_poor ? f.poor[sp] : f.rich[sp];
      const double got = sp ? st.drift.mean_dx_large_m[r] : st.drift.mean_dx_small_m[r];
      const double se = sp ? st.drift.se_dx_large_m[r] : st.drift.se_dx_small_m[r];
      EXPECT_NEAR(got, want, 4 * se + 1e-12) << sp << " x = " << st.drift.x_m[r];
    }
  }
  EXPECT_GE(poor, 3);
  EXPECT_GE(rich, 3);
  // Every pass entered after the profile counts: the passes opened before it do not.
  EXPECT_GT(tracker.state_passes(), 0u);
  EXPECT_LE(tracker.state_passes(), tracker.passes() - before);
  EXPECT_GT(tracker.state_passes(), (tracker.passes() - before) * 9 / 10);
}

TEST(DriftByState, CheckpointContinuesExactlyAndAnOlderOneLoadsWithoutIt) {
  Field f;
  f.by_state = true;
  const int n = 400;
  Driver d1(f, n, 9);
  dem::PassTracker uninterrupted = make_tracker(n);
  step_profile(uninterrupted);
  std::stringstream ckpt;
  std::optional<Driver> saved_driver;
  const long stop = 1700;
  for (long k = 0; k < 4000; ++k) {
    d1.step(k, uninterrupted);
    if (k == stop) {
      uninterrupted.save(ckpt);
      saved_driver.emplace(d1);
    }
  }
  const std::string bytes = ckpt.str();
  dem::PassTracker resumed = make_tracker(0);
  resumed.load(ckpt);
  EXPECT_TRUE(resumed.state_recorded());
  for (long k = stop + 1; k < 4000; ++k) saved_driver->step(k, resumed);
  const auto a = uninterrupted.state_table(1), b = resumed.state_table(1);
  ASSERT_EQ(a.c_large.size(), b.c_large.size());
  ASSERT_GT(a.c_large.size(), 0u);
  for (std::size_t r = 0; r < a.c_large.size(); ++r) {
    EXPECT_EQ(a.c_large[r], b.c_large[r]);
    EXPECT_EQ(a.drift.x_m[r], b.drift.x_m[r]);
    EXPECT_EQ(a.drift.mean_dx_small_m[r], b.drift.mean_dx_small_m[r]);  // bit for bit
    EXPECT_EQ(a.drift.var_dx_large_m2[r], b.drift.var_dx_large_m2[r]);
    EXPECT_EQ(a.drift.n_large[r], b.drift.n_large[r]);
  }
  EXPECT_EQ(uninterrupted.state_passes(), resumed.state_passes());
  // A checkpoint from before the state table (cut at its tag): windows load, the state table is
  // marked as not recorded, and the stream is left at the next section.
  const auto at = bytes.find("DRTSTAT1");
  ASSERT_NE(at, std::string::npos);
  std::stringstream legacy;
  legacy.write(bytes.data(), static_cast<std::streamsize>(at));
  const std::uint64_t next = 0x1234567812345678ULL;
  dem::binary::put(legacy, next);
  dem::PassTracker loaded = make_tracker(0);
  loaded.load(legacy);
  EXPECT_TRUE(loaded.windows_recorded());
  EXPECT_FALSE(loaded.state_recorded());
  std::uint64_t after = 0;
  dem::binary::get(legacy, after);
  EXPECT_EQ(after, next);
  // The resumed tracker observes on: its entry compositions were reset to unknown, not left short.
  Driver d2(f, n, 9);
  for (long k = 0; k < 50; ++k) d2.step(k, loaded);
}
