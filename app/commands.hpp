// Subcommands of the `tumbler` front end. Each file app/cmd_*.cpp registers one.
#pragma once

namespace CLI { class App; }

namespace app {
// Exit status a subcommand asks for (non-zero on a failed verification, say).
int& exit_code();

void add_collide_command(CLI::App& root);
void add_geometry_command(CLI::App& root);  // perfect-segregation reference (app/cmd_geometry.cpp)
void add_run_command(CLI::App& root);
void add_combine_command(CLI::App& root);
void add_verify_command(CLI::App& root);
void add_predict_command(CLI::App& root);   // reduced model (app/cmd_predict.cpp)
void add_phase_command(CLI::App& root);     // reduced model phase diagram (app/cmd_predict.cpp)
void add_bench_command(CLI::App& root);     // DEM throughput (app/cmd_bench.cpp)
void add_compare_lammps_command(CLI::App& root);  // physics beside LAMMPS (app/cmd_compare_lammps.cpp)
void add_pipeline_command(CLI::App& root);  // DEM -> reduced -> report (app/cmd_pipeline.cpp)
void add_verify_agreement(CLI::App& verify_cmd);  // app/cmd_verify_agreement.cpp
void add_sweep_command(CLI::App& root);     // parameter sweeps, here or on Slurm (app/cmd_sweep.cpp)
void add_plot_command(CLI::App& root);      // matplotlib figures of run files (app/cmd_plot.cpp)
void add_lammps_commands(CLI::App& root);   // export-lammps, import-lammps (app/cmd_export_lammps.cpp)
}  // namespace app
