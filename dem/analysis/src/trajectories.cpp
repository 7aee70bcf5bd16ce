#include "dem/analysis/trajectories.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

#include "dem/analysis/analysis.hpp"
#include "dem/engine/binary_io.hpp"
#include "dem/engine/species.hpp"

namespace dem {

TrajectorySettings TrajectorySettings::for_tumbler(double R, double rpm, double interval, bool upstream) {
  TrajectorySettings s;
  s.tumbler_radius = R;
  s.x_starts = {0.0, 0.2 * R, 0.4 * R, 0.6 * R};
  s.chord.assign(s.x_starts.size(), 0.0);
  if (upstream)
    for (std::size_t k = 0, n = s.x_starts.size(); k < n; ++k) s.x_starts.push_back(s.x_starts[k]), s.chord.push_back(0.5);
  s.follow = 60.0 / rpm;
  s.interval = interval;
  s.criterion = PassCriterion::for_tumbler(rpm * 2.0 * std::numbers::pi / 60.0, R);
  return s;
}

Vec3 trajectory_start_point(double z0, double angle_deg, double x, double depth, double R, double chord) {
  FreeSurface s;
  s.z0 = z0;
  s.angle_deg = angle_deg;
  const Vec3 n = s.normal();
  // The surface plane n · q = n.z z0; its point nearest the axis in the slice x is (n.z z0) n,
  // the chord's midpoint; the chord ends on the slice's circle of radius sqrt(R² − x²).
  const double m = n.z * z0;
  Vec3 q = Vec3{x, 0.0, 0.0} + (m - depth) * n;
  if (chord != 0.0) q = q - chord * std::sqrt(std::max(0.0, R * R - x * x - m * m)) * s.downhill();
  return q;
}

TrajectoryAverager::TrajectoryAverager(std::size_t n, const TrajectorySettings& s)
    : s_(s), busy_(n, 0), sums_(2 * s.x_starts.size()) {
  if (!(s.interval > 0) || !(s.follow > 0) || !(s.to >= s.from) || !(s.radius > 0) || s.depth < 0 ||
      !(s.tumbler_radius > 0))
    throw std::invalid_argument("TrajectoryAverager: need interval > 0, follow > 0, to >= from, radius > 0, depth >= 0, tumbler_radius > 0");
  if (!(s.criterion.enter > s.criterion.leave && s.criterion.leave >= 0))
    throw std::invalid_argument("TrajectoryAverager: need enter > leave >= 0");
  if (!s_.chord.empty() && s_.chord.size() != s_.x_starts.size())
    throw std::invalid_argument("TrajectoryAverager: need one chord position per start point (or none)");
  for (double u : s_.chord)
    if (!(u >= -1.0 && u <= 1.0)) throw std::invalid_argument("TrajectoryAverager: chord positions must be in [-1, 1]");
  samples_ = static_cast<std::uint64_t>(std::llround(s.follow / s.interval)) + 1;
  for (auto& q : sums_) q.n.assign(samples_, 0.0), q.dx.assign(samples_, 0.0), q.dy.assign(samples_, 0.0), q.dz.assign(samples_, 0.0);
}

void TrajectoryAverager::observe(std::uint64_t tick, const Particles& p, double omega) {
  // Follow the active trajectories (in start order: the sums are bit-reproducible).
  std::size_t kept = 0;
  for (std::size_t a = 0; a < active_.size(); ++a) {
    Active& t = active_[a];
    const std::size_t i = t.particle;
    const std::uint64_t k = tick - t.start_tick;
    // A start after this tick, or one followed past its last sample, comes only from a damaged
    // checkpoint whose checksum could not be checked (written before format 1).
    if (tick < t.start_tick || k >= samples_ || i >= p.size())
      throw std::runtime_error("averaged trajectories: followed particle " + std::to_string(i) + " started at tick " +
                               std::to_string(t.start_tick) + ", now " + std::to_string(tick) + " (a damaged checkpoint?)");
    const Vec3 r = p.position(i), v = p.velocity(i);
    const int sp = p.species[i] == kLarge ? 1 : 0;
    Sums& q = sums(t.point, sp);
    const double dx = r.x - t.sx, dy = r.y - t.sy, dz = r.z - t.sz;
    if (!t.ended && k > 0) {
      if (t.flowing) {
        if (!departs_from_rotation(r, v, omega, s_.criterion.leave)) t.flowing = 0, t.left = 1;
      } else if (departs_from_rotation(r, v, omega, s_.criterion.enter)) {
        t.flowing = 1;
        if (t.left) {  // re-entry: the first pass through the layer and the bed ends here
          t.ended = 1;
          q.ended += 1;
          q.end_tau += static_cast<double>(k) * s_.interval;
          q.end_dx += dx;
          q.end_dx2 += dx * dx;
          q.end_dy += dy;
          q.end_dz += dz;
        }
      }
    }
    q.n[k] += 1;
    q.dx[k] += dx;
    q.dy[k] += dy;
    q.dz[k] += dz;
    if (k + 1 >= samples_) {
      busy_[i] = 0;
      continue;
    }
    active_[kept++] = t;
  }
  active_.resize(kept);

  // New starts within the start window.
  const double t = static_cast<double>(tick) * s_.interval;
  if (t < s_.from || t > s_.to || s_.x_starts.empty()) return;
  const FreeSurface fs = fit_free_surface(p, s_.tumbler_radius);
  if (!fs.valid) return;
  std::vector<Vec3> points;
  for (std::size_t k = 0; k < s_.x_starts.size(); ++k)
    points.push_back(trajectory_start_point(fs.z0, fs.angle_deg, s_.x_starts[k], s_.depth, s_.tumbler_radius,
                                            s_.chord.empty() ? 0.0 : s_.chord[k]));
  const double r2 = s_.radius * s_.radius;
  for (std::size_t i = 0; i < p.size() && i < busy_.size(); ++i) {
    if (busy_[i] || p.fixed(i) || p.species[i] < 0) continue;
    const Vec3 r = p.position(i);
    for (std::uint32_t k = 0; k < points.size(); ++k) {
      if (norm2(r - points[k]) > r2) continue;
      if (!departs_from_rotation(r, p.velocity(i), omega, s_.criterion.enter)) break;
      Active a;
      a.particle = static_cast<std::uint32_t>(i);
      a.point = k;
      a.start_tick = tick;
      a.sx = r.x, a.sy = r.y, a.sz = r.z;
      Sums& q = sums(k, p.species[i] == kLarge ? 1 : 0);
      q.started += 1;
      q.px += points[k].x, q.py += points[k].y, q.pz += points[k].z;
      q.n[0] += 1;  // τ = 0: zero displacement
      busy_[i] = 1;
      active_.push_back(a);
      break;
    }
  }
}

void TrajectoryAverager::permute(const std::vector<std::size_t>& order) {
  if (order.size() != busy_.size()) throw std::invalid_argument("TrajectoryAverager::permute: wrong size");
  std::vector<std::uint32_t> to(order.size());
  std::vector<std::uint8_t> busy(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    to[order[k]] = static_cast<std::uint32_t>(k);
    busy[k] = busy_[order[k]];
  }
  busy_ = std::move(busy);
  for (auto& a : active_) a.particle = to[a.particle];  // the start order (the sums') stays
}

std::vector<AveragedTrajectory> TrajectoryAverager::result() const {
  std::vector<AveragedTrajectory> out;
  for (std::size_t k = 0; k < s_.x_starts.size(); ++k)
    for (int sp = 0; sp < 2; ++sp) {
      const Sums& q = sums_[2 * k + static_cast<std::size_t>(sp)];
      AveragedTrajectory a;
      a.point = static_cast<int>(k);
      a.species = sp;
      a.started = q.started;
      a.ended = q.ended;
      if (q.started > 0) a.x0 = q.px / q.started, a.y0 = q.py / q.started, a.z0 = q.pz / q.started;
      else a.x0 = s_.x_starts[k], a.y0 = NAN, a.z0 = NAN;
      for (std::uint64_t j = 0; j < samples_; ++j) {
        a.tau.push_back(static_cast<double>(j) * s_.interval);
        a.count.push_back(q.n[j]);
        const double n = q.n[j];
        a.dx.push_back(n > 0 ? q.dx[j] / n : NAN);
        a.dy.push_back(n > 0 ? q.dy[j] / n : NAN);
        a.dz.push_back(n > 0 ? q.dz[j] / n : NAN);
      }
      if (q.ended > 0) {
        a.end_tau = q.end_tau / q.ended;
        a.end_dx = q.end_dx / q.ended;
        a.end_dy = q.end_dy / q.ended;
        a.end_dz = q.end_dz / q.ended;
        if (q.ended > 1)
          a.end_dx_se = std::sqrt(std::max(0.0, (q.end_dx2 - q.end_dx * q.end_dx / q.ended) / (q.ended - 1)) / q.ended);
      }
      out.push_back(std::move(a));
    }
  return out;
}

namespace {
constexpr std::uint64_t kTrajectoryTag = 0x314a415254475641ULL;  // "AVGTRAJ1"
}

void TrajectoryAverager::save(std::ostream& o) const {
  using binary::put;
  using binary::put_vec;
  put(o, kTrajectoryTag);
  put(o, samples_);
  put(o, static_cast<std::uint64_t>(sums_.size()));
  put_vec(o, busy_);
  put_vec(o, active_);
  for (const Sums& q : sums_) {
    put_vec(o, q.n);
    put_vec(o, q.dx);
    put_vec(o, q.dy);
    put_vec(o, q.dz);
    for (double v : {q.started, q.ended, q.end_tau, q.end_dx, q.end_dx2, q.end_dy, q.end_dz, q.px, q.py, q.pz}) put(o, v);
  }
  put(o, recorded_);
}

void TrajectoryAverager::load(std::istream& in) {
  using binary::get;
  using binary::get_vec;
  if (!binary::take_tag(in, kTrajectoryTag)) {
    recorded_ = false;  // a checkpoint from before the averaged trajectories
    return;
  }
  std::uint64_t samples = 0, n = 0;
  get(in, samples);
  get(in, n);
  if (samples != samples_ || n != sums_.size())
    throw CheckpointError(CheckpointFault::foreign, "checkpoint: averaged trajectories do not match the case (" +
                             std::to_string(samples) + " samples, " + std::to_string(n) +
                             " curves; expected " + std::to_string(samples_) + ", " +
                             std::to_string(sums_.size()) + ")");
  get_vec(in, busy_);
  get_vec(in, active_);
  for (Sums& q : sums_) {
    get_vec(in, q.n);
    get_vec(in, q.dx);
    get_vec(in, q.dy);
    get_vec(in, q.dz);
    for (double* v : {&q.started, &q.ended, &q.end_tau, &q.end_dx, &q.end_dx2, &q.end_dy, &q.end_dz, &q.px, &q.py, &q.pz}) get(in, *v);
    if (q.n.size() != samples_ || q.dx.size() != samples_ || q.dy.size() != samples_ || q.dz.size() != samples_)
      binary::corrupt("averaged trajectory samples");
  }
  binary::get_flag(in, recorded_);
  // Each followed particle exists, is marked busy, and starts at one of the points.
  for (const Active& a : active_)
    if (a.particle >= busy_.size() || !busy_[a.particle] || 2 * std::size_t{a.point} + 1 >= sums_.size() ||
        a.flowing > 1 || a.left > 1 || a.ended > 1)
      binary::corrupt("followed particle " + std::to_string(a.particle));
}

}  // namespace dem
