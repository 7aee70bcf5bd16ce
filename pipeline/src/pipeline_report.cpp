#include "pipeline/pipeline_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "dem/io/outputs.hpp"
#include "dem/io/pictures.hpp"
#include "dem/tumbler/run.hpp"
#include "pipeline/pipeline.hpp"
#include "reduced/output.hpp"
#include "format.hpp"

namespace pipeline {

namespace fs = std::filesystem;

namespace {

std::string prediction_text(const WindowPrediction& w) {
  if (!w.ok) return w.error;
  return reduced::to_string(w.prediction.pattern) + ", I_inf = " + formatted("%+.3f", w.prediction.index_final);
}

}  // namespace

std::string window_verdict(const PipelineResult& r) {
  if (!r.dem.settled.settled)
    return "DEM not settled (I = " + formatted("%+.3f", r.dem.index.empty() ? NAN : r.dem.index.back()) +
           " at t = " + formatted("%.3g", r.dem.t.empty() ? NAN : r.dem.t.back()) + " s, trend " +
           formatted("%+.3f", r.dem.trend_per_100s) +
           " per 100 s): no verdict on which window predicts the DEM's pattern yet (early predicts " +
           prediction_text(r.early) + "; late predicts " + prediction_text(r.late) + ").";
  std::string agree;
  if (r.early_vs_dem.available && r.early_vs_dem.pattern_agrees) agree += "early";
  if (r.late_vs_dem.available && r.late_vs_dem.pattern_agrees) agree += agree.empty() ? "late" : " and late";
  if (agree.empty())
    return "Neither window predicts the DEM's pattern " + r.dem.pattern + " (early: " + prediction_text(r.early) +
           "; late: " + prediction_text(r.late) + ").";
  return "The " + agree + " window" + (agree.find(" and ") != std::string::npos ? "s predict" : " predicts") +
         " the DEM's pattern " + r.dem.pattern + ".";
}

std::string write_pipeline_report(const std::string& dir, const PipelineResult& r, const AgreementSettings& s) {
  const fs::path d(dir);
  const auto& c = r.dem.c;
  std::vector<std::string> problems;
  // Measured drift: mean per-pass displacement against entry x, per species and window.
  {
    std::vector<dem::PlotPath> paths;
    for (const WindowPrediction* w : {&r.early, &r.late}) {
      if (w->x.empty()) continue;
      const bool late = w == &r.late;
      for (int sp = 0; sp < 2; ++sp) {
        dem::PlotPath p;
        p.label = std::string(sp ? "large" : "small") + ", " + (late ? "late" : "early");
        p.colour = sp ? (late ? dem::Rgb{140, 20, 20} : dem::kLargeColour) : (late ? dem::Rgb{20, 40, 140} : dem::kSmallColour);
        p.dashed = late;
        for (std::size_t k = 0; k < w->x.size(); ++k) {
          p.a.push_back(1e3 * w->x[k]);
          p.b.push_back(1e3 * (sp ? w->mean_large[k] : w->mean_small[k]));
        }
        paths.push_back(p);
      }
    }
    try {
      if (!paths.empty())
        dem::plot_paths_png((d / "drift.png").string(), "per-pass axial displacement (mean), " + c.name,
                            "entry x [mm]", "mean dx per pass [mm]", paths);
    } catch (const std::exception& e) {
      problems.push_back(std::string("drift plot: ") + e.what());
    }
  }
  // I(t): the DEM and both predictions, log time.
  {
    std::vector<dem::PlotPath> paths;
    dem::PlotPath dm{"DEM I(t)", {}, {}, {0, 0, 0}, false, false};
    for (std::size_t k = 0; k < r.dem.t.size(); ++k)
      if (r.dem.t[k] > 0) dm.a.push_back(r.dem.t[k]), dm.b.push_back(r.dem.index[k]);
    paths.push_back(dm);
    for (const WindowPrediction* w : {&r.early, &r.late}) {
      if (!w->ok) continue;
      dem::PlotPath p{std::string("reduced, ") + (w == &r.late ? "late" : "early") + " window", {}, {},
                      w == &r.late ? dem::Rgb{200, 60, 0} : dem::Rgb{0, 130, 60}, w == &r.late, false};
      const auto& tr = w->prediction.transient;
      for (std::size_t k = 0; k < tr.times.size(); ++k)
        if (tr.times[k] > 0) p.a.push_back(tr.times[k]), p.b.push_back(tr.index[k]);
      paths.push_back(p);
    }
    try {
      dem::plot_paths_png((d / "index.png").string(), "axial segregation index I(t), " + c.name, "t [s]", "I",
                          paths, {}, false, true);
    } catch (const std::exception& e) {
      problems.push_back(std::string("I(t) plot: ") + e.what());
    }
  }
  for (const WindowPrediction* w : {&r.early, &r.late}) {
    if (!w->ok) continue;
    const std::string name = w == &r.late ? "late" : "early";
    try {
      reduced::plot_prediction((d / name).string(), w->prediction, "reduced model from the " + w->label + " drift, " + c.name);
      for (const char* suffix : {"_profiles.png", "_index.png"}) dem::mark_png((d / name).string() + suffix);
    } catch (const std::exception& e) {
      problems.push_back("prediction plot (" + name + "): " + e.what());
    }
  }

  std::ostringstream md;
  md << "# Pipeline report: " << c.name << "\n\n";
  md << "Case `" << r.case_used << "`: R = " << formatted("%.3g", c.radius * 1e2) << " cm, fill " << formatted("%.2f", c.fill)
     << " (achieved " << formatted("%.3f", r.dem.fill_achieved) << "), " << formatted("%.3g", c.rpm) << " rpm, "
     << (c.wall == dem::WallKind::rough ? "rough wall (d_w = " + formatted("%.3g", c.wall_particle_diameter * 1e3) + " mm)" : std::string("smooth wall"))
     << ", " << formatted("%.3g", c.small.diameter * 1e3) << " + " << formatted("%.3g", c.large.diameter * 1e3)
     << " mm particles, large share " << formatted("%.2f", c.large.volume_share) << ".\n";
  if (c.contact.collision_time > 1.0001e-4)
    md << "**Soft contact**: collision time " << formatted("%.3g", c.contact.collision_time)
       << " s (paper: 1e-4 s), dt = tc/" << formatted("%.3g", c.dt_ratio) << ": a CI-tier scene, not the paper's numbers.\n";
  if (r.quick) md << "**Quick mode**: rotation capped at " << formatted("%.3g", c.duration) << " s (late window start + 3 s).\n";
  md << "Settings: `" << s.source << "` (reduced model: " << s.cells << " cells, rtol " << formatted("%.0e", s.rel_tol)
     << ", fill = " << (s.achieved_fill ? "achieved" : "case") << ").\n\n";

  md << "## Verdict\n\n" << window_verdict(r) << "\n\n";
  md << "## DEM\n\n| quantity | value |\n| --- | --- |\n";
  md << "| rotation simulated | " << formatted("%.3g", r.dem.t.empty() ? NAN : r.dem.t.back()) << " s |\n";
  md << "| settled test (window " << formatted("%.3g", r.dem.settled.window) << " s) | "
     << (r.dem.settled.settled ? "passed" : "**DEM not settled**") << " (change " << formatted("%+.4f", r.dem.settled.change)
     << ", fluctuation " << formatted("%.4f", r.dem.settled.fluctuation) << ", thirds spread " << formatted("%.4f", r.dem.settled.thirds_spread) << ") |\n";
  md << "| I over the window | " << formatted("%+.4f", r.dem.settled.i_inf) << " ± " << formatted("%.4f", r.dem.settled.i_inf_error) << " |\n";
  md << "| trend of I | " << formatted("%+.4f", r.dem.trend_per_100s) << " per 100 s |\n";
  md << "| pattern | " << r.dem.pattern << " |\n";
  md << "| t_half (running mean over " << formatted("%.3g", s.t_half_smoothing_s) << " s) | " << formatted("%.3g s", r.dem.t_half) << " |\n\n";

  md << "## Measured drift per species\n\n![measured drift](drift.png)\n\n";
  md << "| window | passes entered | rows | median SE small / large [mm] | target SE " << formatted("%.3g", s.se_target_m * 1e3)
     << " mm | radial segregation (mean over the window; > " << formatted("%.2g", dem::kRadialThreshold)
     << ": segregated) |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const WindowPrediction* w : {&r.early, &r.late}) {
    const bool reached = std::isfinite(w->se_small_median) && w->se_small_median <= s.se_target_m &&
                         std::isfinite(w->se_large_median) && w->se_large_median <= s.se_target_m;
    md << "| " << w->label << " | " << formatted("%.0f", w->passes) << " | " << w->x.size() << " | "
       << formatted("%.3f", w->se_small_median * 1e3) << " / " << formatted("%.3f", w->se_large_median * 1e3) << " | "
       << (w->x.empty() ? "no table" : reached ? "reached" : "not reached") << " | "
       << formatted("%.2f", mean_radial(r.dem, w->from, w->to)) << " |\n";
  }
  md << "\n## Predictions of the reduced model\n\n| window | pattern | I_inf | t_half [s] | steady | vs DEM: pattern | ΔI | t_half ratio |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [w, cmp] : {std::pair{&r.early, &r.early_vs_dem}, std::pair{&r.late, &r.late_vs_dem}}) {
    if (!w->ok) {
      md << "| " << w->label << " | " << w->error << " | | | | | | |\n";
      continue;
    }
    const auto& p = w->prediction;
    const bool spread = w->spread.samples > 1;
    md << "| " << w->label << " | " << reduced::to_string(p.pattern) << " | " << formatted("%+.4f", p.index_final)
       << (spread ? " ± " + formatted("%.4f", w->spread.index_sd) : "") << " | " << formatted("%.4g", p.t_half)
       << (spread ? " ± " + formatted("%.2g", w->spread.t_half_sd) : "") << " | " << (p.transient.steady ? "yes" : "no") << " | "
       << (cmp->available ? (cmp->pattern_agrees ? "agrees" : "differs") : "DEM not settled") << " | "
       << (cmp->available ? formatted("%+.3f", cmp->d_index) + " ± " + formatted("%.3f", cmp->d_index_error) : "") << " | "
       << (cmp->available ? formatted("%.3g", cmp->half_time_ratio) : "") << " |\n";
  }
  md << "\n± on the predictions: their spread over " << s.uncertainty_samples
     << " drift tables resampled within the measured sampling error (reduced/uncertainty.hpp); ΔI combines it with the DEM's I_inf error.";
  for (const WindowPrediction* w : {&r.early, &r.late})
    if (w->ok && w->spread.samples > 1)
      md << " " << w->label << ": patterns over the resamples SLS " << w->spread.sls << ", LSL " << w->spread.lsl
         << ", none " << w->spread.none << ", other " << w->spread.other << (w->spread.failed ? ", failed " + std::to_string(w->spread.failed) : "") << ".";
    else if (w->ok)
      md << " " << w->label << ": no spread (" << w->spread_error << ").";
  md << "\n";
  md << "\n![I(t): DEM and predictions](index.png)\n\n";
  for (const WindowPrediction* w : {&r.early, &r.late})
    if (w->ok) {
      const std::string name = w == &r.late ? "late" : "early";
      md << "Predicted pattern, " << w->label << ": ![" << name << " profiles](" << name << "_profiles.png)\n\n";
    }
  const std::string stem = fs::path(r.run_file).stem().string();
  if (fs::exists(d / (stem + "_trajectories_top.png")))
    md << "## Averaged trajectories (entries 2-6 s, start within 1 mm of points 3 mm below the surface)\n\n![top]("
       << stem << "_trajectories_top.png) ![side](" << stem << "_trajectories_side.png)\n\n";
  if (!problems.empty()) {
    md << "## Problems\n\n";
    for (const auto& p : problems) md << "- " << p << "\n";
  }
  md << "\nRun file: `" << r.run_file << "` (/drift_early, /drift_late, /trajectories, /series).\n";
  const std::string path = (d / "report.md").string();
  reduced::write_text_atomically(path, md.str());
  return path;
}

}  // namespace pipeline
