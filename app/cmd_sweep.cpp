// `tumbler sweep`: parameter sweeps of our own engine (docs/sweeps.md). expand writes a folder of
// validated cases and a manifest; run advances every point on this machine; task runs one chunk of
// one point (what a Slurm array task runs); slurm writes the job-array script; status and collect
// read the folder.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "dem/io/outputs.hpp"
#include "json_output.hpp"
#include "python_figures.hpp"
#include "reduced/output.hpp"
#include "sweep/collect.hpp"
#include "sweep/runner.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_dir.hpp"

namespace app {

namespace {
namespace fs = std::filesystem;

std::string this_executable() { return fs::read_symlink("/proc/self/exe").string(); }

void print_status(const sweep::SweepDir& d, bool json) {
  Json points = Json::array();
  int counts[4] = {0, 0, 0, 0};
  for (const auto& p : d.points) {
    const auto s = d.state(p);
    ++counts[static_cast<int>(s)];
    points.push_back({{"point", p.index}, {"name", p.name}, {"labels", p.labels}, {"seed", p.seed}, {"state", sweep::to_string(s)}});
  }
  if (json) {
    print_json({{"dir", d.dir},
                {"points", points},
                {"states", {{"pending", counts[0]}, {"resumable", counts[1]}, {"finished", counts[2]}, {"failed", counts[3]}}}});
    return;
  }
  for (const auto& p : points)
    std::printf("%4d  %-40s  %s\n", p["point"].get<int>(), p["name"].get<std::string>().c_str(), p["state"].get<std::string>().c_str());
  std::printf("%zu points: %d pending, %d resumable, %d finished, %d failed\n", d.points.size(), counts[0], counts[1], counts[2],
              counts[3]);
}
}  // namespace

void add_sweep_command(CLI::App& root) {
  auto* cmd = root.add_subcommand("sweep", "Parameter sweeps of the DEM: expand, run (here or on Slurm), collect");
  cmd->require_subcommand(1);

  struct Expand {
    std::string file, dir;
    bool force = false;
  };
  auto e = std::make_shared<Expand>();
  auto* expand = cmd->add_subcommand("expand", "Write a sweep folder: one validated case per point and the manifest");
  expand->add_option("sweep", e->file, "sweep file (TOML)")->required()->check(CLI::ExistingFile);
  expand->add_option("--out-dir", e->dir, "the sweep's folder (cases/, manifest.csv, the runs)")->required();
  expand->add_flag("--force", e->force, "expand into a folder that holds another sweep's manifest");
  expand->callback([e] {
    const auto d = sweep::expand_into(e->file, e->dir, e->force);
    std::printf("%zu points in %s (manifest.csv, cases/)\n", d.points.size(), d.dir.c_str());
  });

  struct Run {
    std::string dir, only;
    int jobs = 1;
    double chunk_s = 1200;
  };
  auto r = std::make_shared<Run>();
  auto* run = cmd->add_subcommand("run", "Advance every unfinished point on this machine, round robin, at the lowest priority");
  run->add_option("dir", r->dir, "sweep folder")->required()->check(CLI::ExistingDirectory);
  run->add_option("--jobs", r->jobs, "points run at a time, in [1, 256]")->check(CLI::Range(1, 256))->capture_default_str();
  run->add_option("--chunk-s", r->chunk_s, "wall seconds a point runs before the next one's turn, in [1, 1e6]")
      ->check(CLI::Range(1.0, 1e6))->capture_default_str();
  run->add_option("--only", r->only, "only the points whose names match this glob (e.g. '*rough2*'); the others wait");
  run->callback([r] {
    const auto d = sweep::open_sweep_dir(r->dir);
    const int failed = sweep::run_local(d, {r->jobs, r->chunk_s, this_executable(), r->only}, std::cout);
    print_status(d, false);
    if (failed > 0) exit_code() = 2;
  });

  struct Task {
    std::string dir;
    std::size_t point = 0;
    double stop_after = 0;
    int threads = 0;
  };
  auto t = std::make_shared<Task>();
  auto* task = cmd->add_subcommand("task", "Run one chunk of one point (a Slurm array task); exit 0 finished, 3 stopped, 2 failed");
  task->add_option("dir", t->dir, "sweep folder")->required()->check(CLI::ExistingDirectory);
  task->add_option("point", t->point, "the point's number (manifest.csv)")->required();
  task->add_option("--stop-after", t->stop_after, "stop, resumable, after this many wall seconds")->check(CLI::PositiveNumber);
  task->add_option("--threads", t->threads, "OpenMP threads (changes no bit)")->check(CLI::Range(1, 256));
  task->callback([t] { exit_code() = sweep::run_task(sweep::open_sweep_dir(t->dir), t->point, {t->stop_after, t->threads}); });

  struct Status {
    std::string dir;
    bool json = false;
  };
  auto st = std::make_shared<Status>();
  auto* status = cmd->add_subcommand("status", "Each point's state (pending, resumable, finished, failed); rewrites manifest.csv");
  status->add_option("dir", st->dir, "sweep folder")->required()->check(CLI::ExistingDirectory);
  status->add_flag("--json", st->json, "print the states as JSON");
  status->callback([st] {
    const auto d = sweep::open_sweep_dir(st->dir);
    sweep::write_manifest(d);
    print_status(d, st->json);
  });

  struct Collect {
    std::string dir, out, plot;
    bool force = false, json = false;
  };
  auto c = std::make_shared<Collect>();
  auto* collect = cmd->add_subcommand("collect", "I_inf ± SE over seeds per point and the reduced model's prediction beside it");
  collect->add_option("dir", c->dir, "sweep folder")->required()->check(CLI::ExistingDirectory);
  collect->add_option("--out", c->out, "the table (CSV; default DIR/collected.csv)");
  collect->add_option("--plot", c->plot, "also draw I_inf against the first numeric axis, one curve per other axis (PNG, matplotlib)");
  collect->add_flag("--force", c->force, "replace an existing --out or --plot this command wrote");
  collect->add_flag("--json", c->json, "print the table as JSON");
  collect->callback([c] {
    const auto d = sweep::open_sweep_dir(c->dir);
    if (c->out.empty()) c->out = (fs::path(c->dir) / "collected.csv").string();
    dem::claim_output({c->out, dem::OutputKind::text, sweep::kCollectedHeader}, c->force);
    if (!c->plot.empty()) dem::claim_output({c->plot, dem::OutputKind::png}, c->force);
    const auto rows = sweep::collect(d);
    reduced::write_text_atomically(c->out, sweep::collected_csv(d, rows));
    if (!c->plot.empty()) draw_with_python({"sweep", c->out, "--out", c->plot, "--force"});
    if (c->json) {
      Json j = Json::array();
      for (const auto& row : rows)
        j.push_back({{"labels", row.labels},         {"seeds", row.seeds},           {"finished", row.finished},
                     {"settled", row.settled},       {"dem_patterns", row.dem_patterns}, {"dem_I_inf", row.dem_i_inf},
                     {"dem_I_err", row.dem_i_err},   {"pred_patterns", row.pred_patterns}, {"pred_I_inf", row.pred_i_inf},
                     {"pred_I_err", row.pred_i_err}, {"pred_error", row.pred_error}});
      print_json({{"dir", d.dir}, {"table", c->out}, {"rows", j}});
    } else {
      std::printf("%zu rows -> %s%s%s\n", rows.size(), c->out.c_str(), c->plot.empty() ? "" : ", ", c->plot.c_str());
    }
  });

  struct Slurm {
    std::string dir, out;
    sweep::SlurmOptions o;
    bool force = false;
  };
  auto s = std::make_shared<Slurm>();
  auto* slurm = cmd->add_subcommand("slurm", "Write the sweep's Slurm job-array script (each task requeues itself until its point is done)");
  slurm->add_option("dir", s->dir, "sweep folder")->required()->check(CLI::ExistingDirectory);
  slurm->add_option("--partition", s->o.partition, "Slurm partition (default: the cluster's)");
  slurm->add_option("--time", s->o.time_limit, "time limit of one allocation, as sbatch --time")->capture_default_str();
  slurm->add_option("--cpus-per-task", s->o.cpus_per_task, "CPUs of one task, also its threads, in [1, 256]")->capture_default_str();
  slurm->add_option("--margin-s", s->o.margin_s, "the run stops this many seconds before the limit")->capture_default_str();
  slurm->add_option("--max-requeues", s->o.max_requeues, "a point still unfinished after this many requeues fails")
      ->check(CLI::Range(0, 1000000))->capture_default_str();
  slurm->add_option("--out", s->out, "the script (default DIR/slurm.sh)");
  slurm->add_flag("--force", s->force, "replace an existing script this command wrote");
  slurm->callback([s] {
    const auto d = sweep::open_sweep_dir(s->dir);
    if (s->out.empty()) s->out = (fs::path(s->dir) / "slurm.sh").string();
    s->o.executable = this_executable();
    const std::string script = sweep::slurm_script(d, s->o);
    dem::claim_output({s->out, dem::OutputKind::text, sweep::kSlurmHeader}, s->force);
    reduced::write_text_atomically(s->out, script);
    fs::permissions(s->out, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
    std::printf("%s: %zu array tasks; submit with: sbatch %s\n", s->out.c_str(), d.points.size(), s->out.c_str());
  });
}

}  // namespace app
