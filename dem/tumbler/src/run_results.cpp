#include "dem/tumbler/run_results.hpp"

#include <filesystem>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dem/analysis/analysis.hpp"

namespace dem {

void summarise_series(RunSummary& r, const Columns& s, const Case& c) {
  const auto& t = s.at("time");
  r.simulated = t.empty() ? 0 : t.back();
  const double t_flow = 0.25 * 60.0 / c.rpm;  // after the start-up of the flow
  auto mean_after = [&](const std::string& name) {
    double acc = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t_flow && std::isfinite(s.at(name)[k])) acc += s.at(name)[k], ++n;
    return n ? acc / n : NAN;
  };
  r.angle_of_repose = mean_after("angle_of_repose_deg");
  r.flowing_layer = mean_after("flowing_layer_m");
  r.surface_speed = mean_after("surface_speed_m_s");
  r.corotation = mean_after("wall_corotation");
  r.bed_corotation = mean_after("bed_corotation");
  // Slip: the layer at the wall turns at less than half the wall's rate (bed_slips). Slumping:
  // flow_slumps on the surface speed after the first quarter turn.
  r.slipping = bed_slips(r.corotation);
  std::vector<double> u_flow;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_flow) u_flow.push_back(s.at("surface_speed_m_s")[k]);
  r.slumping = flow_slumps(u_flow);
  bool residual = false;
  r.energy_residual_max = 0;
  for (double v : s.at("energy_residual"))
    if (std::isfinite(v)) r.energy_residual_max = std::max(r.energy_residual_max, std::fabs(v)), residual = true;
  if (!residual || !c.energy_budget) r.energy_residual_max = NAN;
  for (double v : s.at("max_overlap")) r.max_overlap = std::max(r.max_overlap, v);
  const auto& rs = s.at("core_segregation");
  r.radially_segregated = !rs.empty() && rs.back() > kRadialThreshold;
  r.settled = settled_test(t, s.at("segregation_index"), kSettledWindow);
  for (std::size_t k = 1, n = t.size(); n > 0 && k <= 8; ++k) {
    const std::size_t at = k * n / 8 - (k * n / 8 > 0 ? 1 : 0);
    if (r.index_so_far.empty() || r.index_so_far.back()[0] != t[at]) r.index_so_far.push_back({t[at], s.at("segregation_index")[at]});
  }
  if (!r.settled.settled) r.pattern = "transient";
  else if (r.settled.i_inf > kPatternThreshold) r.pattern = "LSL";
  else if (r.settled.i_inf < -kPatternThreshold) r.pattern = "SLS";
  else r.pattern = "none";
}

Attributes result_attributes(const RunSummary& r) {
  return {{"I_inf", r.settled.i_inf}, {"I_inf_error", r.settled.i_inf_error}, {"I_fluctuation", r.settled.fluctuation},
          {"settled", std::int64_t(r.settled.settled)}, {"pattern", r.pattern},
          {"angle_of_repose_deg", r.angle_of_repose}, {"flowing_layer_m", r.flowing_layer},
          {"surface_speed_m_s", r.surface_speed}, {"wall_corotation", r.corotation},
          {"bed_corotation", r.bed_corotation}, {"slipping", std::int64_t(r.slipping)},
          {"slumping", std::int64_t(r.slumping)}, {"energy_residual_max", r.energy_residual_max}};
}

Columns drift_columns(const DriftColumns& d) {
  return {{"x_m", d.x_m}, {"mean_dx_small_m", d.mean_dx_small_m}, {"mean_dx_large_m", d.mean_dx_large_m},
          {"var_dx_small_m2", d.var_dx_small_m2}, {"var_dx_large_m2", d.var_dx_large_m2},
          {"pass_period_s", d.pass_period_s}, {"pass_period_small_s", d.pass_period_small_s},
          {"pass_period_large_s", d.pass_period_large_s}, {"n_small", d.n_small}, {"n_large", d.n_large},
          {"se_dx_small_m", d.se_dx_small_m}, {"se_dx_large_m", d.se_dx_large_m}};
}

void write_state_drift(RunFile& file, const PassTracker& tracker, const std::string& base) {
  const bool recorded = tracker.state_recorded();
  const PassTracker::StateColumns st = recorded ? tracker.state_table() : PassTracker::StateColumns{};
  Columns cols = drift_columns(st.drift);
  cols["c_large"] = st.c_large;
  file.write_table("drift_state", cols, {{"passes", static_cast<std::int64_t>(recorded ? tracker.state_passes() : 0)}});
  if (!recorded) file.set_attribute("drift_state", std::string("not recorded: resumed from a checkpoint that predates it"));
  write_state_drift_csv(tracker, base);
}

void write_state_drift_csv(const PassTracker& tracker, const std::string& base) {
  if (!tracker.state_recorded()) return;
  if (const auto st = tracker.state_table(); !st.c_large.empty()) write_state_csv(base + "_drift_state.csv", st);
}

std::string run_base(const std::string& h5) {
  const std::filesystem::path p(h5);
  return (p.parent_path() / p.stem()).string();
}

std::vector<std::string> side_outputs(const std::string& h5, double rpm) {
  const std::string b = run_base(h5);
  std::vector<std::string> out;
  for (const char* suffix : {"_surface.png", "_section.png", "_index.png", "_profiles.png", "_trajectories_top.png",
                             "_trajectories_side.png", "_drift.csv", "_drift_state.csv"})
    out.push_back(b + suffix);
  for (const auto& w : standard_windows(rpm)) out.push_back(b + "_" + w.name + ".csv");
  return out;
}

}  // namespace dem
