// `tumbler combine RUN.h5 ...`: runs of one case over several seeds, combined with error bars.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "json_output.hpp"
#include "dem/tumbler/combine.hpp"
#include "dem/io/outputs.hpp"
#include "dem/io/pictures.hpp"

namespace app {

void add_combine_command(CLI::App& root) {
  struct Options {
    std::vector<std::string> runs;
    std::string plot;
    bool force = false, json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand("combine", "Combine runs of one case over several seeds");
  cmd->add_option("runs", o->runs, "completed run files (.h5)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--plot", o->plot, "write the mean I(t) with its standard-error band to this PNG");
  cmd->add_flag("--force", o->force, "replace an existing --plot");
  cmd->add_flag("--json", o->json, "print the combination as JSON (the per-seed I_inf, their mean and I(t) across seeds)");
  cmd->callback([o] {
    if (!o->plot.empty()) dem::claim_output({o->plot, dem::OutputKind::png}, o->force, o->runs);
    const auto c = dem::combine_runs(o->runs);
    if (o->json) {
      Json j;
      j["runs"] = o->runs;
      j["I_inf"] = c.i_inf;
      j["I_inf_mean"] = c.i_inf_mean;
      j["I_inf_error"] = c.i_inf_error;
      j["series"] = {{"t_s", c.time}, {"segregation_index_mean", c.mean_index}, {"standard_error", c.standard_error}};
      print_json(j);
    } else {
      std::printf("%zu runs; I_inf per seed:", c.runs);
      for (double x : c.i_inf) std::printf(" %+.4f", x);
      std::printf("\nI_inf over seeds = %+.4f +- %.4f (standard error)\n", c.i_inf_mean, c.i_inf_error);
      std::printf("I(t_end) over seeds = %+.4f +- %.4f at t = %.3f s\n", c.mean_index.back(), c.standard_error.back(),
                  c.time.back());
    }
    if (!o->plot.empty()) {
      std::vector<double> lo, hi;
      for (std::size_t k = 0; k < c.time.size(); ++k) {
        lo.push_back(c.mean_index[k] - c.standard_error[k]);
        hi.push_back(c.mean_index[k] + c.standard_error[k]);
      }
      dem::plot_series_png(o->plot, "I(t), mean over seeds +- standard error", "t [s]", "I", c.time,
                           {{"mean", c.mean_index}, {"mean - SE", lo}, {"mean + SE", hi}});
    }
  });
}

}  // namespace app
