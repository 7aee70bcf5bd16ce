// `tumbler pipeline CASE [--out-dir DIR] [--quick]`: DEM run -> reduced predictions from the early and
// late drift windows -> DIR/report.md (pipeline/pipeline.hpp).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/pipeline_report.hpp"

namespace app {

using namespace pipeline;

void add_pipeline_command(CLI::App& root) {
  auto o = std::make_shared<PipelineOptions>();
  auto quiet = std::make_shared<bool>(false);
  auto* cmd = root.add_subcommand("pipeline", "DEM run, reduced predictions from its early and late drift "
                                              "windows, and a one-page report (report.md)");
  cmd->add_option("case", o->case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out-dir", o->out_dir, "output folder (run.h5, report.md, pictures)")->capture_default_str();
  cmd->add_flag("--quick", o->quick, "cap the rotation at the late window's start + 3 s (CI; use a tiny case)");
  cmd->add_option("--settings", o->settings_path, "prediction settings (default docs/agreement-settings.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--force", o->force, "replace an existing DIR/run.h5");
  cmd->add_flag("--resume", o->resume, "continue a killed DEM run from DIR/run.h5.ckpt");
  cmd->add_flag("--quiet", *quiet, "no DEM progress line");
  cmd->callback([o, quiet] {
    o->progress = !*quiet;
    const PipelineResult r = run_pipeline(*o, std::cout);
    std::cout << "\n" << window_verdict(r) << "\nreport: " << r.report << "\n";
  });
}

}  // namespace app
