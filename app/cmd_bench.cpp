// `tumbler bench --scene NAME`: DEM throughput on a named benchmark scene (docs/performance.md).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "bench/throughput.hpp"
#include "commands.hpp"
#include "dem/io/outputs.hpp"
#include "dem/tumbler/scene.hpp"

namespace app {

void add_bench_command(CLI::App& root) {
  auto o = std::make_shared<dem::BenchOptions>();
  auto json = std::make_shared<bool>(false);
  // Read signed, so that a negative count gets our message rather than a conversion error.
  auto steps = std::make_shared<std::pair<long long, long long>>(static_cast<long long>(o->steps),
                                                                 static_cast<long long>(o->analysis_every));
  auto* cmd = root.add_subcommand("bench", "DEM throughput on a benchmark scene (particle-steps per second)");
  // Ranges are checked by dem::check_bench_options, whose messages name option, value and range.
  cmd->add_option("--scene", o->scene, "scaled-smooth | scaled-rough | paper-smooth | loose")->capture_default_str();
  cmd->add_option("--steps", steps->first, "measured steps per repeat")->capture_default_str();
  cmd->add_option("--warmup", o->warmup,
                  "steps after the start of rotation before measuring (default: 2000; scaled-rough 25000; loose 5000)");
  cmd->add_option("--threads", o->threads, "OpenMP threads, in [1, 256]")->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "measured repeats, in [1, 1000]; the median is reported")->capture_default_str();
  cmd->add_option("--bed-data", o->bed_data,
                  "LAMMPS data file of the settled bed (default: bench/data/lammps/tumbler/"
                  "settled_R0.035.data from --repo)");
  cmd->add_option("--repo", o->repo_root, "repository root the default --bed-data is found from")->capture_default_str();
  cmd->add_flag("--settle-soft", o->settle_soft, "paper-smooth: settle 0.05 s instead of 0.5 s (not a settled bed)");
  cmd->add_flag("!--no-energy", o->energy, "switch off energy tracking (on in `tumbler run`)");
  cmd->add_option("--analysis-every", steps->second, "steps between on-line analysis samples (0: none)")
      ->capture_default_str();
  cmd->add_option("--radius", o->radius, "loose scene: tumbler radius [m]")->capture_default_str();
  cmd->add_option("--skin", o->skin, "neighbour skin [m] (0: the case default, 0.1 d_small)")->capture_default_str();
  cmd->add_option("--near-share", o->near_share, "near lists' skin as a share of the skin, in (0, 1] (0: the default)")
      ->capture_default_str();
  cmd->add_option("--settle", o->settle,
                  "loose scene: settle the bed by dem::settle for this many seconds first, so that it has contacts "
                  "(0: not settled)")->capture_default_str();
  cmd->add_option("--bed", o->bed_in, "loose scene: start from this bed (as written by --save-bed or `tumbler run --bed-out`)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--save-bed", o->bed_out, "write the bed here after the settle (to measure it again with --bed)");
  cmd->add_option("--collision-time", o->collision_time, "collision time tc [s] (0: the shared scene's 1e-4)")
      ->capture_default_str();
  cmd->add_option("--dt-ratio", o->dt_ratio, "tc / dt (0: the shared scene's 50)")->capture_default_str();
  cmd->add_option("--resort", o->resort_every,
                  "steps between spatial re-sorts of the particles (0: never; default: the scenes' setting)");
  cmd->add_option("--prefetch-from", o->prefetch_from,
                  "particles from which the pair loop prefetches the far side of the pairs ahead (0: always; "
                  "default: dem::Simulation::kPrefetchFrom = 20000)");
  cmd->add_flag("--shuffle", o->shuffle,
                "shuffle the particles' memory order at the start of rotation (a long run's decayed order)");
  cmd->add_flag("--order-study", o->order_study,
                "after the warm-up, log the cost sorted by x, shuffled and re-sorted, interleaved (--repeat rounds of --steps each)");
  cmd->add_flag("--thread-study", o->thread_study,
                "after the warm-up, log the 2-thread efficiency from --repeat interleaved rounds of 1 and --threads threads");
  cmd->add_flag("--json", *json, "print the result as JSON on stdout");
  auto force = std::make_shared<bool>(false);
  cmd->add_flag("--force", *force, "replace an existing --save-bed file this program wrote");
  cmd->callback([o, json, steps, cmd, force] {
    // Negative values stand for "the scene's default" inside BenchOptions; given, they are mistakes.
    const std::string steps_range = "in [1, " + std::to_string(dem::kMaxBenchSteps) + "]";
    const std::tuple<const char*, long long, std::string> counts[] = {{"--steps", steps->first, steps_range},
                                                                      {"--analysis-every", steps->second, ">= 0"},
                                                                      {"--warmup", o->warmup, ">= 0"},
                                                                      {"--resort", o->resort_every, ">= 0"},
                                                                      {"--prefetch-from", o->prefetch_from, ">= 0"}};
    for (const auto& [name, v, range] : counts)
      if (cmd->count(name) > 0 && v < 0)
        throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) + ": must be " + range);
    o->steps = static_cast<std::uint64_t>(steps->first);
    o->analysis_every = static_cast<std::uint64_t>(steps->second);
    if (!o->bed_out.empty()) dem::claim_output({o->bed_out, dem::OutputKind::text, dem::kBedHeader}, *force, {o->bed_in});
    const auto r = dem::run_bench(*o, std::cerr);  // checks the rest first (dem::check_bench_options)
    if (*json) dem::print_bench_json(std::cout, r);
    else dem::print_bench(std::cout, r);
  });
}

}  // namespace app
