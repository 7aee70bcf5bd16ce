#include "h5/vocabulary.hpp"

#include <map>
#include <regex>
#include <utility>

#include "h5/h5.hpp"

namespace h5 {

namespace {
using Table = std::map<std::string, DatasetMeaning>;

const Table kSeries = {
    {"time", {"s", "rotation time: steps since rotation began times the time step"}},
    {"segregation_index", {"1", "axial segregation index I (paper Eq. 1): > 0 large at the poles (LSL), < 0 small at the poles (SLS)"}},
    {"angle_of_repose_deg", {"deg", "angle of the fitted free surface to the horizontal"}},
    {"flowing_layer_m", {"m", "thickness of the flowing layer at the surface's centre"}},
    {"surface_speed_m_s", {"m/s", "mean downhill speed of the particles at the free surface"}},
    {"radial_segregation", {"1", "how much the large particles have gathered at the surface (0: mixed)"}},
    {"core_segregation", {"1", "how much the small particles have gathered in the core (0: mixed)"}},
    {"wall_corotation", {"1", "speed of the particles at the wall as a share of the wall's"}},
    {"bed_corotation", {"1", "speed of the bed below the flowing layer as a share of solid-body rotation"}},
    {"max_overlap", {"1", "largest contact overlap, as a share of r_i + r_j"}},
    {"outside", {"1", "free particles outside the tumbler (a count)"}},
    {"wall_work_J", {"J", "work done by the wall on the particles since rotation began"}},
    {"dissipation_J", {"J", "energy dissipated by the dashpots and by friction since rotation began"}},
    {"mechanical_energy_change_J", {"J", "change of the particles' kinetic and potential energy since rotation began"}},
    {"energy_residual", {"1", "energy budget residual (dE - W + D) / |W|"}},
};
const Table kSnapshot = {
    {"x", {"m", "position on the rotation axis"}},
    {"y", {"m", "horizontal position across the axis"}},
    {"z", {"m", "height (gravity along -z)"}},
    {"vx", {"m/s", "velocity along x"}},
    {"vy", {"m/s", "velocity along y"}},
    {"vz", {"m/s", "velocity along z"}},
    {"wx", {"rad/s", "angular velocity about x"}},
    {"wy", {"rad/s", "angular velocity about y"}},
    {"wz", {"rad/s", "angular velocity about z"}},
    {"radius", {"m", "particle radius"}},
    {"species", {"1", "0 small, 1 large, -1 rough-wall particle"}},
    {"index", {"1", "the particle's slot in the simulation"}},
};
const Table kProfile = {
    {"x", {"m", "position of the plane on the rotation axis (a reduced-model prediction: the cell centre)"}},
    {"c_small", {"1", "share of the plane's intersection with the bed held by small particles"}},
    {"c_large", {"1", "share of the plane's intersection with the bed held by large particles"}},
};
const Table kSteady = {
    {"x", {"m", "cell centre on the rotation axis"}},
    {"c_small", {"1", "small-particle share of the analytic steady state (zero net flux)"}},
    {"c_large", {"1", "large-particle share of the analytic steady state (zero net flux)"}},
};
const Table kDrift = {
    {"x_m", {"m", "entry position on the axis (bin centre)"}},
    {"mean_dx_small_m", {"m", "mean axial displacement per pass through the flowing layer, small particles"}},
    {"mean_dx_large_m", {"m", "mean axial displacement per pass through the flowing layer, large particles"}},
    {"var_dx_small_m2", {"m^2", "variance of the axial displacement per pass, small particles"}},
    {"var_dx_large_m2", {"m^2", "variance of the axial displacement per pass, large particles"}},
    {"pass_period_s", {"s", "mean time from one entry into the flowing layer to the next"}},
    {"pass_period_small_s", {"s", "mean pass period, small particles"}},
    {"pass_period_large_s", {"s", "mean pass period, large particles"}},
    {"n_small", {"1", "passes of small particles counted in the bin"}},
    {"n_large", {"1", "passes of large particles counted in the bin"}},
    {"se_dx_small_m", {"m", "standard error of mean_dx_small_m"}},
    {"se_dx_large_m", {"m", "standard error of mean_dx_large_m"}},
    {"c_large", {"1", "drift_state: centre of the bin of the large-particle share of the axial profile at the pass's entry x"}},
};
const Table kStarts = {
    {"point", {"1", "start point: 0-3 at x = 0, 0.2R, 0.4R, 0.6R (4-7 the same, halfway up the chord)"}},
    {"species", {"1", "0 small, 1 large"}},
    {"x0_m", {"m", "mean start position, x"}},
    {"y0_m", {"m", "mean start position, y"}},
    {"z0_m", {"m", "mean start position, z"}},
    {"started", {"1", "trajectories started here"}},
    {"ended", {"1", "of them, those whose first pass ended within one turn"}},
    {"end_tau_s", {"s", "mean time to the end of the first pass"}},
    {"end_dx_m", {"m", "mean axial displacement at the end of the first pass"}},
    {"end_dy_m", {"m", "mean displacement along y at the end of the first pass"}},
    {"end_dz_m", {"m", "mean displacement along z at the end of the first pass"}},
    {"end_dx_se_m", {"m", "standard error of end_dx_m"}},
};

DatasetMeaning trajectory_curve(const std::string& name) {
  if (name == "tau_s") return {"s", "time since the trajectories' start"};
  static const std::regex curve("p([0-9]+)_(small|large)_(dx_m|dy_m|dz_m|count)");
  std::smatch m;
  if (!std::regex_match(name, m, curve)) return {};
  const std::string what = m[3] == "count" ? "trajectories still followed" : "mean displacement along " + m[3].str().substr(1, 1);
  return {m[3] == "count" ? "1" : "m", what + " from start point " + m[1].str() + ", " + m[2].str() + " particles"};
}
}  // namespace

DatasetMeaning dataset_meaning(const std::string& group, const std::string& name) {
  const Table* t = group == "series"              ? &kSeries
                   : group == "snapshots"         ? &kSnapshot
                   : group == "profiles"          ? &kProfile
                   : group == "trajectory_starts" ? &kStarts
                   : group == "steady_analytic"   ? &kSteady
                   : group.rfind("drift", 0) == 0 ? &kDrift
                                                  : nullptr;
  if (group == "trajectories") return trajectory_curve(name);
  if (!t) return {};
  const auto it = t->find(name);
  return it == t->end() ? DatasetMeaning{} : it->second;
}

void describe(hid_t group, const std::string& group_name, const std::string& name) {
  const DatasetMeaning m = dataset_meaning(group_name, name);
  if (m.units.empty()) return;
  Handle d(check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
  write_attribute(d.get(), "units", m.units);
  write_attribute(d.get(), "description", m.description);
}

}  // namespace h5
