// The memory order of Simulation's particles: the periodic spatial re-sort (docs/performance.md,
// "How the fast path works, and why": spatial re-sort).
#include "dem/engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace dem {

namespace {
// The low 21 bits of v on the even bits (2-D Morton interleave).
std::uint64_t spread2(std::uint64_t v) {
  v &= 0x1FFFFF;
  v = (v | (v << 16)) & 0x0000FFFF0000FFFFULL;
  v = (v | (v << 8)) & 0x00FF00FF00FF00FFULL;
  v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0FULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}
std::uint64_t cell_index(double v, double lo, double w) {
  const double c = std::floor((v - lo) / w);
  if (!(c >= 0.0)) return 0;  // also NaN
  return c > 2097151.0 ? 2097151 : static_cast<std::uint64_t>(c);
}
}  // namespace

std::vector<std::size_t> Simulation::spatial_order() const {
  // The key depends on positions and radii only (not on the skin), so runs with any skin or
  // thread count sort alike. x-major keeps the lanes' axial halves (refresh_pair_constants).
  const std::size_t n = p_.size();
  std::vector<std::size_t> order(n), free;
  std::iota(order.begin(), order.end(), std::size_t{0});
  double rmax = 0.0, lo[3] = {INFINITY, INFINITY, INFINITY};
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.fixed(i)) continue;
    free.push_back(i);
    rmax = std::max(rmax, p_.radius[i]);
    lo[0] = std::min(lo[0], p_.x[i]);
    lo[1] = std::min(lo[1], p_.y[i]);
    lo[2] = std::min(lo[2], p_.z[i]);
  }
  if (free.size() < 2 || !(rmax > 0.0)) return order;
  const double w = 2.0 * rmax;
  std::vector<std::uint64_t> key(n, 0);
  for (std::size_t i : free)
    key[i] = (cell_index(p_.x[i], lo[0], w) << 42) |
             (spread2(cell_index(p_.y[i], lo[1], w)) << 1) | spread2(cell_index(p_.z[i], lo[2], w));
  std::vector<std::size_t> sorted = free;
  std::stable_sort(sorted.begin(), sorted.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  for (std::size_t k = 0; k < free.size(); ++k) order[free[k]] = sorted[k];  // into the free slots
  return order;
}

void Simulation::resort() {
  reorder(spatial_order());
  balance_lanes();
  ++resorts_;
}

void Simulation::balance_lanes() {
  const std::size_t n = p_.size();
  std::vector<std::size_t> row(n, 0);
  std::size_t total = 0;
  for (const auto& [i, j] : pairs_) {
    const Vec3 d = p_.position(i) - p_.position(j);
    const double reach = p_.radius[i] + p_.radius[j];
    if (norm2(d) < reach * reach) ++row[i], ++total;
  }
  for (const auto& c : wall_candidates_)
    if (touch(walls_[c.wall], p_.position(c.i), p_.radius[c.i])) ++row[c.i], ++total;
  if (total == 0) return;  // nothing to balance: keep the split
  std::size_t split = 0;
  for (std::size_t seen = 0; split < n && 2 * seen < total; ++split) seen += row[split];
  lane_split_ = split;
  store_near_history();
  refresh_pair_constants();
}

void Simulation::reorder(const std::vector<std::size_t>& order) {
  const std::size_t n = p_.size();
  if (order.size() != n) throw std::invalid_argument("Simulation::reorder: order has the wrong size");
  std::vector<std::uint32_t> to(n, UINT32_MAX);  // old slot -> new slot
  for (std::size_t k = 0; k < n; ++k) {
    if (order[k] >= n || to[order[k]] != UINT32_MAX)
      throw std::invalid_argument("Simulation::reorder: not a permutation");
    to[order[k]] = static_cast<std::uint32_t>(k);
  }
  store_near_history();
  p_.permute(order);
  const auto apply = [&](auto& a) {
    if (a.size() != n) return;  // e.g. ref_x_ before set_fixed_rotation
    auto b = a;
    for (std::size_t k = 0; k < n; ++k) b[k] = a[order[k]];
    a = std::move(b);
  };
  apply(x0_);
  apply(y0_);
  apply(z0_);
  apply(ref_x_);
  apply(ref_y_);
  apply(ref_z_);
  apply(include_);
  apply(ids_);
  // Pairs keep i < j: a swapped pair sees ζ from the other side, −ζ (0 − ζ: +0 stays +0, as
  // the force loop's reset leaves it).
  std::vector<Pair> pairs(pairs_.size());
  std::vector<Vec3> hist(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    std::uint32_t a = to[pairs_[k].i], b = to[pairs_[k].j];
    Vec3 h = pair_history_[k];
    if (a > b) {
      std::swap(a, b);
      h = {0.0 - h.x, 0.0 - h.y, 0.0 - h.z};
    }
    pairs[k] = {a, b};
    hist[k] = h;
  }
  std::vector<std::size_t> idx(pairs.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return pairs[a] < pairs[b]; });
  for (std::size_t k = 0; k < idx.size(); ++k) {
    pairs_[k] = pairs[idx[k]];
    pair_history_[k] = hist[idx[k]];
  }
  for (auto& c : wall_candidates_) c.i = to[c.i];
  std::sort(wall_candidates_.begin(), wall_candidates_.end(), [](const WallCandidate& a, const WallCandidate& b) {
    return a.wall != b.wall ? a.wall < b.wall : a.i < b.i;
  });
  refresh_pair_constants();
}

Particles Simulation::particles_by_id() const {
  std::vector<std::size_t> order(p_.size());
  for (std::size_t k = 0; k < ids_.size(); ++k) order[ids_[k]] = k;
  Particles q = p_;
  q.permute(order);
  return q;
}

std::vector<std::size_t> Simulation::permutation_since(const std::vector<std::uint32_t>& old_ids) const {
  if (old_ids.size() != ids_.size()) throw std::invalid_argument("permutation_since: wrong size");
  std::vector<std::size_t> slot_of(ids_.size());
  for (std::size_t k = 0; k < old_ids.size(); ++k) slot_of[old_ids[k]] = k;
  std::vector<std::size_t> order(ids_.size());
  for (std::size_t k = 0; k < ids_.size(); ++k) order[k] = slot_of[ids_[k]];
  return order;
}

}  // namespace dem
