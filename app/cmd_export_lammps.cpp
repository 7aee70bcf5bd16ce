// `tumbler export-lammps CASE --out-dir DIR`: the case and its settled bed as a LAMMPS deck
// (dem/peers/export_lammps.hpp, docs/scaling-out.md). Also registers import-lammps, so that
// main.cpp needs one line for the pair.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "dem/engine/species.hpp"
#include "dem/peers/export_lammps.hpp"

namespace app {

void add_import_lammps_command(CLI::App& root);  // app/cmd_import_lammps.cpp

namespace {
const char* kDumpColumns = "id type diameter mass x y z vx vy vz omegax omegay omegaz";

std::string wall_text(const dem::Case& c) {
  return c.wall == dem::WallKind::smooth
             ? "a region sphere of radius R rotated by omega*time about +x, one fix wall/gran/region per type"
             : "its particles turned rigidly about +x by fix move rotate";
}

void print_text(const dem::ExportLammpsResult& r, const dem::ExportLammpsOptions& o) {
  const dem::Case& c = r.c;
  std::printf("export-lammps: %s -> %s\n", c.name.c_str(), o.out_dir.c_str());
  std::printf("  bed        %zu small + %zu large free particles (+ %zu wall), from %s\n", r.small, r.large, r.wall,
              r.bed_source.c_str());
  std::printf("  types      %s\n", dem::describe_typing(r.typing).c_str());
  std::printf("  worst      collision time %.3f %%, restitution %.3f %% from ours (tolerance %.3g %%)\n",
              100 * r.typing.pairs[r.typing.worst_tc].tc_deviation, 100 * r.typing.pairs[r.typing.worst_e].e_deviation,
              100 * r.typing.tolerance);
  std::printf("  time step  %.6g s (tc/%g); gravity 9.81 m/s^2 along -z\n", c.dt(), c.dt_ratio);
  std::printf("  wall       %s at %g rpm = %.6g rad/s: %s\n", c.wall == dem::WallKind::smooth ? "smooth" : "rough", c.rpm,
              c.omega(), wall_text(c).c_str());
  std::printf("  dumps      every %llu steps = %.6g s (the drift tracker's interval) to tumbler.dump: %s\n",
              static_cast<unsigned long long>(r.stride), static_cast<double>(r.stride) * c.dt(), kDumpColumns);
  std::printf("  files     ");
  for (const auto& f : r.files) std::printf(" %s", f.c_str());
  std::printf("\n  run        cd %s && mpirun -np 2 lmp -in tumbler.in   (the case's %g s = %llu steps; -var seconds S)\n",
              o.out_dir.c_str(), c.duration, static_cast<unsigned long long>(r.steps));
  std::printf("  back       tumbler import-lammps %s/tumbler.dump --case %s --out RUN.h5\n", o.out_dir.c_str(),
              o.case_path.c_str());
}

Json to_json(const dem::ExportLammpsResult& r, const dem::ExportLammpsOptions& o) {
  const dem::Case& c = r.c;
  Json j;
  j["case"] = c.name;
  j["out_dir"] = o.out_dir;
  j["files"] = r.files;
  j["bed"] = r.bed_source;
  j["particles"] = {{"small", r.small}, {"large", r.large}, {"wall", r.wall}};
  j["dt_s"] = c.dt();
  j["omega_rad_s"] = c.omega();
  j["dump_every_steps"] = r.stride;
  j["dump_every_s"] = static_cast<double>(r.stride) * c.dt();
  j["dump_columns"] = kDumpColumns;
  j["steps"] = r.steps;
  j["tolerance"] = r.typing.tolerance;
  j["bins_per_species"] = r.typing.bins;
  j["collision_time_s"] = c.contact.collision_time;
  j["restitution"] = c.contact.restitution;
  // |x'/x - 1| over every pair the bed can form, x the collision time tc or the restitution e.
  j["worst_relative_deviation"] = {{"tc", r.typing.pairs[r.typing.worst_tc].tc_deviation},
                                   {"e", r.typing.pairs[r.typing.worst_e].e_deviation}};
  auto& types = j["types"] = Json::array();
  for (const auto& t : r.typing.types)
    types.push_back({{"type", t.id}, {"species", t.species == dem::kSmall ? "small" : t.species == dem::kLarge ? "large" : "wall"},
                     {"d_min_m", t.d_min}, {"d_max_m", t.d_max}, {"count", t.count}});
  auto& pairs = j["pairs"] = Json::array();
  for (const auto& p : r.typing.pairs)
    pairs.push_back({{"a", p.a}, {"b", p.b}, {"kn", p.kn}, {"kt", p.kt}, {"damping", p.damping}, {"mu", p.mu},
                     {"m_eff_min", p.m_eff_min}, {"m_eff_max", p.m_eff_max}, {"tc_min_s", p.tc_min},
                     {"tc_max_s", p.tc_max}, {"e_min", p.e_min}, {"e_max", p.e_max}});
  return j;
}

void add_export_lammps_command(CLI::App& root) {
  auto o = std::make_shared<dem::ExportLammpsOptions>();
  auto json = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto* cmd = root.add_subcommand(
      "export-lammps",
      "Write a LAMMPS deck (GRANULAR package) of the case and its settled bed, for runs beyond one machine "
      "(docs/scaling-out.md)");
  cmd->add_option("case", o->case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--bed", o->bed, "a settled bed (tumbler run --save-bed); default: fill and settle it with our engine")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out-dir", o->out_dir, "folder of the deck (created if missing)")->required();
  cmd->add_flag("--force", o->force, "replace the deck's files (only ones tumbler wrote)");
  cmd->add_option("--tolerance", o->tolerance,
                  "largest relative deviation of any pair's collision time and restitution from ours, [0.001, 0.2]")
      ->capture_default_str();
  cmd->add_flag("--quiet", *quiet, "no progress lines while settling");
  cmd->add_flag("--json", *json, "print the result as JSON on stdout (the log goes to stderr)");
  cmd->callback([o, json, quiet] {
    o->progress = !*quiet;
    const auto r = dem::export_lammps(*o, std::cerr);
    if (*json) print_json(to_json(r, *o));
    else print_text(r, *o);
  });
}
}  // namespace

void add_lammps_commands(CLI::App& root) {
  add_export_lammps_command(root);
  add_import_lammps_command(root);
}

}  // namespace app
