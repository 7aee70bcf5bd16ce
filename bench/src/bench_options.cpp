// `tumbler bench` options checked before any scene is built: each error names the option, the
// value and the allowed range, like the case file's. The ranges follow the case keys they stand
// in for (tumbler.radius_m, contact.skin_mm, run.threads, ...).
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bench/throughput.hpp"

namespace dem {

namespace {
std::string text(double v) {
  char b[32];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

void require(bool ok, const std::string& option, const std::string& value, const std::string& range) {
  if (!ok) throw std::invalid_argument(option + " = " + value + ": must be " + range);
}

void count_in_range(const char* option, long long v, long long lo, long long hi, const std::string& extra = "") {
  require(v >= lo && v <= hi, option, std::to_string(v),
          "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" + extra);
}

// Closed [lo, hi]; `zero_is_default`: 0 also allowed (the option's "use the scene's value").
void in_range(const char* option, double v, double lo, double hi, const char* unit, bool zero_is_default = false) {
  const bool ok = (zero_is_default && v == 0.0) || (v >= lo && v <= hi);  // false for NaN
  require(ok, option, text(v),
          std::string(zero_is_default ? "0 (the default) or " : "") + "in [" + text(lo) + ", " + text(hi) + "]" + unit);
}

constexpr long long kMaxSteps = kMaxBenchSteps;
}  // namespace

void check_bench_options(const BenchOptions& o) {
  const char* const scenes[] = {"scaled-smooth", "scaled-rough", "paper-smooth", "loose"};
  bool known = false;
  for (const char* s : scenes) known = known || o.scene == s;
  require(known, "--scene", "'" + o.scene + "'", "one of scaled-smooth, scaled-rough, paper-smooth, loose");
  require(o.steps >= 1 && o.steps <= static_cast<std::uint64_t>(kMaxSteps), "--steps", std::to_string(o.steps),
          "in [1, " + std::to_string(kMaxSteps) + "]");
  // warmup and resort_every < 0 stand for the scene's default (the front end refuses a negative one given).
  if (o.warmup >= 0) count_in_range("--warmup", o.warmup, 0, kMaxSteps);
  count_in_range("--threads", o.threads, 1, 256);
  count_in_range("--repeat", o.repeat, 1, 1000);
  require(o.analysis_every <= static_cast<std::uint64_t>(kMaxSteps), "--analysis-every",
          std::to_string(o.analysis_every), "in [0, " + std::to_string(kMaxSteps) + "] (0: none)");
  in_range("--radius", o.radius, 0.005, 1.0, " m (as tumbler.radius_m)");
  in_range("--skin", o.skin, 0.0, 0.01, " m (as contact.skin_mm; 0: 0.1 d_small)");
  require(o.near_share == 0.0 || (o.near_share > 0.0 && o.near_share <= 1.0), "--near-share", text(o.near_share),
          "0 (the default) or in (0, 1]");
  in_range("--settle", o.settle, 0.0, 1e4, " s (as run.settle_s)");
  in_range("--collision-time", o.collision_time, 1e-6, 1e-2, " s (as contact.collision_time_s)", true);
  in_range("--dt-ratio", o.dt_ratio, 5.0, 1e4, " (as contact.dt_ratio)", true);
  if (o.resort_every >= 0) count_in_range("--resort", o.resort_every, 0, kMaxSteps, " (0: never)");
  if (o.thread_study) count_in_range("--threads", o.threads, 2, 256, " with --thread-study (it compares 1 against --threads)");
  const bool loose = o.scene == "loose";
  require(loose || o.bed_in.empty(), "--bed", "'" + o.bed_in + "'", "given with --scene loose only (this is " + o.scene + ")");
  require(o.bed_in.empty() || o.bed_out.empty() || o.bed_in != o.bed_out, "--save-bed", "'" + o.bed_out + "'",
          "another file than --bed (it would overwrite the bed it reads)");
}

}  // namespace dem
