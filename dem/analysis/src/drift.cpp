#include "dem/analysis/drift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "dem/engine/binary_io.hpp"
#include "dem/engine/species.hpp"

namespace dem {

bool departs_from_rotation(const Vec3& r, const Vec3& v, double omega, double speed) {
  const Vec3 solid{0.0, -omega * r.z, omega * r.y};  // ω x̂ × r
  return norm2(v - solid) > speed * speed;
}

PassTracker::PassTracker(std::size_t n, double x_min, double x_max, int bins, PassCriterion c)
    : flowing_(n, 0), entry_x_(n, NAN), entry_t_(n, NAN), entry_c_(n, NAN), x_min_(x_min), x_max_(x_max), bins_(bins), c_(c) {
  if (!(x_max > x_min) || bins < 1) throw std::invalid_argument("PassTracker: need x_max > x_min and bins >= 1");
  if (!(c.enter > c.leave && c.leave >= 0)) throw std::invalid_argument("PassTracker: need enter > leave >= 0");
  for (auto& a : acc_) a.assign(static_cast<std::size_t>(bins), {});
  for (auto& a : state_acc_) a.assign(static_cast<std::size_t>(bins * kStateBins), {});
}

void PassTracker::set_composition(std::vector<double> x, std::vector<double> c_large) {
  if (x.size() != c_large.size()) throw std::invalid_argument("PassTracker::set_composition: sizes differ");
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(x[k] > x[k - 1])) throw std::invalid_argument("PassTracker::set_composition: x must ascend");
  comp_x_ = std::move(x);
  comp_c_ = std::move(c_large);
}

double PassTracker::composition_at(double x) const {
  if (comp_x_.empty() || x < comp_x_.front() || x > comp_x_.back()) return NAN;
  const auto hi = static_cast<std::size_t>(std::upper_bound(comp_x_.begin(), comp_x_.end(), x) - comp_x_.begin());
  if (hi >= comp_x_.size()) return comp_c_.back();
  const std::size_t lo = hi - 1;
  const double u = (x - comp_x_[lo]) / (comp_x_[hi] - comp_x_[lo]);
  return comp_c_[lo] + u * (comp_c_[hi] - comp_c_[lo]);  // NaN where a plane holds no particle
}

void PassTracker::observe(double t, const Particles& p, double omega) {
  const bool first = !primed_;
  primed_ = true;
  for (std::size_t i = 0; i < flowing_.size() && i < p.size(); ++i) {
    if (p.fixed(i) || p.species[i] < 0) continue;
    const Vec3 r = p.position(i), v = p.velocity(i);
    if (first) {  // already in the layer when tracking starts: its entry was not seen
      flowing_[i] = departs_from_rotation(r, v, omega, c_.enter) ? 1 : 0;
      continue;
    }
    if (flowing_[i]) {
      if (!departs_from_rotation(r, v, omega, c_.leave)) flowing_[i] = 0;
      continue;
    }
    if (!departs_from_rotation(r, v, omega, c_.enter)) continue;
    flowing_[i] = 1;  // an entry: closes the previous pass, opens the next
    if (std::isfinite(entry_x_[i])) {
      const double w = (x_max_ - x_min_) / bins_;
      const int b = static_cast<int>(std::floor((entry_x_[i] - x_min_) / w));
      if (b >= 0 && b < bins_) {
        const int sp = p.species[i] == kLarge ? 1 : 0;
        const double dx = r.x - entry_x_[i], period = t - entry_t_[i];
        const auto add = [&](Acc& a) {
          a.n += 1;
          a.sum += dx;
          a.sum2 += dx * dx;
          a.period += period;
        };
        add(acc_[sp][static_cast<std::size_t>(b)]);
        ++passes_;
        if (const double ce = entry_c_[i]; ce >= 0.0 && ce <= 1.0) {
          const int cb = std::min(kStateBins - 1, static_cast<int>(ce * kStateBins));
          add(state_acc_[sp][static_cast<std::size_t>(b * kStateBins + cb)]);
          ++state_passes_;
        }
        for (std::size_t wi = 0; wi < windows_.size(); ++wi)
          if (entry_t_[i] >= windows_[wi].from && entry_t_[i] < windows_[wi].to) {
            add(win_[wi].acc[sp][static_cast<std::size_t>(b)]);
            ++win_[wi].passes;
          }
      }
    }
    entry_x_[i] = r.x;
    entry_t_[i] = t;
    entry_c_[i] = composition_at(r.x);
  }
}

void PassTracker::permute(const std::vector<std::size_t>& order) {
  if (order.size() != flowing_.size()) throw std::invalid_argument("PassTracker::permute: wrong size");
  const auto apply = [&](auto& a) {
    auto b = a;
    for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
    a = std::move(b);
  };
  apply(flowing_);
  apply(entry_x_);
  apply(entry_t_);
  apply(entry_c_);
}

std::size_t PassTracker::in_layer() const {
  std::size_t n = 0;
  for (auto f : flowing_) n += f;
  return n;
}

std::vector<EntryWindow> standard_windows(double rpm) {
  if (!(rpm > 0)) throw std::invalid_argument("standard_windows: rpm must be > 0");
  return {{"drift_early", kEarlyWindowFrom, kEarlyWindowTo},
          {"drift_late", kLateWindowTurns * 60.0 / rpm, INFINITY}};
}

std::size_t PassTracker::add_window(const EntryWindow& w) {
  if (!(w.to > w.from)) throw std::invalid_argument("PassTracker: window " + w.name + " needs to > from");
  windows_.push_back(w);
  WindowAcc a;
  for (auto& v : a.acc) v.assign(static_cast<std::size_t>(bins_), {});
  win_.push_back(std::move(a));
  return windows_.size() - 1;
}

DriftColumns PassTracker::table(std::size_t min_count) const {
  DriftColumns d;
  append_columns(d, acc_, x_min_, x_max_, bins_, min_count);
  return d;
}

DriftColumns PassTracker::window_table(std::size_t w, std::size_t min_count) const {
  DriftColumns d;
  append_columns(d, win_.at(w).acc, x_min_, x_max_, bins_, min_count);
  return d;
}

void PassTracker::append_columns(DriftColumns& d, const std::vector<Acc> (&acc)[2], double x_min, double x_max,
                                 int bins, std::size_t min_count) {
  const double w = (x_max - x_min) / bins, m = static_cast<double>(min_count);
  for (int b = 0; b < bins; ++b) {
    const auto& s = acc[0][static_cast<std::size_t>(b)];
    const auto& l = acc[1][static_cast<std::size_t>(b)];
    if (s.n < std::max(2.0, m) || l.n < std::max(2.0, m)) continue;
    auto mean = [](const Acc& a) { return a.sum / a.n; };
    auto var = [&](const Acc& a) { return std::max(0.0, (a.sum2 - a.sum * a.sum / a.n) / (a.n - 1)); };
    d.x_m.push_back(x_min + (b + 0.5) * w);
    d.mean_dx_small_m.push_back(mean(s));
    d.mean_dx_large_m.push_back(mean(l));
    d.var_dx_small_m2.push_back(var(s));
    d.var_dx_large_m2.push_back(var(l));
    d.pass_period_small_s.push_back(s.period / s.n);
    d.pass_period_large_s.push_back(l.period / l.n);
    d.pass_period_s.push_back((s.period + l.period) / (s.n + l.n));
    d.n_small.push_back(s.n);
    d.n_large.push_back(l.n);
    d.se_dx_small_m.push_back(std::sqrt(var(s) / s.n));
    d.se_dx_large_m.push_back(std::sqrt(var(l) / l.n));
  }
}

PassTracker::StateColumns PassTracker::state_table(std::size_t min_count) const {
  StateColumns out;
  for (int cb = 0; cb < kStateBins; ++cb) {
    // The x-only table's rows, for the passes of one composition bin.
    std::vector<Acc> one[2];
    for (int sp = 0; sp < 2; ++sp)
      for (int b = 0; b < bins_; ++b) one[sp].push_back(state_acc_[sp][static_cast<std::size_t>(b * kStateBins + cb)]);
    append_columns(out.drift, one, x_min_, x_max_, bins_, min_count);
    out.c_large.resize(out.drift.x_m.size(), (cb + 0.5) / kStateBins);
  }
  return out;
}

using binary::get;
using binary::get_vec;
using binary::put;
using binary::put_vec;

constexpr std::uint64_t kWindowsTag = 0x31574e4957545244ULL;  // "DRTWINW1"
constexpr std::uint64_t kStateTag = 0x3154415453545244ULL;    // "DRTSTAT1"

void PassTracker::save(std::ostream& o) const {
  put_vec(o, flowing_);
  put_vec(o, entry_x_);
  put_vec(o, entry_t_);
  put_vec(o, acc_[0]);
  put_vec(o, acc_[1]);
  put(o, passes_);
  put(o, primed_);
  // The windows: an optional section, so checkpoints from before it still load.
  put(o, kWindowsTag);
  put(o, static_cast<std::uint64_t>(windows_.size()));
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    put(o, windows_[w].from);
    put(o, windows_[w].to);
    put_vec(o, win_[w].acc[0]);
    put_vec(o, win_[w].acc[1]);
    put(o, win_[w].passes);
  }
  put(o, windows_recorded_);
  // The drift by state: optional too.
  put(o, kStateTag);
  put_vec(o, entry_c_);
  put_vec(o, state_acc_[0]);
  put_vec(o, state_acc_[1]);
  put_vec(o, comp_x_);
  put_vec(o, comp_c_);
  put(o, state_passes_);
  put(o, state_recorded_);
}

void PassTracker::load(std::istream& in) {
  get_vec(in, flowing_);
  get_vec(in, entry_x_);
  get_vec(in, entry_t_);
  get_vec(in, acc_[0]);
  get_vec(in, acc_[1]);
  get(in, passes_);
  binary::get_flag(in, primed_);
  if (acc_[0].size() != static_cast<std::size_t>(bins_) || acc_[1].size() != static_cast<std::size_t>(bins_))
    throw CheckpointError(CheckpointFault::foreign, "checkpoint: drift tracker does not match the case");
  if (entry_x_.size() != flowing_.size() || entry_t_.size() != flowing_.size()) binary::corrupt("drift tracker arrays");
  // Sections a checkpoint may lack: their statistics would miss the passes before the resume.
  const auto no_state_section = [&] {
    state_recorded_ = false;
    entry_c_.assign(flowing_.size(), NAN);
  };
  if (!binary::take_tag(in, kWindowsTag)) {
    windows_recorded_ = false;  // written before windows existed
    no_state_section();
    return;
  }
  std::uint64_t n = 0;
  get(in, n);
  if (n != windows_.size())
    throw CheckpointError(CheckpointFault::foreign, "checkpoint: drift windows (" + std::to_string(n) +
                             ") do not match the run's (" + std::to_string(windows_.size()) + ")");
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    double from = 0, to = 0;
    get(in, from);
    get(in, to);
    if (from != windows_[w].from || to != windows_[w].to)
      throw CheckpointError(CheckpointFault::foreign, "checkpoint: drift window " + windows_[w].name + " differs from the run's");
    get_vec(in, win_[w].acc[0]);
    get_vec(in, win_[w].acc[1]);
    get(in, win_[w].passes);
    if (win_[w].acc[0].size() != static_cast<std::size_t>(bins_) || win_[w].acc[1].size() != static_cast<std::size_t>(bins_))
      throw CheckpointError(CheckpointFault::foreign, "checkpoint: drift window " + windows_[w].name + " does not match the case");
  }
  binary::get_flag(in, windows_recorded_);
  if (!binary::take_tag(in, kStateTag)) {  // written before the state table existed
    no_state_section();
    return;
  }
  get_vec(in, entry_c_);
  get_vec(in, state_acc_[0]);
  get_vec(in, state_acc_[1]);
  get_vec(in, comp_x_);
  get_vec(in, comp_c_);
  get(in, state_passes_);
  binary::get_flag(in, state_recorded_);
  const auto cells = static_cast<std::size_t>(bins_ * kStateBins);
  if (state_acc_[0].size() != cells || state_acc_[1].size() != cells)
    throw CheckpointError(CheckpointFault::foreign, "checkpoint: drift-by-state table does not match the case");
  if (entry_c_.size() != flowing_.size() || comp_x_.size() != comp_c_.size()) binary::corrupt("drift tracker state arrays");
}

namespace {
// Rows of a drift table, optionally after a first column (the state table's c_large).
void write_rows(const std::string& path, const DriftColumns& d, const std::vector<double>* first) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << (first ? "c_large," : "") << kDriftCsvHeader << "\n";
    char line[512];
    for (std::size_t k = 0; k < d.x_m.size(); ++k) {
      if (first) {
        std::snprintf(line, sizeof line, "%.10g,", (*first)[k]);
        f << line;
      }
      std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.0f,%.0f\n",
                    d.x_m[k], d.mean_dx_small_m[k], d.mean_dx_large_m[k], d.var_dx_small_m2[k],
                    d.var_dx_large_m2[k], d.pass_period_s[k], d.pass_period_small_s[k],
                    d.pass_period_large_s[k], d.n_small[k], d.n_large[k]);
      f << line;
    }
    if (!f) throw std::runtime_error("writing " + tmp + " failed");
  }
  std::filesystem::rename(tmp, path);
}
}  // namespace

void write_drift_csv(const std::string& path, const DriftColumns& d) { write_rows(path, d, nullptr); }

void write_state_csv(const std::string& path, const PassTracker::StateColumns& s) {
  write_rows(path, s.drift, &s.c_large);
}

}  // namespace dem
