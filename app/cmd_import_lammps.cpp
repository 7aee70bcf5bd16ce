// `tumbler import-lammps DUMP... --case CASE --out RUN.h5`: a LAMMPS run of an exported deck as
// one of our run files (dem/peers/import_lammps.hpp, docs/scaling-out.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "dem/peers/import_lammps.hpp"

namespace app {

namespace {
void print_text(const dem::ImportLammpsResult& r, const dem::ImportLammpsOptions& o) {
  const auto& s = r.summary;
  std::printf("import-lammps: %s\n", o.output.c_str());
  std::printf("  frames          %zu read, %zu analysed, %zu between the samples skipped, %zu repeated (every %.6g s)\n",
              r.frames, r.used, r.skipped, r.repeated, r.dump_interval);
  std::printf("  particles       %zu small + %zu large\n", s.small, s.large);
  std::printf("  simulated       %.4g s of rotation; achieved fill %.3f\n", s.simulated, s.achieved_fill);
  std::printf("  angle of repose %.1f deg    flowing layer %.2f mm    surface speed %.3f m/s\n", s.angle_of_repose,
              1e3 * s.flowing_layer, s.surface_speed);
  std::printf("  drift           %llu passes (/drift), %llu entered in 2-6 s (/drift_early), %llu after 3 turns (/drift_late)\n",
              static_cast<unsigned long long>(s.passes), static_cast<unsigned long long>(s.early_passes),
              static_cast<unsigned long long>(s.late_passes));
  std::printf("  trajectories    %llu starts\n", static_cast<unsigned long long>(s.trajectories));
  std::printf("  I(t)           ");
  for (const auto& [t, i] : s.index_so_far) std::printf(" %.3g s: %+.3f", t, i);
  std::printf("\n  pattern         %s\n", s.pattern.c_str());
  if (!s.pictures_error.empty()) std::printf("  pictures        NOT DRAWN: %s\n", s.pictures_error.c_str());
}

Json to_json(const dem::ImportLammpsResult& r, const dem::ImportLammpsOptions& o) {
  const auto& s = r.summary;
  Json j;
  j["output"] = o.output;
  j["dumps"] = o.dumps;
  j["frames"] = {{"read", r.frames}, {"analysed", r.used}, {"skipped", r.skipped}, {"repeated", r.repeated}};
  j["dump_interval_s"] = r.dump_interval;
  j["particles"] = {{"small", s.small}, {"large", s.large}};
  j["simulated_s"] = s.simulated;
  j["achieved_fill"] = s.achieved_fill;
  j["angle_of_repose_deg"] = s.angle_of_repose;
  j["flowing_layer_m"] = s.flowing_layer;
  j["surface_speed_m_s"] = s.surface_speed;
  j["wall_corotation"] = s.corotation;
  j["passes"] = {{"all", s.passes}, {"drift_early", s.early_passes}, {"drift_late", s.late_passes}};
  j["trajectory_starts"] = s.trajectories;
  j["I_inf"] = s.settled.i_inf;
  j["pattern"] = s.pattern;
  auto& so_far = j["index_so_far"] = Json::array();
  for (const auto& [t, i] : s.index_so_far) so_far.push_back({{"t_s", t}, {"I", i}});
  j["pictures_error"] = s.pictures_error.empty() ? Json(nullptr) : Json(s.pictures_error);
  return j;
}
}  // namespace

void add_import_lammps_command(CLI::App& root) {
  auto o = std::make_shared<dem::ImportLammpsOptions>();
  auto json = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto no_pictures = std::make_shared<bool>(false);
  auto* cmd = root.add_subcommand(
      "import-lammps",
      "Turn the dumps of a LAMMPS run of an exported deck into one of our run files, with the same analysis as "
      "tumbler run (docs/scaling-out.md)");
  cmd->add_option("dumps", o->dumps, "LAMMPS dumps (tumbler.dump of the deck), in the order they were written")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--case", o->case_path, "the case the deck was exported from")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->output, "the run file to write (.h5)")->required();
  cmd->add_flag("--force", o->force, "replace an earlier run file of that name (only one tumbler wrote)");
  cmd->add_flag("--no-pictures", *no_pictures, "skip the PNG pictures");
  cmd->add_flag("--quiet", *quiet, "no progress lines");
  cmd->add_flag("--json", *json, "print the summary as JSON on stdout");
  cmd->callback([o, json, quiet, no_pictures] {
    o->progress = !*quiet;
    o->pictures = !*no_pictures;
    const auto r = dem::import_lammps(*o, std::cerr);
    if (*json) print_json(to_json(r, *o));
    else print_text(r, *o);
  });
}

}  // namespace app
