// The observables of a tumbler state that two codes are compared on, computed by one function from
// dem::Particles, whichever code produced them (our simulation, or a LAMMPS dump read by
// dem/peers/lammps_dump.hpp): kinetic energy (translational and rotational), the dynamic angle of
// repose, the surface velocity and the flowing-layer thickness of dem/analysis/analysis.hpp with
// the settings `tumbler run` uses, and the centroid angle LAMMPS's bench deck prints. And time
// means with standard errors from block averages.
#pragma once

#include <string>
#include <vector>

#include "dem/engine/particles.hpp"

namespace dem {

struct ObservableSettings {
  double radius = 0.035;         // tumbler radius R [m]
  double large_diameter = 4e-3;  // surface layer = d_large, flowing-layer bin = d_large / 2 (as `tumbler run`)
};

struct TumblerObservables {
  double ke_translational = 0;  // Σ m v²/2 over free particles [J]
  double ke_rotational = 0;     // Σ I ω²/2, I = 2/5 m r² [J]
  double angle_deg = NAN;       // fit_free_surface(...).angle_deg (NaN if the fit failed)
  double surface_velocity = NAN;    // surface_velocity(p, fs, d_large) [m/s]
  double flowing_layer = NAN;       // flowing_layer_thickness(p, fs, d_large / 2) [m]
  double centroid_angle_deg = NAN;  // atan2(y_cm, −z_cm) of the free particles' mass centre
};

TumblerObservables observe_tumbler(const Particles& p, const ObservableSettings& s);

// The observables by name, in a fixed order, with their units for tables ("J", "deg", "m/s", "m").
struct ObservableInfo {
  const char* key;
  const char* unit;
  double TumblerObservables::*member;
};
const std::vector<ObservableInfo>& observable_list();

// Time mean over [t0, t1) of a sampled series, from `blocks` blocks of equal length: mean of the
// block means and its standard error sd(block means)/√blocks. NaN samples are skipped (counted);
// a block without a finite sample makes the result invalid (mean and se NaN).
struct BlockMean {
  double mean = NAN, se = NAN;
  int blocks = 0;
  std::size_t samples = 0, skipped = 0;
  bool valid = false;
};
BlockMean block_mean(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1, int blocks);

// (a − b) / √(se_a² + se_b²); NaN when either is invalid or both SEs are 0 and a ≠ b (then ±inf
// would mislead: the spread is unknown). 0 when a == b exactly.
double difference_in_se(const BlockMean& a, const BlockMean& b);

}  // namespace dem
