// `tumbler bench` options (bench/src/bench_options.cpp): the defaults and every scene are accepted;
// each value out of range is refused naming the option, the value and the range. Nothing is run.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "bench/throughput.hpp"

namespace {

std::string refusal(const dem::BenchOptions& o) {
  try {
    dem::check_bench_options(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BenchOptions, DefaultsAndEveryValidChoiceAreAccepted) {
  dem::BenchOptions o;
  EXPECT_EQ(refusal(o), "");
  for (const char* scene : {"scaled-smooth", "scaled-rough", "paper-smooth", "loose"}) {
    o.scene = scene;
    EXPECT_EQ(refusal(o), "") << scene;
  }
  o.scene = "loose";
  o.bed_in = "bed.txt";
  o.bed_out = "bed2.txt";
  o.threads = 256;
  o.thread_study = true;
  o.warmup = 0;
  o.resort_every = 0;
  o.skin = 1e-3;
  o.near_share = 1.0;
  o.collision_time = 1e-6;
  o.dt_ratio = 5;
  o.settle = 0.05;
  o.radius = 0.005;
  o.steps = 1;
  EXPECT_EQ(refusal(o), "");
}

TEST(BenchOptions, EachValueOutOfRangeIsRefusedNamingOptionValueAndRange) {
  struct Bad {
    std::function<void(dem::BenchOptions&)> edit;
    std::string message;
  };
  const std::vector<Bad> bad = {
      {[](auto& o) { o.scene = "paper-rough"; },
       "--scene = 'paper-rough': must be one of scaled-smooth, scaled-rough, paper-smooth, loose"},
      {[](auto& o) { o.steps = 0; }, "--steps = 0: must be in [1, 1000000000]"},
      {[](auto& o) { o.steps = 18446744073709551615ULL; }, "--steps = 18446744073709551615: must be in [1, 1000000000]"},
      {[](auto& o) { o.warmup = 2000000000; }, "--warmup = 2000000000: must be in [0, 1000000000]"},
      {[](auto& o) { o.threads = 0; }, "--threads = 0: must be in [1, 256]"},
      {[](auto& o) { o.threads = 1000; }, "--threads = 1000: must be in [1, 256]"},
      {[](auto& o) { o.thread_study = true; }, "--threads = 1: must be in [2, 256] with --thread-study"},
      {[](auto& o) { o.repeat = 0; }, "--repeat = 0: must be in [1, 1000]"},
      {[](auto& o) { o.radius = 0.001; }, "--radius = 0.001: must be in [0.005, 1] m"},
      {[](auto& o) { o.radius = NAN; }, "--radius = nan: must be in [0.005, 1] m"},
      {[](auto& o) { o.skin = -1e-4; }, "--skin = -1e-04: must be in [0, 0.01] m"},
      {[](auto& o) { o.near_share = 1.5; }, "--near-share = 1.5: must be 0 (the default) or in (0, 1]"},
      {[](auto& o) { o.settle = INFINITY; }, "--settle = inf: must be in [0, 10000] s"},
      {[](auto& o) { o.collision_time = 1.0; }, "--collision-time = 1: must be 0 (the default) or in [1e-06, 0.01] s"},
      {[](auto& o) { o.dt_ratio = 2; }, "--dt-ratio = 2: must be 0 (the default) or in [5, 10000]"},
      {[](auto& o) { o.resort_every = 5000000000LL; }, "--resort = 5000000000: must be in [0, 1000000000]"},
      {[](auto& o) { o.analysis_every = 5000000000ULL; }, "--analysis-every = 5000000000: must be in [0, 1000000000]"},
      {[](auto& o) { o.bed_in = "bed.txt"; }, "--bed = 'bed.txt': must be given with --scene loose only"},
      {[](auto& o) {
         o.scene = "loose";
         o.bed_in = o.bed_out = "bed.txt";
       },
       "--save-bed = 'bed.txt': must be another file than --bed"},
  };
  for (const auto& b : bad) {
    dem::BenchOptions o;
    b.edit(o);
    const std::string e = refusal(o);
    EXPECT_NE(e.find(b.message), std::string::npos) << "expected '" << b.message << "', got '" << e << "'";
  }
}

}  // namespace
