#include "run_checkpoint.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dem/engine/binary_io.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {
constexpr std::uint64_t kCkptMagic = 0x31545055534e5552ULL;    // "RUNSUPT1"
constexpr std::uint64_t kSettleMagic = 0x31454c5454455353ULL;  // "SSETTLE1"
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
  if (magic != kCkptMagic) throw std::runtime_error("not a tumbler run checkpoint");
  get(in, n);
  for (std::uint64_t k = 0; k < n; ++k) {
    std::vector<char> name;
    binary::get_vec(in, name);
    binary::get_vec(in, s.series[std::string(name.begin(), name.end())]);
  }
  get(in, s.rotation_step0);
  get(in, s.energy0);
  get(in, s.ledger0);
  get(in, s.achieved_fill);
  return s;
}

void write_settle_checkpoint(const std::string& path, const Simulation& sim, const SettlePoint& at) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write checkpoint " + tmp);
    binary::put(f, kSettleMagic);
    binary::put(f, at.stage);
    binary::put(f, at.step);
    sim.save(f);
    if (!f) throw std::runtime_error("writing checkpoint " + tmp + " failed");
  }
  fs::rename(tmp, path);
}
SettlePoint read_settle_checkpoint(const std::string& path, Simulation& sim) {
  std::ifstream f(path, std::ios::binary);
  std::uint64_t magic = 0;
  binary::get(f, magic);
  if (!f || magic != kSettleMagic) throw std::runtime_error(path + " is not a tumbler settling checkpoint");
  SettlePoint at;
  binary::get(f, at.stage);
  binary::get(f, at.step);
  sim.load(f);
  return at;
}

void write_checkpoint(const std::string& path, const Simulation& sim, const RunState& st,
                      const PassTracker& tracker, const TrajectoryAverager& traj) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write checkpoint " + tmp);
    save_state(f, st);
    tracker.save(f);
    traj.save(f);
    sim.save(f);
    if (!f) throw std::runtime_error("writing checkpoint " + tmp + " failed");
  }
  fs::rename(tmp, path);
}

}  // namespace dem
