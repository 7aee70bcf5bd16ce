#include "dem/peers/lammps_types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "dem/engine/contact/law.hpp"
#include "dem/engine/species.hpp"

namespace dem {

double lammps_collision_time(double kn, double damping, double m_eff) {
  const double gamma = 0.5 * damping, w2 = kn / m_eff - gamma * gamma;
  return w2 > 0 ? std::numbers::pi / std::sqrt(w2) : INFINITY;  // overdamped: no rebound
}

double lammps_restitution(double kn, double damping, double m_eff) {
  return std::exp(-0.5 * damping * lammps_collision_time(kn, damping, m_eff));
}

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

double reduced(double a, double b) { return a * b / (a + b); }

}  // namespace

void refuse_unexportable(const Case& c, double tolerance) {
  if (!(tolerance >= 1e-3 && tolerance <= 0.2))
    throw std::invalid_argument("--tolerance = " + num(tolerance) +
                                ": must be in [0.001, 0.2] (a fraction of the collision time and restitution: 0.01 is 1 %)");
  if (c.contact.tangential != TangentialModel::cundall_strack)
    throw CaseError("contact.tangential = \"literal-sign\": LAMMPS's linear_history is the Cundall-Strack spring; "
                    "allowed for an export: \"cundall-strack\"");
  const double s_hi = c.small.diameter * (1 + c.small.polydispersity), l_lo = c.large.diameter * (1 - c.large.polydispersity);
  if (!(s_hi < l_lo))
    throw CaseError("particles.small.d_mm x (1 + polydispersity) = " + num(s_hi * 1e3) +
                    " mm reaches particles.large.d_mm x (1 - polydispersity) = " + num(l_lo * 1e3) +
                    " mm: the species' sizes overlap, so a LAMMPS dump (types and diameters, no species) could not be "
                    "read back; allowed for an export: size ranges that do not overlap");
}

namespace {

// The pair's range of reduced masses, its k_n from their geometric mean, and the deviations.
LammpsTypePair make_pair(int a, int b, double m_lo, double m_hi, double mu, const ContactLaw& law, const Case& c) {
  LammpsTypePair p;
  p.a = a;
  p.b = b;
  p.m_eff_min = m_lo;
  p.m_eff_max = m_hi;
  p.kn = law.normal_stiffness(std::sqrt(m_lo * m_hi));
  p.kt = c.contact.stiffness_ratio * p.kn;
  p.damping = 2.0 * law.gamma();
  p.mu = mu;
  // Δt_c' rises with m; both ends bound the pair.
  p.tc_min = lammps_collision_time(p.kn, p.damping, m_lo);
  p.tc_max = lammps_collision_time(p.kn, p.damping, m_hi);
  p.e_max = lammps_restitution(p.kn, p.damping, m_lo);
  p.e_min = lammps_restitution(p.kn, p.damping, m_hi);
  const double tc = c.contact.collision_time, e = c.contact.restitution;
  p.tc_deviation = std::max(std::fabs(p.tc_min / tc - 1), std::fabs(p.tc_max / tc - 1));
  p.e_deviation = std::max(std::fabs(p.e_min / e - 1), std::fabs(p.e_max / e - 1));
  return p;
}

LammpsTyping bin(const Particles& bed, std::size_t wall_particles, const Case& c, int bins) {
  const ContactLaw law(c.contact);
  LammpsTyping t;
  t.bins = bins;
  t.collision_time = c.contact.collision_time;
  t.restitution = c.contact.restitution;
  t.type_of.assign(bed.size(), 0);
  const auto mass = [&](double d) { return c.density * std::numbers::pi / 6.0 * d * d * d; };
  int next_id = 1;
  for (const int species : {kSmall, kLarge}) {
    double lo = INFINITY, hi = 0;
    for (std::size_t i = 0; i < bed.size(); ++i)
      if (bed.species[i] == species) lo = std::min(lo, 2 * bed.radius[i]), hi = std::max(hi, 2 * bed.radius[i]);
    if (!(hi > 0)) continue;
    const double span = std::log(hi / lo);
    std::vector<LammpsAtomType> bin_types(static_cast<std::size_t>(bins));
    std::vector<int> bin_of(bed.size(), -1);
    for (std::size_t i = 0; i < bed.size(); ++i) {
      if (bed.species[i] != species) continue;
      const double d = 2 * bed.radius[i];
      const int k = span > 0 ? std::min(bins - 1, static_cast<int>(bins * std::log(d / lo) / span)) : 0;
      auto& bt = bin_types[static_cast<std::size_t>(k)];
      bt.d_min = bt.count ? std::min(bt.d_min, d) : d;
      bt.d_max = bt.count ? std::max(bt.d_max, d) : d;
      ++bt.count;
      bin_of[i] = k;
    }
    std::vector<int> id_of_bin(static_cast<std::size_t>(bins), 0);
    for (int k = 0; k < bins; ++k) {
      auto& bt = bin_types[static_cast<std::size_t>(k)];
      if (!bt.count) continue;  // an empty bin takes no type
      bt.id = next_id++;
      bt.species = species;
      bt.m_min = mass(bt.d_min);
      bt.m_max = mass(bt.d_max);
      id_of_bin[static_cast<std::size_t>(k)] = bt.id;
      t.types.push_back(bt);
    }
    for (std::size_t i = 0; i < bed.size(); ++i)
      if (bin_of[i] >= 0) t.type_of[i] = id_of_bin[static_cast<std::size_t>(bin_of[i])];
  }
  const std::size_t free_types = t.types.size();
  for (std::size_t i = 0; i < free_types; ++i)
    for (std::size_t j = i; j < free_types; ++j) {
      const auto &a = t.types[i], &b = t.types[j];
      t.pairs.push_back(make_pair(a.id, b.id, reduced(a.m_min, b.m_min), reduced(a.m_max, b.m_max), c.mu, law, c));
    }
  if (wall_particles > 0) {
    LammpsAtomType w;
    w.id = next_id;
    w.species = kWall;
    w.d_min = w.d_max = c.wall_particle_diameter;
    w.count = wall_particles;
    t.wall_type = w.id;
    t.types.push_back(w);
  }
  // Against the wall (smooth: b = 0; rough: its particles) m_eff = m_i, as in ours.
  for (std::size_t i = 0; i < free_types; ++i)
    t.pairs.push_back(make_pair(t.types[i].id, t.wall_type, t.types[i].m_min, t.types[i].m_max, c.mu_wall, law, c));
  for (std::size_t k = 0; k < t.pairs.size(); ++k) {
    if (t.pairs[k].tc_deviation > t.pairs[t.worst_tc].tc_deviation) t.worst_tc = k;
    if (t.pairs[k].e_deviation > t.pairs[t.worst_e].e_deviation) t.worst_e = k;
  }
  return t;
}
}  // namespace

LammpsTyping type_bed(const Particles& bed, std::size_t wall_particles, const Case& c, double tolerance) {
  refuse_unexportable(c, tolerance);
  for (int bins = 1; bins <= kMaxBinsPerSpecies; ++bins) {
    LammpsTyping t = bin(bed, wall_particles, c, bins);
    t.tolerance = tolerance;
    if (t.pairs.empty()) throw std::invalid_argument("the bed holds no free particle");
    if (t.pairs[t.worst_tc].tc_deviation <= tolerance && t.pairs[t.worst_e].e_deviation <= tolerance) return t;
  }
  const LammpsTyping t = bin(bed, wall_particles, c, kMaxBinsPerSpecies);
  throw std::invalid_argument("--tolerance = " + num(tolerance) + ": " + std::to_string(kMaxBinsPerSpecies) +
                              " types per species still leave a collision time " +
                              num(100 * t.pairs[t.worst_tc].tc_deviation) + " % from ours; allowed: [0.001, 0.2], "
                              "and at least that");
}

std::string describe_typing(const LammpsTyping& t) {
  std::size_t small = 0, large = 0;
  for (const auto& a : t.types) small += a.species == kSmall, large += a.species == kLarge;
  const auto who = [&](const LammpsTypePair& p) {
    return "types " + std::to_string(p.a) + "-" + (p.b == 0 ? std::string("wall") : std::to_string(p.b));
  };
  const auto& wt = t.pairs[t.worst_tc];
  const auto& we = t.pairs[t.worst_e];
  char line[640];
  std::snprintf(line, sizeof line,
                "%zu small + %zu large atom types (%d log-spaced diameter bins per species%s); over every pair the bed "
                "can form, the collision time is within %.3f %% of ours (worst %s: %.6g to %.6g s against %.6g s) and "
                "the restitution within %.3f %% (worst %s: %.5f to %.5f against %.5f); tolerance %.3g %%",
                small, large, t.bins, t.wall_type ? ", and one type for the rough wall's particles" : "",
                100 * wt.tc_deviation, who(wt).c_str(), wt.tc_min, wt.tc_max, t.collision_time, 100 * we.e_deviation,
                who(we).c_str(), we.e_min, we.e_max, t.restitution, 100 * t.tolerance);
  return line;
}

}  // namespace dem
