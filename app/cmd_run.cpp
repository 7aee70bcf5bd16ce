// `tumbler run CASE`: a DEM run of a tumbler case to its HDF5 file, pictures and summary.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "json_output.hpp"
#include "dem/tumbler/run.hpp"

namespace app {

namespace {
void print_summary(const dem::RunSummary& s, const dem::RunOptions& o) {
  std::printf("\n== summary: %s ==\n", o.output.c_str());
  std::printf("particles            %zu small + %zu large (+ %zu wall)\n", s.small, s.large, s.wall);
  std::printf("simulated            %.3f s of rotation, %.3g particle-steps/s (free particles)\n",
              s.simulated, s.particle_steps_per_second);
  std::printf("achieved fill        %.3f (from the settled free surface)\n", s.achieved_fill);
  std::printf("angle of repose      %.1f deg    flowing layer %.2f mm    surface speed %.3f m/s\n",
              s.angle_of_repose, s.flowing_layer * 1e3, s.surface_speed);
  std::printf("flow regime          %s%s (co-rotation with the wall: bed %.2f, outer layer %.2f)\n",
              s.slipping ? "the bed SLIPS against the wall; " : "",
              s.slumping ? "slumps (intermittent)" : "continuous flow", s.bed_corotation, s.corotation);
  if (s.slipping || s.slumping)
    std::printf("                     the paper excludes slipping or slumping beds from its results\n");
  std::printf("per-pass drift       %llu passes binned by entry x (/drift, *_drift.csv)\n",
              static_cast<unsigned long long>(s.passes));
  std::printf("drift windows        %llu passes entered in 2-6 s (/drift_early), %llu after 3 turns (/drift_late)\n",
              static_cast<unsigned long long>(s.early_passes), static_cast<unsigned long long>(s.late_passes));
  std::printf("averaged trajectories %llu starts within 1 mm of 4 points 3 mm below the surface, 2-6 s (/trajectories)\n",
              static_cast<unsigned long long>(s.trajectories));
  if (s.radially_segregated)
    std::printf("radial segregation   yes (small particles in the core: core_segregation > %.2g)\n", dem::kRadialThreshold);
  else
    std::printf("radial segregation   not yet (core_segregation <= %.2g)\n", dem::kRadialThreshold);
  if (std::isnan(s.energy_residual_max))
    std::printf("energy budget        not tracked (output.energy_budget = false)\n");
  else
    std::printf("energy budget        max |dE - W + D| / W = %.3g (tolerance 5 dt/tc = %.3g) %s\n",
                s.energy_residual_max, s.energy_tolerance,
                s.energy_residual_max <= s.energy_tolerance ? "closes" : "DOES NOT CLOSE");
  std::printf("largest overlap      %.3g of r_i + r_j at the samples\n", s.max_overlap);
  std::printf("segregation index    I = %+.4f +- %.4f over the last %.3g s (fluctuation %.4f)\n",
              s.settled.i_inf, s.settled.i_inf_error, s.settled.window, s.settled.fluctuation);
  if (!s.pictures_error.empty()) std::printf("pictures             NOT DRAWN: %s\n", s.pictures_error.c_str());
  std::printf("I(t) so far         ");
  for (const auto& [t, i] : s.index_so_far) std::printf(" %.3g s: %+.3f", t, i);
  std::printf("\n");
  if (s.settled.settled)
    std::printf("pattern              %s (settled: |change| %.4f < 2 x fluctuation)\n", s.pattern.c_str(),
                std::fabs(s.settled.change));
  else if (!s.settled.long_enough)
    std::printf("pattern              still transient: the settled test needs %.0f s of rotation, this run has %.3g s\n",
                2.0 * dem::kSettledWindow, s.simulated);
  else
    std::printf("pattern              still transient (|change| %.4f >= 2 x fluctuation %.4f): no pattern yet\n",
                std::fabs(s.settled.change), s.settled.fluctuation);
}
Json summary_json(const dem::RunSummary& s, const dem::RunOptions& o) {
  Json j;
  j["output"] = o.output;
  j["completed"] = s.completed;
  if (!s.completed) return j;  // stopped by --stop-after: resume with --resume
  j["particles"] = {{"small", s.small}, {"large", s.large}, {"wall", s.wall}};
  j["simulated_s"] = s.simulated;
  j["particle_steps_per_second"] = s.particle_steps_per_second;
  j["achieved_fill"] = s.achieved_fill;
  j["angle_of_repose_deg"] = s.angle_of_repose;
  j["flowing_layer_m"] = s.flowing_layer;
  j["surface_speed_m_s"] = s.surface_speed;
  j["wall_corotation"] = s.corotation;
  j["bed_corotation"] = s.bed_corotation;
  j["slipping"] = s.slipping;
  j["slumping"] = s.slumping;
  j["passes"] = {{"all", s.passes}, {"drift_early", s.early_passes}, {"drift_late", s.late_passes}};
  j["trajectory_starts"] = s.trajectories;
  j["radially_segregated"] = s.radially_segregated;
  j["energy_residual_max"] = s.energy_residual_max;  // null when the budget is not tracked
  j["energy_tolerance"] = s.energy_tolerance;
  j["max_overlap"] = s.max_overlap;
  const auto& t = s.settled;
  j["settled"] = {{"settled", t.settled},         {"long_enough", t.long_enough}, {"window_s", t.window},
                  {"change", t.change},           {"fluctuation", t.fluctuation}, {"thirds_spread", t.thirds_spread},
                  {"I_inf", t.i_inf},             {"I_inf_error", t.i_inf_error}};
  j["pattern"] = s.pattern;
  auto& so_far = j["index_so_far"] = Json::array();
  for (const auto& [time, index] : s.index_so_far) so_far.push_back({{"t_s", time}, {"I", index}});
  j["pictures_error"] = s.pictures_error.empty() ? Json(nullptr) : Json(s.pictures_error);
  return j;
}
}  // namespace

void add_run_command(CLI::App& root) {
  auto o = std::make_shared<dem::RunOptions>();
  auto no_pictures = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  auto* cmd = root.add_subcommand("run", "Run a tumbler case (DEM)");
  cmd->add_option("case", o->case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->output, "output HDF5 file (default: <case name>.h5 here)");
  cmd->add_flag("--force", o->force, "replace an existing output");
  cmd->add_flag("--resume", o->resume, "continue a killed run from its checkpoint");
  cmd->add_option("--bed", o->bed_in, "start from a settled bed file instead of filling")->check(CLI::ExistingFile);
  cmd->add_option("--save-bed", o->bed_out, "write the settled bed to this file");
  auto* stop_after = cmd->add_option("--stop-after", o->stop_after_wall_seconds,
                                     "stop after this many wall seconds, pouring and settling included, with exit "
                                     "status 3 (resumable with --resume once the run file exists)");
  auto* extend = cmd->add_option("--extend", o->extend_seconds,
                                 "continue the finished run in --out this many simulated seconds beyond its end, from "
                                 "the final restart it kept (<out>.restart); the same bits as one longer run");
  cmd->add_flag("--until-settled", o->until_settled, "end the run as soon as the settled test passes (checked every 5 s from t = 100 s)");
  cmd->add_flag("--no-pictures", *no_pictures, "skip the PNG pictures");
  cmd->add_flag("--quiet", *quiet, "no progress line");
  cmd->add_flag("--json", *json, "print the summary as JSON on stdout (the run's log goes to stderr)");
  cmd->add_option("--progress-every", o->progress_seconds, "wall seconds between progress lines")
      ->check(CLI::Range(0.0, 86400.0))->capture_default_str();
  cmd->add_option("--set", o->overrides,
                  "override a case key, validated as in the file and recorded in the run file's case "
                  "(repeatable): --set run.seed=2 --set tumbler.fill=0.4");
  auto threads = std::make_shared<int>(0);
  cmd->add_option("--threads", *threads, "OpenMP threads (the same as --set run.threads=N; changes no bit)")
      ->check(CLI::Range(1, 256));
  cmd->callback([o, no_pictures, quiet, json, threads, stop_after, extend] {
    if (*threads > 0) o->overrides.push_back("run.threads=" + std::to_string(*threads));
    if (stop_after->count() > 0 && !(o->stop_after_wall_seconds > 0 && std::isfinite(o->stop_after_wall_seconds)))
      throw std::invalid_argument("--stop-after = " + std::to_string(o->stop_after_wall_seconds) +
                                  ": must be a finite number of wall seconds > 0");
    if (extend->count() > 0 && !(o->extend_seconds > 0 && std::isfinite(o->extend_seconds)))
      throw std::invalid_argument("--extend = " + std::to_string(o->extend_seconds) +
                                  ": must be a finite number of simulated seconds > 0");
    if (o->output.empty()) o->output = std::filesystem::path(o->case_path).stem().string() + ".h5";
    o->pictures = !*no_pictures;
    o->progress = !*quiet;
    std::cout << std::unitbuf;  // a killed run keeps every line it wrote (logs are read by scripts)
    const auto s = dem::run_case(*o, *json ? std::cerr : std::cout);
    if (*json) print_json(summary_json(s, *o));
    else if (s.completed) print_summary(s, *o);
    if (!s.completed) exit_code() = dem::kExitStopped;  // stopped by --stop-after: resumable
  });
}

}  // namespace app
