// The `tumbler` front end: one binary, one subcommand per job.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "commands.hpp"
#include "dem/io/provenance.hpp"

int& app::exit_code() {
  static int code = 0;
  return code;
}

int main(int argc, char** argv) {
  CLI::App root{"tumbler: size segregation in a rotating spherical tumbler (DEM + reduced model)"};
  const auto& bi = dem::build_info();
  root.set_version_flag("--version", "tumbler " + bi.git_revision + " (" + bi.build_type + ", " + bi.compiler + ", " +
                                         bi.compiler_flags + ")");
  root.require_subcommand(1);
  app::add_run_command(root);
  app::add_combine_command(root);
  app::add_collide_command(root);
  app::add_geometry_command(root);
  app::add_verify_command(root);
  app::add_predict_command(root);
  app::add_phase_command(root);
  app::add_bench_command(root);
  app::add_compare_lammps_command(root);
  app::add_pipeline_command(root);
  app::add_lammps_commands(root);
  app::add_sweep_command(root);
  app::add_plot_command(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return root.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tumbler: error: " << e.what() << "\n";
    return 2;
  }
  return app::exit_code();
}
