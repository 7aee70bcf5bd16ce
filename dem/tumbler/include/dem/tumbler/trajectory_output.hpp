// The averaged trajectories (dem/analysis/trajectories.hpp) as run-file tables and pictures.
//   /trajectories:       tau_s and, per start point k and species, p<k>_<small|large>_{dx_m, dy_m,
//                        dz_m, count} (mean displacement from the start point at τ)
//   /trajectory_starts:  one row per curve: point, species, x0_m, y0_m, z0_m, started, ended,
//                        end_tau_s, end_dx_m, end_dy_m, end_dz_m, end_dx_se_m
//   <prefix>_top.png (x–y, seen along gravity: paper Fig. 9) and <prefix>_side.png (x–z: Fig. 10):
//   small particles dashed, large solid, × at the start point, ○ at the mean end of the first pass;
//   each curve drawn up to the mean end of the first pass (the whole followed span if none ended).
#pragma once

#include <string>
#include <vector>

#include "dem/io/run_file.hpp"
#include "dem/analysis/trajectories.hpp"

namespace dem {

Columns trajectory_curves(const std::vector<AveragedTrajectory>& t);
Columns trajectory_starts(const std::vector<AveragedTrajectory>& t);
void trajectories_png(const std::string& prefix, const std::vector<AveragedTrajectory>& t,
                      const std::string& title);

}  // namespace dem
