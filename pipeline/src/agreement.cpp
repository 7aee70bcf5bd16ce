#include "pipeline/agreement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "dem/io/run_file.hpp"
#include "reduced/output.hpp"
#include "format.hpp"

namespace pipeline {

namespace fs = std::filesystem;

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

namespace {

std::string wall_name(const DemResult& d) {
  return d.c.wall == dem::WallKind::rough
             ? "rough " + formatted("%.3g", d.c.wall_particle_diameter * 1e3) + " mm (" + d.wall_lattice + ")"
             : "smooth";
}

// Mean of the finite samples of I over [end - span, end] (the last finite one at or before `end`
// when the span holds none).
double index_before(const DemResult& d, double end, double span) {
  double sum = 0;
  int n = 0;
  double last = NAN;
  for (std::size_t k = 0; k < d.t.size() && d.t[k] <= end; ++k) {
    if (!std::isfinite(d.index[k])) continue;
    last = d.index[k];
    if (d.t[k] >= end - span) sum += d.index[k], ++n;
  }
  return n > 0 ? sum / n : last;
}

}  // namespace

RunRecord evaluate_run(const std::string& file, const AgreementSettings& s, const StateSource* source) {
  RunRecord r;
  r.file = file;
  r.dem = read_dem_result(file, s);
  const DemResult& d = r.dem;
  const double t_end = d.t.empty() ? 0.0 : d.t.back();
  // A pass counts by its entry time and closes at its next entry, within a turn: the early table
  // is final one turn after its last entry time, which is the DEM time its prediction needs.
  const double early_final = s.early_to_s + 60.0 / d.c.rpm;
  const std::pair<const char*, double> windows[] = {
      {"drift_early", early_final}, {"drift_late", t_end}, {"drift", t_end}, {"drift_state", t_end}};
  for (const auto& [group, end] : windows) {
    WindowRecord w;
    w.prediction = predict_window(d, group, s);
    w.comparison = compare(d, w.prediction);
    w.verdict = judge(d, w.comparison, s);
    w.window_end_s = end;
    w.dem_index_at_window_end = index_before(d, end, s.persistence_average_s);
    w.blind = d.settled.settled && end < t_end;
    r.windows.push_back(std::move(w));
  }
  if (source) {
    WindowRecord w;
    const std::string refused = borrowing_refused(d, *source);
    w.applies = refused.empty();
    if (w.applies) {
      w.prediction = predict_borrowed(d, r.windows[0].prediction, *source, s);
      w.comparison = compare(d, w.prediction);
      w.verdict = judge(d, w.comparison, s);
    } else {
      w.prediction.error = "not borrowed: " + refused;
    }
    w.window_end_s = early_final;
    w.dem_index_at_window_end = index_before(d, early_final, s.persistence_average_s);
    w.blind = d.settled.settled && early_final < t_end;
    r.windows.push_back(std::move(w));
  }
  return r;
}

std::string agreement_row(const RunRecord& r) {
  const DemResult& d = r.dem;
  std::ostringstream o;
  o << "| " << fs::path(r.file).stem().string() << " | " << wall_name(d) << " | " << formatted("%.2f", d.c.fill) << " | " << d.c.seed << " | "
    << formatted("%.0f", d.t.back()) << " | ";
  if (d.settled.settled) o << formatted("%+.3f", d.settled.i_inf) << " ± " << formatted("%.3f", d.settled.i_inf_error) << " (" << d.pattern << ")";
  else o << "not settled (I " << formatted("%+.3f", d.settled.i_inf) << ", trend " << formatted("%+.3f", d.trend_per_100s) << "/100 s)";
  auto pred = [](const WindowPrediction& w) {
    if (!w.ok) return "— (" + w.error + ")";
    std::string t = reduced::to_string(w.prediction.pattern) + " " + formatted("%+.3f", w.prediction.index_final);
    if (w.spread.samples > 1) t += " ± " + formatted("%.3f", w.spread.index_sd);
    return t;
  };
  auto agree = [](const Comparison& c) { return c.available ? (c.pattern_agrees ? "yes" : "no") : "—"; };
  auto d_index = [](const Comparison& c) {
    return c.available ? formatted("%+.3f", c.d_index) + " ± " + formatted("%.3f", c.d_index_error) : std::string("—");
  };
  auto ratio = [](const Comparison& c) {
    if (!c.available) return std::string("—");
    return formatted("%.2g", c.half_time_ratio) + (std::isfinite(c.half_time_ratio_error) ? " ± " + formatted("%.1g", c.half_time_ratio_error) : "");
  };
  auto verdict = [](const Verdict& v) { return v.available ? (v.agrees() ? "yes" : "no") : "—"; };
  const WindowRecord &e = r.windows[0], &l = r.windows[1], &whole = r.windows[2];
  o << " | " << pred(e.prediction) << " | " << pred(l.prediction) << " | " << pred(whole.prediction) << " | "
    << agree(e.comparison) << " / " << agree(l.comparison) << " | " << d_index(e.comparison) << " / " << d_index(l.comparison)
    << " | " << ratio(e.comparison) << " / " << ratio(l.comparison) << " | " << verdict(e.verdict) << " / " << verdict(l.verdict) << " |\n";
  return o.str();
}

Skill skill(const std::vector<RunRecord>& runs, std::size_t window) {
  Skill k;
  // Every settled run counts, also one whose window gave no prediction: that one predicts no
  // pattern (I = 0) and does not agree.
  std::vector<const RunRecord*> settled;
  for (const auto& r : runs)
    if (r.dem.settled.settled && window < r.windows.size() && r.windows[window].applies) settled.push_back(&r);
  k.runs = settled.size();
  if (k.runs < 2) return k;  // the constant baseline needs another run
  double sum_model = 0, sum_persistence = 0, sum_constant = 0, worst_share = 0;
  for (const RunRecord* r : settled) {
    const double i_inf = r->dem.settled.i_inf;
    double others = 0;
    for (const RunRecord* q : settled) others += q == r ? 0.0 : q->dem.settled.i_inf;
    others /= static_cast<double>(k.runs - 1);
    const WindowRecord& w = r->windows.at(window);
    sum_model += w.comparison.available ? std::fabs(w.comparison.d_index) : std::fabs(i_inf);
    sum_persistence += std::fabs(w.dem_index_at_window_end - i_inf);
    sum_constant += std::fabs(others - i_inf);
    worst_share = std::max(worst_share, w.window_end_s / r->dem.t.back());
    k.agreeing += w.verdict.agrees() ? 1 : 0;
    k.failed += w.comparison.available ? 0 : 1;
  }
  const auto n = static_cast<double>(k.runs);
  k.model = sum_model / n;
  k.persistence = sum_persistence / n;
  k.constant = sum_constant / n;
  k.worst_time_share = worst_share;
  return k;
}

std::vector<RunRecord> evaluate_runs(const std::vector<std::string>& runs_dirs, const AgreementSettings& s,
                                     std::vector<std::string>& running, std::vector<std::string>& failed,
                                     const StateSource* source) {
  std::vector<RunRecord> runs;
  for (const auto& dir : runs_dirs) {
    std::vector<std::string> done, going;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string p = e.path().string();
      if (e.path().extension() == ".h5") done.push_back(p);
      else if (p.size() > 11 && p.compare(p.size() - 11, 11, ".h5.partial") == 0) going.push_back(p);
    }
    std::sort(done.begin(), done.end());
    std::sort(going.begin(), going.end());
    running.insert(running.end(), going.begin(), going.end());
    for (const auto& f : done) {
      try {
        runs.push_back(evaluate_run(f, s, source));
      } catch (const std::exception& e) {
        failed.push_back(fs::path(f).stem().string() + ": " + e.what());
      }
    }
  }
  return runs;
}

std::string agreement_table(const std::vector<RunRecord>& runs, const std::vector<std::string>& running,
                            const std::vector<std::string>& failed, const AgreementSettings& s,
                            const std::string& state_source) {
  std::ostringstream t;
  t << "| run | wall | fill | seed | t [s] | DEM I_inf ± error | predicted, early | predicted, late | whole run (info) | pattern agrees e / l | ΔI e / l | t_half ratio e / l | agrees (all criteria) e / l |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : runs) t << agreement_row(r);
  for (const auto& f : failed) t << "| " << f << " | error | | | | | | | | | | | |\n";
  for (const auto& f : running) t << "| " << fs::path(f).filename().string() << " | runs in progress | | | | | | | | | | | |\n";
  t << "\nCriteria (" << fs::path(s.source).filename().string() << "): a run and window agree when the pattern is equal, |ΔI| <= max(" << formatted("%g", s.di_floor)
    << ", " << formatted("%g", s.di_share) << " |I_inf(DEM)|) and the t_half ratio lies in [1/" << formatted("%g", s.ratio_tolerance) << ", "
    << formatted("%g", s.ratio_tolerance) << "]. Predictions ± their spread over the drift tables resampled within their sampling error ("
    << s.uncertainty_samples << " samples); ΔI = I_pred - I_inf(DEM) ± the DEM's block-mean error and that spread in quadrature; "
       "\"whole run\" is the prediction from /drift (all entries), for information only.\n\n";
  t << "| window | settled runs | agree | mean \\|ΔI\\| (model) | persistence | constant | skill (beats both) | DEM time used / to settle (worst) |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  const std::string names[] = {"early", "late", "", "", "early + state of " + fs::path(state_source).stem().string()};
  for (std::size_t w : {std::size_t{0}, std::size_t{1}, kBorrowedWindow}) {
    if (w == kBorrowedWindow && state_source.empty()) break;
    const Skill k = skill(runs, w);
    t << "| " << names[w] << " | " << k.runs << (k.failed ? " (" + std::to_string(k.failed) + " without a prediction)" : "")
      << " | " << k.agreeing << " | ";
    if (k.runs < 2) {
      t << "— | — | — | needs 2 settled runs | — |\n";
      continue;
    }
    t << formatted("%.3f", k.model) << " | " << formatted("%.3f", k.persistence) << " | " << formatted("%.3f", k.constant) << " | "
      << (k.beats_both() ? "yes" : "no") << " | " << formatted("%.2f", k.worst_time_share)
      << (k.worst_time_share <= s.max_time_share ? " (within " : " (beyond ") << formatted("%g", s.max_time_share) << ") |\n";
  }
  t << "\nBaselines: persistence predicts the DEM's own I at the time the window's table is final (mean over the last "
    << formatted("%g", s.persistence_average_s) << " s before it; the early table one turn after its last entry time, the late one at "
       "the run's end); constant predicts, for each run, the mean I_inf of the other settled runs. A window without a "
       "prediction counts as predicting no pattern (I = 0).\n";
  return t.str();
}

std::string agreement_csv(const std::vector<RunRecord>& runs) {
  std::ostringstream o;
  o << "run,radius_m,wall,wall_d_mm,wall_lattice,fill,fill_achieved,seed,settled,dem_pattern,dem_I_inf,dem_I_err,dem_t_settle_s,"
       "window,blind,pred_pattern,pred_I_inf,pred_I_err,dI,dI_tolerance,t_half_ratio,pattern_agrees,dI_agrees,"
       "ratio_agrees,agrees,window_end_s,dem_I_at_window_end,time_share\n";
  auto g = [](double v) { return std::isfinite(v) ? formatted("%.6g", v) : std::string(); };
  auto b = [](bool v) { return std::string(v ? "true" : "false"); };
  const char* names[] = {"early", "late", "whole", "state", "borrowed"};
  for (const auto& r : runs) {
    const DemResult& d = r.dem;
    const bool settled = d.settled.settled;
    for (std::size_t w = 0; w < r.windows.size(); ++w) {
      const WindowRecord& x = r.windows[w];
      if (!x.applies) continue;
      const WindowPrediction& p = x.prediction;
      o << fs::path(r.file).stem().string() << ',' << g(d.c.radius) << ',' << (d.c.wall == dem::WallKind::rough ? "rough" : "smooth")
        << ',' << (d.c.wall == dem::WallKind::rough ? g(d.c.wall_particle_diameter * 1e3) : std::string()) << ','
        << d.wall_lattice << ',' << g(d.c.fill)
        << ',' << g(d.fill_achieved) << ',' << d.c.seed << ',' << b(settled) << ',' << d.pattern << ','
        << g(d.settled.i_inf) << ',' << g(d.settled.i_inf_error) << ',' << (settled ? g(d.t.back()) : std::string()) << ','
        << names[w] << ',' << b(x.blind) << ',' << (p.ok ? reduced::to_string(p.prediction.pattern) : std::string()) << ','
        << (p.ok ? g(p.prediction.index_final) : std::string()) << ',' << (p.ok && p.spread.samples > 1 ? g(p.spread.index_sd) : std::string())
        << ',' << g(x.comparison.d_index) << ',' << g(x.verdict.d_index_tolerance) << ',' << g(x.comparison.half_time_ratio) << ',';
      if (x.verdict.available)
        o << b(x.verdict.pattern) << ',' << b(x.verdict.d_index) << ',' << b(x.verdict.ratio) << ',' << b(x.verdict.agrees());
      else
        o << ",,,";
      o << ',' << g(x.window_end_s) << ',' << g(x.dem_index_at_window_end) << ','
        << (settled ? g(x.window_end_s / d.t.back()) : std::string()) << '\n';
    }
  }
  return o.str();
}

}  // namespace pipeline
