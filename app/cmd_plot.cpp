// `tumbler plot RUN.h5 ...`: the paper-like figures of run files, drawn by python/tumbler_plot.py
// (matplotlib): the surface and the y = 0 section with axes in mm, a scale bar, the time and a
// species legend; I(t) of several seeds with a shaded standard-error band; the drift tables with
// error bars; the space-time plot of the large particles' axial concentration.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "python_figures.hpp"

namespace app {

void add_plot_command(CLI::App& root) {
  struct Options {
    std::vector<std::string> runs;
    std::string what, out_dir, format = "png";
    int snapshot = 0;
    double time = 0;
    bool force = false, allow_partial = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand("plot", "Figures of run files: surface, section, index, drift, spacetime (matplotlib)");
  cmd->add_option("runs", o->runs, "run files (tumbler run); several seeds of one case share the index figure")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--what", o->what, "comma-separated: surface, section, index, drift, spacetime (default: all the files have)");
  cmd->add_option("--out-dir", o->out_dir, "folder of the figures (default: beside each run file)");
  cmd->add_option("--format", o->format, "png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}))->capture_default_str();
  auto* snapshot = cmd->add_option("--snapshot", o->snapshot, "surface and section of snapshot N (0 the first, -1 the last)");
  auto* time = cmd->add_option("--time", o->time, "surface and section of the snapshot nearest this rotation time [s]");
  snapshot->excludes(time);
  cmd->add_flag("--force", o->force, "replace figures this program wrote");
  cmd->add_flag("--allow-partial", o->allow_partial, "read runs that are still going (.partial)");
  cmd->callback([o, snapshot, time] {
    std::vector<std::string> args = o->runs;
    if (!o->what.empty()) args.insert(args.end(), {"--what", o->what});
    if (!o->out_dir.empty()) args.insert(args.end(), {"--out-dir", o->out_dir});
    args.insert(args.end(), {"--format", o->format});
    if (snapshot->count() > 0) args.insert(args.end(), {"--snapshot", std::to_string(o->snapshot)});
    if (time->count() > 0) {
      char t[32];
      std::snprintf(t, sizeof t, "%.17g", o->time);
      args.insert(args.end(), {"--time", t});
    }
    if (o->force) args.push_back("--force");
    if (o->allow_partial) args.push_back("--allow-partial");
    draw_with_python(args);
  });
}

}  // namespace app
