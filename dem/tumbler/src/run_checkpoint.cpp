#include "run_checkpoint.hpp"

#include <cstdio>
#include <random>
#include <sstream>

#include "dem/engine/binary_io.hpp"

namespace dem {

namespace {
// The payloads' own markers (also the first bytes of a checkpoint from before the envelope).
constexpr std::uint64_t kCkptMagic = 0x31545055534e5552ULL;    // "RUNSUPT1"
constexpr std::uint64_t kSettleMagic = 0x31454c5454455353ULL;  // "SSETTLE1"

// What a checkpoint's state does not depend on: the cost settings and the planned duration (a
// resume may run longer: `tumbler run --extend`).
Case without_free_keys(Case c) {
  c.skin = Case{}.skin;
  c.threads = Case{}.threads;
  c.duration = Case{}.duration;
  return c;
}

// Two case texts are the same case when they parse to the same case (another build may write a
// case differently: a new key at its default, another number format); otherwise the first key
// that differs. Skin, threads and duration are left out of both (also of checkpoints written
// before the duration was).
std::string case_text_difference(const std::string& stored, const std::string& expected) {
  try {
    const auto d = case_differences(without_free_keys(parse_case(stored, "the checkpoint's case")),
                                    without_free_keys(parse_case(expected, "this run's case")));
    return d.empty() ? "" : d.front().key + " (" + d.front().a + " in the checkpoint, " + d.front().b + " in this run's case)";
  } catch (const CaseError& e) {
    return std::string("its case does not parse (") + e.what() + ")";
  }
}

// The payload must be read to its last byte: anything after it is damage.
void expect_end(std::istream& in) {
  if (in.peek() != std::char_traits<char>::eof()) binary::corrupt("bytes after the end of the state");
}
}  // namespace

void save_state(std::ostream& o, const RunState& s) {
  using binary::put;
  put(o, kCkptMagic);
  put(o, static_cast<std::uint64_t>(s.series.size()));
  for (const auto& [name, v] : s.series) {
    binary::put_vec(o, std::vector<char>(name.begin(), name.end()));
    binary::put_vec(o, v);
  }
  put(o, s.rotation_step0);
  put(o, s.energy0);
  put(o, s.ledger0);
  put(o, s.achieved_fill);
}

RunState load_state(std::istream& in) {
  using binary::get;
  RunState s;
  std::uint64_t magic = 0, n = 0;
  get(in, magic);
  if (magic != kCkptMagic) throw CheckpointError(CheckpointFault::foreign, "not a tumbler run checkpoint");
  get(in, n);
  if (n > 256) binary::corrupt(std::to_string(n) + " series");
  for (std::uint64_t k = 0; k < n; ++k) {
    std::vector<char> name;
    binary::get_vec(in, name);
    if (name.empty() || name.size() > 64) binary::corrupt("a series name of " + std::to_string(name.size()) + " bytes");
    binary::get_vec(in, s.series[std::string(name.begin(), name.end())]);
  }
  get(in, s.rotation_step0);
  get(in, s.energy0);
  get(in, s.ledger0);
  get(in, s.achieved_fill);
  // Every series is sampled with the time (one that predates a series is shorter: NaN-padded).
  const auto t = s.series.find("time");
  for (const auto& [name, v] : s.series)
    if (v.size() > (t == s.series.end() ? 0 : t->second.size())) binary::corrupt("series " + name + " is longer than the time");
  return s;
}

CheckpointIdentity checkpoint_identity(const Case& c, const std::string& run_id) {
  return {static_cast<std::uint64_t>(c.seed), to_toml(without_free_keys(c)), run_id};
}

std::string new_run_id() {
  std::random_device rd;
  std::string id;
  for (int k = 0; k < 4; ++k) {
    char word[9];
    std::snprintf(word, sizeof word, "%08x", static_cast<unsigned>(rd()));
    id += word;
  }
  return id;
}

void write_settle_checkpoint(const std::string& path, const CheckpointIdentity& id, const Simulation& sim,
                             const SettlePoint& at) {
  std::ostringstream o;
  binary::put(o, kSettleMagic);
  binary::put(o, at.stage);
  binary::put(o, at.step);
  sim.save(o);
  write_checkpoint_file(path, CheckpointKind::settling, id, o.str());
}

SettlePoint read_settle_checkpoint(const std::string& path, const CheckpointIdentity& id, Simulation& sim, bool& legacy) {
  const CheckpointPayload payload = read_checkpoint_file(path, CheckpointKind::settling, id, {kSettleMagic}, case_text_difference);
  legacy = payload.legacy;
  try {
    std::istringstream in(payload.bytes);
    std::uint64_t magic = 0;
    binary::get(in, magic);
    if (magic != kSettleMagic) throw CheckpointError(CheckpointFault::foreign, "not a tumbler settling checkpoint");
    SettlePoint at;
    binary::get(in, at.stage);
    binary::get(in, at.step);
    if (at.stage > kLastSettleStage) binary::corrupt("settling stage " + std::to_string(at.stage));
    sim.load(in);
    expect_end(in);
    return at;
  } catch (const CheckpointError& e) {
    throw CheckpointError(e.fault(), path + ": " + e.what());
  }
}

void write_checkpoint(const std::string& path, const CheckpointIdentity& id, const Simulation& sim,
                      const RunState& st, const PassTracker& tracker, const TrajectoryAverager& traj) {
  std::ostringstream o;
  save_state(o, st);
  tracker.save(o);
  traj.save(o);
  sim.save(o);
  write_checkpoint_file(path, CheckpointKind::rotation, id, o.str(), /*keep_previous=*/true);
}

bool read_checkpoint(const std::string& path, const CheckpointIdentity& id, Simulation& sim, RunState& st,
                     PassTracker& tracker, TrajectoryAverager& traj) {
  const CheckpointPayload payload = read_checkpoint_file(path, CheckpointKind::rotation, id, {kCkptMagic}, case_text_difference);
  try {
    std::istringstream in(payload.bytes);
    st = load_state(in);
    tracker.load(in);
    traj.load(in);
    sim.load(in);
    expect_end(in);
    const std::size_t n = sim.particles().size();
    // (A checkpoint from before the averaged trajectories has none: nothing is recorded then.)
    if (tracker.particles() != n || (traj.particles() != n && !(traj.particles() == 0 && !traj.recorded())))
      binary::corrupt("the drift tracker or the trajectories hold another particle count than the simulation");
    if (st.rotation_step0 > sim.steps()) binary::corrupt("rotation began after the checkpoint's step");
  } catch (const CheckpointError& e) {
    throw CheckpointError(e.fault(), path + ": " + e.what());
  }
  return payload.legacy;
}

}  // namespace dem
