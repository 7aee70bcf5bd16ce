#include "dem/tumbler/trajectory_output.hpp"

#include <cmath>
#include <cstdio>

#include "dem/io/pictures.hpp"

namespace dem {

namespace {
std::string curve_name(const AveragedTrajectory& a) {
  return "p" + std::to_string(a.point) + (a.species ? "_large" : "_small");
}
}  // namespace

Columns trajectory_curves(const std::vector<AveragedTrajectory>& t) {
  Columns c{{"tau_s", t.empty() ? std::vector<double>{} : t.front().tau}};  // no starts: an empty table
  for (const auto& a : t) {
    const std::string n = curve_name(a);
    c[n + "_dx_m"] = a.dx;
    c[n + "_dy_m"] = a.dy;
    c[n + "_dz_m"] = a.dz;
    c[n + "_count"] = a.count;
  }
  return c;
}

Columns trajectory_starts(const std::vector<AveragedTrajectory>& t) {
  Columns c;  // every column, also for no starts (an empty table)
  for (const char* n : {"point", "species", "x0_m", "y0_m", "z0_m", "started", "ended", "end_tau_s", "end_dx_m", "end_dy_m",
                        "end_dz_m", "end_dx_se_m"})
    c[n];
  for (const auto& a : t) {
    c["point"].push_back(a.point);
    c["species"].push_back(a.species);
    c["x0_m"].push_back(a.x0);
    c["y0_m"].push_back(a.y0);
    c["z0_m"].push_back(a.z0);
    c["started"].push_back(a.started);
    c["ended"].push_back(a.ended);
    c["end_tau_s"].push_back(a.end_tau);
    c["end_dx_m"].push_back(a.end_dx);
    c["end_dy_m"].push_back(a.end_dy);
    c["end_dz_m"].push_back(a.end_dz);
    c["end_dx_se_m"].push_back(a.end_dx_se);
  }
  return c;
}

void trajectories_png(const std::string& prefix, const std::vector<AveragedTrajectory>& t,
                      const std::string& title) {
  for (int view = 0; view < 2; ++view) {  // 0: top (x–y), 1: side (x–z)
    std::vector<PlotPath> paths;
    std::vector<PlotMarker> marks;
    bool labelled[2] = {false, false};
    for (const auto& a : t) {
      if (a.started <= 0) continue;
      const Rgb colour = a.species ? kLargeColour : kSmallColour;
      PlotPath p;
      if (!labelled[a.species]) p.label = a.species ? "large (solid)" : "small (dashed)";
      labelled[a.species] = true;
      p.colour = colour;
      p.dashed = a.species == 0;
      const double b0 = view == 0 ? a.y0 : a.z0;
      const double tau_end = std::isfinite(a.end_tau) ? a.end_tau : a.tau.back();
      for (std::size_t k = 0; k < a.tau.size() && a.tau[k] <= tau_end + 1e-12; ++k) {
        p.a.push_back(1e3 * (a.x0 + a.dx[k]));
        p.b.push_back(1e3 * (b0 + (view == 0 ? a.dy[k] : a.dz[k])));
      }
      paths.push_back(std::move(p));
      marks.push_back({1e3 * a.x0, 1e3 * b0, kOutline, true});
      if (std::isfinite(a.end_tau))
        marks.push_back({1e3 * (a.x0 + a.end_dx), 1e3 * (b0 + (view == 0 ? a.end_dy : a.end_dz)), colour, false});
    }
    if (paths.empty()) continue;
    plot_paths_png(prefix + (view == 0 ? "_top.png" : "_side.png"),
                   title + (view == 0 ? " (top view, along gravity)" : " (side view)"), "x [mm]",
                   view == 0 ? "y [mm]" : "z [mm]", paths, marks, true);
  }
}

}  // namespace dem
