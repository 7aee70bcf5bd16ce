// `tumbler verify agreement`: the DEM against the reduced model's blind prediction
// (docs/agreement.md). --quick runs the pipeline's quick mode on tiny scenes and checks that it
// ran end to end and that its outputs are consistent; --runs DIR tabulates finished study runs.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "dem/io/outputs.hpp"
#include "pipeline/agreement.hpp"
#include "pipeline/pipeline_report.hpp"
#include "reduced/output.hpp"
#include "verify/report.hpp"

namespace app {

using namespace pipeline;

namespace fs = std::filesystem;

void add_verify_agreement(CLI::App& verify_cmd) {
  struct Options {
    bool quick = false, force = false;
    std::vector<std::string> cases, runs;
    std::string out = "agreement-quick", settings, output, csv, state_source;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = verify_cmd.add_subcommand("agreement", "DEM against the reduced model's blind prediction "
                                                     "(--quick: pipeline on tiny scenes; --runs DIR...: study table)");
  auto* quick = cmd->add_flag("--quick", o->quick, "run the pipeline's quick mode on --cases and check its outputs");
  cmd->add_option("--cases", o->cases, "tiny case files for --quick (two or more)")->check(CLI::ExistingFile)->needs(quick);
  cmd->add_option("--out-dir", o->out, "output folder for --quick")->capture_default_str();
  auto* runs = cmd->add_option("--runs", o->runs, "folders of finished run files (*.h5), one or more, e.g. out/study out/paper-study")
                   ->check(CLI::ExistingDirectory)->excludes(quick);
  cmd->add_option("--settings", o->settings, "prediction settings (default docs/agreement-settings.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->output, "--runs: also write the table to this markdown file")->needs(runs);
  cmd->add_option("--csv", o->csv, "--runs: also write one row per run and window to this CSV file "
                                    "(docs/data/agreement-runs.csv)")->needs(runs);
  cmd->add_option("--state-source", o->state_source,
                  "--runs: a finished run file whose /drift_state lends its departures by composition to the "
                  "early tables of the other runs of the same radius and fill (window 'borrowed')")
      ->check(CLI::ExistingFile)->needs(runs);
  cmd->add_flag("--force", o->force, "replace an existing --out or --csv this command wrote");
  cmd->callback([o] {
    if (!o->quick && o->runs.empty())
      throw std::invalid_argument("verify agreement: give --quick (with --cases) or --runs DIR...");
    const AgreementSettings s = read_agreement_settings(o->settings.empty() ? default_agreement_settings_path() : o->settings);
    if (o->quick) {
      if (o->cases.size() < 2)
        throw std::invalid_argument("verify agreement --quick: --cases needs at least two case files, got " +
                                    std::to_string(o->cases.size()));
      verify::Report rep;
      for (const auto& c : o->cases) {
        PipelineOptions po;
        po.case_path = c;
        po.out_dir = (fs::path(o->out) / fs::path(c).stem()).string();
        po.settings_path = s.source;
        po.quick = true;
        po.force = true;
        po.progress = false;
        const PipelineResult r = run_pipeline(po, std::cout);
        check_pipeline(rep, r);
        rep.note(fs::path(c).stem().string() + ": " + window_verdict(r));
      }
      rep.print_table(std::cout);
      if (rep.failures() > 0) exit_code() = 1;
      return;
    }
    // Before any work: replaced only with --force, and only a table this command wrote (its
    // first line, which an empty table has too).
    const auto first_line = [](const std::string& t) { return t.substr(0, t.find('\n')); };
    if (!o->output.empty())
      dem::claim_output({o->output, dem::OutputKind::text, first_line(agreement_table({}, {}, {}, s))}, o->force, o->runs);
    if (!o->csv.empty()) dem::claim_output({o->csv, dem::OutputKind::text, first_line(agreement_csv({}))}, o->force, o->runs);
    std::vector<std::string> running, failed;
    const std::optional<StateSource> source =
        o->state_source.empty() ? std::nullopt : std::optional(read_state_source(o->state_source, s));
    const std::vector<RunRecord> records = evaluate_runs(o->runs, s, running, failed, source ? &*source : nullptr);
    const std::string table = agreement_table(records, running, failed, s, o->state_source);
    std::cout << table;
    if (!o->output.empty()) reduced::write_text_atomically(o->output, table);
    if (!o->csv.empty()) reduced::write_text_atomically(o->csv, agreement_csv(records));
  });
}

}  // namespace app
