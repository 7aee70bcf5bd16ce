// `tumbler verify agreement`: the DEM against the reduced model's blind prediction
// (docs/agreement.md). --quick runs the pipeline's quick mode on tiny scenes and checks that it
// ran end to end and that its outputs are consistent; --runs DIR tabulates finished study runs.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>

#include "commands.hpp"
#include "dem/run_file.hpp"
#include "pipeline.hpp"
#include "pipeline_report.hpp"
#include "reduced/output.hpp"
#include "verify/report.hpp"

namespace app {

namespace fs = std::filesystem;

namespace {

std::string num(const char* fmt, double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// Consistency of one pipeline run's outputs.
void check_pipeline(verify::Report& rep, const PipelineResult& r) {
  const std::string g = fs::path(r.case_used).stem().string();
  rep.add_property(g, "run file complete", dem::read_attribute_int(r.run_file, "complete") == 1, "RunFile::finish");
  for (const WindowPrediction* w : {&r.early, &r.late}) {
    rep.add_property(g, w->group + ": passes entered and >= 2 table rows", w->passes > 0 && w->x.size() >= 2,
                     "PassTracker windows");
    // A window's counts are a subset of the whole run's, row by row.
    bool subset = !w->x.empty();
    try {
      const auto x = dem::read_dataset(r.run_file, "/drift/x_m"), ns = dem::read_dataset(r.run_file, "/drift/n_small"),
                 nl = dem::read_dataset(r.run_file, "/drift/n_large");
      for (std::size_t k = 0; k < w->x.size(); ++k) {
        const auto it = std::find(x.begin(), x.end(), w->x[k]);
        if (it == x.end()) { subset = false; break; }
        const auto j = static_cast<std::size_t>(it - x.begin());
        subset = subset && w->n_small[k] <= ns[j] && w->n_large[k] <= nl[j];
      }
    } catch (const std::exception&) {
      subset = false;
    }
    rep.add_property(g, w->group + ": counts within the whole run's (/drift), row by row", subset, "entry-time windows");
    rep.add_property(g, w->group + ": reduced prediction made", w->ok, w->ok ? "reduced::predict" : w->error);
    if (!w->ok) continue;
    const auto& p = w->prediction;
    const auto [lo, hi] = std::minmax_element(p.transient.index.begin(), p.transient.index.end());
    rep.add_property(g, w->group + ": -I_max(f,1-phi) <= I(t) <= I_max(f,phi)",
                     *lo >= p.index_min - 1e-9 && *hi <= p.index_max + 1e-9, "perfect bands (docs/reduced-model.md sec. 1)");
    rep.add(g, w->group + ": relative large-volume change", p.transient.max_volume_error, 0.0, 1e-8,
            "conservative scheme (docs/reduced-model.md sec. 5)");
  }
  double started = 0;
  try {
    for (double v : dem::read_dataset(r.run_file, "/trajectory_starts/started")) started += v;
  } catch (const std::exception&) {
  }
  rep.add_property(g, "averaged trajectories recorded (starts > 0)", started > 0, "TrajectoryAverager");
  std::ifstream in(r.report);
  std::stringstream text;
  text << in.rdbuf();
  const std::string md = text.str();
  bool pictures = !md.empty();
  int n = 0;
  const std::regex img(R"(\]\(([^)]+\.png)\))");
  for (std::sregex_iterator it(md.begin(), md.end(), img), end; it != end; ++it, ++n)
    pictures = pictures && fs::exists(fs::path(r.report).parent_path() / (*it)[1].str());
  rep.add_property(g, "report.md written, its " + std::to_string(n) + " pictures exist", pictures && n >= 3, "pipeline report");
  rep.add_property(g, "report says \"DEM not settled\" exactly when the settled test failed",
                   (md.find("DEM not settled") != std::string::npos) == !r.dem.settled.settled, "settled test");
}

std::string row_for(const std::string& file, const AgreementSettings& s) {
  const DemResult d = read_dem_result(file, s);
  const WindowPrediction e = predict_window(d, "drift_early", s), l = predict_window(d, "drift_late", s),
                         whole = predict_window(d, "drift", s);
  const Comparison ce = compare(d, e), cl = compare(d, l);
  std::ostringstream o;
  const std::string wall = d.c.wall == dem::WallKind::rough ? "rough " + num("%.3g", d.c.wall_particle_diameter * 1e3) + " mm" : "smooth";
  o << "| " << fs::path(file).stem().string() << " | " << wall << " | " << num("%.2f", d.c.fill) << " | " << d.c.seed << " | "
    << num("%.0f", d.t.back()) << " | ";
  if (d.settled.settled) o << num("%+.3f", d.settled.i_inf) << " ± " << num("%.3f", d.settled.i_inf_error) << " (" << d.pattern << ")";
  else o << "not settled (I " << num("%+.3f", d.settled.i_inf) << ", trend " << num("%+.3f", d.trend_per_100s) << "/100 s)";
  auto pred = [](const WindowPrediction& w) {
    if (!w.ok) return "— (" + w.error + ")";
    std::string t = reduced::to_string(w.prediction.pattern) + " " + num("%+.3f", w.prediction.index_final);
    if (w.spread.samples > 1) t += " ± " + num("%.3f", w.spread.index_sd);
    return t;
  };
  auto agree = [](const Comparison& c) { return c.available ? (c.pattern_agrees ? "yes" : "no") : "—"; };
  auto d_index = [](const Comparison& c) {
    return c.available ? num("%+.3f", c.d_index) + " ± " + num("%.3f", c.d_index_error) : std::string("—");
  };
  auto ratio = [](const Comparison& c) {
    if (!c.available) return std::string("—");
    return num("%.2g", c.half_time_ratio) + (std::isfinite(c.half_time_ratio_error) ? " ± " + num("%.1g", c.half_time_ratio_error) : "");
  };
  o << " | " << pred(e) << " | " << pred(l) << " | " << pred(whole) << " | " << agree(ce) << " / " << agree(cl) << " | "
    << d_index(ce) << " / " << d_index(cl) << " | " << ratio(ce) << " / " << ratio(cl) << " |\n";
  return o.str();
}

}  // namespace

void add_verify_agreement(CLI::App& verify_cmd) {
  struct Options {
    bool quick = false;
    std::vector<std::string> cases;
    std::string out = "agreement-quick", runs, settings, output;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = verify_cmd.add_subcommand("agreement", "DEM against the reduced model's blind prediction "
                                                     "(--quick: pipeline on tiny scenes; --runs DIR: study table)");
  auto* quick = cmd->add_flag("--quick", o->quick, "run the pipeline's quick mode on --cases and check its outputs");
  cmd->add_option("--cases", o->cases, "tiny case files for --quick (two or more)")->check(CLI::ExistingFile)->needs(quick);
  cmd->add_option("--out", o->out, "output directory for --quick")->capture_default_str();
  auto* runs = cmd->add_option("--runs", o->runs, "directory of finished run files (*.h5), e.g. out/study")
                   ->check(CLI::ExistingDirectory)->excludes(quick);
  cmd->add_option("--settings", o->settings, "prediction settings (default docs/agreement-settings.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--output", o->output, "--runs: also write the table to this markdown file")->needs(runs);
  cmd->callback([o] {
    if (!o->quick && o->runs.empty())
      throw std::invalid_argument("verify agreement: give --quick (with --cases) or --runs DIR");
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
    std::vector<std::string> done, running;
    for (const auto& e : fs::directory_iterator(o->runs)) {
      const std::string p = e.path().string();
      if (e.path().extension() == ".h5") done.push_back(p);
      else if (p.size() > 11 && p.compare(p.size() - 11, 11, ".h5.partial") == 0) running.push_back(p);
    }
    std::sort(done.begin(), done.end());
    std::sort(running.begin(), running.end());
    std::ostringstream t;
    t << "| run | wall | fill | seed | t [s] | DEM I_inf ± error | predicted, early | predicted, late | whole run (info) | pattern agrees e / l | ΔI e / l | t_half ratio e / l |\n"
      << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& f : done) {
      try {
        t << row_for(f, s);
      } catch (const std::exception& e) {
        t << "| " << fs::path(f).stem().string() << " | error: " << e.what() << " | | | | | | | | | | |\n";
      }
    }
    for (const auto& f : running) t << "| " << fs::path(f).filename().string() << " | runs in progress | | | | | | | | | | |\n";
    t << "\nSettings: " << s.source << "; predictions ± their spread over the drift tables resampled within their sampling error (" << s.uncertainty_samples << " samples); ΔI = I_pred - I_inf(DEM) ± the DEM's block-mean error and that spread in quadrature; ratio = t_half(pred)/t_half(DEM) ± the prediction's spread; \"whole run\" is the prediction from /drift (all entries), shown for information only.\n";
    std::cout << t.str();
    if (!o->output.empty()) reduced::write_text_atomically(o->output, t.str());
  });
}

}  // namespace app
