// `tumbler compare-lammps`: observables of our DEM beside LAMMPS's on the shared scene
// (dem/peers/compare_lammps.hpp, docs/performance.md "Physics beside LAMMPS").
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "dem/peers/compare_lammps.hpp"

namespace app {

void add_compare_lammps_command(CLI::App& root) {
  auto o = std::make_shared<dem::CompareLammpsOptions>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = root.add_subcommand(
      "compare-lammps",
      "run the scaled-smooth scene from the shared settled bed and compare angle of repose, surface velocity, "
      "flowing layer and kinetic energy with a LAMMPS dump of the same times (scripts/physics-vs-lammps.sh)");
  cmd->add_option("--lammps-dump", o->lammps_dump,
                  "LAMMPS text dump, frames every --every from t = 0 (columns id type diameter mass x y z vx vy vz "
                  "[omegax omegay omegaz]; scripts/lammps/physics.in)")
      ->required();
  cmd->add_option("--lammps-step0", o->lammps_step0, "LAMMPS step of t = 0 (default: the first frame's step)");
  cmd->add_option("--duration", o->duration, "simulated time [s], (0, 1000]")->capture_default_str();
  cmd->add_option("--every", o->every, "sampling interval [s], a whole number of steps")->capture_default_str();
  cmd->add_option("--print-every", o->print_every, "interval of the printed time series [s]")->capture_default_str();
  cmd->add_option("--window-start", o->window_start, "time means from this time [s]")->capture_default_str();
  cmd->add_option("--window-end", o->window_end, "time means up to this time [s] (< 0: --duration)")->capture_default_str();
  cmd->add_option("--blocks", o->blocks, "blocks for the standard errors, [2, 1000]")->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads for our run, [1, 256]")->capture_default_str();
  cmd->add_option("--bed-data", o->bed_data,
                  "LAMMPS data file of the settled bed (default: bench/data/lammps/tumbler/settled_R0.035.data from --repo)");
  cmd->add_option("--repo", o->repo_root, "repository root the default --bed-data is found from")->capture_default_str();
  cmd->add_option("--write-dump", o->write_dump, "also write our samples to this dump (the LAMMPS layout)");
  cmd->add_option("--ours-dump", o->ours_dump, "do not run: read our series from a dump written by --write-dump");
  cmd->add_flag("--json", *json, "print the result as JSON on stdout");
  cmd->callback([o, json] {
    const auto r = dem::compare_lammps(*o, std::cerr);
    if (*json) dem::print_compare_lammps_json(std::cout, r);
    else dem::print_compare_lammps(std::cout, r);
  });
}

}  // namespace app
